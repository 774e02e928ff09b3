"""The relaxation of the initial adaptive lattice (``--relax-iterations``,
:func:`pysph_adaptive.layout.relax_lattice`): it evens out the seams
between band lattices, so a tank at rest does not start with spurious
pressure forces; it moves particles only a fraction of their spacing,
keeps them in the fluid, and leaves masses untouched."""
import numpy as np
import pytest
from pysph.tools.sph_evaluator import SPHEvaluator

from pysph_adaptive.scenes import scene_class

ARGS = ['--dx', '0.006', '--dx-max', '0.024', '--gate-speed', '1e-6']


def dam(tmp_path, *extra):
    app = scene_class('dam_break_gate')(fname='dam_break_gate')
    app.setup(['-d', str(tmp_path), '-q', '--max-steps', '0',
               '--disable-output'] + ARGS + list(extra))
    return app


def spurious_acceleration(app):
    """RMS of |a + g| over the deep water away from its walls: zero for
    a liquid exactly at rest."""
    SPHEvaluator(app.particles, app.scheme.get_equations(), dim=2,
                 kernel=app.solver.kernel).evaluate(0.0, 1e-6)
    liq = next(pa for pa in app.particles if pa.name == 'liquid')
    s = (liq.x > 0.05) & (liq.x < 0.3) & (liq.y > 0.03) & (liq.y < 0.12)
    return float(np.sqrt(np.mean(liq.au[s] ** 2 + (liq.av[s] + 9.81) ** 2)))


@pytest.fixture(scope='module')
def pair(tmp_path_factory):
    raw = dam(tmp_path_factory.mktemp('raw'), '--relax-iterations', '0')
    relaxed = dam(tmp_path_factory.mktemp('relaxed'))
    return raw, relaxed


def test_relaxation_evens_out_the_seams(pair):
    raw, relaxed = pair
    before, after = relaxed.relaxed
    assert after < before / 5
    assert not hasattr(raw, 'relaxed')
    a_raw, a_relaxed = spurious_acceleration(raw), spurious_acceleration(
        relaxed)
    assert a_relaxed < a_raw / 5, (a_raw, a_relaxed)


def test_relaxation_moves_positions_only_and_keeps_the_fluid_in(pair):
    raw, relaxed = pair
    for pa0, pa1 in zip(raw.particles, relaxed.particles):
        assert pa0.name == pa1.name
        assert np.array_equal(pa0.m, pa1.m)
        if pa0.name not in ('liquid', 'gas'):
            assert np.array_equal(pa0.x, pa1.x)
            continue
        assert np.array_equal(pa0.uid, pa1.uid)
        assert np.all(pa1.u == 0) and np.all(pa1.v == 0)
        ds = np.sqrt(pa0.m / relaxed.phase_props[pa0.name].rho_ref)
        moved = np.hypot(pa1.x - pa0.x, pa1.y - pa0.y) / ds
        assert moved.max() < 1.5 and moved.mean() < 0.5
        q = np.c_[pa1.x, pa1.y]
        assert np.all(relaxed.fluid_region(q))
        assert np.all((q > 0).all(axis=1) & (pa1.x < relaxed.width)
                      & (pa1.y < relaxed.height))
        # the densities are those at rest at the new positions
        rho = pa1.rho.copy()
        relaxed.set_hydrostatic_density(pa1)
        assert np.array_equal(rho, pa1.rho)


def test_relax_iterations_must_not_be_negative(tmp_path, capsys):
    with pytest.raises(SystemExit) as exc:
        dam(tmp_path, '--relax-iterations', '-1')
    assert exc.value.code == 2
    assert 'relax-iterations' in capsys.readouterr().err


def largest_kinetic_energy(tmp_path, *extra):
    """The liquid's largest kinetic energy (J/m) over 0.015 s of the
    quick dam break with its gate held (1e-6 m/s): a tank at rest."""
    from pysph.solver.utils import get_files, load
    app = scene_class('dam_break_gate')(fname='still')
    app.setup(['-d', str(tmp_path), '-q', '--tf', '0.015', '--pfreq', '200',
               '--gate-speed', '1e-6'] + list(extra))
    app.solver.solve()
    energy = []
    for f in get_files(str(tmp_path), 'still'):
        liq = load(f)['arrays']['liquid']
        energy.append(0.5 * np.sum(liq.m * (liq.u ** 2 + liq.v ** 2)))
    return max(energy)


@pytest.mark.slow
def test_a_relaxed_tank_at_rest_rings_less(tmp_path):
    """Measured (4 -> 16 mm): 0.060 J/m relaxed, 0.154 unrelaxed (0.019
    with the uniform 4 mm lattice); ~5 min."""
    relaxed = largest_kinetic_energy(tmp_path / 'relaxed')
    raw = largest_kinetic_energy(tmp_path / 'raw', '--relax-iterations', '0')
    assert relaxed < 0.5 * raw, (relaxed, raw)
