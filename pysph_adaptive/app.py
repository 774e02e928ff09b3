"""Base ``Application`` for the Yang & Kong scenes.

A scene subclasses :class:`TwoPhaseApplication` and implements

* :meth:`scene_effects` -- the :class:`~pysph_adaptive.scene.SceneEffects`
  it needs (phases, gravity, solids, ...);
* :meth:`create_particles` and :meth:`create_domain`;
* optionally ``defaults`` (the options whose default it changes, e.g. its
  sound speeds), ``paper`` / ``medium`` presets, :meth:`measure`.

The options are the rows of :data:`pysph_adaptive.options.OPTIONS`: the
scheme adds its own, this class the run's.  Every value is checked before
anything is compiled (a bad value ends the run with exit status 2 and a
one-line message naming the option and its range).  Only the declared
equations are built, and a one-line summary is printed at the end of the
run.  Pictures are :mod:`pysph_adaptive.plots`, ``results.json``
:mod:`pysph_adaptive.results`, restarts :mod:`pysph_adaptive.restart`.
"""
import math
import sys
import time

from pysph.solver.application import Application

from . import monitors
from .options import (AS_PRINTED, OPTIONS, SIZES, add_options,  # noqa
                      check_options, given_on_command_line, output_times)
from .scene import SceneEffects, default_gas, default_liquid
from .scheme import YangKongScheme


def _preset_text(preset):
    return ', '.join('%s=%s' % kv for kv in sorted(preset.items())) or \
        'as the quick default'


class TwoPhaseApplication(Application):
    """Common options and set-up of the two-phase scenes."""

    #: The options whose default the scene changes (by option ``dest``;
    #: everything else is the option table's default), its end time
    #: ``tf`` and its own options' defaults.
    defaults = dict(tf=1e-3)
    #: Option values of ``--paper`` / ``--size paper`` (the paper's
    #: resolution, adaptive numbers and end time), by option ``dest``;
    #: applied where the option was left at its default.
    paper = {}
    #: Option values of ``--size medium``: the paper's end time at a
    #: resolution where its features appear.  Applied like :attr:`paper`.
    medium = {}
    #: Times of the paper's figures (s): written as outputs and plotted.
    figure_times = ()
    #: Plot units: (factor, name) for lengths and times.
    length_unit = (1e3, 'mm')
    time_unit = (1e3, 'ms')
    #: Title of the scene's plots.
    title = ''
    #: Space dimension (the scheme is made before options are read).
    dim = 2

    # -- to be provided by scenes ---------------------------------------
    def scene_effects(self):
        """Return the scene's :class:`SceneEffects` (after options are read)."""
        raise NotImplementedError

    def scene_phase_props(self):
        """Per-phase properties: water and air with the sound speeds and
        the gas's artificial viscosity of the options."""
        o = self.options
        gas = default_gas(c=o.c_gas)
        gas.alpha_av, gas.beta_av = o.alpha_gas, o.beta_gas
        return {'liquid': default_liquid(c=o.c_liquid), 'gas': gas}

    def add_scene_options(self, group):
        """Scene-specific options."""

    def consume_scene_options(self):
        """Read and validate scene-specific options (raise ValueError)."""

    # -- PySPH Application API -------------------------------------------
    def create_scheme(self):
        props = {'liquid': default_liquid(), 'gas': default_gas()}
        return YangKongScheme(effects=SceneEffects(), phase_props=props,
                              dim=self.dim)

    def add_user_options(self, group):
        add_options(group, 'run')
        for action in group._group_actions:
            if action.dest == 'size':
                action.help += ' Here medium: %s; paper: %s.' % (
                    _preset_text(self.medium), _preset_text(self.paper))
            elif action.dest == 'scheme_as_printed':
                action.help += ' (%s)' % _preset_text(AS_PRINTED)
        table = {o.dest for o in OPTIONS}
        self.arg_parse.set_defaults(**{k: v for k, v in self.defaults.items()
                                       if k in table})
        self.add_scene_options(group)

    def _apply_presets(self):
        """``--size`` and ``--scheme-as-printed``: their values where an
        option was left at its default."""
        o = self.options
        if o.paper:
            o.size = 'paper'
        presets = [{'quick': {}, 'medium': self.medium,
                    'paper': self.paper}[o.size]]
        if o.scheme_as_printed:
            presets.append(AS_PRINTED)
        given = given_on_command_line(self.arg_parse, self.args)
        for preset in presets:
            for key, val in preset.items():
                if key not in given:
                    setattr(o, key, val)

    def consume_user_options(self):
        from .restart import read_restart
        self._apply_presets()
        o = self.options
        try:
            check_options(o)
            self.scheme.consume_user_options(o)
            self.consume_scene_options()
            self.effects = self.scene_effects()
            self.phase_props = {ph: pp for ph, pp in
                                self.scene_phase_props().items()
                                if ph in self.effects.phases}
            self.scheme.configure(effects=self.effects,
                                  phase_props=self.phase_props,
                                  shift_phases=self._shift_phases())
            self._restart_data = None
            if o.restart_file is not None:
                self._restart_data = read_restart(
                    o.restart_file, self.effects.phases,
                    self.effects.solids)
        except ValueError as exc:
            self._fail(str(exc))

    def _shift_phases(self):
        """``--shift-phases`` as a tuple (the scheme checks the names)."""
        text = self.options.shift_phases
        if not self.options.shift_coeff > 0:
            return ()
        if text.strip() == 'all':
            return tuple(self.effects.phases)
        return tuple(n.strip() for n in text.split(',') if n.strip())

    def _create_particles(self, particle_factory, *args, **kw):
        """With ``--restart-file``, the scene is built as usual, then
        :func:`pysph_adaptive.restart.resume` puts the file's arrays in."""
        from .restart import resume
        restart = self.options.restart_file
        if restart is None:
            return super(TwoPhaseApplication, self)._create_particles(
                particle_factory, *args, **kw)
        self.options.restart_file = None
        try:
            super(TwoPhaseApplication, self)._create_particles(
                particle_factory, *args, **kw)
        finally:
            self.options.restart_file = restart
        resume(self, self._restart_data)

    def adaptive_specs(self, ranges):
        """``{phase: AdaptivePhase}`` from the options, for the phases of
        ``ranges`` (phase -> ``(ds_min, ds_max)``) the scene may adapt
        (:func:`pysph_adaptive.adaptivity.adaptive_specs`)."""
        from .adaptivity import adaptive_specs
        return adaptive_specs(self.options, ranges, self.scheme.dim)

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
        if not (math.isfinite(tf) and tf > 0):
            self._fail('tf (end time) must be finite and > 0 s, got %r' % tf)
        try:
            times = output_times(self.options.output_at_times, tf,
                                 self.figure_times)
        except ValueError as exc:
            self._fail(str(exc))
        self.scheme.configure_solver(tf=tf, dt=self.initial_dt(),
                                     pfreq=self.default_pfreq(),
                                     output_at_times=times)

    def initial_dt(self):
        """A safe first time step, 1/20 of the acoustic limit at the finest
        spacing ``self.dx``; adaptive stepping takes over after it."""
        dx = getattr(self, 'dx', None)
        if dx is None:
            return 1e-9
        return 0.05 * 1.5 * dx / max(self.scheme.c_eff(ph) for ph in
                                     self.effects.phases)

    def default_pfreq(self):
        return 1000000

    def reference_speed(self):
        """A speed scale of the scene (m/s), for the monitor's limit."""
        return 1.0

    def fluid_bounds(self):
        """``(lo, hi)`` the fluid must stay in, or ``None``."""
        return None

    def max_density_error(self):
        """``{phase: bound}`` of the density monitor
        (:func:`pysph_adaptive.monitors.density_bounds`)."""
        return monitors.density_bounds(self.options.max_density_error,
                                       self.reference_speed(),
                                       getattr(self, 'phase_props', {}))

    def create_tools(self):
        from .viewing import write_mayavi_config
        o = self.options
        write_mayavi_config(self.output_dir, list(self.effects.phases),
                            list(self.effects.solids))
        tools = []
        if o.reorder_every > 0:
            from .tools import SpatialReorder
            tools.append(SpatialReorder(
                self.particles, list(self.effects.phases),
                every=o.reorder_every, domain=getattr(self, 'domain', None),
                radius_scale=self.solver.kernel.radius_scale))
        tools += list(self.scheme.get_tools(self))
        if o.monitor:
            tools.append(monitors.monitor_for(self))
        return tools

    def stability_monitor(self):
        """The :class:`~pysph_adaptive.monitors.StabilityMonitor`, or
        ``None`` (``--no-monitor``)."""
        from .monitors import StabilityMonitor
        return self._tool(StabilityMonitor)

    def linked_list_class(self):
        """The linked-list search class of this run
        (:func:`pysph_adaptive.nnps.linked_list_class`)."""
        from .nnps import linked_list_class
        return linked_list_class(self.options)

    def create_nnps(self):
        """The fine-cell linked-list search (``--nnps-cells fine``, for the
        default ``--nnps ll``); ``None`` lets PySPH build the search the
        options ask for."""
        from .nnps import fine_cell_nnps
        return fine_cell_nnps(self)

    # -- results ----------------------------------------------------------
    def measure(self, arrays, t):
        """The scene's measured quantities at one output, ``{name: value}``
        (NaN where undefined, e.g. a crown before the impact)."""
        return {}

    def measure_label(self):
        """Axis label of the measured quantities' plot."""
        return ''

    def post_process(self, info_fname):
        """Write the scene's results and pictures
        (:func:`pysph_adaptive.results.write_results`)."""
        from .results import write_results
        for fname in write_results(self):
            print('pysph_adaptive: wrote', fname)

    # -- run summary ----------------------------------------------------
    def run_scene(self, argv=None):
        """Run, then write the results and pictures -- also when a monitor
        stopped the run (from the output written until then), keeping the
        monitor's exit status."""
        from .monitors import EXIT_STATUS
        try:
            self.run(argv)
        except SystemExit as exc:
            if exc.code == EXIT_STATUS and self.output_files:
                self.post_process(self.info_filename)
            raise
        self.post_process(self.info_filename)

    def solve(self):
        """PySPH's solve; an output file that cannot be written (a full
        disk) stops the run with exit status 4 and keeps every complete
        output (:func:`pysph_adaptive.results.guard_output`); an error
        raised inside a time step becomes a clean monitor stop (last good
        state, report, exit status 3)."""
        from .results import OutputWriteError, guard_output
        guard_output(self.solver)
        try:
            super(TwoPhaseApplication, self).solve()
        except (OutputWriteError, OSError) as exc:
            from .results import OUTPUT_EXIT_STATUS    # a full disk, say
            sys.stderr.write('error: %s\n' % exc)
            raise SystemExit(OUTPUT_EXIT_STATUS)
        except Exception as exc:
            mon = self.stability_monitor()
            if mon is None:
                raise
            mon.stop_on_error(self.solver, exc)

    def run(self, argv=None):
        t0 = time.perf_counter()
        super(TwoPhaseApplication, self).run(argv)
        self.wall_time = time.perf_counter() - t0
        self.summary = self._summarise()

    def _summarise(self):
        """The run summary (``results.json``), printed on one line."""
        counts = {pa.name: pa.get_number_of_particles(real=True)
                  for pa in self.particles}
        summary = dict(t=float(self.solver.t), steps=int(self.solver.count),
                       particles=counts, wall_time=self.wall_time)
        extra = ''
        for tool in self.tools:         # adaptivity, lone gas particles
            if hasattr(tool, 'summary'):
                part, text = tool.summary(self.solver)
                summary.update(part)
                extra += text
        mon = self.stability_monitor()
        if mon is not None:
            summary['monitor_extremes'] = mon.extremes
        relaxed = getattr(self, 'relaxed', None)
        if relaxed is not None:
            summary['initial_lattice_gradient_rms'] = dict(
                before=relaxed[0], after=relaxed[1])
        print('pysph_adaptive: %s done: t = %.4g s, %d steps, particles %s, '
              'wall time %.1f s%s' % (self.__class__.__name__, self.solver.t,
                                      self.solver.count, counts,
                                      self.wall_time, extra))
        return summary
