"""Drop impact on a deep pool (Yang & Kong Sec. 4.3); quick default: adaptive gas and liquid Level 1 -> 0, to the paper's first figure time 0.5 ms.

A water drop (D = 1 mm) hits a pool of depth 10D at U0 = 5 m/s in air;
domain 20D x 20D, periodic sides, mirror top.  Both phases adapt, with
different adaptive numbers (paper: gas C_r = 1.1, liquid C_r = 1.05; the
defaults here).

Run::

    python examples/drop_impact_pool.py --openmp                 # quick
    python examples/drop_impact_pool.py --openmp --paper         # L3 -> L0, 2 ms
    python examples/drop_impact_pool.py --openmp --no-adaptive --level 1

Measured: crown height and width and cavity depth (``results.json``).
Output: PySPH files and PNGs (phase, spacing, figure times as Fig. 16,
R_N(t) of gas and liquid as Figs. 18-19).
"""
import numpy as np

from .drop_impact import D, DropImpact


class DropImpactPool(DropImpact):
    film = 10 * D
    height = 20 * D
    title = 'Drop impact on a deep pool'
    defaults = dict(DropImpact.defaults, tf=0.5e-3, cr_gas=1.1,
                    cr_liquid=1.05)
    figure_times = (0.5e-3, 1.0e-3, 1.5e-3, 2.0e-3)

    def measure(self, arrays, t):
        """Crown height and width (see ``DropImpact.crown``) and cavity
        depth: how far below the undisturbed surface the lowest gas
        particle within one diameter of the impact axis lies (0 before
        impact)."""
        height, width = self.crown(arrays)
        res = {'crown_height_mm': height * 1e3, 'crown_width_mm': width * 1e3,
               'drop_penetration_mm': self.drop_penetration(arrays) * 1e3}
        if 'gas' in arrays:
            gas = arrays['gas']
            near = np.abs(gas.get('x') - self.axis_x) < self.diameter
            depth = (self.film - gas.get('y')[near].min()) if near.any() \
                else np.nan
            res['cavity_depth_mm'] = max(depth, 0.0) * 1e3
        return res

    def measure_label(self):
        return 'crown height / width, drop penetration, cavity depth (mm)'


if __name__ == '__main__':
    app = DropImpactPool()
    app.run_scene()
