"""The package's own Cython modules, compiled at first use.

PySPH compiles its equations with compyle when a run starts and caches
the modules in ``~/.pysph/source``; the package's ``.pyx`` files
(installed beside this one) are compiled the same way, into the same
cache, so that ``pip install`` needs no compiler step of its own and a
second run loads the cached module.
"""
import os
from os.path import dirname, expanduser, join

_MODULES = {}


def load_pyx(filename, depends=(), extra_compile_args=None):
    """The compiled module of ``filename`` (a ``.pyx`` beside this file),
    built with compyle's ``ExtModule`` on first use and cached; ``depends``
    are modules whose change forces a rebuild."""
    if filename not in _MODULES:
        import pysph.base
        from compyle.ext_module import ExtModule, get_platform_dir
        with open(join(dirname(os.path.abspath(__file__)), filename)) as fp:
            src = fp.read()
        root = expanduser(join('~', '.pysph', 'source', get_platform_dir()))
        ext = ExtModule(src, root=root, depends=list(depends),
                        extra_inc_dirs=[dirname(pysph.base.__file__)],
                        extra_compile_args=list(extra_compile_args or []))
        _MODULES[filename] = ext.load()
    return _MODULES[filename]
