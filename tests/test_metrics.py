"""The interface measures of :mod:`pysph_adaptive.metrics` on hand-built
fields and particle sets."""
import numpy as np
import pytest
from pysph.base.utils import get_particle_array

from pysph_adaptive.metrics import (colour_grid, contour_length, grid,
                                    interface_roughness, liquid_mask,
                                    mean_interface_distance)


def _circle_field(cell, amplitude=0.0, mode=40, radius=1.0):
    """A smooth indicator of a disc whose radius varies as
    1 + amplitude sin(mode theta)."""
    gx, gy = grid(-2, 2, -2, 2, cell)
    r, theta = np.hypot(gx, gy), np.arctan2(gy, gx)
    edge = radius * (1 + amplitude * np.sin(mode * theta))
    return 1.0 / (1.0 + np.exp((r - edge) / (2 * cell)))


def _liquid_block(dx, top, width, jitter=0.0, seed=0):
    """A lattice of liquid particles filling 0 < y < top over a periodic
    strip of ``width``; ``jitter`` moves the top row's particles up or down
    at random by up to that fraction of dx."""
    xs = np.arange(0.5 * dx, width, dx)
    ys = np.arange(0.5 * dx, top, dx)
    x, y = [a.ravel() for a in np.meshgrid(xs, ys)]
    top_row = y > ys[-1] - 0.5 * dx
    rng = np.random.default_rng(seed)
    y[top_row] += jitter * dx * rng.uniform(-1, 1, top_row.sum())
    return get_particle_array(name='liquid', x=x, y=y, m=np.full(x.size,
                              dx * dx), rho=np.ones(x.size),
                              h=np.full(x.size, 1.3 * dx))


def test_contour_length_of_a_circle():
    assert contour_length(_circle_field(0.01), 0.01) == \
        pytest.approx(2 * np.pi, rel=1e-3)


def test_roughness_of_a_circle_is_its_smoothing_shrinkage():
    # Smoothing a disc of radius R by a Gaussian of width w moves its
    # c = 1/2 contour in by about w^2 / (2 R): the roughness is (w / R)^2 / 2.
    rough = interface_roughness(_circle_field(0.01), 0.01, 0.05)
    assert rough == pytest.approx(0.5 * 0.05 ** 2, rel=0.1)


def test_roughness_grows_with_short_wiggles():
    rough = [interface_roughness(_circle_field(0.01, a), 0.01, 0.05)
             for a in (0.0, 0.01, 0.03, 0.05)]
    assert rough == sorted(rough)
    assert rough[1] > 10 * rough[0]
    assert rough[-1] > 0.5


def test_rough_top_row_of_particles_is_measured_rougher():
    """The use it is made for: the same block of liquid particles, with its
    top row in line or scattered by up to 0.2, 0.4 or 0.8 spacings.  The
    colour function smooths the scatter (measured: 0.0007, 0.003, 0.014):
    the excess length of a wiggle grows as its slope squared."""
    dx, width = 1e-4, 4e-3
    gx, gy = grid(0, width, 0, 2e-3, dx / 4)
    rough = []
    for jitter in (0.0, 0.2, 0.4, 0.8):
        c = colour_grid(_liquid_block(dx, 1e-3, width, jitter), gx, gy,
                        box_x=(0.0, width))
        rough.append(interface_roughness(c, dx / 4, dx, periodic_x=True))
    # A straight top, wrapped in x: no interface is lost to the ends.
    assert abs(rough[0]) < 1e-5
    assert rough == sorted(rough)
    assert rough[2] > 1e-3 and rough[3] > 3 * rough[2]


def test_mean_interface_distance_of_a_shifted_interface_is_the_shift():
    dx, width = 1e-4, 4e-3
    gx, gy = grid(0, width, 0, 2e-3, dx / 8)
    box = (0.0, width)
    ref = liquid_mask(_liquid_block(dx, 1e-3, width), gx, gy, box)
    up = liquid_mask(_liquid_block(dx, 1e-3 + 2 * dx, width), gx, gy, box)
    assert mean_interface_distance(ref, ref, dx / 8) == 0.0
    assert mean_interface_distance(up, ref, dx / 8) == \
        pytest.approx(2 * dx, rel=0.07)


def test_roughness_width_must_be_positive():
    with pytest.raises(ValueError, match='width must be > 0'):
        interface_roughness(_circle_field(0.05), 0.05, 0.0)


class _Arrays(dict):
    get = dict.__getitem__


def _slab(top, dx=0.1, n=20):
    """A periodic lattice of unit-volume particles filling y < ``top``."""
    ax = (np.arange(n) + 0.5) * dx
    x, y, z = (a.ravel() for a in np.meshgrid(ax, ax, ax, indexing='ij'))
    keep = y < top
    k = int(keep.sum())
    return _Arrays(x=x[keep], y=y[keep], z=z[keep], m=np.full(k, dx**3),
                   rho=np.ones(k), h=np.full(k, 1.5 * dx))


def test_3d_colour_is_one_inside_across_the_periodic_sides_and_a_shift_is_measured():
    from pysph_adaptive.metrics import (colour_grid_3d, interface_length,
                                        mean_interface_distance)
    per = ((0.0, 2.0), None, (0.0, 2.0))
    low = colour_grid_3d(_slab(1.0), (0, 0, 0), (2, 2, 2), 0.05, per)
    high = colour_grid_3d(_slab(1.2), (0, 0, 0), (2, 2, 2), 0.05, per)
    inside = low[:, 4:12, :]            # y from 0.2 to 0.6, every x and z
    assert abs(inside.min() - 1) < 0.01 and abs(inside.max() - 1) < 0.01
    assert np.ptp(low[:, 15, :]) < 1e-12      # the same in every column
    assert interface_length(low > 0.5, 0.05) == pytest.approx(4.0)
    assert mean_interface_distance(high > 0.5, low > 0.5, 0.05) == \
        pytest.approx(0.2)


#: The axis measure resolves to half its sample step (h / 20, h = 1.5 dx).
SAMPLE = 0.5 * 0.05 * 1.5e-4


def _film_and_drop(dx=1e-4, top=30, boundary=15):
    """A lattice: rows below ``boundary`` unmarked liquid, above it drop."""
    X, Y = np.meshgrid((np.arange(-20, 20) + 0.5) * dx,
                       (np.arange(top) + 0.5) * dx)
    x, y = X.ravel(), Y.ravel()
    phase = np.where(y > boundary * dx, 2, 1)
    return x, y, np.full(x.size, dx * dx), np.full(x.size, 1.5 * dx), phase


def test_axis_interface_at_the_drop_film_boundary():
    from pysph_adaptive.metrics import axis_interface_y
    dx = 1e-4
    x, y, v, h, ph = _film_and_drop(dx)
    yi = axis_interface_y(np.abs(x), y, v, h, ph)
    assert abs(yi - 15 * dx) < SAMPLE


def test_axis_interface_at_a_free_surface_and_through_a_gas_particle():
    """Above a gas gap the answer is the drop's surface, half a spacing
    below its last row; a gas particle on the axis inside the drop does
    not move the drop--film boundary."""
    from pysph_adaptive.metrics import axis_interface_y
    dx = 1e-4
    x, y, v, h, ph = _film_and_drop(dx)
    gap = (y > 10 * dx) & (y < 15 * dx)
    ph = np.where(gap, 0, ph)
    yi = axis_interface_y(np.abs(x), y, v, h, ph)
    assert abs(yi - 15 * dx) < SAMPLE
    x, y, v, h, ph = _film_and_drop(dx)
    x = np.r_[x, 0.0]
    y = np.r_[y, 18 * dx]
    v, h, ph = np.r_[v, dx * dx], np.r_[h, 1.5 * dx], np.r_[ph, 0]
    yi = axis_interface_y(np.abs(x), y, v, h, ph)
    assert abs(yi - 15 * dx) < SAMPLE
    assert np.isnan(axis_interface_y(np.abs(x), y, v, h,
                                     np.where(ph == 2, 1, ph)))


def test_axis_interface_stops_at_a_wall():
    """Drop liquid down to the floor: the answer is the floor (where the
    liquid's colour falls to 1/2), not a support below it."""
    from pysph_adaptive.metrics import axis_interface_y
    dx = 1e-4
    x, y, v, h, ph = _film_and_drop(dx, boundary=-1)
    yi = axis_interface_y(np.abs(x), y, v, h, ph)
    assert abs(yi) < SAMPLE
