"""Scenes reject bad input with a one-line message before compiling."""
import pytest

from drop_impact_wet import DropImpactWet


@pytest.mark.parametrize('args, match', [
    (['--level', '7'], 'level must be one of 0, 1, 2, 3'),
    (['--dx=-1e-4'], 'dx .* must be > 0'),
    (['--dx', '1e-3'], 'dx must be <='),
    (['--tf=-1'], r'tf \(end time\) must be > 0'),
    (['--c-gas', '0'], 'gas: sound speed c must be > 0'),
    (['--rep-eps', '1.2'], 'eps'),
    (['--U0=-5'], 'U0'),
])
def test_drop_impact_rejects_bad_input(tmp_path, capsys, args, match):
    app = DropImpactWet()
    with pytest.raises(SystemExit) as exc:
        app.run(['-d', str(tmp_path), '-q'] + args)
    assert exc.value.code == 2
    err = capsys.readouterr().err
    import re
    assert re.search(match, err), err
    # nothing was compiled or written: no output files
    assert not list(tmp_path.glob('*.hdf5')) and not list(tmp_path.glob('*.npz'))
