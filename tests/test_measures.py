"""Scene measures on hand-built particle sets."""
import numpy as np
from pysph.base.utils import get_particle_array

from drop_impact_wet import DropImpactWet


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
