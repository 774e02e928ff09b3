import os

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run_app(app, tmp_path, *args):
    """Run an Application quietly in tmp_path; return the app."""
    argv = ['-d', str(tmp_path), '-q'] + [str(a) for a in args]
    app.run(argv)
    return app


@pytest.fixture
def run():
    return run_app


def load_benchmark(name):
    """Import ``benchmarks/<name>.py`` as a module (benchmarks/ is not a
    package)."""
    import importlib.util
    spec = importlib.util.spec_from_file_location(
        name, os.path.join(ROOT, 'benchmarks', name + '.py'))
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod
