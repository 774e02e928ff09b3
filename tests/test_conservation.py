"""Split and merge conserve mass, momentum and the centre of mass in
compiled runs, through the real AdaptiveResolution tool on real particle
arrays (``pysph_adaptive.testing.ConservationProbe``).

Every scene at a tiny size refreshes its bands every 5 steps and merges
at every pass with the paper's gamma_m = 0.7, so that within 100 steps
both splits and merges happen (asserted).  A liquid disk moving through
gas in a periodic box with no gravity and no walls makes several hundred
events, serial and with OpenMP; there the total momentum of both phases
is conserved too.
"""
import pytest
from pysph.solver.utils import get_files, load

from pysph_adaptive.scenes import scene_class
from pysph_adaptive.testing import (BoxScene, ConservationProbe,
                                    momentum_drift)

TOL = 1e-12
EVENTS = ['--band-every', 5, '--merge-every', 1, '--gamma-m', 0.7]
SCENES = {
    # gamma_s near 2 gamma_m: its initial lattice (bands at the finest
    # lattice's column parity) splits nothing in 100 steps at 1.5
    'drop_impact_wet': ['--gamma-s', 1.45],
    'drop_impact_dry': ['--drops', 3, '--cr-gas', 1.2],
    'drop_impact_pool': ['--cr-gas', 1.2, '--cr-liquid', 1.2],
    'cylinder_water_entry': ['--dx', 0.008, '--dx-max', 0.032],
    'dam_break_gate': ['--dx', 0.006, '--dx-max', 0.024],
}


def probed_run(run, app, tmp_path, *args):
    probe = ConservationProbe().attach(app)
    try:
        run(app, tmp_path, *args)
    finally:
        probe.detach()
    return probe


def assert_exact(probe, min_splits=1, min_merges=1):
    assert probe.splits >= min_splits and probe.merges >= min_merges, (
        probe.splits, probe.merges)
    assert probe.largest_error <= TOL


def mass_over_run(tmp_path, fname):
    files = get_files(str(tmp_path), fname)
    first, last = load(files[0])['arrays'], load(files[-1])['arrays']
    return max(abs(last[ph].get('m').sum() - first[ph].get('m').sum()) /
               first[ph].get('m').sum() for ph in ('liquid', 'gas'))


@pytest.mark.parametrize('name', list(SCENES))
def test_every_scene_conserves_through_splits_and_merges(run, tmp_path,
                                                         name):
    app = scene_class(name)(fname=name)
    probe = probed_run(run, app, tmp_path, '--max-steps', 100, '--pfreq',
                       50, *EVENTS, *SCENES[name])
    assert_exact(probe)
    assert mass_over_run(tmp_path, name) <= TOL


DROP_BOX = ['--periodic', '--nx', 40, '--ny', 24, '--dx', 1e-3, '--drop',
            0.15, '--drop-speed', 5, '--c-liquid', 40, '--c-gas', 60,
            '--p-ref', 200, '--adaptive', '--cr-gas', 1.2, '--gamma-m', 0.7,
            '--coarsen', 4, '--band-every', 2, '--merge-every', 1,
            '--max-steps', 3000, '--pfreq', 1000]


@pytest.mark.parametrize('openmp', [False, True], ids=['serial', 'openmp'])
def test_moving_drop_conserves_momentum_over_hundreds_of_events(
        run, tmp_path, openmp):
    app = BoxScene(fname='drop')
    probe = probed_run(run, app, tmp_path, *DROP_BOX,
                       *(['--openmp'] if openmp else []))
    # Measured: 181 splits and 218 merges in the 2,675 steps to the end
    # time (0.01 s).
    assert_exact(probe, min_splits=100, min_merges=100)
    assert probe.splits + probe.merges >= 300
    files = get_files(str(tmp_path), 'drop')
    assert len(files) == 4
    assert momentum_drift(files) <= TOL


def test_the_probe_catches_a_merge_that_loses_momentum(run, tmp_path,
                                                       monkeypatch):
    """A merge that keeps the keeper's velocity instead of the pair's
    mass-weighted one (a plausible bug) must fail the checks above."""
    from pysph_adaptive import adaptivity
    exact = adaptivity.merge

    def sloppy(props, keep, drop, dim, box=None):
        u = props['u'][keep].copy()
        exact(props, keep, drop, dim, box)
        props['u'][keep] = u
    monkeypatch.setattr(adaptivity, 'merge', sloppy)
    app = scene_class('dam_break_gate')(fname='dam')
    probe = probed_run(run, app, tmp_path, '--max-steps', 100, '--pfreq', 50,
                       *EVENTS, *SCENES['dam_break_gate'])
    assert probe.merges > 0
    assert probe.pair_momentum_error > 1e-6
    assert probe.momentum_error > TOL
