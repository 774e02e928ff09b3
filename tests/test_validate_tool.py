"""benchmarks/validate.py's comparisons on synthetic series whose errors
are known (the scene runs themselves are tests/test_validation.py, slow)."""
import os

import numpy as np
import pytest

from conftest import load_benchmark


def _validate():
    return load_benchmark('validate')


def _res(t, options=None, **measured):
    return dict(t=list(t), measured={k: list(v) for k, v in
                                     measured.items()},
                options=options or {}, status=0)


def test_dam_front_speed_error():
    v = _validate()
    from pysph_adaptive.references import stoker_wet_bed
    s = stoker_wet_bed(0.15, 0.018)[2]
    t = np.linspace(0.05, 0.6, 56)
    exact = v.compare_dam({'a': _res(t, surge_front_m=s * (t - 0.04))})
    slow = v.compare_dam({'a': _res(t, surge_front_m=0.9 * s * (t - 0.04))})
    assert exact['runs']['a']['speed_error'] < 1e-9
    assert abs(exact['runs']['a']['delay_s'] - 0.04) < 1e-9
    assert abs(slow['runs']['a']['speed_error'] - 0.1) < 1e-9


def test_drop_penetration_error_and_window():
    v = _validate()
    t = 1e-4 + np.linspace(-2e-5, 1e-4, 25)
    tp = t - 1e-4
    exact = 0.5 * 5.0 * np.maximum(tp, 0) * 1e3
    opts = {'level': 1}
    r0 = v.compare_drop({'a': _res(t, opts, drop_penetration_mm=exact)},
                        'pool')['runs']['a']
    r1 = v.compare_drop({'a': _res(t, opts, drop_penetration_mm=exact +
                                   0.05)}, 'pool')['runs']['a']
    assert r0['error_mean_mm'] < 1e-12
    assert abs(r1['error_mean_mm'] - 0.05) < 1e-12
    assert abs(r1['error_in_spacings'] - 0.5) < 1e-9      # Level 1: 0.1 mm
    # the wet film's window ends at 0.05 ms after contact
    rw = v.compare_drop({'a': _res(t, opts, drop_penetration_mm=exact)},
                        'wet')['runs']['a']
    assert rw['n_compared'] == int(np.sum((tp > 0) & (tp <= 0.5e-4 + 1e-12)))


def test_dry_tip_lagging_wagner_is_counted():
    v = _validate()
    from pysph_adaptive.references import wetted_halfwidth
    t = 1e-4 + np.linspace(1e-5, 1e-4, 10)
    wag = wetted_halfwidth(t - 1e-4, 0.5e-3, 5.0) * 1e3
    ahead = v.compare_drop({'a': _res(t, {'level': 1},
                                      spread_radius_mm=1.5 * wag)},
                           'dry')['runs']['a']
    behind = v.compare_drop({'a': _res(t, {'level': 1},
                                       spread_radius_mm=0.5 * wag)},
                            'dry')['runs']['a']
    assert ahead['lagging_fraction'] == 0.0
    assert behind['lagging_fraction'] == 1.0
    assert abs(ahead['ratio_to_wagner_mean'] - 1.5) < 1e-12


def test_cylinder_band_and_rebound():
    v = _validate()
    from pysph_adaptive.references import cylinder_entry
    t = np.linspace(0, 0.1, 41)
    d, s = cylinder_entry(t, 0.055, 500.0, 1000.0, 2.955)
    r = v.compare_cylinder({'a': _res(t, {'body_density': 500.0},
                                      penetration_m=d, speed_m_s=s)})
    r = r['runs']['a']
    assert r['band_error_max'] < 1e-12          # von Karman is the band edge
    assert r['speed_rebound_after_half_immersion_m_s'] == 0.0
    bumpy = s.copy()
    bumpy[30] += 0.2
    r2 = v.compare_cylinder({'a': _res(t, {'body_density': 500.0},
                                       penetration_m=d, speed_m_s=bumpy)})
    assert abs(r2['runs']['a']['speed_rebound_after_half_immersion_m_s'] -
               (bumpy[30] - bumpy[29])) < 1e-9


def test_cylinder_against_greenhow_lin_points():
    """A history through the experiment's points has no error there; one
    10 % deeper everywhere is 0.1 off at each point deeper than D/10, and
    a run that stops early is compared only at the points it reached."""
    v = _validate()
    from pysph_adaptive.references import greenhow_lin_penetration
    te, de = greenhow_lin_penetration('experiment')
    t = np.union1d(np.linspace(0.0, 0.2, 801), te)     # through the points
    d = np.interp(t, te, de)
    s = np.zeros_like(t)
    exact = v.compare_cylinder({'a': _res(t, {}, penetration_m=d,
                                          speed_m_s=s)})['runs']['a']
    deeper = v.compare_cylinder({'a': _res(t, {}, penetration_m=1.1 * d,
                                           speed_m_s=s)})['runs']['a']
    k = t <= 0.05
    early = v.compare_cylinder({'a': _res(t[k], {}, penetration_m=d[k],
                                          speed_m_s=s[k])})['runs']['a']
    n_deep = int(np.sum(de >= 0.011))
    assert len(exact['experiment_t']) == n_deep == 5
    assert exact['experiment_error_max'] < 1e-12
    assert abs(deeper['experiment_error_mean'] - 0.1) < 1e-12
    assert abs(deeper['experiment_error_max'] - 0.1) < 1e-12
    assert len(early['experiment_t']) == int(np.sum((de >= 0.011) &
                                                    (te <= 0.05)))
    # the published solutions are held against the same points
    pub = v.compare_cylinder({'a': _res(t, {}, penetration_m=d,
                                        speed_m_s=s)})['published']
    assert 0 < pub['sph']['experiment_error_mean'] < 0.5


def test_column_front_against_martin_moyce():
    """A front on the experiment's own points has no error; one a tenth
    of a column ahead is 0.1 off, with a positive bias."""
    v = _validate()
    from pysph_adaptive.references import martin_moyce_front
    T, Z = martin_moyce_front()['a = 2.25 in']
    L, g = 0.05, 9.81
    t = T / np.sqrt(2 * g / L)
    keep = Z <= 3.6
    exact = v.compare_column({'a': _res(t[keep], surge_front_m=Z[keep] * L)})
    ahead = v.compare_column({'a': _res(t[keep],
                                        surge_front_m=(Z[keep] + 0.1) * L)})
    e, a = exact['runs']['a'], ahead['runs']['a']
    assert e['compared_points'] >= 5
    # the other series lies off this one by the experiment's scatter
    assert e['front_error_mean'] < 0.15
    assert abs(a['front_bias'] - e['front_bias'] - 0.1) < 1e-9


def test_term_runs_read_each_launcher_s_defaults():
    """``--terms`` reads the scene's option defaults from its launcher in
    ``examples/`` (which imports the scene's class) and makes one run per
    term whose printed form is not the default: every term of
    ``--scheme-as-printed``, except shifting in the scenes that do not
    shift (the cylinder and the 3D column) and the absorption of lone gas
    particles outside the drop scenes."""
    v = load_benchmark('validate')
    every = {'printed ' + key for key in v.AS_PRINTED}
    for scene, (script, _) in sorted(v.SCENES.items()):
        runs = dict(v.term_runs(script, ['--tf', '1']))
        unshifted = scene in ('cylinder', 'column3d')
        no_lone = scene not in ('wet', 'dry', 'pool')
        assert set(runs) == every - ({'printed shift_coeff'} if unshifted
                                     else set()) - (
            {'printed lone_gas_every'} if no_lone else set()), scene
        assert runs['printed gamma_m'] == ['--tf', '1', '--gamma-m', '0.7']


def test_reuse_leaves_a_run_without_results_alone(tmp_path):
    """``--reuse`` on a run directory with no ``results.json`` (a run
    still writing it, or one that stopped) neither deletes nor re-runs
    it; a finished run reports the command it was made with."""
    v = load_benchmark('validate')
    out = tmp_path / 'run'
    out.mkdir()
    (out / 'keep.hdf5').write_text('')
    res = v.run_scene('drop_impact_wet.py', ['--tf', '1'], str(out),
                      'quick', reuse=True)
    assert res['failed'] and (out / 'keep.hdf5').exists()
    (out / 'results.json').write_text('{"t": [0.0]}')
    (out / 'drop_impact_wet.info').write_text(
        '{"args": ["--tf", "0.5", "--no-adaptive"]}')
    res = v.run_scene('drop_impact_wet.py', ['--tf', '1'], str(out),
                      'quick', reuse=True)
    assert res['command'].endswith('drop_impact_wet.py --tf 0.5 '
                                   '--no-adaptive')


def test_phase_runs_and_their_ensemble():
    """--phases: each of the adaptive and uniform runs again at every
    lattice phase, and the ensemble's mean and spread of the measure."""
    v = _validate()
    base = [('adaptive', ['--tf', '1']), ('uniform', ['--tf', '1',
                                                      '--no-adaptive'])]
    runs = dict(v.phase_runs(base))
    assert len(runs) == 2 * len(v.LATTICE_PHASES)
    assert runs['uniform phase 0.5'] == ['--tf', '1', '--no-adaptive',
                                         '--lattice-phase', '0.5']
    t = 1e-4 + np.linspace(1e-6, 1e-4, 20)
    exact = 0.5 * 5.0 * (t - 1e-4) * 1e3
    series = {label: _res(t, {'level': 1}, drop_penetration_mm=exact + off)
              for label, off in [('adaptive', 0.01), ('uniform', 0.02)] + [
                  (k, 0.03 if k.startswith('adaptive') else 0.02)
                  for k in runs]}
    ens = v.phase_ensemble(v.compare_drop(series, 'pool'))
    a, u = ens['adaptive'], ens['uniform']
    assert abs(a['mean'] - 0.025) < 1e-12 and abs(a['min'] - 0.01) < 1e-12
    assert abs(u['mean'] - 0.02) < 1e-12 and u['std'] < 1e-12
    assert len(a['values']) == 1 + len(v.LATTICE_PHASES)


def test_phases_refuse_a_scene_without_a_lattice_phase(capsys):
    v = _validate()
    with pytest.raises(SystemExit):
        v.main(['--scene', 'dam', '--phases'])
    assert '--phases: the drop scenes only' in capsys.readouterr().err


def test_recorded_commands_hold_no_machine_path(tmp_path):
    v = _validate()
    inside = v.portable('x -d %s/validation_runs/wet_quick_adaptive' % v.ROOT)
    assert inside == 'x -d validation_runs/wet_quick_adaptive'
    outside = v.portable('x -d %s/wet_quick_adaptive --work-dir %s'
                         % (tmp_path, tmp_path), str(tmp_path))
    assert outside == 'x -d WORK_DIR/wet_quick_adaptive --work-dir WORK_DIR'


def test_phases_of_the_runs_asked_for(tmp_path, monkeypatch):
    """--phases --runs L: L and each of L's lattice phases; with a phase
    named in --runs, only the runs named."""
    v = _validate()
    done = []

    def fake_run(script, args, out_dir, size, reuse):
        done.append(os.path.basename(out_dir))
        return dict(command='', failed=True)
    monkeypatch.setattr(v, 'run_scene', fake_run)
    monkeypatch.setattr(v, 'plot', lambda *a: None)
    monkeypatch.setattr(v, 'RESULTS', str(tmp_path))
    monkeypatch.setattr(v, 'DOCS', str(tmp_path))
    v.main(['--scene', 'pool', '--phases', '--runs', 'gas band K 6',
            '--work-dir', str(tmp_path)])
    assert done == ['pool_quick_gas_band_K_6'] + [
        'pool_quick_gas_band_K_6_phase_%g' % f for f in v.LATTICE_PHASES]
    done.clear()
    v.main(['--scene', 'pool', '--phases', '--runs',
            'adaptive,adaptive phase 0.5', '--work-dir', str(tmp_path)])
    assert done == ['pool_quick_adaptive', 'pool_quick_adaptive_phase_0.5']
