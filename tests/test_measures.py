"""Scene measures on hand-built particle sets."""
import numpy as np
from pysph.base.utils import get_particle_array

from pysph_adaptive.scenes.drop_impact_wet import DropImpactWet


def _film_with_crown(dx, xc, film, crown_half_width, stray_x=None):
    xs = np.arange(0.5 * dx, 2 * xc, dx)
    x, y = [a.ravel() for a in np.meshgrid(xs, np.arange(0.5 * dx, film, dx))]
    # two crown walls, three particles thick, 4 dx high, whose outer faces
    # are at xc -/+ crown_half_width
    wall_y = np.tile(film + dx * np.arange(1, 5), 3)
    for side in (-1, 1):
        wx = xc + side * (crown_half_width - dx * np.repeat([0, 1, 2], 4))
        x, y = np.r_[x, wx], np.r_[y, wall_y]
    if stray_x is not None:   # a bump of four film particles far away
        x = np.r_[x, stray_x + dx * np.array([0, 1, 0, 1])]
        y = np.r_[y, film + dx * np.array([1.5, 1.5, 2.5, 2.5])]
    return {'liquid': get_particle_array(name='liquid', x=x, y=y)}


def test_crown_width_ignores_a_lifted_film_particle_far_away():
    app = DropImpactWet()
    app.dx = 1e-4
    xc = 0.5 * app.width
    arrays = _film_with_crown(app.dx, xc, app.film, 1.5e-3)
    height, width = app.crown(arrays)
    assert abs(width - 3.0e-3) < 1e-12
    assert abs(height - (app.film + 4 * app.dx - (app.film - 0.5 * app.dx))) < 1e-12
    stray = _film_with_crown(app.dx, xc, app.film, 1.5e-3, stray_x=xc + 8e-3)
    assert abs(app.crown(stray)[1] - 3.0e-3) < 1e-12


def _film(dx, width, film):
    xs = np.arange(0.5 * dx, width, dx)
    x, y = [a.ravel() for a in np.meshgrid(xs, np.arange(0.5 * dx, film, dx))]
    return x, y


def test_crown_width_ignores_film_waves_at_the_finest_spacing():
    """At Level 3 a film wave lifts long rows of particles by more than a
    spacing (connected groups far larger than CROWN_MIN_PARTICLES), also
    across the periodic boundary; the crown walls are the highest lifted
    groups on each side, so the width stays the crown's."""
    app = DropImpactWet()
    app.dx = 0.025e-3
    dx, xc = app.dx, 0.5 * app.width
    x, y = _film(dx, app.width, app.film)
    # crown walls, 3 particles thick, 40 dx high, outer faces at xc -/+ 3 mm
    wall_y = np.tile(app.film + dx * np.arange(1, 41), 3)
    for side in (-1, 1):
        wx = xc + side * (3e-3 - dx * np.repeat([0, 1, 2], 40))
        x, y = np.r_[x, wx], np.r_[y, wall_y]
    # wave crests, two rows lifted by 1.5 and 2.5 dx: from the left wall's
    # foot to the left periodic edge, over 2 mm at the right edge (one wave
    # across the boundary), and over 1 mm between the right wall and edge
    for lo, hi in ((0.0, xc - 3e-3), (app.width - 2e-3, app.width),
                   (xc + 5e-3, xc + 6e-3)):
        wx = np.arange(lo + 0.5 * dx, hi, dx)
        for lift in (1.5, 2.5):
            x = np.r_[x, wx]
            y = np.r_[y, np.full(len(wx), app.film + lift * dx)]
    arrays = {'liquid': get_particle_array(name='liquid', x=x, y=y)}
    height, width = app.crown(arrays)
    assert abs(width - 6e-3) < 1e-12
    assert abs(height - (app.film + 40 * dx - (app.film - 0.5 * dx))) < 1e-12


def test_crown_before_the_impact_is_the_drop():
    """A drop above the film, its edge particles jittered a little beyond
    D/2: height about 0 (no liquid lifted outside the footprint), width
    the drop's."""
    app = DropImpactWet()
    app.dx = 0.1e-3
    dx, xc = app.dx, 0.5 * app.width
    x, y = _film(dx, app.width, app.film)
    film_top = y.max() - (app.film - 0.5 * dx)
    g = np.arange(-0.5e-3 + 0.5 * dx, 0.5e-3, dx)
    gx, gy = [a.ravel() for a in np.meshgrid(g, g)]
    inside = gx**2 + gy**2 < (0.5e-3)**2
    gx, gy = gx[inside], gy[inside]
    gx = gx * (1 + 0.15 * (np.abs(gx) > 0.4e-3))  # edge particles past D/2
    yc = app.film + 1e-3
    x, y = np.r_[x, xc + gx], np.r_[y, yc + gy]
    arrays = {'liquid': get_particle_array(name='liquid', x=x, y=y)}
    height, width = app.crown(arrays)
    assert abs(height - film_top) < 1e-12   # the film's top row, not the drop
    assert abs(height) <= dx
    assert abs(width - 2 * np.abs(gx).max()) < 1e-12


def test_crown_just_after_the_impact_is_not_the_drop():
    """Just after the impact the drop is still the highest liquid; the
    lower sheets ejected outside its footprint are the crown."""
    app = DropImpactWet()
    app.dx = 0.1e-3
    dx, xc = app.dx, 0.5 * app.width
    x, y = _film(dx, app.width, app.film)
    g = np.arange(-0.5e-3 + 0.5 * dx, 0.5e-3, dx)
    gx, gy = [a.ravel() for a in np.meshgrid(g, g)]
    inside = gx**2 + gy**2 < (0.5e-3)**2
    x, y = np.r_[x, xc + gx[inside]], np.r_[y, app.film + 0.5e-3 + gy[inside]]
    # two sheets 3 particles thick, 4 dx high, outer faces at xc -/+ 1.2 mm
    sheet_y = np.tile(app.film + dx * np.arange(1, 5), 3)
    for side in (-1, 1):
        sx = xc + side * (1.2e-3 - dx * np.repeat([0, 1, 2], 4))
        x, y = np.r_[x, sx], np.r_[y, sheet_y]
    arrays = {'liquid': get_particle_array(name='liquid', x=x, y=y)}
    height, width = app.crown(arrays)
    assert abs(width - 2.4e-3) < 1e-12


def _prepared_wet(tmp_path, *args):
    app = DropImpactWet(fname='wet')
    app.options = app.arg_parse.parse_args(['-d', str(tmp_path), '-q',
                                            '--no-adaptive'] + list(args))
    app.output_dir = str(tmp_path)
    app.consume_user_options()
    return app


def test_lattice_phase_moves_the_drop_not_the_lattice(tmp_path):
    """``--lattice-phase 0.5`` centres the drop half a spacing along x from
    its plain position on the same lattice: the particles lie on the plain
    run's lattice, the drop is made of other ones, and the axis the
    measures use is the drop's centre."""
    plain = _prepared_wet(tmp_path / 'a')
    moved = _prepared_wet(tmp_path / 'b', '--lattice-phase', '0.5')
    assert abs(moved.axis_x - plain.axis_x - 0.5 * plain.dx) < 1e-15
    liq = [{pa.name: pa for pa in app.create_particles()}['liquid']
           for app in (plain, moved)]
    for app, pa in zip((plain, moved), liq):
        # the drop is symmetric about its axis on both arrangements
        drop = np.isin(pa.get('uid'), app.drop_uids)
        assert abs(pa.get('x')[drop].mean() - app.axis_x) < 1e-6 * app.dx
    for pa in liq:   # one lattice: every x is a cell centre
        k = pa.get('x') / plain.dx - 0.5
        assert np.allclose(k, np.round(k), atol=1e-6)
    xs = [set(np.round(pa.get('x')[np.isin(pa.get('uid'), app.drop_uids)]
                       / plain.dx, 6)) for app, pa in zip((plain, moved), liq)]
    assert xs[0] != xs[1]


def _wet_without_and_with(tmp_path, *extra):
    """Two wet-film scenes set up (options read, no particles yet): the
    default and one with ``extra`` options."""
    apps = []
    for sub, more in (('a', []), ('b', list(extra))):
        app = DropImpactWet(fname='wet')
        app.options = app.arg_parse.parse_args(
            ['-d', str(tmp_path / sub), '-q'] + more)
        app.output_dir = str(tmp_path / sub)
        app.consume_user_options()
        apps.append(app)
    return apps


def test_fine_within_keeps_the_gas_about_the_axis_finest(tmp_path):
    """``--fine-within R``: at the start every gas particle within R of
    the impact axis has the finest spacing, the bands grade away from the
    zone's edge (no jump from finest to coarsest there), far from it they
    are coarse, and the band refresh keeps the zone finest."""
    from pysph_adaptive.adaptivity import band_distance, reference_spacing
    R = 2e-3
    apps = _wet_without_and_with(tmp_path, '--fine-within', str(R))
    plain, zoned = apps
    gas = {}
    for app in apps:
        pa = {p.name: p for p in app.create_particles()}['gas']
        gas[app] = (np.column_stack([pa.get('x'), pa.get('y')]),
                    (pa.get('m') / pa.get('rho')) ** 0.5)
    spec = zoned.effects.adaptive['gas']
    pts, ds = gas[zoned]
    near = zoned.axis_distance(pts[:, 0], None) < R
    assert near.sum() > 100
    assert np.allclose(ds[near], zoned.dx, rtol=0.05)
    ppts, pds = gas[plain]
    assert np.any(pds[plain.axis_distance(ppts[:, 0], None) < R]
                  > 1.5 * plain.dx)
    liq = {p.name: p for p in zoned.create_particles()}['liquid']
    other = np.column_stack([liq.get('x'), liq.get('y')])
    ref = reference_spacing(band_distance(pts, other, spec, zoned.box()),
                            spec)
    assert np.all(ref[near] == spec.ds_min)
    far = zoned.axis_distance(pts[:, 0], None) > R + 4 * zoned.dx_max
    assert np.any(ref[far] > spec.ds_min)
    # just outside the zone, within the finest band's width: still finest
    edge = np.abs(zoned.axis_distance(pts[:, 0], None) - R - 0.5 *
                  spec.band_k * spec.ds_min) < 0.5 * zoned.dx
    assert edge.sum() > 10 and np.all(ref[edge] == spec.ds_min)


def test_fine_near_drop_keeps_the_gas_about_the_drop_finest(tmp_path):
    """``--fine-near-drop W``: at the start the gas within W of the drop
    has the finest spacing (without the option part of it is coarse); the
    zone is measured from the drop's particles once they exist, so it
    moves with them."""
    from pysph_adaptive.adaptivity import band_distance, reference_spacing
    W = 0.5e-3
    apps = _wet_without_and_with(tmp_path, '--fine-near-drop', str(W))
    plain, zoned = apps
    (cx, cy), = zoned.drop_centres()
    ring = {}
    for app in apps:
        pa = {p.name: p for p in app.create_particles()}
        g = pa['gas']
        r = np.hypot(g.get('x') - cx, g.get('y') - cy)
        near = (r > 0.5 * zoned.diameter) & (r < 0.5 * zoned.diameter + W)
        ring[app] = ((g.get('m') / g.get('rho')) ** 0.5)[near]
        if app is zoned:
            arrays = pa
    assert len(ring[zoned]) > 50
    assert np.allclose(ring[zoned], zoned.dx, rtol=0.05)
    assert np.any(ring[plain] > 1.15 * plain.dx)    # the next band
    # the drop's particles moved down by 0.3 mm: the zone follows them
    liq, gas = arrays['liquid'], arrays['gas']
    drop = np.isin(liq.get('uid'), zoned.drop_uids)
    liq.get('y')[drop] -= 0.3e-3
    zoned.particles = list(arrays.values())
    pts = np.column_stack([gas.get('x'), gas.get('y')])
    above = np.column_stack([[cx], [cy + 0.5 * zoned.diameter + 0.9 * W]])
    below = np.column_stack([[cx + 0.4e-3], [cy - 0.5 * zoned.diameter
                                             - 0.2e-3]])
    assert zoned.near_drop(above)[0] > 0          # left behind
    assert zoned.near_drop(below)[0] == 0         # reached
    spec = zoned.effects.adaptive['gas']
    other = np.column_stack([liq.get('x'), liq.get('y')])
    ref = reference_spacing(band_distance(pts, other, spec, zoned.box()),
                            spec)
    assert np.all(ref[zoned.near_drop(pts) == 0] == spec.ds_min)
