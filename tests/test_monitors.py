"""Stability monitors stop a diverging run cleanly and keep its last good
state; bad monitor settings are rejected before compile."""
import json
import os

import numpy as np
import pytest
from pysph.solver.tools import Tool
from pysph.solver.utils import get_files, load

from pysph_adaptive.monitors import EXIT_STATUS
from pysph_adaptive.testing import BoxScene


def _stability_report(out):
    with open(os.path.join(str(out), 'stability_report.json')) as fp:
        return json.load(fp)


BOX = ['--periodic', '--nx', 12, '--ny', 12, '--dx', 1e-3, '--shake', 0.05,
       '--c-liquid', 20, '--c-gas', 60, '--p-ref', 200]


def test_healthy_run_passes_and_records_extremes(run, tmp_path):
    app = run(BoxScene(fname='ok'), tmp_path, *BOX, '--max-steps', 40,
              '--monitor-every', 10, '--mixing-open-angle', 150)
    mon = app.stability_monitor()
    assert mon.checks == 4
    assert mon.mixing_open_angle == 150
    assert 0 < mon.extremes['liquid']['max_speed'] < 0.1
    assert mon.extremes['liquid']['max_density_error'] < 0.1


def test_violation_stops_with_report_and_last_good_state(run, tmp_path):
    # The shaken box compresses the liquid by more than 1e-6 at once.
    with pytest.raises(SystemExit) as exc:
        run(BoxScene(fname='bad'), tmp_path, *BOX, '--max-steps', 100,
            '--monitor-every', 5, '--max-density-error', 1e-6, 1e-6,
            '--pfreq', 5)
    assert exc.value.code == EXIT_STATUS
    rep = _stability_report(tmp_path)
    assert rep['check'].startswith('density error')
    assert rep['step'] == 5 and rep['count'] > 0
    assert len(rep['positions'][0]) == 2
    good = rep['last_good']
    data = load(os.path.join(str(tmp_path), good['file'] + '.hdf5'))
    assert data['solver_data']['count'] == 0
    assert data['arrays']['liquid'].get_number_of_particles() > 0
    # Earlier output stays readable.
    first = load(get_files(str(tmp_path), 'bad')[0])
    assert np.all(np.isfinite(first['arrays']['gas'].get('rho')))


@pytest.mark.parametrize('args, word', [
    (['--max-speed', '-1'], 'max-speed'),
    (['--max-density-error', '0', '1'], 'max-density-error'),
    (['--monitor-every', '0'], 'monitor-every'),
    (['--mixing-open-angle', '0'], 'mixing-open-angle'),
    (['--mixing-open-angle', '400'], 'mixing-open-angle'),
])
def test_bad_monitor_settings(run, tmp_path, capsys, args, word):
    with pytest.raises(SystemExit) as exc:
        run(BoxScene(fname='x'), tmp_path, *BOX, *args)
    assert exc.value.code == 2
    assert word in capsys.readouterr().err


def _options(app, *args):
    """Parse and check ``args`` as the app would, without running."""
    app.args = [str(a) for a in args]
    app._parse_command_line(force=True)
    app._process_command_line()
    return app


def test_default_gas_bound_is_the_impact_compression():
    """Without --max-density-error the gas may be compressed as much as the
    water-hammer pressure rho_l c_l U0 compresses it (4.3 for the drop
    impacts), never less than 1; the option overrides it."""
    from pysph_adaptive.scenes.drop_impact_wet import DropImpactWet
    app = _options(DropImpactWet(fname='w'))
    tol = app.max_density_error()
    assert tol['liquid'] == 0.1
    assert tol['gas'] == pytest.approx(1000 * 100 * 5 / (1.29 * 300**2))
    slow = _options(DropImpactWet(fname='w'), '--U0', 0.5)
    assert slow.max_density_error()['gas'] == 1.0
    given = _options(DropImpactWet(fname='w'), '--max-density-error', 0.05,
                     2)
    assert given.max_density_error() == dict(liquid=0.05, gas=2.0)
    assert _options(BoxScene(fname='b'), *BOX).max_density_error()[
        'gas'] == pytest.approx(max(1.0, 1000 * 20 * 1.0 / (1.29 * 60**2)))


def test_divergence_between_full_checks_is_stopped_at_once(run, tmp_path):
    """The velocity guard runs every step: a speed bound below the shaking
    speed stops the run at its first step, though the full checks would
    only come at step 1000."""
    with pytest.raises(SystemExit) as exc:
        run(BoxScene(fname='fast'), tmp_path, *BOX, '--max-steps', 50,
            '--monitor-every', 1000, '--max-speed', 0.01)
    assert exc.value.code == EXIT_STATUS
    rep = _stability_report(tmp_path)
    assert rep['check'].startswith('speed') and rep['step'] == 1
    assert rep['last_good']['count'] == 0


class _FailingStep(Tool):
    """A post-step tool that raises like a diverged neighbour search."""

    def __init__(self, at):
        self.at = at

    def post_step(self, solver):
        if solver.count + 1 == self.at:
            raise RuntimeError('ERROR: LinkedListNNPS requires too many '
                               'cells (287910579).')


def test_an_error_inside_a_step_stops_cleanly(run, tmp_path, capsys):
    class Failing(BoxScene):
        def create_tools(self):
            return super(Failing, self).create_tools() + [_FailingStep(25)]
    with pytest.raises(SystemExit) as exc:
        run(Failing(fname='crash'), tmp_path, *BOX, '--max-steps', 50,
            '--monitor-every', 10, '--pfreq', 10)
    assert exc.value.code == EXIT_STATUS
    rep = _stability_report(tmp_path)
    assert 'RuntimeError' in rep['check'] and 'too many cells' in rep['check']
    assert rep['step'] == 25 and rep['last_good']['count'] == 20
    data = load(os.path.join(str(tmp_path), rep['last_good']['file'] +
                             '.hdf5'))
    assert np.all(np.isfinite(data['arrays']['liquid'].get('x')))
    assert 'the time step failed' in capsys.readouterr().out


def _lattice(x0, x1, y0, y1, dx):
    x, y = np.mgrid[x0 + dx / 2:x1:dx, y0 + dx / 2:y1:dx]
    return np.column_stack([x.ravel(), y.ravel()])


def test_widest_open_angle_tells_bulk_from_edge():
    """In the bulk of a lattice every side has a neighbour within 2h (the
    widest open angle is a few tens of degrees); at the lattice's flat
    edge the outer half-plane is open (180 degrees or more); with no point
    within reach the whole circle is open."""
    from pysph_adaptive.monitors import widest_open_angle
    dx, h = 1.0, 1.3
    other = _lattice(0, 20, 0, 20, dx)
    pts = np.array([[10.0, 10.0], [10.0, 10.3], [10.0, -0.2],
                    [-0.1, 5.0], [50.0, 50.0]])
    gap = widest_open_angle(pts, np.full(len(pts), 2 * h), other)
    assert gap[0] < 60 and gap[1] < 60
    assert 180 <= gap[2] < 240 and 180 <= gap[3] < 240
    assert gap[4] == 360


def _two_phase_monitor(stray, **kw):
    """A monitor on a liquid layer under a gas layer, 1 mm spacing, plus
    one liquid particle at ``stray``."""
    from types import SimpleNamespace
    from pysph.base.utils import get_particle_array
    from pysph_adaptive.monitors import StabilityMonitor
    dx = 1e-3
    liq = np.vstack([_lattice(0, 0.02, 0, 0.005, dx), [stray]])
    gas = _lattice(0, 0.02, 0.005, 0.02, dx)
    arrays = []
    for name, pos, rho in (('liquid', liq, 1000.0), ('gas', gas, 1.29)):
        n = len(pos)
        arrays.append(get_particle_array(
            name=name, x=pos[:, 0], y=pos[:, 1], h=np.full(n, 1.3 * dx),
            m=np.full(n, rho * dx**2), rho=np.full(n, rho)))
    app = SimpleNamespace(particles=arrays)
    return StabilityMonitor(app, dict(liquid=1000.0, gas=1.29),
                            dict(liquid=0.1, gas=1.0), max_speed=10.0,
                            max_mixed_fraction=0.005, **kw)


def test_mixing_is_a_particle_enclosed_by_the_other_phase():
    """One liquid particle (1 of 101) deep in the gas is mixing and stops
    the check; one alone at the gas layer's open top edge is recorded as
    isolated but is not mixing, unless --mixing-open-angle 360 counts
    every isolated particle."""
    deep = _two_phase_monitor([0.0101, 0.0121])
    rep = deep.check()
    assert rep is not None and rep['check'].startswith('phase mixing')
    assert rep['array'] == 'liquid' and rep['count'] == 1
    assert rep['positions'][0] == pytest.approx([0.0101, 0.0121])
    edge = _two_phase_monitor([0.0101, 0.0202])
    assert edge.check() is None
    assert edge.extremes['liquid']['max_isolated_fraction'] == \
        pytest.approx(1 / 101)
    assert edge.extremes['liquid']['max_mixed_fraction'] == 0
    every = _two_phase_monitor([0.0101, 0.0202], mixing_open_angle=360)
    assert every.check()['check'].startswith('phase mixing')


def _box_with_wall(fluid_pos):
    """A monitor on liquid particles ``fluid_pos`` and a solid: a floor
    4 layers thick (y < 0) and a side wall (x < 0), 1 mm spacing, plus a
    lid over a slot one spacing high at 10 < x < 20 mm, 0 < y < 1 mm."""
    from types import SimpleNamespace
    from pysph.base.utils import get_particle_array
    from pysph_adaptive.monitors import StabilityMonitor
    dx = 1e-3
    floor = _lattice(-0.004, 0.03, -0.004, 0.0, dx)
    side = _lattice(-0.004, 0.0, 0.0, 0.02, dx)
    lid = _lattice(0.01, 0.02, 0.001, 0.005, dx)
    wall = np.vstack([floor, side, lid])
    liq = np.asarray(fluid_pos, float)
    arrays = [get_particle_array(name='liquid', x=liq[:, 0], y=liq[:, 1],
                                 h=np.full(len(liq), 1.3 * dx),
                                 m=np.full(len(liq), dx**2),
                                 rho=np.full(len(liq), 1000.0)),
              get_particle_array(name='wall', x=wall[:, 0], y=wall[:, 1],
                                 h=np.full(len(wall), 1.3 * dx),
                                 V=np.full(len(wall), dx**2))]
    return StabilityMonitor(SimpleNamespace(particles=arrays),
                            dict(liquid=1000.0), dict(liquid=0.1),
                            max_speed=10.0)


def test_a_fluid_particle_inside_a_solid_is_caught():
    """A liquid particle 2.2 spacings deep in the floor stops the check;
    liquid beside the floor, in the tank's corner and in a slot one
    spacing high under a lid does not."""
    ok = [[0.005, 0.0005], [0.0005, 0.0005], [0.015, 0.0005],
          [0.025, 0.003], [0.0005, 0.01]]
    mon = _box_with_wall(ok)
    assert mon.check() is None
    assert mon.extremes['liquid']['max_inside_solids'] == 0
    rep = _box_with_wall(ok + [[0.006, -0.0022]]).check()
    assert rep is not None and 'inside a solid' in rep['check']
    assert rep['count'] == 1
    assert rep['positions'][0] == pytest.approx([0.006, -0.0022])
