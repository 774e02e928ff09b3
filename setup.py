from setuptools import setup, find_packages

setup(
    name='pysph_adaptive',
    version='0.1.0',
    description='Adaptive particle resolution for multiphase (liquid-gas) '
                'SPH on PySPH, after Yang & Kong',
    long_description=open('README.md').read() if __import__('os').path.exists('README.md') else '',
    long_description_content_type='text/markdown',
    packages=find_packages(include=['pysph_adaptive', 'pysph_adaptive.*']),
    # Cython source compiled at first use (pysph_adaptive.nnps).
    package_data={'pysph_adaptive': ['*.pyx', 'data/*.csv']},
    python_requires='>=3.9',
    install_requires=[
        'pysph==1.0b2', 'compyle>=0.9.1', 'cyarray>=1.2', 'numpy>=2,<3',
        'Cython>=3', 'h5py', 'scipy', 'matplotlib', 'contourpy', 'setuptools',
        'mako',
    ],
    extras_require={'test': ['pytest', 'pytest-xdist']},
    entry_points={'console_scripts': [
        'pysph-adaptive = pysph_adaptive.__main__:main']},
    license='BSD-3-Clause',
)
