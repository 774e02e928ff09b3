"""The scene of docs/adding_a_scene.md is complete: it parses its options,
refuses a bad one and lays out both phases and its walls."""
import os
import re

import numpy as np
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def doc_scene():
    text = open(os.path.join(ROOT, 'docs', 'adding_a_scene.md')).read()
    code = re.search(r'```python\n(.*?)```', text, re.S).group(1)
    ns = {'__name__': 'adding_a_scene'}
    exec(compile(code, 'adding_a_scene.md', 'exec'), ns)
    return ns['ColumnCollapse']


def prepared(cls, tmp_path, *args):
    app = cls(fname='column')
    app.options = app.arg_parse.parse_args(['-d', str(tmp_path), '-q'] +
                                           list(args))
    app.output_dir = str(tmp_path)
    app.consume_user_options()
    return app


def test_the_documented_scene_builds_its_particles(tmp_path):
    app = prepared(doc_scene(), tmp_path)
    assert app.options.c_liquid == 30.0 and app.options.adaptive
    assert set(app.effects.adaptive) == {'liquid', 'gas'}
    arrays = {pa.name: pa for pa in app.create_particles()}
    assert set(arrays) == {'liquid', 'gas', 'wall'}
    liq = arrays['liquid']
    assert liq.get('x').max() < 0.1 and liq.get('y').max() < 0.2
    # hydrostatic: denser at the bottom
    y, rho = liq.get('y'), liq.get('rho')
    assert rho[np.argmin(y)] > rho[np.argmax(y)]
    assert len(np.unique(np.round(arrays['gas'].get('m'), 12))) > 1


def test_the_documented_scene_refuses_a_bad_spacing(tmp_path, capsys):
    with pytest.raises(SystemExit) as exc:
        prepared(doc_scene(), tmp_path, '--dx', '0.05')
    assert exc.value.code == 2
    assert 'five rows across the column' in capsys.readouterr().err
