"""Hard cases stay numerically stable, or are stopped cleanly.

Marker ``stability``.  The CI suite runs the fast ones (a long static tank,
the fast-drop limit case); ``python -m pytest -m stability tests`` runs all,
including the scenes at quick size over the adaptive numbers and the
aggressive ends of the split/merge parameters (tens of minutes).
"""
import importlib
import json

import numpy as np
import pytest
from pysph.solver.utils import get_files, load

from pysph_adaptive.testing import BoxScene

pytestmark = pytest.mark.stability

FLUIDS = ('liquid', 'gas')

# Two layers at rest under gravity in a closed tank, gas adaptive.
TANK = ['--nx', 24, '--ny', 24, '--dx', 1e-3, '--liquid-fraction', 0.4,
        '--gravity', 9.81, '--c-liquid', 20, '--c-gas', 60, '--p-ref', 200,
        '--adaptive', '--cr-gas', 1.2, '--coarsen', 2, '--band-every', 20,
        '--tf', 10]


def test_static_tank_long_run(run, tmp_path):
    """4000 steps, 10 x the other tank tests.  Measured: count constant,
    spurious speed 0.047 m/s in the water and 5.8 m/s in the air (the
    air's sound speed is 60 m/s; docs/stability.md)."""
    app = run(BoxScene(fname='tank'), tmp_path, *TANK, '--max-steps', 4000,
              '--pfreq', 1000, '--monitor-every', 100)
    assert app.solver.count == 4000
    mon = app.stability_monitor()
    assert mon.checks == 40
    assert mon.extremes['liquid']['max_speed'] < 0.1
    assert mon.extremes['gas']['max_speed'] < 10.0
    assert mon.extremes['liquid']['max_density_error'] < 0.01
    files = get_files(str(tmp_path), 'tank')
    first, last = load(files[0])['arrays'], load(files[-1])['arrays']
    for ph in FLUIDS:
        n0, n1 = len(first[ph].get('x')), len(last[ph].get('x'))
        assert abs(n1 - n0) <= 0.02 * n0, (ph, n0, n1)
        m0 = first[ph].get('m').sum()
        assert abs(last[ph].get('m').sum() - m0) <= 1e-12 * m0


def test_fast_drop_survives_the_impact(run, tmp_path):
    """The wet film at twice the paper's impact speed (10 m/s), uniform
    Level 0, through the impact to 0.3 ms: the impact compresses the water
    by about U0/c_l = 0.1.  It must finish with finite fields and the
    liquid's density error below 0.08 (measured: 0.067; the gas reaches
    248 m/s, under its 300 m/s sound speed)."""
    from pysph_adaptive.scenes.drop_impact_wet import DropImpactWet
    app = DropImpactWet(fname='fast')
    run(app, tmp_path, '--U0', 10, '--level', 0, '--no-adaptive',
        '--tf', 0.3e-3, '--pfreq', 200, '--monitor-every', 20)
    assert app.solver.t >= 0.3e-3 * (1 - 1e-9)
    ext = app.stability_monitor().extremes
    assert ext['liquid']['max_density_error'] < 0.08
    for f in get_files(str(tmp_path), 'fast'):
        data = load(f)['arrays']
        for ph in FLUIDS:
            for prop in ('x', 'y', 'u', 'v', 'rho'):
                assert np.all(np.isfinite(data[ph].get(prop))), (f, prop)


# -- the full set (long) ---------------------------------------------------
QUICK_SCENES = [
    ('drop_impact_wet', 'DropImpactWet', 'gas'),
    ('drop_impact_dry', 'DropImpactDry', 'gas'),
    ('drop_impact_pool', 'DropImpactPool', 'both'),
    ('cylinder_water_entry', 'CylinderWaterEntry', 'liquid'),
    ('dam_break_gate', 'DamBreakGate', 'both'),
]
VARIANTS = [
    ('cr1.05', ['1.05']), ('cr1.1', ['1.1']), ('cr1.2', ['1.2']),
    ('gamma-limits', ['1.2', '--gamma-s', '1.3', '--gamma-m', '0.6']),
    # lambda only acts when a particle splits.  At C_r = 1.2 a particle
    # must cross two band edges before its mass ratio (1.2^4 = 2.07)
    # exceeds gamma_s = 1.5, and the dry-wall and pool runs at 1.2 had no
    # split at all, so the lambda rows run at C_r = 1.1, where they split.
    ('lambda0.5', ['1.1', '--split-lambda', '0.5']),
    ('lambda0.7', ['1.1', '--split-lambda', '0.7']),
]


def _cr_args(which, cr_and_more):
    cr, more = cr_and_more[0], cr_and_more[1:]
    args = []
    if which in ('gas', 'both'):
        args += ['--cr-gas', cr]
    if which in ('liquid', 'both'):
        args += ['--cr-liquid', cr]
    return args + more


@pytest.mark.slow
@pytest.mark.parametrize('variant', VARIANTS, ids=[v[0] for v in VARIANTS])
@pytest.mark.parametrize('scene', QUICK_SCENES, ids=[s[0] for s in
                                                      QUICK_SCENES])
def test_quick_scene_stays_stable(run, tmp_path, scene, variant):
    """Each scene's quick default with each adaptive number and the
    aggressive ends of gamma_s, gamma_m and lambda: no monitor fires,
    mass per phase exact, density error inside the monitor's bounds."""
    _run_and_check(run, tmp_path, scene, variant)


QUICK_3D_SCENES = [
    ('drop_impact_wet_3d', 'DropImpactWet3D', 'gas'),
    ('column_collapse_3d', 'ColumnCollapse3D', 'both'),
]


@pytest.mark.slow
@pytest.mark.parametrize('variant', VARIANTS[:3], ids=[v[0] for v in
                                                       VARIANTS[:3]])
@pytest.mark.parametrize('scene', QUICK_3D_SCENES, ids=[s[0] for s in
                                                         QUICK_3D_SCENES])
def test_quick_3d_scene_stays_stable(run, tmp_path, scene, variant):
    """The 3D scenes' quick defaults with each adaptive number, checked
    as the 2D ones are."""
    _run_and_check(run, tmp_path, scene, variant)


def _run_and_check(run, tmp_path, scene, variant, *more):
    module, cls, which = scene
    app = getattr(importlib.import_module('pysph_adaptive.scenes.' + module), cls)(fname=module)
    run(app, tmp_path, '--openmp', *_cr_args(which, variant[1]), *more)
    # The run's extremes, events and wall time, for docs/stability.md.
    (tmp_path / 'summary.json').write_text(json.dumps(app.summary, indent=1))
    # The run finished (a monitor would have stopped it).  The density
    # bound is tighter than the monitor's 0.1: measured at most 0.033 over
    # every row.
    mon = app.stability_monitor()
    assert mon.extremes['liquid']['max_density_error'] < 0.05
    files = get_files(str(tmp_path), module)
    first, last = load(files[0])['arrays'], load(files[-1])['arrays']
    for ph in FLUIDS:
        m0 = first[ph].get('m').sum()
        assert abs(last[ph].get('m').sum() - m0) <= 1e-12 * m0


DROP_SCENES = QUICK_SCENES[:3]


@pytest.mark.slow
@pytest.mark.parametrize('variant', VARIANTS, ids=[v[0] for v in VARIANTS])
@pytest.mark.parametrize('scene', DROP_SCENES, ids=[s[0] for s in
                                                     DROP_SCENES])
def test_drop_to_paper_end_time(run, tmp_path, scene, variant):
    """The drop scenes at quick size to the paper's end time (wet film and
    pool 2 ms, dry wall 1.5 ms): the crown, the spreading lamella and the
    splash, with each adaptive number and the aggressive parameter ends.
    15-50 min per run on 2 cores (docs/stability.md)."""
    module, cls, _ = scene
    final_time = getattr(importlib.import_module('pysph_adaptive.scenes.' + module), cls).paper[
        'final_time']
    _run_and_check(run, tmp_path, scene, variant, '--tf', final_time)


SMALL_DRY_LEVEL2 = ['--openmp', '--no-adaptive', '--level', 2, '--tf',
                    0.25e-3, '--pfreq', 500, '--monitor-every', 200]


def _small_dry():
    from pysph_adaptive.scenes.drop_impact_dry import DropImpactDry
    from pysph_adaptive.scenes.drop_impact import D
    return type('SmallDropImpactDry', (DropImpactDry,),
                dict(width=8 * D, height=4 * D))(fname='dry')


@pytest.mark.slow
def test_dry_wall_holds_trapped_gas(run, tmp_path):
    """The dry wall's uniform Level 2 run of the benchmark (8 x 4 mm, to
    0.25 ms; about 1 min on 2 cores).  A gas particle trapped between the
    spreading drop and the wall is squeezed by the liquid.  With the
    per-phase wall pressure the liquid drives it through the four wall
    layers and the monitors stop the run at 0.190 ms (step 5,857, gas at
    302 m/s below the wall; docs/accuracy_cost.md); with the larger of
    each phase's own and both phases' wall pressure, the default, no gas
    particle gets into the wall.  The air particle left alone in the
    liquid at contact is absorbed into the gas (the default
    ``--lone-gas-every 50``) and the run ends at 0.25 ms."""
    app = run(_small_dry(), tmp_path, *SMALL_DRY_LEVEL2,
              '--wall-pressure', 'larger')
    assert app.solver.t >= 0.25e-3 * (1 - 1e-9)
    assert app.summary['lone_absorbed']['gas'] >= 1
    for f in get_files(str(tmp_path), 'dry'):
        assert load(f)['arrays']['gas'].get('y').min() > 0.0, f


@pytest.mark.slow
def test_dry_wall_crushes_a_lone_gas_particle_left_in_the_liquid(
        run, tmp_path):
    """The same run with the lone gas particles left in the liquid
    (``--lone-gas-every 0``, as printed): the liquid around the one under
    the drop compresses it past the gas density bound, and the monitors
    stop the run (measured: at 0.128 ms, density error 4.67 > 4.31,
    commit 6f3cf0e)."""
    app = _small_dry()
    with pytest.raises(SystemExit):
        run(app, tmp_path, *SMALL_DRY_LEVEL2, '--lone-gas-every', 0)
    assert app.solver.t < 0.2e-3
    report = json.load(open(str(tmp_path / 'stability_report.json')))
    assert report['array'] == 'gas' and 'density error' in report['check']
