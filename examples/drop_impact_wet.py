"""Drop impact on a wet surface (Yang & Kong Sec. 4.1); quick default: Level 0, t = 0.15 ms (impact at 0.1 ms), about 1 min on 2 cores with --openmp.

A water drop (D = 1 mm) hits a film of depth D/4 at U0 = 5 m/s in air
(1000 : 1.29 kg/m^3, 1e-3 / 2e-5 Pa s).  Domain 20D x 10D, periodic left and
right, mirror (free-slip) top, solid bottom.  Resolution levels follow
Table 1 of the paper: Level 0/1/2/3 = 0.2/0.1/0.05/0.025 mm.

Run::

    python examples/drop_impact_wet.py --openmp                  # quick
    python examples/drop_impact_wet.py --openmp --level 1 --tf 2e-3

Known limit: at Level 0 the film is a single particle row; gas squeezes
through it after the impact and the run diverges at about t = 0.2 ms
(measured with the default c_l = 100, c_g = 300 m/s, p_r = 1e4 Pa).  The
quick default therefore stops at 0.15 ms.

Output: PySPH files (``pysph view``, ``pysph dump_vtk``) and
``drop_impact_wet.png`` (particles by phase at the last time) in the output
directory.
"""
import os

import numpy as np
from pysph.base.nnps import DomainManager

from pysph_adaptive.app import (TwoPhaseApplication, plot_phases,
                                plot_relative_number, plot_spacing)
from pysph_adaptive.scene import SceneEffects
from pysph_adaptive.scheme import make_fluid, make_solid

#: Particle spacing of the resolution levels of Table 1 (m).
LEVEL_SPACING = {0: 0.2e-3, 1: 0.1e-3, 2: 0.05e-3, 3: 0.025e-3}

D = 1.0e-3          # drop diameter (m)
WIDTH = 20 * D      # domain width
HEIGHT = 10 * D     # domain height
FILM = D / 4        # film depth H_f
GAP = D / 2         # gap between drop and film H_d
U0 = 5.0            # impact speed (m/s)
WALL_LAYERS = 4     # solid layers below the film


def drop_impact_geometry(dx, width=WIDTH, height=HEIGHT, film=FILM, gap=GAP,
                         diameter=D, wall_layers=WALL_LAYERS):
    """Lattice points of the film+drop (liquid), the gas and the wall.

    Returns ``(liquid_xy, in_drop, gas_xy, wall_xy)``; ``in_drop`` flags the
    liquid points of the drop (they get the impact velocity).
    """
    nx = int(round(width / dx))
    ny = int(round(height / dx))
    xs = (np.arange(nx) + 0.5) * dx
    ys = (np.arange(ny) + 0.5) * dx
    x, y = [a.ravel() for a in np.meshgrid(xs, ys)]
    xc, yc = 0.5 * width, film + gap + 0.5 * diameter
    drop = (x - xc)**2 + (y - yc)**2 < (0.5 * diameter)**2
    liquid = (y < film) | drop
    yw = -(np.arange(wall_layers) + 0.5) * dx
    xw, yw = [a.ravel() for a in np.meshgrid(xs, yw)]
    return ((x[liquid], y[liquid]), drop[liquid], (x[~liquid], y[~liquid]),
            (xw, yw))


def liquid_region(pts, width=WIDTH, film=FILM, gap=GAP, diameter=D):
    """True for points (n, 2) in the film or the drop."""
    xc, yc = 0.5 * width, film + gap + 0.5 * diameter
    x, y = pts[:, 0], pts[:, 1]
    return (y < film) | ((x - xc)**2 + (y - yc)**2 < (0.5 * diameter)**2)


def adaptive_gas_points(liquid_xy, spec, width=WIDTH, height=HEIGHT):
    """Gas points at their band spacing around the liquid (Sec. 3.1)."""
    from pysph_adaptive.adaptivity import Box, adaptive_lattice
    box = Box(2, lo=(0.0, 0.0), hi=(width, height), periodic=(True, False))
    return adaptive_lattice((0.0, 0.0), (width, height),
                            lambda p: ~liquid_region(p, width), liquid_xy,
                            spec, box)


class DropImpactWet(TwoPhaseApplication):
    defaults = dict(c_liquid=100.0, c_gas=300.0, p_ref=1.0e4, tf=0.1e-3,
                    adaptive=True, cr_gas=1.2, cr_liquid=1.0, level=1,
                    coarsest_level=0)

    def add_scene_options(self, group):
        d = self.defaults
        group.add_argument('--level', type=int, default=d['level'],
                           dest='level',
                           help='Finest resolution level of Table 1, 0-3 '
                           '(0.2/0.1/0.05/0.025 mm): the uniform spacing, or '
                           'the liquid and interface spacing when adaptive '
                           '(default %(default)s).')
        group.add_argument('--coarsest-level', type=int,
                           default=d['coarsest_level'], dest='coarsest_level',
                           help='Coarsest level of the adaptive gas, '
                           '<= --level (default %(default)s).')
        group.add_argument('--dx', type=float, default=None, dest='dx',
                           help='Finest particle spacing in m (overrides '
                           '--level).')
        group.add_argument('--U0', type=float, default=U0, dest='U0',
                           help='Impact speed, m/s (default %(default)s).')
        group.add_argument('--no-gas', action='store_true', dest='no_gas',
                           help='Liquid only (no ambient gas).')

    def consume_scene_options(self):
        o = self.options
        if o.dx is None:
            if o.level not in LEVEL_SPACING:
                raise ValueError('level must be one of 0, 1, 2, 3 (Table 1),'
                                 ' got %r' % o.level)
            self.dx = LEVEL_SPACING[o.level]
        else:
            if not o.dx > 0:
                raise ValueError('dx (particle spacing) must be > 0 m, got %r'
                                 % o.dx)
            if o.dx > FILM / 2:
                raise ValueError('dx must be <= %g m to resolve the film, '
                                 'got %r' % (FILM / 2, o.dx))
            self.dx = o.dx
        if o.coarsest_level not in LEVEL_SPACING:
            raise ValueError('coarsest-level must be one of 0, 1, 2, 3 '
                             '(Table 1), got %r' % o.coarsest_level)
        self.dx_max = max(LEVEL_SPACING[o.coarsest_level], self.dx)
        if not o.U0 >= 0:
            raise ValueError('U0 (impact speed) must be >= 0 m/s, got %r'
                             % o.U0)

    def scene_effects(self):
        phases = ('liquid',) if self.options.no_gas else ('liquid', 'gas')
        adaptive = {}
        if 'gas' in phases:
            adaptive = self.adaptive_specs({'gas': (self.dx, self.dx_max)})
        return SceneEffects(
            adaptive=adaptive,
            phases=phases, gravity=(0.0, -9.81, 0.0), viscosity=self.options.viscosity,
            artificial_viscosity=True, repulsion=self.options.repulsion,
            shepard_every=self.options.shepard_every,
            h_update=self.options.h_update, solids={'wall': 'fixed'})

    def initial_dt(self):
        return 0.05 * 1.5 * self.dx / self.scheme.c_eff('gas' if 'gas' in
                                                      self.effects.phases
                                                      else 'liquid')

    def default_pfreq(self):
        return 200

    def create_particles(self):
        dx = self.dx
        (xl, yl), in_drop, (xg, yg), (xw, yw) = drop_impact_geometry(dx)
        props = self.phase_props
        liquid = make_fluid('liquid', xl, yl, dx, props['liquid'])
        liquid.v[in_drop] = -self.options.U0
        arrays = [liquid]
        self.n_reference = {'liquid': len(xl), 'gas': len(xg)}
        if 'gas' in self.effects.phases:
            spec = self.effects.adaptive.get('gas')
            dsg = dx
            if spec is not None:
                pts, dsg = adaptive_gas_points(np.column_stack([xl, yl]),
                                               spec)
                xg, yg = pts[:, 0], pts[:, 1]
            arrays.append(make_fluid('gas', xg, yg, dsg, props['gas'],
                                     uid_start=len(xl)))
        arrays.append(make_solid('wall', xw, yw, dx))
        self.scheme.setup_properties(arrays)
        return arrays

    def reference_speed(self):
        return max(self.options.U0, 1.0)

    def fluid_bounds(self):
        # Periodic in x; the bottom wall is at y = 0, the mirror at 10 D.
        return ((-np.inf, 0.0), (np.inf, HEIGHT))

    def create_domain(self):
        return DomainManager(xmin=0.0, xmax=WIDTH, ymin=-1.0, ymax=HEIGHT,
                             periodic_in_x=True, mirror_in_y=True)

    def post_process(self, info_fname):
        from pysph.solver.utils import load
        files = self.output_files
        if not files:
            return
        data = load(files[-1])
        t = data['solver_data']['t']
        fname = os.path.join(self.output_dir, 'drop_impact_wet.png')
        plot_phases(fname, data['arrays'],
                    title='Drop impact on a wet surface, t = %.3f ms, '
                    'dx = %.3g mm' % (t * 1e3, self.dx * 1e3))
        print('pysph_adaptive: wrote', fname)
        rho_ref = {ph: pp.rho_ref for ph, pp in self.phase_props.items()}
        fname = os.path.join(self.output_dir, 'drop_impact_wet_spacing.png')
        plot_spacing(fname, data['arrays'], rho_ref,
                     title='Particle spacing, t = %.3f ms' % (t * 1e3))
        print('pysph_adaptive: wrote', fname)
        res = os.path.join(self.output_dir, 'results.npz')
        if os.path.exists(res):
            series = dict(np.load(res))
            fname = os.path.join(self.output_dir, 'drop_impact_wet_RN.png')
            plot_relative_number(fname, series, title='Relative particle '
                                 'number vs uniform Level %d'
                                 % self.options.level)
            print('pysph_adaptive: wrote', fname)


if __name__ == '__main__':
    app = DropImpactWet()
    app.run()
    app.post_process(app.info_filename)
