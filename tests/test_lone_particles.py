"""Lone gas particles (pysph_adaptive/lone_particles.py): found when no
particle of their phase is within 2h, absorbed into the nearest one with
the phase's mass and momentum exact, in a real run too."""
import numpy as np
import pytest

from pysph_adaptive.adaptivity import Box
from pysph_adaptive.lone_particles import (LoneParticleAbsorption, absorb,
                                           lone_particles, receivers)
from pysph_adaptive.testing import BoxScene


def lattice_with_hole(n=20, dx=1.0, hole=4.0):
    """An n x n lattice of spacing dx with the points within ``hole`` of
    its centre removed and one point put back at the centre."""
    xs = (np.arange(n) + 0.5) * dx
    pts = np.column_stack([a.ravel() for a in np.meshgrid(xs, xs)])
    c = 0.5 * n * dx
    far = np.hypot(pts[:, 0] - c, pts[:, 1] - c) > hole
    return np.vstack([pts[far], [[c, c]]])


def test_a_particle_alone_in_a_hole_is_lone_and_nothing_else_is():
    pts = lattice_with_hole()
    # the lattice's nearest point is 4.30 from the centre
    h = np.full(len(pts), 2.1)               # support 4.2
    assert lone_particles(pts, h).tolist() == [len(pts) - 1]
    # a support wider than the hole reaches the lattice: not lone
    assert len(lone_particles(pts, np.full(len(pts), 2.2))) == 0


def test_a_shrunk_h_beside_neighbours_one_spacing_away_is_not_lone():
    """A coarse particle whose h fell to 0.45 of its spacing (beside a fine
    wall) has no neighbour within 2h, but its lattice neighbours sit one
    spacing away: given its spacing it is not lone; the particle alone in
    a hole still is."""
    xs = np.arange(5) * 1.0
    pts = np.column_stack([a.ravel() for a in np.meshgrid(xs, xs)])
    h = np.full(len(pts), 0.45)
    assert len(lone_particles(pts, h)) == len(pts)        # by h alone
    assert len(lone_particles(pts, h, spacing=np.ones(len(pts)))) == 0
    hole = lattice_with_hole()
    assert lone_particles(hole, np.full(len(hole), 2.1),
                          spacing=np.ones(len(hole))).tolist() == [
        len(hole) - 1]


def test_periodic_neighbour_across_the_side_counts():
    # two points 0.2 apart across the periodic side x = 0 = 10
    pts = np.array([[0.1, 5.0], [9.9, 5.0]])
    h = np.full(2, 0.15)
    assert lone_particles(pts, h).tolist() == [0, 1]
    box = Box(2, (0, 0), (10, 10), (True, False))
    assert len(lone_particles(pts, h, box)) == 0


def test_receiver_is_the_nearest_particle_that_is_not_lone():
    pts = np.array([[0.0, 0.0], [1.0, 0.0], [5.0, 0.0], [7.0, 0.0]])
    assert receivers(pts, [1, 2]).tolist() == [0, 3]
    assert receivers(pts, [0, 1, 2, 3]).tolist() == [-1] * 4


def random_props(n, rng, dim=2):
    props = dict(m=rng.uniform(0.5, 2.0, n), rho=rng.uniform(1.0, 2.0, n),
                 h=rng.uniform(0.5, 1.5, n), h_new=rng.uniform(0.5, 1.5, n),
                 x=rng.uniform(0, 1, n), y=rng.uniform(0, 1, n),
                 p=rng.uniform(0, 1, n))
    for c in ('u', 'v', 'w')[:dim]:
        props[c] = rng.normal(size=n)
    return props


def totals(props, keep, dim):
    m = props['m'][keep]
    mom = [np.sum(m * props[c][keep]) for c in ('u', 'v', 'w')[:dim]]
    return m.sum(), np.array(mom)


@pytest.mark.parametrize('dim', [2, 3])
def test_absorb_conserves_mass_and_momentum_over_many_events(dim):
    rng = np.random.default_rng(3)
    props = random_props(500, rng, dim)
    alive = np.ones(500, bool)
    m0, p0 = totals(props, alive, dim)
    scale = np.sum(props['m'] * np.abs(props['u']))
    events = 0
    for _ in range(40):               # 40 passes, several into one receiver
        idx = np.flatnonzero(alive)
        lone = rng.choice(idx, 5, replace=False)
        others = np.setdiff1d(idx, lone)
        into = rng.choice(others[:3], 5)            # shared receivers
        before = {k: v[into].copy() for k, v in props.items()}
        added = np.zeros(len(props['m']))
        np.add.at(added, into, props['m'][lone])
        absorb(props, lone, into, dim)
        alive[lone] = False
        events += len(lone)
        r = np.unique(into)
        ratio = props['m'][r] / (props['m'][r] - added[r])
        # the receiver keeps position, density and pressure; h follows
        # the d-th root of its mass
        for k in ('x', 'y', 'rho', 'p'):
            assert np.array_equal(props[k][into], before[k])
        np.testing.assert_allclose(
            props['h'][r], [before['h'][list(into).index(j)] for j in r]
            * ratio ** (1.0 / dim), rtol=1e-14)
    m1, p1 = totals(props, alive, dim)
    assert events == 200
    assert abs(m1 - m0) <= 1e-14 * m0
    assert np.abs(p1 - p0).max() <= 1e-13 * scale


def test_absorb_refuses_a_receiver_that_is_absorbed():
    props = random_props(4, np.random.default_rng(0))
    with pytest.raises(ValueError, match='receiver is itself'):
        absorb(props, [0, 1], [1, 2], 2)


class BubbleInDrop(BoxScene):
    """The BoxScene drop with one gas particle moved to the drop's centre:
    a one-particle bubble in the liquid."""

    def create_particles(self):
        arrays = super(BubbleInDrop, self).create_particles()
        gas = next(pa for pa in arrays if pa.name == 'gas')
        gas.x[0], gas.y[0] = 0.5 * self.width, 0.5 * self.height
        self.bubble_uid = int(gas.uid[0])
        return arrays


def test_a_run_absorbs_the_bubble_with_the_gas_mass_and_momentum_exact(
        run, tmp_path):
    app = BubbleInDrop(fname='bubble')
    seen = []

    def watch(tool):
        orig = tool.apply

        def apply(step=0, t=0.0):
            gas = tool.arrays[0]
            before = _gas_totals(gas)
            n = orig(step, t)
            seen.append((n, before, _gas_totals(gas)))
            return n
        tool.apply = apply

    orig_tools = app.create_tools

    def create_tools():
        tools = orig_tools()
        for t in tools:
            if isinstance(t, LoneParticleAbsorption):
                watch(t)
        return tools
    app.create_tools = create_tools
    run(app, tmp_path, '--periodic', '--nx', 24, '--ny', 24, '--dx', 1e-3,
        '--drop', 0.3, '--shake', 0.5, '--lone-gas-every', 5,
        '--max-steps', 20, '--pfreq', 100)
    tool = next(t for t in app.tools if isinstance(t, LoneParticleAbsorption))
    assert tool.n_absorbed == {'gas': 1}
    assert tool.history[0][3] == [app.bubble_uid]
    assert app.summary['lone_absorbed'] == {'gas': 1}
    assert [s[0] for s in seen] == [1, 0, 0, 0]
    for _, (m0, p0, s0), (m1, p1, _) in seen:
        assert abs(m1 - m0) <= 1e-14 * m0
        assert np.abs(p1 - p0).max() <= 1e-13 * s0
    gas = next(pa for pa in app.particles if pa.name == 'gas')
    assert app.bubble_uid not in gas.uid


def _gas_totals(pa):
    n = pa.get_number_of_particles(real=True)
    m = pa.get('m')[:n]
    vel = np.column_stack([pa.get(c)[:n] for c in ('u', 'v')])
    return (m.sum(), (m[:, None] * vel).sum(axis=0),
            (m * np.linalg.norm(vel, axis=1)).sum())


def test_the_tool_is_off_by_default_and_refuses_a_bad_interval(run,
                                                                tmp_path):
    app = run(BoxScene(fname='box'), tmp_path, '--nx', 8, '--ny', 8,
              '--max-steps', 2)
    assert not any(isinstance(t, LoneParticleAbsorption) for t in app.tools)
    with pytest.raises(ValueError, match='lone-gas-every'):
        LoneParticleAbsorption(app, ['gas'], 2, Box(2), every=0)
