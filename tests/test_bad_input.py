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
    (['--cr-gas', '1.5'], r'cr-gas .* \[1, 1.2\]'),
    (['--cr-liquid', '0.9'], r'cr-liquid .* \[1, 1.2\]'),
    (['--gamma-s', '1.2'], 'gamma_s must be > 2 gamma_m'),
    (['--gamma-m', '1.0'], r'gamma_m .* \(0, 1\)'),
    (['--split-lambda', '0.8'], r'lam .* \[0.5, 0.7\]'),
    (['--band-k', '0'], 'band_k .* > 0'),
    (['--band-every', '0'], 'band_every must be an integer >= 1'),
    (['--coarsest-level', '5'], 'coarsest-level must be one of'),
    (['--output-at-times', '1.0'], r'output-at-times must lie in \(0, tf'),
    (['--max-speed', '0'], 'max-speed must be > 0'),
    (['--neighbour-count', 'exact'], 'invalid choice'),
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
