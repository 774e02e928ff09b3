"""Scenes reject bad input with a one-line message before compiling."""
import pytest

from pysph_adaptive.scenes.drop_impact_wet import DropImpactWet


@pytest.mark.parametrize('args, match', [
    (['--level', '7'], 'level must be one of 0, 1, 2, 3'),
    (['--dx=-1e-4'], 'dx .* must be > 0'),
    (['--dx', '1e-3'], 'dx must be <='),
    (['--tf=-1'], r'tf \(end time\) must be finite and > 0'),
    (['--tf', 'nan'], r'tf \(end time\) must be finite and > 0'),
    (['--tf', 'inf'], r'tf \(end time\) must be finite and > 0'),
    (['--size', 'huge'], 'invalid choice'),
    (['--scheme-as-printed', '--gamma-s', '1.3'],
     'gamma_s must be > 2 gamma_m'),
    (['--c-gas', '0'], r'--c-gas \(gas sound speed .*\) must be > 0'),
    (['--rep-eps', '1.2'], r'--rep-eps .* must be in \(0, 1\)'),
    (['--U0=-5'], 'U0'),
    (['--lattice-phase', '1'], r'lattice-phase must be in \[0, 1\)'),
    (['--fine-within=-1e-3'], r'fine-within .* must be finite and >= 0'),
    (['--fine-near-drop', 'nan'], r'fine-near-drop .* finite and >= 0'),
    (['--cr-gas', '1.5'], r'--cr-gas .* \[1, 1.2\]'),
    (['--cr-liquid', '0.9'], r'cr-liquid .* \[1, 1.2\]'),
    (['--gamma-s', '1.2'], 'gamma_s must be > 2 gamma_m'),
    (['--gamma-m', '1.0'], r'--gamma-m .* \(0, 1\)'),
    (['--split-lambda', '0.8'], r'--split-lambda .* \[0.5, 0.7\]'),
    (['--band-k', '0'], '--band-k .* > 0'),
    (['--band-every', '0'], '--band-every .* must be an integer >= 1'),
    (['--merge-every', '0'], '--merge-every .* must be an integer >= 1'),
    (['--reorder-every=-1'], r'--reorder-every .* must be an integer >= 0'),
    (['--coarsest-level', '5'], 'coarsest-level must be one of'),
    (['--output-at-times', '1.0'], r'output-at-times must lie in \(0, tf'),
    (['--max-speed', '0'], '--max-speed .* must be > 0'),
    (['--neighbour-count', 'exact'], 'invalid choice'),
    (['--shift-coeff=-1'], r'--shift-coeff .* must be >= 0'),
    (['--shift-coeff', '1', '--shift-phases', 'oil'],
     "shift_phases: 'oil' is not a phase of this scene"),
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


# Every scene: (module, class, arguments, message)
SCENE_CASES = [
    ('drop_impact_dry', 'DropImpactDry', ['--drops', '4'], 'drops must be 1, 2 or 3'),
    ('drop_impact_dry', 'DropImpactDry', ['--dx', '0'], 'dx .* must be > 0'),
    ('drop_impact_dry', 'DropImpactDry', ['--tf', '0'], r'tf \(end time\) must be finite and > 0'),
    ('drop_impact_pool', 'DropImpactPool', ['--cr-liquid', '1.3'], r'--cr-liquid .* \[1, 1.2\]'),
    ('drop_impact_pool', 'DropImpactPool', ['--c-liquid=-1'], r'--c-liquid \(liquid sound speed .*\) must be > 0'),
    ('drop_impact_pool', 'DropImpactPool', ['--p-ref=-1'], '--p-ref .* must be >= 0'),
    ('cylinder_water_entry', 'CylinderWaterEntry', ['--body-density', '0'], 'body-density must be finite and > 0'),
    ('cylinder_water_entry', 'CylinderWaterEntry', ['--dx', '0.02'], r'dx \(finest spacing\) must be in \(0, 0.011\]'),
    ('cylinder_water_entry', 'CylinderWaterEntry', ['--dx-max', '0.001'], 'dx-max must be in'),
    ('cylinder_water_entry', 'CylinderWaterEntry', ['--level', '7'], 'level must be one of 0, 1, 2, 3, 4'),
    ('cylinder_water_entry', 'CylinderWaterEntry', ['--U0=-1'], 'U0'),
    ('cylinder_water_entry', 'CylinderWaterEntry', ['--gamma-m', '0'], r'--gamma-m .* \(0, 1\)'),
    ('dam_break_gate', 'DamBreakGate', ['--gate-speed', '0'], 'gate-speed must be finite and > 0'),
    ('dam_break_gate', 'DamBreakGate', ['--dx', '0.01'], 'three rows in the shallow layer'),
    ('dam_break_gate', 'DamBreakGate', ['--cr-gas', '2'], r'--cr-gas .* \[1, 1.2\]'),
    ('dam_break_gate', 'DamBreakGate', ['--tf=-0.1'], r'tf \(end time\) must be finite and > 0'),
    ('dam_break_gate', 'DamBreakGate', ['--momentum-pressure', 'x'], 'invalid choice'),
    ('cylinder_water_entry', 'CylinderWaterEntry', ['--shift-coeff=-0.5'], r'--shift-coeff .* must be >= 0'),
    # NaN and inf of every scene's own float options
    ('drop_impact_wet', 'DropImpactWet', ['--U0', 'inf'], 'U0 .* must be finite'),
    ('drop_impact_wet', 'DropImpactWet', ['--U0', 'nan'], 'U0 .* must be finite'),
    ('drop_impact_wet', 'DropImpactWet', ['--dx', 'nan'], 'dx .* must be > 0'),
    ('drop_impact_wet', 'DropImpactWet', ['--dx', 'inf'], 'dx must be <='),
    ('cylinder_water_entry', 'CylinderWaterEntry', ['--body-density', 'inf'], 'body-density must be finite'),
    ('cylinder_water_entry', 'CylinderWaterEntry', ['--U0', 'inf'], 'U0 .* must be finite'),
    ('cylinder_water_entry', 'CylinderWaterEntry', ['--sponge-width', '0.5'], r'sponge-width must be in \[0, 0.2\] m'),
    ('cylinder_water_entry', 'CylinderWaterEntry', ['--sponge-width=-0.1'], r'sponge-width must be in \[0, 0.2\] m'),
    ('cylinder_water_entry', 'CylinderWaterEntry', ['--dx', 'nan'], r'dx \(finest spacing\) must be in'),
    ('cylinder_water_entry', 'CylinderWaterEntry', ['--dx-max', 'inf'], 'dx-max must be in'),
    ('dam_break_gate', 'DamBreakGate', ['--gate-speed', 'inf'], 'gate-speed must be finite'),
    ('dam_break_gate', 'DamBreakGate', ['--gate-speed', 'nan'], 'gate-speed must be finite'),
    ('dam_break_gate', 'DamBreakGate', ['--dx', 'inf'], r'dx \(finest spacing\) must be in'),
    ('dam_break_gate', 'DamBreakGate', ['--dx-max', 'nan'], 'dx-max must be in'),
    ('dam_break_gate', 'DamBreakGate', ['--gate-thickness', '0.008'], r'gate-thickness must be in \[2.5 dx = 0.01, 0.05\] m'),
    ('dam_break_gate', 'DamBreakGate', ['--gate-thickness', 'nan'], 'gate-thickness must be in'),
    ('dam_break_gate', 'DamBreakGate', ['--gate-thickness', '0.1'], 'gate-thickness must be in'),
]


@pytest.mark.parametrize('module, cls, args, match', SCENE_CASES)
def test_every_scene_rejects_bad_input(tmp_path, capsys, module, cls, args,
                                       match):
    import importlib
    import re
    app = getattr(importlib.import_module('pysph_adaptive.scenes.' + module), cls)()
    with pytest.raises(SystemExit) as exc:
        app.run(['-d', str(tmp_path), '-q'] + args)
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert re.search(match, err), err
    assert not list(tmp_path.glob('*.hdf5'))
