"""Base ``Application`` for the Yang & Kong scenes.

A scene subclasses :class:`TwoPhaseApplication` and implements

* :meth:`scene_effects` -- the :class:`~pysph_adaptive.scene.SceneEffects`
  it needs (phases, gravity, solids, ...);
* :meth:`create_particles` and :meth:`create_domain`;
* optionally :meth:`scene_defaults` for its sound speeds etc.

The base class adds the scheme's command-line options, validates every
parameter before anything is compiled (a bad value ends the run with a
one-line message naming the parameter and its range), builds only the
declared equations, and prints a one-line summary at the end of the run.
"""
import sys
import time

import numpy as np
from pysph.solver.application import Application
from pysph.sph.scheme import add_bool_argument

from .scene import H_UPDATES, default_gas, default_liquid
from .scheme import CONTINUITY_ACROSS, NEIGHBOUR_COUNTS, YangKongScheme
from .scene import SceneEffects


#: Default monitor speed limit, in multiples of a scene's reference speed.
SPEED_FACTOR = 20


class TwoPhaseApplication(Application):
    """Common options and set-up of the two-phase scenes."""

    #: Scene defaults; subclasses override entries.
    defaults = dict(c_liquid=100.0, c_gas=100.0, p_ref=1.0e4, tf=1e-3)

    # -- to be provided by scenes ---------------------------------------
    def scene_effects(self):
        """Return the scene's :class:`SceneEffects` (after options are read)."""
        raise NotImplementedError

    def scene_phase_props(self):
        """Per-phase properties; defaults are water and air with the sound
        speeds of the options."""
        o = self.options
        props = {'liquid': default_liquid(c=o.c_liquid),
                 'gas': default_gas(c=o.c_gas)}
        return props

    # -- PySPH Application API -------------------------------------------
    def create_scheme(self):
        eff = SceneEffects()
        props = {'liquid': default_liquid(), 'gas': default_gas()}
        return YangKongScheme(effects=eff, phase_props=props, dim=2)

    def add_user_options(self, group):
        d = self.defaults
        group.add_argument('--c-liquid', type=float, default=d['c_liquid'],
                           dest='c_liquid', help='Liquid sound speed, m/s '
                           '(default %(default)s).')
        group.add_argument('--c-gas', type=float, default=d['c_gas'],
                           dest='c_gas', help='Gas sound speed, m/s '
                           '(default %(default)s).')
        group.add_argument('--p-ref', type=float, default=d['p_ref'],
                           dest='p_ref', help='Reference pressure p_r of '
                           'Eq. (15)-(16), Pa (default %(default)s).')
        group.add_argument('--chi', type=float, default=0.05, dest='chi',
                           help='Repulsion strength chi of Eq. (15) (> 0).')
        group.add_argument('--zeta', type=float, default=4.0, dest='zeta',
                           help='Repulsion exponent zeta of Eq. (15) (> 0).')
        group.add_argument('--rep-eps', type=float, default=0.8,
                           dest='rep_eps', help='Repulsion cut-off epsilon '
                           'of Eq. (15), 0 < eps < 1.')
        group.add_argument('--n-ref', type=float, default=28.0, dest='n_ref',
                           help='Reference neighbour number N_r, Eq. (10).')
        group.add_argument('--h-update', choices=H_UPDATES, default='eq9',
                           dest='h_update', help='Smoothing-length update: '
                           'eq9 (improved, default), eq8 (Hernquist-Katz) or '
                           'constant.')
        group.add_argument('--shepard-every', type=int, default=20,
                           dest='shepard_every', help='Shepard density '
                           're-initialisation (Eq. 17) every N steps; 0 = off.')
        group.add_argument('--continuity-across', choices=CONTINUITY_ACROSS,
                           default='lighter', dest='continuity_across',
                           help='Continuity form for liquid-gas pairs '
                           '(default %(default)s).')
        group.add_argument('--interface-eps', type=float,
                           default=d.get('interface_eps', 0.0),
                           dest='interface_eps', help='Interface term between'
                           ' unlike phases (Grenier 2009), [0, 1]; 0 = off '
                           '(default %(default)s).')
        group.add_argument('--neighbour-count', choices=NEIGHBOUR_COUNTS,
                           default='count', dest='neighbour_count',
                           help='N_i of Eqs. (8)-(9): the raw count '
                           '(default, as printed) or a smooth kernel '
                           'estimate.')
        group.add_argument('--cfl-acoustic', type=float, default=0.25,
                           dest='cfl_acoustic', help='Safety factor of the '
                           'acoustic time-step limit, (0, 1].')
        add_bool_argument(group, 'adaptive', dest='adaptive',
                          help='Adaptive resolution (Sec. 3) in the phases '
                          'the scene adapts.',
                          default=d.get('adaptive', False))
        group.add_argument('--cr-gas', type=float,
                           default=d.get('cr_gas', 1.1), dest='cr_gas',
                           help='Adaptive number C_r of the gas, Eq. (19), '
                           '[1, 1.2]; 1 = uniform (default %(default)s).')
        group.add_argument('--cr-liquid', type=float,
                           default=d.get('cr_liquid', 1.0), dest='cr_liquid',
                           help='Adaptive number C_r of the liquid, [1, 1.2];'
                           ' 1 = uniform (default %(default)s).')
        group.add_argument('--gamma-s', type=float, default=1.5,
                           dest='gamma_s', help='Split threshold gamma_s, '
                           'Eq. (21), > 1 and > 2 gamma_m.')
        group.add_argument('--gamma-m', type=float, default=0.7,
                           dest='gamma_m', help='Merge threshold gamma_m, '
                           'Eq. (22), in (0, 1).')
        group.add_argument('--split-lambda', type=float, default=0.6,
                           dest='split_lambda', help='Child separation '
                           'lambda, Eq. (29), in [0.5, 0.7].')
        group.add_argument('--band-k', type=float, default=3.0,
                           dest='band_k', help='Band width K (in band '
                           'spacings), > 0 (default: kernel support 2h).')
        group.add_argument('--band-every', type=int, default=200,
                           dest='band_every', help='Steps between '
                           'reference-spacing refreshes (paper: 200).')
        group.add_argument('--adapt-every', type=int, default=1,
                           dest='adapt_every', help='Steps between '
                           'split/merge passes (default 1).')
        group.add_argument('--output-at-times', default='',
                           dest='output_at_times', metavar='T1,T2,...',
                           help='Also write output at these times (s).')
        add_bool_argument(group, 'monitor', dest='monitor',
                          help='Stability monitors: stop a diverging run '
                          'cleanly, keeping its last good state.',
                          default=True)
        group.add_argument('--monitor-every', type=int, default=None,
                           dest='monitor_every', help='Steps between '
                           'monitor checks (default: each output step).')
        group.add_argument('--max-speed', type=float, default=None,
                           dest='max_speed', help='Monitor: largest '
                           'allowed speed, m/s (default: the scene\'s '
                           '%d x its reference speed).' % SPEED_FACTOR)
        group.add_argument('--max-density-error', type=float, nargs=2,
                           default=(0.1, 1.0), dest='max_density_error',
                           metavar=('LIQUID', 'GAS'), help='Monitor: largest'
                           ' allowed |rho - rho_r| / rho_r per phase '
                           '(default %(default)s).')
        add_bool_argument(group, 'repulsion', dest='repulsion',
                          help='Use the repulsion of Eq. (15).', default=True)
        add_bool_argument(group, 'viscosity', dest='viscosity',
                          help='Use physical viscosity.', default=True)
        self.add_scene_options(group)

    def add_scene_options(self, group):
        """Scene-specific options."""

    def consume_user_options(self):
        try:
            self.consume_scene_options()
            self.effects = self.scene_effects()
            self.phase_props = {ph: pp for ph, pp in
                                self.scene_phase_props().items()
                                if ph in self.effects.phases}
            o = self.options
            from .monitors import check_settings
            check_settings(o.max_speed, dict(zip(('liquid', 'gas'),
                                                 o.max_density_error)),
                           o.monitor_every)
            self.scheme.configure(
                effects=self.effects, phase_props=self.phase_props,
                p_ref=o.p_ref, chi=o.chi, zeta=o.zeta, eps=o.rep_eps,
                n_ref=o.n_ref, cfl=o.cfl_acoustic,
                continuity_across=o.continuity_across,
                band_every=o.band_every, adapt_every=o.adapt_every,
                interface_eps=o.interface_eps,
                neighbour_count=o.neighbour_count)
        except ValueError as exc:
            self._fail(str(exc))

    def consume_scene_options(self):
        """Read and validate scene-specific options (raise ValueError)."""

    def adaptive_specs(self, ranges):
        """Adaptivity per phase from the options.

        ``ranges`` maps each phase the scene may adapt to its
        ``(ds_min, ds_max)``.  A phase adapts if ``--adaptive`` is on and its
        ``--cr-<phase>`` is above 1; returns ``{phase: AdaptivePhase}``.
        """
        from .adaptivity import AdaptivePhase
        o = self.options
        for ph in ('gas', 'liquid'):
            cr = getattr(o, 'cr_' + ph)
            if not 1.0 <= cr <= 1.2:
                raise ValueError('cr-%s (adaptive number C_r, Eq. 19) must '
                                 'be in [1, 1.2], got %r' % (ph, cr))
        specs = {}
        if not o.adaptive:
            return specs
        for ph, (ds_min, ds_max) in ranges.items():
            cr = getattr(o, 'cr_' + ph)
            if cr <= 1.0:
                continue
            specs[ph] = AdaptivePhase(
                ds_min=ds_min, ds_max=ds_max, cr=cr, gamma_s=o.gamma_s,
                gamma_m=o.gamma_m, lam=o.split_lambda,
                band_k=o.band_k).validate(ph)
        return specs

    def _tool(self, cls):
        """The run's tool of class ``cls``, or ``None``."""
        return next((t for t in self.tools if isinstance(t, cls)), None)

    def adaptivity_tool(self):
        """The :class:`~pysph_adaptive.adaptivity.AdaptiveResolution` tool
        of the run, or ``None``."""
        from .adaptivity import AdaptiveResolution
        return self._tool(AdaptiveResolution)

    def _fail(self, msg):
        """Stop with a clear one-line message, before any compile."""
        sys.stderr.write('error: %s\n' % msg)
        raise SystemExit(2)

    def configure_scheme(self):
        tf = self.options.final_time
        if tf is None:
            tf = self.defaults['tf']
        if tf <= 0:
            self._fail('tf (end time) must be > 0 s, got %r' % tf)
        try:
            times = [float(t) for t in self.options.output_at_times.split(',')
                     if t.strip()]
        except ValueError:
            self._fail('output-at-times must be comma-separated times in s, '
                       'got %r' % self.options.output_at_times)
        if any(not 0 < t <= tf for t in times):
            self._fail('output-at-times must lie in (0, tf = %g] s, got %r'
                       % (tf, times))
        self.scheme.configure_solver(tf=tf, dt=self.initial_dt(),
                                     pfreq=self.default_pfreq(),
                                     output_at_times=times)

    def initial_dt(self):
        """A safe first time step; adaptive stepping takes over after it."""
        return 1e-9

    def default_pfreq(self):
        return 1000000

    def reference_speed(self):
        """A speed scale of the scene (m/s), for the monitor's limit."""
        return 1.0

    def fluid_bounds(self):
        """``(lo, hi)`` the fluid must stay in, or ``None``."""
        return None

    def create_tools(self):
        tools = list(self.scheme.get_tools(self))
        o = self.options
        if o.monitor:
            from .monitors import StabilityMonitor
            max_speed = o.max_speed
            if max_speed is None:
                max_speed = SPEED_FACTOR * self.reference_speed()
            tol = dict(zip(('liquid', 'gas'), o.max_density_error))
            tools.append(StabilityMonitor(
                self, {ph: pp.rho_ref for ph, pp in self.phase_props.items()},
                {ph: tol[ph] for ph in self.phase_props},
                max_speed, bounds=self.fluid_bounds(),
                every=o.monitor_every, dim=self.scheme.dim,
                margin=0.5 * getattr(self, 'dx', 0.0)))
        return tools

    def stability_monitor(self):
        """The :class:`~pysph_adaptive.monitors.StabilityMonitor`, or
        ``None`` (``--no-monitor``)."""
        from .monitors import StabilityMonitor
        return self._tool(StabilityMonitor)

    def create_nnps(self):
        return None

    # -- run summary ----------------------------------------------------
    def run(self, argv=None):
        t0 = time.perf_counter()
        super(TwoPhaseApplication, self).run(argv)
        self.wall_time = time.perf_counter() - t0
        counts = {pa.name: pa.get_number_of_particles(real=True)
                  for pa in self.particles}
        extra = ''
        tool = self.adaptivity_tool()
        if tool is not None:
            if tool.records[-1]['step'] != self.solver.count:
                tool.record(self.solver.t, self.solver.count)
            tool.write()
            extra = (', %d splits, %d merges, adaptivity %.1f%% of the stepping time'
                     % (tool.n_split, tool.n_merge, 100.0 * tool.share))
        print('pysph_adaptive: %s done: t = %.4g s, %d steps, particles %s, '
              'wall time %.1f s%s' % (self.__class__.__name__, self.solver.t,
                                      self.solver.count, counts,
                                      self.wall_time, extra))


def phase_colours():
    return {'liquid': '#1f5fbf', 'gas': '#d9d9d9', 'wall': '#333333'}


def plot_phases(fname, arrays, title='', scale=1e3, unit='mm'):
    """Write a PNG of the particles coloured by phase."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    colours = phase_colours()
    fig, ax = plt.subplots(figsize=(10, 5.5))
    order = [n for n in ('gas', 'liquid') if n in arrays] + \
        [n for n in arrays if n not in ('gas', 'liquid')]
    for name in order:
        pa = arrays[name]
        x = pa.get('x') * scale
        y = pa.get('y') * scale
        h = pa.get('h') * scale
        size = max(0.2, 2.0 * float(np.median(h)) * 72 / 25.4 * 3) if len(h) else 1
        ax.scatter(x, y, s=size, c=colours.get(name, '#aa5500'), lw=0,
                   label='%s (%d)' % (name, len(x)))
    ax.set_aspect('equal')
    ax.set_xlabel('x (%s)' % unit)
    ax.set_ylabel('y (%s)' % unit)
    ax.set_title(title)
    ax.legend(loc='upper right', markerscale=6, fontsize=8)
    fig.tight_layout()
    fig.savefig(fname, dpi=150)
    plt.close(fig)


def plot_spacing(fname, arrays, rho_ref, dim=2, title='', scale=1e3,
                 unit='mm'):
    """Write a PNG of the fluid particles coloured by their spacing
    :math:`(m/\\rho_r)^{1/d}` (like Fig. 7 of the paper)."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    from matplotlib.colors import LogNorm
    fig, ax = plt.subplots(figsize=(10, 5.5))
    xs, ys, ds = [], [], []
    for name, pa in arrays.items():
        if name not in rho_ref:
            continue
        xs.append(pa.get('x') * scale)
        ys.append(pa.get('y') * scale)
        ds.append((pa.get('m') / rho_ref[name]) ** (1.0 / dim) * scale)
    if not xs:
        plt.close(fig)
        return
    x, y, d = (np.concatenate(a) for a in (xs, ys, ds))
    vmin, vmax = d.min(), max(d.max(), d.min() * 1.0001)
    sc = ax.scatter(x, y, s=0.6, c=d, cmap='viridis', lw=0,
                    norm=LogNorm(vmin=vmin, vmax=vmax))
    fig.colorbar(sc, ax=ax, label='particle spacing (%s)' % unit,
                 shrink=0.8)
    ax.set_aspect('equal')
    ax.set_xlabel('x (%s)' % unit)
    ax.set_ylabel('y (%s)' % unit)
    ax.set_title(title)
    fig.tight_layout()
    fig.savefig(fname, dpi=150)
    plt.close(fig)


def plot_relative_number(fname, series, scale=1e3, unit='ms', title=''):
    """Write a PNG of the relative particle number R_N(t) of Eq. (30) per
    phase (like Fig. 11), from an adaptivity tool's ``series()``."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 4))
    for key in sorted(series):
        if key.startswith('RN_'):
            ax.plot(series['t'] * scale, 100 * series[key], '.-',
                    label=key[3:])
    ax.set_xlabel('t (%s)' % unit)
    ax.set_ylabel('R_N = N / N_finest uniform (%)')
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend()
    ax.set_title(title)
    fig.tight_layout()
    fig.savefig(fname, dpi=150)
    plt.close(fig)
