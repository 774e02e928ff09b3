"""Adaptivity as pure functions (no solver): bands (Eq. 19), reference mass
(Eq. 20), split (Eq. 21), merge (Eq. 22), parameter validation."""
import numpy as np
import pytest
from scipy.spatial import cKDTree

from pysph_adaptive.adaptivity import (
    AdaptivePhase, Box, adaptive_lattice, band_index, band_spacings,
    interface_distance, merge, merge_pairs, reference_mass,
    reference_spacing, split)
from pysph_adaptive.scene import SceneEffects

RTOL = 1e-12


def particles(n, dim=2, seed=0, ds=0.1, rho=1000.0):
    """A jittered lattice of about n particles with random velocities."""
    rng = np.random.default_rng(seed)
    side = int(np.ceil(n ** (1.0 / dim)))
    axes = [np.arange(side) * ds for _ in range(dim)]
    pts = np.column_stack([g.ravel() for g in np.meshgrid(*axes)])[:n]
    pts = pts + rng.uniform(-0.1, 0.1, pts.shape) * ds
    names = ('x', 'y', 'z')
    props = {c: np.zeros(n) for c in names}
    for a in range(dim):
        props[names[a]] = pts[:, a].copy()
    for c in ('u', 'v', 'w', 'au', 'av', 'aw', 'arho'):
        props[c] = rng.normal(size=n)
    props['rho'] = rho * (1 + 0.01 * rng.normal(size=n))
    props['p'] = rng.normal(size=n)
    props['m'] = rho * ds**dim * rng.uniform(0.5, 2.0, n)
    props['h'] = 1.5 * (props['m'] / props['rho']) ** (1.0 / dim)
    props['h_new'] = props['h'].copy()
    props['dt_adapt'] = np.full(n, 1e-6)
    props['split_axis'] = np.zeros(n)
    props['ds_ref'] = np.full(n, ds)
    props['uid'] = np.arange(n, dtype=np.int64)
    return props


def totals(props, dim=2):
    m = props['m']
    mom = [np.sum(m * props[c]) for c in ('u', 'v', 'w')[:dim]]
    com = [np.sum(m * props[c]) / m.sum() for c in ('x', 'y', 'z')[:dim]]
    return m.sum(), np.array(mom), np.array(com)


def apply_split(props, idx, lam=0.6, dim=2, box=None, next_uid=None):
    if next_uid is None:
        next_uid = int(props['uid'].max()) + 1
    new = split(props, idx, lam, dim, box, next_uid)
    return {k: np.concatenate([props[k], new[k]]) for k in props}


def apply_merge(props, keep, drop, dim=2, box=None):
    merge(props, keep, drop, dim, box)
    alive = np.ones(len(props['m']), bool)
    alive[drop] = False
    return {k: v[alive] for k, v in props.items()}


# -- parameters ---------------------------------------------------------------
@pytest.mark.parametrize('kw, word', [
    (dict(cr=0.99), 'cr'), (dict(cr=1.21), 'cr'),
    (dict(gamma_m=0.0), 'gamma_m'), (dict(gamma_m=1.0), 'gamma_m'),
    (dict(gamma_s=1.0), 'gamma_s'),
    (dict(gamma_s=1.3, gamma_m=0.7), '2 gamma_m'),
    (dict(ds_min=0.0), 'ds_min'), (dict(ds_min=-1.0), 'ds_min'),
    (dict(ds_max=0.05), 'ds_max'),
    (dict(lam=0.49), 'lam'), (dict(lam=0.71), 'lam'),
    (dict(band_k=0.0), 'band_k'),
])
def test_invalid_parameters_are_named(kw, word):
    args = dict(ds_min=0.1, ds_max=0.4)
    args.update(kw)
    with pytest.raises(ValueError, match=word):
        AdaptivePhase(**args).validate('gas')


def test_paper_parameters_are_valid():
    AdaptivePhase(ds_min=0.025e-3, ds_max=0.2e-3, cr=1.2).validate('gas')
    AdaptivePhase(ds_min=1.0, ds_max=1.0, cr=1.0).validate('gas')


def test_scene_rejects_adaptivity_of_absent_phase():
    spec = AdaptivePhase(ds_min=0.1, ds_max=0.4)
    with pytest.raises(ValueError, match='not present'):
        SceneEffects(phases=('liquid',), adaptive={'gas': spec})
    with pytest.raises(ValueError, match='AdaptivePhase'):
        SceneEffects(adaptive={'gas': 1.1})
    with pytest.raises(ValueError, match='cr'):
        SceneEffects(adaptive={'gas': AdaptivePhase(0.1, 0.4, cr=1.5)})


# -- bands and reference mass -------------------------------------------------
def test_band_spacings_follow_eq19():
    ds = band_spacings(1.0, 2.0, 1.2)
    assert ds[0] == 1.0 and ds[-1] == 2.0
    assert np.allclose(ds[1:-1] / ds[:-2], 1.2)
    assert np.all(np.diff(ds) > 0)
    assert list(band_spacings(1.0, 4.0, 1.0)) == [1.0]


def test_bands_have_width_k_times_their_spacing():
    spec = AdaptivePhase(ds_min=1.0, ds_max=3.0, cr=1.1, band_k=3.0)
    ds = spec.spacings()
    edges = np.concatenate([[0.0], np.cumsum(3.0 * ds[:-1])])
    # Just inside each band's lower edge, and just below the next one.
    assert np.array_equal(band_index(edges + 1e-9, spec), np.arange(len(ds)))
    assert np.array_equal(band_index(edges[1:] - 1e-9, spec),
                          np.arange(len(ds) - 1))
    assert reference_spacing(np.array([1e9]), spec)[0] == 3.0
    assert reference_spacing(np.array([np.inf]), spec)[0] == 3.0
    assert reference_spacing(np.array([0.0]), spec)[0] == 1.0


def test_reference_mass_eq20():
    assert reference_mass(1000.0, 0.1, 2) == pytest.approx(10.0)
    assert reference_mass(1.29, 0.1, 3) == pytest.approx(1.29e-3)


def test_interface_distance_uses_periodic_images():
    box = Box(2, lo=(0, 0), hi=(1, 1), periodic=(True, False))
    d = interface_distance(np.array([[0.02, 0.5]]), np.array([[0.98, 0.5]]),
                           box)
    assert d[0] == pytest.approx(0.04)
    d = interface_distance(np.array([[0.5, 0.02]]), np.array([[0.5, 0.98]]),
                           box)
    assert d[0] == pytest.approx(0.96)


def test_fine_band_follows_a_moving_drop():
    """A drop translating through gas: the finest spacing sits at its
    current surface, the far field is at ds_max."""
    spec = AdaptivePhase(ds_min=0.01, ds_max=0.08, cr=1.2)
    box = Box(2)
    th = np.linspace(0, 2 * np.pi, 200, endpoint=False)
    g = np.linspace(0, 2, 201)
    gas = np.column_stack([a.ravel() for a in np.meshgrid(g, g)])
    for xc in (0.5, 1.5):
        drop = np.column_stack([xc + 0.2 * np.cos(th), 1 + 0.2 * np.sin(th)])
        r = np.hypot(gas[:, 0] - xc, gas[:, 1] - 1)
        gas_out = gas[r > 0.21]
        ds = reference_spacing(interface_distance(gas_out, drop, box), spec)
        r = r[r > 0.21]
        assert np.all(ds[r < 0.22] == spec.ds_min)
        assert np.all(ds[r > 1.45] == spec.ds_max)   # bands end at d = 1.19
        # Spacing grows with distance from the current surface.
        order = np.argsort(r)
        assert ds[order][:50].max() < ds[order][-50:].min()


# -- split ----------------------------------------------------------------------
def test_split_conserves_mass_and_momentum_exactly():
    p = particles(400)
    m0, mom0, com0 = totals(p)
    q = apply_split(p, np.arange(0, 400, 3))
    m1, mom1, com1 = totals(q)
    assert len(q['m']) == 400 + len(range(0, 400, 3))
    assert abs(m1 - m0) <= RTOL * m0
    assert np.allclose(mom1, mom0, rtol=RTOL, atol=RTOL * np.abs(mom0).max())
    # Children are symmetric about the parent: the centre of mass stays.
    assert np.allclose(com1, com0, rtol=1e-12, atol=1e-14)


def test_split_geometry_and_child_properties():
    p = particles(1, seed=3)
    x0, y0 = p['x'][0], p['y'][0]
    m, rho, h = p['m'][0], p['rho'][0], p['h'][0]
    q = apply_split(p, [0], lam=0.6)
    ds = np.sqrt(m / rho)
    assert np.allclose(q['x'], [x0 - 0.3 * ds, x0 + 0.3 * ds])
    assert np.allclose(q['y'], y0)
    assert np.allclose(q['m'], 0.5 * m)
    assert np.allclose(q['h'], h / np.sqrt(2))
    assert np.all(q['rho'] == rho) and np.all(q['p'] == p['p'][0])
    assert np.all(q['u'] == p['u'][0])
    assert np.all(q['split_axis'] == 1.0)
    assert len(set(q['uid'])) == 2


def test_one_two_four_gives_the_square_pattern_of_fig5():
    """1 -> 2 along x, then 2 -> 4 along y: a rectangle of four children,
    aligned with the axes, centred on the parent."""
    p = particles(1, seed=5)
    x0, y0 = p['x'][0], p['y'][0]
    ds = np.sqrt(p['m'][0] / p['rho'][0])
    q = apply_split(p, [0])
    q = apply_split(q, [0, 1])
    assert len(q['m']) == 4
    xs, ys = np.unique(np.round(q['x'], 12)), np.unique(np.round(q['y'], 12))
    assert len(xs) == 2 and len(ys) == 2
    assert np.isclose(q['x'].mean(), x0) and np.isclose(q['y'].mean(), y0)
    assert np.isclose(xs[1] - xs[0], 0.6 * ds)
    assert np.isclose(ys[1] - ys[0], 0.6 * ds / np.sqrt(2))
    assert np.all(q['split_axis'] == 0.0)


def test_split_in_3d_cycles_axes():
    p = particles(8, dim=3)
    h0 = p['h'].copy()
    q = apply_split(p, np.arange(8), dim=3)
    assert np.all(q['split_axis'] == 1.0)
    assert np.allclose(q['h'][:8], h0 * 0.5 ** (1 / 3))


# -- merge --------------------------------------------------------------------------
def test_merge_pairs_are_mutual_and_disjoint():
    p = particles(900, seed=1)
    box = Box(2)
    pts = np.column_stack([p['x'], p['y']])
    cand = np.random.default_rng(2).random(900) < 0.6
    keep, drop = merge_pairs(pts, p['h'], p['uid'], cand, box)
    assert len(keep) > 50
    both = np.concatenate([keep, drop])
    assert len(np.unique(both)) == len(both)          # nobody merges twice
    assert np.all(cand[both])
    assert np.all(p['uid'][keep] < p['uid'][drop])    # lower id keeps
    # Each pair is mutually nearest among all particles.
    for k, d in list(zip(keep, drop))[:40]:
        for a, b in ((k, d), (d, k)):
            dist = np.hypot(*(pts - pts[a]).T)
            dist[a] = np.inf
            assert np.argmin(dist) == b


def test_merged_particle_never_lands_on_a_non_candidate():
    """Candidates interleaved with non-candidates (alternate rows of a
    lattice): a pair of candidates two rows apart would merge on top of
    the non-candidate between them.  No other particle may come within
    sqrt(3)/2 of the pair distance of a merged position."""
    xs, ys = np.meshgrid(np.arange(30) * 1.0, np.arange(30) * 1.0)
    rng = np.random.default_rng(5)
    pts = np.column_stack([xs.ravel(), ys.ravel()]) + \
        rng.normal(0, 0.02, (900, 2))
    cand = (np.round(pts[:, 1]) % 2 == 0) & (np.round(pts[:, 0]) % 2 == 0)
    h = np.full(900, 1.5)
    keep, drop = merge_pairs(pts, h, np.arange(900), cand, Box(2))
    assert len(keep) == 0      # no candidate is another's nearest particle
    cand = np.round(pts[:, 1]) % 3 != 1    # rows 0,2 | 3,5 | ... adjacent
    keep, drop = merge_pairs(pts, h, np.arange(900), cand, Box(2))
    assert len(keep) > 20
    mid = 0.5 * (pts[keep] + pts[drop])
    sep = np.hypot(*(pts[keep] - pts[drop]).T)
    for k, d, c, s in zip(keep, drop, mid, sep):
        dist = np.hypot(*(pts - c).T)
        dist[[k, d]] = np.inf
        assert dist.min() >= np.sqrt(3) / 2 * s * (1 - 1e-12)


def test_merge_conserves_mass_momentum_and_centre_of_mass():
    p = particles(900, seed=4)
    m0, mom0, com0 = totals(p)
    pts = np.column_stack([p['x'], p['y']])
    vol0 = np.sum(p['m'] / p['rho'])
    keep, drop = merge_pairs(pts, p['h'], p['uid'], np.ones(900, bool),
                             Box(2))
    q = apply_merge(p, keep, drop)
    m1, mom1, com1 = totals(q)
    assert len(q['m']) == 900 - len(keep)
    assert abs(m1 - m0) <= RTOL * m0
    assert np.allclose(mom1, mom0, rtol=RTOL, atol=RTOL * np.abs(mom0).max())
    assert np.allclose(com1, com0, rtol=RTOL, atol=1e-15)
    assert np.sum(q['m'] / q['rho']) == pytest.approx(vol0, rel=1e-12)


def test_merge_across_a_periodic_boundary_stays_at_the_boundary():
    box = Box(2, lo=(0, 0), hi=(1, 1), periodic=(True, False))
    p = particles(2)
    p['x'][:] = [0.01, 0.97]
    p['y'][:] = 0.5
    p['m'][:] = 1.0
    p['h'][:] = 0.1
    q = apply_merge(p, [0], [1], box=box)
    assert q['x'][0] == pytest.approx(0.99, abs=1e-12)
    keep, drop = merge_pairs(np.column_stack([p['x'], p['y']]), p['h'],
                             p['uid'], np.ones(2, bool), box)
    assert len(keep) == 1


def test_merge_ignores_candidates_beyond_the_support():
    p = particles(2)
    p['x'][:] = [0.0, 1.0]
    p['y'][:] = 0.0
    p['h'][:] = 0.1
    keep, _ = merge_pairs(np.column_stack([p['x'], p['y']]), p['h'],
                          p['uid'], np.ones(2, bool), Box(2))
    assert len(keep) == 0


@pytest.mark.parametrize('dim', [2, 3])
def test_thousands_of_events_conserve_mass_momentum_and_centre(dim):
    """Over more than 1000 random splits and merges (2D and 3D), mass,
    momentum and the centre of mass stay at their initial values to
    round-off (splits are symmetric about the parent, merges put the
    particle at the pair's centre of mass)."""
    rng = np.random.default_rng(7)
    p = particles(600 if dim == 2 else 1000, dim=dim, seed=7)
    m0, mom0, com0 = totals(p, dim)
    events = 0
    for it in range(60):
        n = len(p['m'])
        idx = np.flatnonzero(rng.random(n) < 0.05)
        p = apply_split(p, idx, dim=dim)
        events += len(idx)
        pts = np.column_stack([p[c] for c in ('x', 'y', 'z')[:dim]])
        keep, drop = merge_pairs(pts, p['h'], p['uid'],
                                 rng.random(len(p['m'])) < 0.1, Box(dim))
        p = apply_merge(p, keep, drop, dim=dim)
        events += len(keep)
    m1, mom1, com1 = totals(p, dim)
    assert events > 1000
    assert abs(m1 - m0) <= RTOL * m0
    assert np.allclose(mom1, mom0, rtol=RTOL, atol=RTOL * np.abs(mom0).max())
    assert np.allclose(com1, com0, rtol=0, atol=1e-12 * 0.1 * len(p['m']) **
                       (1.0 / dim))


def test_one_two_four_eight_gives_the_cube_in_3d():
    """1 -> 2 along x, -> 4 along y, -> 8 along z (the 3D analogue of
    Fig. 5): a box of eight children centred on the parent, with sides
    lambda ds, lambda ds / 2^(1/3), lambda ds / 2^(2/3), each of mass
    m / 8 and smoothing length h / 2."""
    p = particles(1, dim=3, seed=5)
    centre = np.array([p[c][0] for c in 'xyz'])
    m, h = p['m'][0], p['h'][0]
    ds = (m / p['rho'][0]) ** (1 / 3)
    q = p
    for _ in range(3):
        q = apply_split(q, np.arange(len(q['m'])), dim=3)
    assert len(q['m']) == 8
    pts = np.column_stack([q[c] for c in 'xyz'])
    assert np.allclose(pts.mean(axis=0), centre, rtol=0, atol=1e-15)
    sides = [np.ptp(np.unique(np.round(pts[:, a], 12))) for a in range(3)]
    assert np.allclose(sides, 0.6 * ds * 0.5 ** (np.arange(3) / 3))
    assert np.allclose(q['m'], m / 8) and np.allclose(q['h'], h / 2)
    assert np.all(q['split_axis'] == 0.0)


def test_merge_in_3d_keeps_the_volume_and_h_cubed():
    p = particles(2, dim=3, seed=2)
    h1, h2 = p['h']
    vol = np.sum(p['m'] / p['rho'])
    q = apply_merge(p, [0], [1], dim=3)
    assert q['h'][0] == pytest.approx((h1 ** 3 + h2 ** 3) ** (1 / 3), rel=1e-14)
    assert q['m'][0] / q['rho'][0] == pytest.approx(vol, rel=1e-14)


def test_reference_mass_and_periodic_distance_in_3d():
    assert reference_mass(1000.0, 0.1, 3) == pytest.approx(1.0)
    box = Box(3, lo=(0, 0, 0), hi=(1, 1, 1), periodic=(True, True, True))
    d = interface_distance(np.array([[0.02, 0.5, 0.98]]),
                           np.array([[0.97, 0.5, 0.03]]), box)
    assert d[0] == pytest.approx(np.sqrt(0.05 ** 2 + 0.05 ** 2), rel=1e-12)


def test_uniform_field_stays_uniform_after_split_then_merge():
    p = particles(400, seed=9)
    for c in ('u', 'v'):
        p[c][:] = 1.25
    p['rho'][:] = 1000.0
    p['p'][:] = 3.0e4
    q = apply_split(p, np.arange(400))
    pts = np.column_stack([q['x'], q['y']])
    keep, drop = merge_pairs(pts, q['h'], q['uid'], np.ones(800, bool),
                             Box(2))
    q = apply_merge(q, keep, drop)
    assert len(keep) > 100
    for c in ('u', 'v'):
        assert np.allclose(q[c], 1.25, rtol=1e-14)
    assert np.allclose(q['rho'], 1000.0, rtol=1e-14)
    assert np.allclose(q['p'], 3.0e4, rtol=1e-14)


# -- initial lattice ------------------------------------------------------------------
def test_adaptive_lattice_starts_in_band_and_fills_the_region():
    spec = AdaptivePhase(ds_min=0.01, ds_max=0.04, cr=1.2)
    box = Box(2, lo=(0, 0), hi=(1, 1), periodic=(True, False))
    liquid = np.column_stack([np.linspace(0.005, 0.995, 100),
                              np.full(100, 0.005)])
    pts, ds = adaptive_lattice((0, 0), (1, 1), lambda q: q[:, 1] > 0.01,
                               liquid, spec, box)
    ref = reference_spacing(interface_distance(pts, liquid, box), spec)
    ratio = (ds / ref) ** 2                       # m / m_r of Eq. (20)
    assert np.all((ratio > spec.gamma_m) & (ratio < spec.gamma_s))
    assert np.sum(ds**2) == pytest.approx(0.99, rel=0.03)
    assert ds.min() == pytest.approx(0.01) and ds.max() == pytest.approx(
        0.04, rel=0.01)


@pytest.mark.parametrize('axes', [(0,), ()])
def test_adaptive_lattice_bands_share_the_finest_parity(axes):
    """The wet film's box: 200 finest columns (0.1 mm in 20 mm), so none on
    the mid-plane; at 0.12 mm the nearest count, 167, puts a coarse column
    on it.  Matched, every band has an even count and no column there."""
    spec = AdaptivePhase(ds_min=1e-4, ds_max=1.2e-4, cr=1.2)
    box = Box(2, lo=(0, 0), hi=(0.02, 0.01), periodic=(True, False))
    liquid = np.column_stack([np.arange(0.5e-4, 0.02, 1e-4),
                              np.full(200, 0.5e-4)])
    pts, ds = adaptive_lattice((0, 0), (0.02, 0.01),
                               lambda q: q[:, 1] > 2e-4, liquid, spec, box,
                               parity_axes=axes)
    match = bool(axes)
    coarse = pts[ds > 1.1e-4]
    assert len(coarse)
    on_axis = np.abs(coarse[:, 0] - 0.01) < 1e-9
    assert on_axis.any() != match
    columns = np.unique(np.round(coarse[:, 0] / 1e-7))
    assert (len(columns) % 2 == 0) == match


@pytest.mark.parametrize('periodic', [(False, False), (True, False),
                                      (True, True)])
def test_merge_pairs_near_candidates_equal_a_full_search(periodic):
    """The pair search restricted to particles near the candidates finds
    exactly the pairs of a search tree over all particles."""
    from pysph_adaptive.adaptivity import _merge_pairs_all, near_points
    rng = np.random.default_rng(7)
    box = Box(2, lo=(0, 0), hi=(1, 0.5), periodic=periodic)
    for trial in range(20):
        n = 600
        pts = rng.uniform(0, 1, (n, 2)) * [1, 0.5]
        h = rng.uniform(0.01, 0.03, n)
        cand = rng.uniform(size=n) < rng.uniform(0.01, 0.3)
        uid = rng.permutation(n)
        k1, d1 = merge_pairs(pts, h, uid, cand, box)
        k0, d0 = _merge_pairs_all(pts, h, uid, cand, box)
        assert np.array_equal(np.sort(k1), np.sort(k0))
        assert np.array_equal(d1[np.argsort(k1)], d0[np.argsort(k0)])
        # every point within the radius of a candidate is kept
        c = np.flatnonzero(cand)
        mask = near_points(pts, pts[c], 0.06, box)
        sep = box.minimum_image((pts[:, None, :] - pts[None, c, :]).reshape(
            -1, 2)).reshape(n, len(c), 2)
        close = (np.hypot(sep[..., 0], sep[..., 1]) < 0.06).any(axis=1)
        assert np.all(mask[close])
    # and the mask does leave out far particles: one centre marks its 3 x 3
    # cells, about 9 (0.06)^2 / 0.5 = 6.5 % of the box
    mask = near_points(pts, pts[:1], 0.06, box)
    assert 0 < mask.sum() < 0.15 * n


def _volume_sum(pts, ds, probes):
    """Shepard volume sum sum_j ds_j^2 W(|r - r_j|, 1.5 ds_j) (cubic
    spline) at ``probes``: 1 in a complete lattice, less in a hole."""
    from scipy.sparse import coo_matrix
    h = 1.5 * ds
    d = cKDTree(probes).sparse_distance_matrix(cKDTree(pts), 2 * h.max(),
                                               output_type='coo_matrix')
    q = d.data / h[d.col]
    w = 10 / (7 * np.pi * h[d.col]**2) * np.where(
        q < 1, 1 - 1.5 * q**2 + 0.75 * q**3, 0.25 * np.clip(2 - q, 0, None)**3)
    s = coo_matrix((ds[d.col]**2 * w, (d.row, d.col)),
                   shape=(len(probes), len(pts)))
    return np.asarray(s.sum(axis=1)).ravel()


@pytest.mark.parametrize('cr, offset', [(1.05, 0.0025), (1.1, 0.001),
                                        (1.2, 0.0025)])
@pytest.mark.parametrize('axes', [(), (0,)])
def test_adaptive_lattice_leaves_no_hole_at_band_edges(cr, offset, axes):
    """A flat interface, 5 -> 20 mm (the cylinder tank's liquid).  Band
    membership decided point by point used to leave holes where bands
    meet (a whole row missing at C_r = 1.1: volume sum 0.595; 0.591 at
    C_r = 1.05); holes are now filled by the coarser band."""
    spec = AdaptivePhase(ds_min=0.005, ds_max=0.02, cr=cr)
    box = Box(2, lo=(0, 0), hi=(1, 0.8))
    gas = np.column_stack([np.arange(0.0025, 1, 0.005),
                           np.full(200, 0.5 + offset)])
    pts, ds = adaptive_lattice((0, 0), (1, 0.8), lambda q: q[:, 1] < 0.5,
                               gas, spec, box, parity_axes=axes)
    probes = np.mgrid[0.3:0.7:81j, 0.1:0.48:153j].reshape(2, -1).T
    s = _volume_sum(pts, ds, probes)
    assert s.min() > 0.68, s.min()
    # and no particle lands on another one
    pair = cKDTree(pts).query(pts, k=2)
    assert np.all(pair[0][:, 1] >= 0.6 * ds.min())


@pytest.mark.parametrize('cr', [1.05, 1.1, 1.2])
def test_adaptive_lattice_keeps_clear_of_the_other_phase(cr):
    """The dam break's 18 mm shallow layer at 4 mm (both phases adaptive):
    the depth is not a whole number of coarse spacings, and a coarse row
    filling a hole below the interface landed 0.2 mm under the gas (gas at
    384 m/s after one step).  No liquid particle may start closer to a gas
    particle than the two lattices' own minimum gap."""
    from pysph_adaptive.layout import phase_points
    dx = 0.004
    specs = {ph: AdaptivePhase(ds_min=dx, ds_max=4 * dx, cr=cr)
             for ph in ('liquid', 'gas')}
    box = Box(2, lo=(0, 0), hi=(0.4, 0.12))
    layout, _ = phase_points((0, 0), (0.4, 0.12), dx,
                             lambda q: np.ones(len(q), bool),
                             lambda q: q[:, 1] < 0.018, specs, box)
    (liq, ds_l), (gas, ds_g) = layout['liquid'], layout['gas']
    assert len(liq) and len(gas) and ds_g.max() > dx
    gap, _ = cKDTree(gas).query(liq, k=1)
    assert gap.min() >= 0.6 * dx, gap.min()
