"""Compiled runs at tiny sizes: hydrostatics, conservation, the wet-film scene."""
import numpy as np
import pytest
from pysph.solver.utils import get_files, load

from pysph_adaptive.testing import BoxScene, momentum_drift

# p_ref = 200 Pa = 0.043 rho_g c_g^2.  With p_ref = 1e3 Pa (0.22 rho_g c_g^2)
# the gas develops a growing spurious current (0.34 m/s after 800 steps).
TANK = ['--liquid-fraction', '0.5', '--gravity', '9.81', '--c-liquid', '20',
        '--c-gas', '60', '--p-ref', '200', '--nx', '16', '--ny', '16']


def test_two_layer_hydrostatic_tank(run, tmp_path):
    """Liquid under gas (1000 : 1.29) in a closed tank under gravity.

    Stated tolerances (16 x 16 particles, c_l = 20 m/s, so the acoustic
    period is 0.8 ms and the run covers about 5 periods):
    * max liquid speed < 2 % of sqrt(g H) = 0.56 m/s (measured 0.006);
    * max gas speed < 40 % of sqrt(g H) at any output (measured 0.18 m/s,
      a start-up transient in which the gas column moves as a whole) and
      < 10 % over the last 200 steps (measured 0.048 m/s);
    * time-mean hydrostatic slope dp/dy within 5 % of -rho_l g; each
      snapshot within 25 % (measured 0.81-1.13 with output every 50 steps,
      the acoustic oscillation of the start-up);
    * mass per phase exact.
    """
    # Given a tank at rest with hydrostatic initial density
    app = run(BoxScene(fname='tank'), tmp_path, *TANK, '--max-steps', 800,
              '--pfreq', 50)
    files = get_files(str(tmp_path), 'tank')
    first = load(files[0])['arrays']
    slopes = []
    H = 16 * 2e-3
    for f in files[1:]:
        arrays = load(f)['arrays']
        liq, gas = arrays['liquid'], arrays['gas']
        inner = (liq.x > 2e-3) & (liq.x < H - 2e-3)
        slope = np.polyfit(liq.y[inner], liq.p[inner], 1)[0] / (-1000 * 9.81)
        slopes.append(slope)
        # Then
        assert abs(slope - 1) < 0.25, (f, slope)
        vmax = np.sqrt(9.81 * H)
        assert np.hypot(liq.u, liq.v).max() < 0.02 * vmax
        gas_speed = np.hypot(gas.u, gas.v).max()
        assert gas_speed < 0.4 * vmax
        if load(f)['solver_data']['count'] >= 600:
            assert gas_speed < 0.1 * vmax, (f, gas_speed)
        for name in ('liquid', 'gas'):
            assert arrays[name].m.sum() == first[name].m.sum()
            assert np.all(np.isfinite(arrays[name].rho))
    assert abs(np.mean(slopes) - 1) < 0.05, slopes
    assert app.solver.count == 800


@pytest.mark.parametrize('shift', [[], ['--shift-coeff', 1.0,
                                         '--shift-phases', 'gas,liquid'],
                                    ['--cross-phase-pressure', 'signed']],
                         ids=['no-shift', 'shift', 'signed'])
def test_total_momentum_conserved_periodic(run, tmp_path, shift):
    """Antisymmetric pair forces: with gravity off and periodic boundaries
    the total momentum of both phases together stays at its initial value to
    round-off (relative to sum m|u|), through pressure, both viscosities,
    repulsion, variable h and Shepard re-initialisation -- and with particle
    shifting, which moves positions only -- with the scenes' no-tension
    cross-phase term (the shaking takes the water's pressure from -440 to
    900 Pa, p_r = 200 Pa, measured, so it clips) and with Eq. (12) as
    printed (``signed``)."""
    app = run(BoxScene(fname='mom'), tmp_path, '--periodic', '--shake', '0.05',
              '--c-liquid', '20', '--c-gas', '60', '--p-ref', '200',
              '--nx', '12', '--ny', '12', '--max-steps', 200, '--pfreq', 40,
              '--shepard-every', 20, *shift)
    assert momentum_drift(get_files(str(tmp_path), 'mom')) < 1e-12
    assert app.solver.count == 200


def test_wet_film_scene_runs_and_loads(run, tmp_path):
    """The wet-film scene at Level 0 for a few steps: output loads, no NaN,
    mass per phase unchanged, PNG written."""
    from pysph_adaptive.scenes.drop_impact_wet import DropImpactWet
    app = run(DropImpactWet(fname='drop_impact_wet'), tmp_path, '--max-steps', 30, '--pfreq', 10)
    app.post_process(app.info_filename)
    files = get_files(str(tmp_path), 'drop_impact_wet')
    assert len(files) >= 3
    first = load(files[0])['arrays']
    last = load(files[-1])['arrays']
    assert set(last) == {'liquid', 'gas', 'wall'}
    for name in ('liquid', 'gas'):
        for prop in ('x', 'y', 'u', 'v', 'rho', 'p', 'h'):
            assert np.all(np.isfinite(getattr(last[name], prop)))
        assert last[name].m.sum() == first[name].m.sum()
    # the drop moves down, the film stays
    drop = first['liquid'].v < 0
    assert drop.sum() > 0
    assert (tmp_path / 'drop_impact_wet.png').exists()


def test_openmp_run_matches_serial(run, tmp_path):
    """The same 30 steps with --openmp give the same particles as serial
    (to 1e-9 of the spacing; summation order may differ between threads)."""
    args = ['--periodic', '--shake', '0.3', '--c-liquid', '20', '--c-gas',
            '60', '--p-ref', '200', '--nx', '12', '--ny', '12',
            '--max-steps', 30, '--pfreq', 30]
    run(BoxScene(fname='serial'), tmp_path / 's', *args)
    run(BoxScene(fname='omp'), tmp_path / 'o', *args, '--openmp')
    a = load(get_files(str(tmp_path / 's'), 'serial')[-1])['arrays']
    b = load(get_files(str(tmp_path / 'o'), 'omp')[-1])['arrays']
    for name in ('liquid', 'gas'):
        ia = np.argsort(a[name].uid)
        ib = np.argsort(b[name].uid)
        assert np.abs(a[name].x[ia] - b[name].x[ib]).max() < 1e-9 * 2e-3
        assert np.abs(a[name].v[ia] - b[name].v[ib]).max() < 1e-9


def test_particle_shifting_keeps_a_shaken_box_ordered(run, tmp_path):
    """Periodic box, half liquid half gas, random velocities of 0.3 m/s,
    300 steps, the same seed with and without shifting (A = 1, both
    phases).  Measured: the closest pair is at 0.57 ds without and 0.78 ds
    with shifting, the fastest particle 15 m/s without and 4.2 m/s with."""
    from scipy.spatial import cKDTree
    result = {}
    for name, extra in (('plain', []),
                        ('shift', ['--shift-coeff', 1.0,
                                   '--shift-phases', 'gas,liquid'])):
        out = tmp_path / name
        run(BoxScene(fname=name), out, '--periodic', '--shake', 0.3,
            '--c-liquid', 20, '--c-gas', 60, '--p-ref', 200, '--nx', 16,
            '--ny', 16, '--max-steps', 300, '--pfreq', 300, '--no-monitor',
            *extra)
        arrays = load(get_files(str(out), name)[-1])['arrays']
        fluids = [arrays[ph] for ph in ('liquid', 'gas')]
        L = 16 * 2e-3
        pts = np.concatenate([np.c_[pa.x, pa.y] for pa in fluids]) % L
        dist, _ = cKDTree(pts, boxsize=L).query(pts, k=2)
        result[name] = (dist[:, 1].min() / 2e-3,
                        max(np.hypot(pa.u, pa.v).max() for pa in fluids))
    assert result['shift'][0] > result['plain'][0] + 0.1, result
    assert result['shift'][1] < 0.5 * result['plain'][1], result
