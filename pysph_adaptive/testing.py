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
    (random velocity amplitude, m/s, to test momentum conservation),
    ``--drop R --drop-speed U`` (the liquid a disk moving through the gas,
    so that the gas refines ahead of it and coarsens behind).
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
        group.add_argument('--drop', type=float, default=0.0, dest='drop',
                           help='Liquid a disk of this radius (in box '
                           'heights) at the centre instead of a layer; '
                           '0 = a layer.')
        group.add_argument('--drop-speed', type=float, default=0.0,
                           dest='drop_speed', help='Initial x-velocity of '
                           'the liquid, m/s.')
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
        if not 0.0 <= o.drop < 0.5:
            raise ValueError('drop (radius in box heights) must be in '
                             '[0, 0.5), got %r' % o.drop)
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
            if o.drop > 0:
                r = o.drop * self.height
                return ((q[:, 0] - 0.5 * self.width)**2 +
                        (q[:, 1] - 0.5 * self.height)**2 < r * r)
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
            if name == 'liquid' and o.drop_speed:
                pa.u[:] = o.drop_speed
            if o.shake > 0:
                pa.u[:] += o.shake * rng.uniform(-1, 1, mask.sum())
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


class DropBox3D(TwoPhaseApplication):
    """A liquid sphere moving through gas in a periodic cube, in 3D, with
    no gravity and no walls: the smallest 3D run in which the gas refines
    ahead of the liquid and coarsens behind it.

    Options: ``--n`` (lattice points per side at the finest spacing),
    ``--dx``, ``--radius`` (in box sides), ``--speed`` (the sphere's
    initial x-velocity, m/s), ``--coarsen`` (ds_max / ds_min of the
    adaptive gas).
    """
    dim = 3
    defaults = dict(c_liquid=40.0, c_gas=60.0, p_ref=200.0, tf=1e-2)

    def add_scene_options(self, group):
        group.add_argument('--n', type=int, default=10, dest='n')
        group.add_argument('--dx', type=float, default=1e-3, dest='dx')
        group.add_argument('--radius', type=float, default=0.25,
                           dest='radius')
        group.add_argument('--speed', type=float, default=0.0,
                           dest='speed')
        group.add_argument('--coarsen', type=float, default=2.0,
                           dest='coarsen')

    def consume_scene_options(self):
        o = self.options
        if not (o.dx > 0 and o.n >= 4 and 0 < o.radius < 0.5 and
                o.coarsen >= 1):
            raise ValueError('need dx > 0, n >= 4, radius in (0, 0.5) and '
                             'coarsen >= 1; got dx %r, n %r, radius %r, '
                             'coarsen %r' % (o.dx, o.n, o.radius, o.coarsen))
        self.dx = o.dx
        self.side = o.n * o.dx

    def scene_effects(self):
        o = self.options
        return SceneEffects(
            phases=('liquid', 'gas'), viscosity=o.viscosity,
            repulsion=o.repulsion, shepard_every=o.shepard_every,
            h_update=o.h_update, adaptive=self.adaptive_specs(
                {'gas': (self.dx, o.coarsen * self.dx)}))

    def initial_dt(self):
        return 0.1 * 1.5 * self.dx / max(self.scheme.c_eff(p) for p in
                                         self.effects.phases)

    def _in_sphere(self, q):
        r = self.options.radius * self.side
        return np.sum((q - 0.5 * self.side) ** 2, axis=1) < r * r

    def create_particles(self):
        from .adaptivity import Box, adaptive_lattice
        o, dx, L = self.options, self.dx, self.side
        axes = [(np.arange(o.n) + 0.5) * dx] * 3
        pts = np.column_stack([g.ravel() for g in
                               np.meshgrid(*axes, indexing='ij')])
        liq = pts[self._in_sphere(pts)]
        self.n_reference = {'liquid': len(liq), 'gas': len(pts) - len(liq)}
        spec = self.effects.adaptive.get('gas')
        if spec is None:
            gas, ds = pts[~self._in_sphere(pts)], dx
        else:
            gas, ds = adaptive_lattice(
                (0, 0, 0), (L, L, L), lambda q: ~self._in_sphere(q), liq,
                spec, Box(3, (0, 0, 0), (L, L, L), (True,) * 3), dim=3)
        arrays, uid = [], 0
        for name, p, s in (('liquid', liq, dx), ('gas', gas, ds)):
            pa = make_fluid(name, p[:, 0], p[:, 1], s, self.phase_props[name],
                            z=p[:, 2], dim=3, uid_start=uid)
            uid += len(p)
            if name == 'liquid':
                pa.u[:] = o.speed
            arrays.append(pa)
        self.scheme.setup_properties(arrays)
        return arrays

    def create_domain(self):
        L = self.side
        return domain_manager(xmin=0.0, xmax=L, ymin=0.0, ymax=L, zmin=0.0,
                              zmax=L, periodic_in_x=True, periodic_in_y=True,
                              periodic_in_z=True)


def momentum_drift(files):
    """The largest change of the total linear momentum of every array
    over PySPH output ``files`` against the first, relative to the first's
    sum of m|u|."""
    from pysph.solver.utils import load
    ref = scale = None
    worst = 0.0
    for f in files:
        arrays = load(f)['arrays'].values()
        mom = sum(np.array([(pa.m * pa.get(c)).sum() for c in 'uvw'])
                  for pa in arrays)
        if ref is None:
            ref = mom
            scale = sum((pa.m * np.sqrt(pa.u**2 + pa.v**2 + pa.w**2)).sum()
                        for pa in arrays)
        worst = max(worst, float(np.abs(mom - ref).max() / scale))
    return worst


class ConservationProbe(object):
    """Watches a run's split/merge events through the real
    :class:`~pysph_adaptive.adaptivity.AdaptiveResolution` tool.

    :meth:`attach` (before the run) wraps the tool's ``adapt`` so that the
    mass and linear momentum of every adaptive phase are summed over its
    real particles just before and just after each split/merge pass, and
    wraps :func:`pysph_adaptive.adaptivity.merge` so that each merged
    pair's centre of mass and momentum are computed independently (the
    second particle taken to the first's periodic image) and compared
    with the merged particle.  Afterwards:

    * ``mass_error``, ``momentum_error``: the largest change of a phase's
      mass (relative) and momentum (relative to its sum m|u|) over one
      pass;
    * ``com_error``: the largest distance of a merged particle from its
      pair's centre of mass, in units of the pair's spacing;
    * ``pair_momentum_error``: the largest change of a merged pair's
      momentum, relative to its m|u|;
    * ``splits``, ``merges``, ``passes``.
    """

    def __init__(self):
        self.mass_error = self.momentum_error = 0.0
        self.com_error = self.pair_momentum_error = 0.0
        self.splits = self.merges = self.passes = 0
        self._undo = []

    @staticmethod
    def _totals(pa, dim):
        n = pa.get_number_of_particles(real=True)
        m = pa.get('m')[:n]
        vel = np.column_stack([pa.get(c)[:n] for c in ('u', 'v', 'w')[:dim]])
        return (m.sum(), (m[:, None] * vel).sum(axis=0),
                (m * np.linalg.norm(vel, axis=1)).sum())

    @property
    def largest_error(self):
        """The largest of the four errors above."""
        return max(self.mass_error, self.momentum_error, self.com_error,
                   self.pair_momentum_error)

    def _wrap_adapt(self, tool):
        orig = tool.adapt

        def adapt(with_merges=True):
            arrays = {ph: tool.arrays[ph] for ph in tool.specs}
            before = {ph: self._totals(pa, tool.dim)
                      for ph, pa in arrays.items()}
            splits, merges = tool.n_split, tool.n_merge
            events = orig(with_merges)
            self.passes += 1
            self.splits += tool.n_split - splits
            self.merges += tool.n_merge - merges
            for ph, pa in arrays.items():
                m0, p0, s0 = before[ph]
                m1, p1, _ = self._totals(pa, tool.dim)
                self.mass_error = max(self.mass_error, abs(m1 - m0) / m0)
                if s0 > 0:
                    self.momentum_error = max(
                        self.momentum_error,
                        float(np.abs(p1 - p0).max()) / s0)
            return events
        tool.adapt = adapt

    def _wrap_merge(self):
        from . import adaptivity
        orig = adaptivity.merge
        probe = self

        def merge(props, keep, drop, dim, box=None):
            keep = np.asarray(keep, dtype=int)
            drop = np.asarray(drop, dtype=int)
            axes = ('x', 'y', 'z')[:dim]
            vels = ('u', 'v', 'w')[:dim]
            m1, m2 = props['m'][keep].copy(), props['m'][drop].copy()
            x1 = np.column_stack([props[c][keep] for c in axes])
            x2 = np.column_stack([props[c][drop] for c in axes])
            if box is not None:           # the second at the first's image
                x2 = x1 + box.minimum_image(x2 - x1)
            com = (m1[:, None] * x1 + m2[:, None] * x2) / (m1 + m2)[:, None]
            mom = (m1[:, None] * np.column_stack([props[c][keep] for c in vels])
                   + m2[:, None] * np.column_stack([props[c][drop]
                                                    for c in vels]))
            scale = (m1 * np.linalg.norm(np.column_stack(
                [props[c][keep] for c in vels]), axis=1) + m2 * np.linalg.norm(
                np.column_stack([props[c][drop] for c in vels]), axis=1))
            spacing = ((m1 + m2) / (props['rho'][keep] + props['rho'][drop])
                       * 2) ** (1.0 / dim)
            orig(props, keep, drop, dim, box)
            if len(keep):
                xm = np.column_stack([props[c][keep] for c in axes])
                d = xm - com
                if box is not None:
                    d = box.minimum_image(d)
                probe.com_error = max(probe.com_error, float(
                    (np.linalg.norm(d, axis=1) / spacing).max()))
                pm = props['m'][keep][:, None] * np.column_stack(
                    [props[c][keep] for c in vels])
                ok = scale > 0
                if ok.any():
                    probe.pair_momentum_error = max(
                        probe.pair_momentum_error, float(
                            (np.abs(pm - mom).max(axis=1)[ok] /
                             scale[ok]).max()))
        adaptivity.merge = merge
        self._undo.append(lambda: setattr(adaptivity, 'merge', orig))

    def attach(self, app):
        """Wrap ``app``'s adaptivity tool (made when the app runs) and the
        merge function; :meth:`detach` puts the merge function back."""
        self._wrap_merge()
        orig = app.create_tools

        def create_tools():
            from .adaptivity import AdaptiveResolution
            tools = orig()
            self._wrap_adapt(next(t for t in tools
                                  if isinstance(t, AdaptiveResolution)))
            return tools
        app.create_tools = create_tools
        return self

    def detach(self):
        while self._undo:
            self._undo.pop()()
