"""Drop impact on a dry surface (Yang & Kong Sec. 4.2); quick default: adaptive gas Level 1 -> 0, to the paper's first figure time 0.5 ms.

A water drop (D = 1 mm) falls from H_d = D/2 onto a dry solid wall at
U0 = 5 m/s in air; domain 20D x 10D, periodic sides, mirror top.
``--drops 3`` drops three drops, centres 2D apart (Fig. 13).  The liquid
stays at the finest level; the gas adapts with C_r = ``--cr-gas``
(paper: 1.1).

Run::

    python examples/drop_impact_dry.py --openmp                  # quick
    python examples/drop_impact_dry.py --openmp --drops 3 --paper
    python examples/drop_impact_dry.py --openmp --no-adaptive --level 1

Measured: the spread radius of the liquid on the wall (``results.json``).
Output: PySPH files and PNGs (phase, spacing, figure times, R_N(t) as in
Fig. 15).
"""
import numpy as np

from .drop_impact import D, DropImpact


class DropImpactDry(DropImpact):
    film = 0.0
    height = 10 * D
    title = 'Drop impact on a dry surface'
    defaults = dict(DropImpact.defaults, tf=0.5e-3, cr_gas=1.1)
    #: ``wall_count='volume'``: at the paper's spacings the wall's fine
    #: layers, counted one per particle in N_i, shrink the coarse gas's h
    #: by the wall until one such particle diverges (0.29 ms); counted by
    #: volume the run reaches 1.5 ms (docs/parameters.md, "Walls in N_i").
    paper = dict(DropImpact.paper, final_time=1.5e-3, wall_count='volume')
    medium = dict(DropImpact.medium, final_time=1.5e-3)
    figure_times = (0.5e-3, 1.0e-3, 1.5e-3)

    def measure(self, arrays, t):
        """Spread radius: the largest |x - x_c| of liquid within two
        spacings of the wall (NaN before contact)."""
        liq = arrays['liquid']
        x, y = liq.get('x'), liq.get('y')
        wet = y < 2 * self.dx
        xc = self.axis_x
        radius = np.abs(x[wet] - xc).max() if wet.any() else np.nan
        return {'spread_radius_mm': radius * 1e3}

    def measure_label(self):
        return 'spread radius on the wall (mm)'


if __name__ == '__main__':
    app = DropImpactDry()
    app.run_scene()
