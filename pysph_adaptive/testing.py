"""Small scenes for tests and benchmarks.

:class:`BoxScene` is a rectangular box of ``nx`` by ``ny`` particles holding a
liquid layer under a gas layer (or either alone), with any of: solid walls
around it (a tank), periodic sides, gravity.  It goes through the same
:class:`~pysph_adaptive.app.TwoPhaseApplication` set-up as the scenes.
"""
import numpy as np

from .app import TwoPhaseApplication
from .domain import domain_manager
from .scene import SceneEffects
from .scheme import make_fluid, make_solid


class BoxScene(TwoPhaseApplication):
    """A box of liquid (bottom ``liquid_fraction`` of the height) and gas.

    Options: ``--nx``, ``--ny``, ``--dx``, ``--liquid-fraction`` (0 = gas
    only, 1 = liquid only), ``--periodic`` (periodic in x and y, no walls)
    or a closed tank (walls on all sides), ``--gravity``, ``--shake``
    (random velocity amplitude, m/s, to test momentum conservation).
    """
    defaults = dict(c_liquid=20.0, c_gas=20.0, p_ref=1.0e3, tf=1e-2)

    def add_scene_options(self, group):
        group.add_argument('--nx', type=int, default=20, dest='nx')
        group.add_argument('--ny', type=int, default=20, dest='ny')
        group.add_argument('--dx', type=float, default=2e-3, dest='dx')
        group.add_argument('--liquid-fraction', type=float, default=0.5,
                           dest='liquid_fraction')
        group.add_argument('--periodic', action='store_true',
                           dest='periodic')
        group.add_argument('--gravity', type=float, default=0.0,
                           dest='gravity')
        group.add_argument('--shake', type=float, default=0.0, dest='shake')
        group.add_argument('--seed', type=int, default=1, dest='seed')
        group.add_argument('--column', type=float, default=1.0,
                           dest='column', help='Liquid only in x < column *'
                           ' width (a dam-break column), (0, 1].')
        group.add_argument('--coarsen', type=float, default=2.0,
                           dest='coarsen', help='ds_max / ds_min of an '
                           'adaptive gas (>= 1).')

    def consume_scene_options(self):
        o = self.options
        if not o.dx > 0:
            raise ValueError('dx (particle spacing) must be > 0 m, got %r'
                             % o.dx)
        if not 0.0 <= o.liquid_fraction <= 1.0:
            raise ValueError('liquid_fraction must be in [0, 1], got %r'
                             % o.liquid_fraction)
        if not 0.0 < o.column <= 1.0:
            raise ValueError('column must be in (0, 1], got %r' % o.column)
        if not o.coarsen >= 1.0:
            raise ValueError('coarsen (ds_max / ds_min) must be >= 1, got %r'
                             % o.coarsen)
        self.dx = o.dx
        self.width = o.nx * o.dx
        self.height = o.ny * o.dx

    def scene_effects(self):
        o = self.options
        phases = []
        if o.liquid_fraction > 0:
            phases.append('liquid')
        if o.liquid_fraction < 1:
            phases.append('gas')
        gravity = (0.0, -o.gravity, 0.0) if o.gravity else None
        solids = {} if o.periodic else {'wall': 'fixed'}
        adaptive = {}
        if len(phases) == 2:
            adaptive = self.adaptive_specs(
                {'gas': (self.dx, o.coarsen * self.dx)})
        return SceneEffects(phases=tuple(phases), gravity=gravity,
                            adaptive=adaptive,
                            viscosity=o.viscosity, repulsion=o.repulsion,
                            shepard_every=o.shepard_every,
                            h_update=o.h_update, solids=solids)

    def initial_dt(self):
        return 0.1 * 1.5 * self.dx / max(self.scheme.c_eff(p) for p in
                                         self.effects.phases)

    def create_particles(self):
        o = self.options
        dx = self.dx
        xs = (np.arange(o.nx) + 0.5) * dx
        ys = (np.arange(o.ny) + 0.5) * dx
        x, y = [a.ravel() for a in np.meshgrid(xs, ys)]
        def liquid_region(q):
            return ((q[:, 1] < o.liquid_fraction * self.height) &
                    (q[:, 0] < o.column * self.width))
        is_liq = liquid_region(np.column_stack([x, y]))
        arrays = []
        uid = 0
        rng = np.random.default_rng(o.seed)
        self.n_reference = {'liquid': int(is_liq.sum()),
                            'gas': int((~is_liq).sum())}
        for name, mask in (('liquid', is_liq), ('gas', ~is_liq)):
            if name not in self.effects.phases:
                continue
            xp, yp, dsp = x[mask], y[mask], dx
            spec = self.effects.adaptive.get(name)
            if spec is not None:
                from .adaptivity import Box, adaptive_lattice
                box = Box(2, (0, 0), (self.width, self.height),
                          (o.periodic, o.periodic))
                pts, dsp = adaptive_lattice(
                    (0, 0), (self.width, self.height),
                    lambda q: ~liquid_region(q),
                    np.column_stack([x[is_liq], y[is_liq]]), spec, box)
                xp, yp = pts[:, 0], pts[:, 1]
                mask = np.ones(len(xp), bool)
            pa = make_fluid(name, xp, yp, dsp,
                            self.phase_props[name], uid_start=uid)
            uid += mask.sum()
            if o.shake > 0:
                pa.u[:] = o.shake * rng.uniform(-1, 1, mask.sum())
                pa.v[:] = o.shake * rng.uniform(-1, 1, mask.sum())
            if o.gravity and name == 'liquid':
                # hydrostatic initial density, Eq. (16) inverted
                depth = o.liquid_fraction * self.height - y[mask]
                pp = self.phase_props['liquid']
                p_gas = 0.0
                if 'gas' in self.effects.phases:
                    p_gas = self.phase_props['gas'].rho_ref * o.gravity * \
                        (1 - o.liquid_fraction) * self.height
                pa.rho[:] = pp.rho_ref + (pp.rho_ref * o.gravity * depth
                                          + p_gas) / pp.c**2
            if o.gravity and name == 'gas':
                pp = self.phase_props['gas']
                pa.rho[:] = pp.rho_ref + pp.rho_ref * o.gravity * (
                    self.height - yp) / pp.c**2
            arrays.append(pa)
        if not o.periodic:
            nl = 4
            xw = (np.arange(-nl, o.nx + nl) + 0.5) * dx
            yw = (np.arange(-nl, o.ny + nl) + 0.5) * dx
            xw, yw = [a.ravel() for a in np.meshgrid(xw, yw)]
            outside = ((xw < 0) | (xw > self.width) | (yw < 0)
                       | (yw > self.height))
            arrays.append(make_solid('wall', xw[outside], yw[outside], dx))
        self.scheme.setup_properties(arrays)
        return arrays

    def create_domain(self):
        if self.options.periodic:
            return domain_manager(xmin=0.0, xmax=self.width, ymin=0.0,
                                  ymax=self.height, periodic_in_x=True,
                                  periodic_in_y=True)
        return None
