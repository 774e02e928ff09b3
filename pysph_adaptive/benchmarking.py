"""The benchmark harness: what the scripts under ``benchmarks/`` share.

* provenance and machine facts for every results file
  (:func:`write_results`: the commit, whether the tree was dirty, the
  command line, the machine);
* runs in turns (:func:`in_turns`, :class:`Turns`): each run in a process
  of its own, one stepping at a time, so that a slow spell of a shared
  machine falls on all runs alike;
* the particle-step counter and stepping-loop clock
  (:class:`ParticleStepCounter`, :func:`add_step_counter`);
* the accuracy-cost scenes (:data:`SCENES`, :func:`make_scene`) and one
  timed run of them (:func:`run_one`);
* the parts of a step in PySPH's profile (:func:`parts_per_step`);
* the small wet film of the cost studies (:func:`small_wet`).
"""
import csv
import json
import os
import platform
import shlex
import subprocess
import sys
import time

import numpy as np
from pysph.solver.tools import Tool
from .lone_particles import LoneParticleAbsorption

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def provenance(argv=None):
    """The commit measured on (``git rev-parse HEAD`` of the package's
    own repository, ``'unknown'`` for an installed copy outside one),
    whether the tree differed from it, and the command line."""
    def git(*args):
        out = subprocess.run(('git',) + args, cwd=ROOT, capture_output=True,
                             text=True)
        return out.stdout.strip() if out.returncode == 0 else ''
    argv = sys.argv if argv is None else argv
    return dict(commit=git('rev-parse', 'HEAD') or 'unknown',
                dirty=bool(git('status', '--porcelain',
                               '--untracked-files=no')),
                command=shlex.join(['python'] + list(argv)))


def write_results(fname, result, argv=None):
    """Write ``result`` (a dict) as JSON to ``fname`` with its provenance
    and the machine's facts (keys ``provenance`` and ``machine``, unless
    already there)."""
    result = dict(result)
    result.setdefault('provenance', provenance(argv))
    result.setdefault('machine', machine())
    os.makedirs(os.path.dirname(os.path.abspath(fname)), exist_ok=True)
    with open(fname, 'w') as fp:
        json.dump(result, fp, indent=1)
    return fname


def small_wet():
    """The wet film in an 8 D x 4 D box (the cost studies' small case)."""
    from .scenes.drop_impact import D
    from .scenes.drop_impact_wet import DropImpactWet

    class SmallWet(DropImpactWet):
        width = 8 * D
        height = 4 * D
    return SmallWet


class Turns(object):
    """Round-robin turns for runs made in processes of their own, one run
    stepping at a time (``--interleave``).

    A run waits for its turn (:meth:`wait`), steps, and passes the turn to
    the next unfinished run (:meth:`pass_on`); a finished run leaves the
    ring (:meth:`leave`).  As all runs take their steps in the same
    minutes, a slow spell of a shared machine falls on all of them alike,
    where runs made one after another each meet a different spell.

    Processes, not threads: libgomp counts the OpenMP threads of every
    team in a process, and with more of them than cores it stops its
    workers spinning between parallel regions, which costs every region a
    wake-up (measured: in threads of one process, uniform Level 2 took
    75 ms per step against 52 ms in processes, adaptive C_r = 1.2 37.5
    against 24.4 ms).
    """

    def __init__(self, n, ctx):
        # One semaphore per run, not a condition or events: their notify
        # waits for every sleeper to wake, so one run's process dying
        # while it waits would stop all the others (seen); a release
        # never waits.
        self.lock = ctx.Lock()
        self.alive = ctx.Array('b', [1] * n, lock=False)
        self.turn = ctx.Value('i', 0, lock=False)
        self.go = [ctx.Semaphore(0) for _ in range(n)]
        self.go[0].release()

    def wait(self, k):
        self.go[k].acquire()

    def _next(self, k):
        n = len(self.alive)
        for i in range(1, n + 1):
            j = (k + i) % n
            if self.alive[j]:
                return j
        return k

    def _give(self, j):
        self.turn.value = j
        self.go[j].release()

    def pass_on(self, k):
        with self.lock:
            self._give(self._next(k))

    def leave(self, k):
        """Run ``k`` leaves the ring; if the turn is its (its process may
        have died in it), the next run gets it."""
        with self.lock:
            self.alive[k] = 0
            if self.turn.value == k:
                j = self._next(k)
                if j != k:
                    self._give(j)


class ParticleStepCounter(Tool):
    """Sums the fluid particle count over steps (``particle_steps``), and
    the count of every real particle, walls and bodies included
    (``all_particle_steps``), and times the stepping loop, from the first
    step's first pre-step callback to the last post-step: set-up and
    compilation are not timed.  Give PySPH both of :meth:`tools`, the
    first before every other tool and the second after them, so that the
    other tools' pre- and post-step work (the sort at step 0, say) is
    timed.

    With ``turns`` (a :class:`Turns` and this run's index in it) the run
    passes the turn on after every ``steps_per_turn`` steps, at the start
    of the next step, and only the time it steps in its turns is counted.
    The wait is in the first pre-step callback, so PySPH's profile
    (``--profile``) counts it in ``Solver.pre_step_callback``, none of the
    parts of a step that ``benchmarks/step_profile.py`` reads.
    """

    def __init__(self, arrays, every_array=None, turns=None,
                 steps_per_turn=100):
        self.arrays = arrays
        self.every_array = arrays if every_array is None else every_array
        self.particle_steps = 0
        self.all_particle_steps = 0
        self.wall0 = self.cpu0 = None
        self.wall = self.cpu = 0.0
        self._wall_done = self._cpu_done = 0.0   # earlier turns
        self.turns = turns
        self.steps_per_turn = steps_per_turn
        self._in_turn = 0
        self.n_turns = 1

    def tools(self):
        """``(first, last)``: the tool that starts a step (and waits for
        the run's turn), and this one, which counts it."""
        return _StepStart(self), self

    def start_step(self):
        if self.wall0 is None:
            self.wall0 = time.perf_counter()
            self.cpu0 = time.process_time()
            return
        if self.turns is None or self._in_turn < self.steps_per_turn:
            return
        self._wall_done += time.perf_counter() - self.wall0
        self._cpu_done += time.process_time() - self.cpu0
        turns, k = self.turns
        turns.pass_on(k)
        turns.wait(k)
        self.n_turns += 1
        self._in_turn = 0
        self.wall0 = time.perf_counter()
        self.cpu0 = time.process_time()

    def post_step(self, solver):
        for pa in self.arrays:
            self.particle_steps += pa.get_number_of_particles(real=True)
        for pa in self.every_array:
            self.all_particle_steps += pa.get_number_of_particles(real=True)
        self.wall = self._wall_done + time.perf_counter() - self.wall0
        self.cpu = self._cpu_done + time.process_time() - self.cpu0
        self._in_turn += 1


class _StepStart(Tool):
    """First tool of a step: starts :class:`ParticleStepCounter`'s clock
    and, in turns, waits for the run's turn."""

    def __init__(self, counter):
        self.counter = counter

    def pre_step(self, solver):
        self.counter.start_step()


def add_step_counter(app, phases=('liquid', 'gas')):
    """Append a :class:`ParticleStepCounter` over ``phases`` to ``app``'s
    tools (made when the app runs); returns a list that then holds it."""
    orig = app.create_tools
    counter = []

    def create_tools():
        counter.append(ParticleStepCounter([pa for pa in app.particles
                                            if pa.name in phases],
                                           list(app.particles)))
        first, last = counter[0].tools()
        return [first] + list(orig()) + [last]
    app.create_tools = create_tools
    return counter


#: Steps between the adaptivity tool's records of R_N (the R_N(t) curves).
RN_EVERY = 100


# -- scene definitions ---------------------------------------------------------
def column_scene(size):
    from .testing import BoxScene
    tf = {'tiny': 2e-4, 'quick': 0.04, 'paper': 0.08}[size]
    base = ['--liquid-fraction', 0.6, '--column', 0.35, '--gravity', 9.81,
            '--c-liquid', 20, '--c-gas', 60, '--p-ref', 200, '--tf', tf]
    # Box 80 mm x 48 mm; Level 1/2/3 = 8/4/2 mm.  (At 4/2/1 mm the three
    # adaptive runs were stopped by the monitors at t = 3-19 ms.)
    levels = {1: 8e-3, 2: 4e-3, 3: 2e-3}

    def lattice(dx):
        return ['--dx', dx, '--nx', int(round(0.08 / dx)),
                '--ny', int(round(0.048 / dx))]
    runs = [('uniform L%d' % k, lattice(dx)) for k, dx in sorted(levels.items())]
    for cr in (1.05, 1.1, 1.2):
        runs.append(('adaptive Cr=%g' % cr, lattice(levels[3]) + [
            '--adaptive', '--cr-gas', cr, '--coarsen', 2,
            '--band-every', 20]))
    return dict(cls=BoxScene, base=base, runs=runs, reference='uniform L3',
                extent=(0, 0.08, 0, 0.048), cell=0.5e-3, periodic_x=None,
                tf=tf, front=front_position, domain_mm=(80.0, 48.0),
                spacing=levels)


#: The paper's speed-ups against uniform Level 3 for C_r = 1.05 / 1.1 /
#: 1.2 (Tables 2, 3 and 4 of Yang & Kong).
PAPER_SPEEDUP = {
    'wet': {'adaptive Cr=1.05': 2.9, 'adaptive Cr=1.1': 4.3,
            'adaptive Cr=1.2': 6.1},
    'dry': {'adaptive Cr=1.05': 3.3, 'adaptive Cr=1.1': 4.7,
            'adaptive Cr=1.2': 6.7},
    'pool': {'adaptive Cr=1.05': 4.4, 'adaptive Cr=1.1': 6.6,
             'adaptive Cr=1.2': 10.2},
}


def drop_scene(size, module, cls_name, quick_height, quick_film=None,
               quick_tf=0.25e-3, paper_tf=2e-3, adapt_liquid=False,
               quick_outputs=4):
    """A drop-impact scene of ``examples/<module>.py``.  ``paper``: the
    paper's 20 D wide domain, Levels 0-3 (reference Level 3; the adaptive
    runs Level 3 -> 0, 0.025-0.2 mm, as the paper's), to ``paper_tf``.  ``quick`` and ``tiny``: an 8 D wide domain
    ``quick_height`` high (the drop and the crown to 0.25 ms fit in it;
    the periodic layer is shorter; ``quick_film`` is the pool's depth)
    with Levels 0/1/2 = 0.2/0.1/0.05 mm (reference Level 2), so that the
    finest uniform run fits on two cores.  The adaptive runs keep the
    interface at the finest level and coarsen two levels, as the paper's
    Level 3 -> 1 runs do: the gas only, or with ``adapt_liquid`` both
    phases with the same C_r (Table 4's runs; Fig. 16's gas 1.1 / liquid
    1.05 is the scene's own default)."""
    import importlib
    from .scenes.drop_impact import D, LEVEL_SPACING
    base_cls = getattr(importlib.import_module('pysph_adaptive.scenes.' + module), cls_name)
    if size == 'paper':
        # the paper's runs: uniform Levels 1-3 (and 0), adaptive Level 3
        # -> 0, 0.025-0.2 mm (Tables 1-4)
        cls, levels, tf = base_cls, (0, 1, 2, 3), paper_tf
    else:
        attrs = dict(width=8 * D, height=quick_height)
        if quick_film is not None:
            attrs['film'] = quick_film
        cls = type('Small' + cls_name, (base_cls,), attrs)
        levels = (0, 1, 2)
        tf = {'tiny': 2e-6, 'quick': quick_tf}[size]
    base = ['--tf', tf]
    runs = [('uniform L%d' % k, ['--no-adaptive', '--level', k])
            for k in levels]
    for cr in (1.05, 1.1, 1.2):
        args = ['--adaptive', '--level', levels[-1], '--coarsest-level',
                levels[0], '--cr-gas', cr]
        # the liquid stays at the finest level unless it adapts
        args += ['--cr-liquid', cr if adapt_liquid else 1.0]
        runs.append(('adaptive Cr=%g' % cr, args))
    # Where the liquid adapts, the interface measures look only above half
    # the pool's depth: next to the bottom wall the coarse liquid's colour
    # function dips below 1/2 between particles, a rough contour that is
    # not the liquid-gas interface (it made the tiny pool's adaptive run
    # 0.41 rough against 0.003 for Level 2).
    ymin = 0.5 * cls.film if adapt_liquid else 0.0
    return dict(cls=cls, base=base, runs=runs,
                outputs=4 if size == 'paper' else quick_outputs,
                reference='uniform L%d' % levels[-1],
                extent=(0, cls.width, ymin, cls.height),
                cell=0.0125e-3, periodic_x=(0.0, cls.width), tf=tf,
                front=None, domain_mm=(cls.width * 1e3, cls.height * 1e3),
                spacing={k: LEVEL_SPACING[k] for k in levels},
                adapts=('gas', 'liquid') if adapt_liquid else ('gas',))


def wet_scene(size):
    """The wet film (Sec. 4.1, Table 2): 8 x 4 mm at quick size, to
    0.25 ms; the paper's 20 x 10 mm to 2 ms."""
    from .scenes.drop_impact import D
    return drop_scene(size, 'drop_impact_wet', 'DropImpactWet', 4 * D)


def dry_scene(size):
    """One drop on a dry wall (Sec. 4.2, Table 3): 8 x 4 mm at quick size,
    to 0.25 ms, compared at 10 times (six after the contact at 0.1 ms);
    the paper's 20 x 10 mm to 1.5 ms.  Table 3's runs are most likely of
    the three drops of Figs. 13-15 (the text does not say); one drop
    here, the scene's default.

    Until the wall pressure took both phases into account
    (``--wall-pressure larger``, the default since 2026-12-17) the quick
    size ended at 0.175 ms: with the per-phase wall pressure, uniform
    Level 2, the reference, was stopped by the monitors at 0.190 ms, a gas
    particle trapped between the spreading drop and the wall having been
    driven through the wall (docs/accuracy_cost.md)."""
    from .scenes.drop_impact import D
    return drop_scene(size, 'drop_impact_dry', 'DropImpactDry', 4 * D,
                      paper_tf=1.5e-3, quick_outputs=10)


def pool_scene(size):
    """A deep pool (Sec. 4.3, Table 4), both phases adapting with the same
    C_r: at quick size 8 x 6 mm with a 3 mm deep pool (three diameters,
    the paper's is ten) to 0.25 ms; the paper's 20 x 20 mm with a 10 mm
    pool to 2 ms."""
    from .scenes.drop_impact import D
    return drop_scene(size, 'drop_impact_pool', 'DropImpactPool', 6 * D,
                      quick_film=3 * D, adapt_liquid=True)


def wet3d_scene(size):
    """The 3D wet film (``drop_impact_wet_3d``) in a 4 x 3 x 4 mm box to
    0.3 ms (``--tf`` shortens it): uniform at 0.2 mm (Level 0) and
    0.125 mm (the reference), adaptive gas 0.125 -> 0.2 mm at C_r = 1.05 /
    1.1 / 1.2.  The interface is compared on a 3D grid of half the finest
    spacing around the impact (3 x 2.5 x 3 mm centred on the axis)."""
    from .scenes.drop_impact_wet_3d import DropImpactWet3D
    if size not in ('tiny', 'quick'):
        raise ValueError('the 3D wet film has sizes tiny and quick, got %r'
                         % size)
    # --dx unset by default, so that --level 0 gives the coarse run (a
    # --dx of 0.2 mm is refused: the film would be one row deep)
    # and a 4D x 3D x 4D box (the scene's is 6D x 4D x 6D): the crown's
    # radius stays under 1.3 mm to 0.2 ms, and the five runs fit in an
    # hour on two cores.
    cls = type('DropImpactWet3DLevels', (DropImpactWet3D,), dict(
        defaults=dict(DropImpactWet3D.defaults, dx=None),
        width=4 * DropImpactWet3D.diameter,
        height=3 * DropImpactWet3D.diameter))
    fine, coarse = 0.125e-3, 0.2e-3
    tf = {'tiny': 2e-6, 'quick': 0.3e-3}[size]
    runs = [('uniform 0.2 mm', ['--no-adaptive', '--level', 0]),
            ('uniform 0.125 mm', ['--no-adaptive', '--dx', fine])]
    for cr in (1.05, 1.1, 1.2):
        runs.append(('adaptive Cr=%g' % cr, [
            '--adaptive', '--dx', fine, '--coarsest-level', 0,
            '--cr-gas', cr, '--cr-liquid', 1.0]))
    mid, w = 0.5 * cls.width, cls.width
    return dict(cls=cls, base=['--tf', tf], runs=runs, outputs=3,
                reference='uniform %g mm' % (fine * 1e3), dim=3,
                extent=(mid - 1.5e-3, mid + 1.5e-3, 0.0, 2.5e-3,
                        mid - 1.5e-3, mid + 1.5e-3),
                cell=0.5 * fine, periodic=((0.0, w), None, (0.0, w)),
                periodic_x=None, tf=tf, front=None,
                domain_mm=(w * 1e3, cls.height * 1e3, w * 1e3),
                spacing={'uniform %g mm' % (dx * 1e3): dx
                         for dx in (coarse, fine)}, adapts=('gas',))


SCENES = {'column': column_scene, 'wet': wet_scene, 'dry': dry_scene,
          'pool': pool_scene, 'wet3d': wet3d_scene}


# -- one run ---------------------------------------------------------------------
def run_one(scene, label, args, out, openmp, pfreq, turns=None,
            steps_per_turn=100, read_output=True):
    """One run; returns its record and its output snapshots.  With
    ``turns`` (a :class:`Turns` and this run's index) it waits for its
    turn before its set-up, steps in turns of ``steps_per_turn`` steps,
    and reads its output before it leaves the ring, so that nothing of it
    runs beside another run's steps.  With ``read_output=False`` the
    output is not read back: the record has only the timing, step and
    adaptivity numbers (no measures, mass drift or final counts) and no
    snapshots are returned."""
    if turns is None:
        return _run_one(scene, label, args, out, openmp, pfreq, None, 0,
                        read_output)
    turns[0].wait(turns[1])
    try:
        return _run_one(scene, label, args, out, openmp, pfreq, turns,
                        steps_per_turn, read_output)
    finally:
        turns[0].leave(turns[1])


def _run_one(scene, label, args, out, openmp, pfreq, turns, steps_per_turn,
             read_output=True):
    from pysph.solver.utils import get_files, load
    app = scene['cls'](fname='run')
    counter = {}
    orig = app.create_tools

    def create_tools():
        tools = orig()
        c = ParticleStepCounter([pa for pa in app.particles
                                 if pa.name in ('liquid', 'gas')],
                                list(app.particles), turns=turns,
                                steps_per_turn=steps_per_turn)
        counter['tool'] = c
        for t in tools:         # R_N(t) every RN_EVERY steps (Fig. 11)
            if hasattr(t, 'record_every'):
                t.record_every = RN_EVERY
        first, last = c.tools()
        return [first] + list(tools) + [last]
    app.create_tools = create_tools
    common = [str(a) for a in scene['base'] + args]
    if openmp:
        common.append('--openmp')
    argv = ['-d', out, '-q', '--pfreq', str(pfreq), '--monitor-every',
            '200'] + common
    status = 'finished'
    try:
        app.run(argv)
    except SystemExit as exc:          # a monitor stopped a diverging run
        # the run directory is a temporary one: keep the path relative
        status = 'stopped by monitor: %s' % str(exc).replace(
            os.path.dirname(os.path.abspath(out)) + os.sep, '')
    wall, cpu = counter['tool'].wall, counter['tool'].cpu
    snaps = [load(f) for f in get_files(out, 'run')] if read_output else []
    rec = dict(label=label, status=status, args=[str(a) for a in args],
               wall_time=wall,
               cpu_time=cpu, steps=int(app.solver.count),
               particle_steps=int(counter['tool'].particle_steps),
               all_particle_steps=int(counter['tool'].all_particle_steps),
               t_reached=float(app.solver.t),
               turns=int(counter['tool'].n_turns))
    # The scene's own measured quantities (crown height and width for the
    # wet film) at every output.
    if read_output:
        rec['measures'] = []
        for snap in snaps:
            t = float(snap['solver_data']['t'])
            m = {k: float(v) for k, v in
                 app.measure(snap['arrays'], t).items()}
            rec['measures'].append(dict(t=t, **m))
        first, last = snaps[0]['arrays'], snaps[-1]['arrays']
        for ph in ('liquid', 'gas'):
            m0, m1 = first[ph].get('m').sum(), last[ph].get('m').sum()
            rec['mass_drift_' + ph] = float((m1 - m0) / m0)
            rec['n_final_' + ph] = int(last[ph].get_number_of_particles())
    lone = app._tool(LoneParticleAbsorption)
    if lone is not None:
        part, _ = lone.summary(app.solver)
        rec.update(part, lone_share=float(lone.tool_time / wall
                                          if wall > 0 else 0.0))
    tool = app.adaptivity_tool()
    if tool is not None:
        s = tool.series()
        rec.update(splits=int(tool.n_split), merges=int(tool.n_merge),
                   adaptivity_time=float(tool.tool_time),
                   # of this run's own stepping time (in turns, the
                   # tool's own clock runs through the other runs' turns)
                   adaptivity_share=float(tool.tool_time / wall
                                          if wall > 0 else 0.0),
                   adaptivity_times={k: float(v) for k, v in
                                     tool.part_times.items()})
        for ph in ('liquid', 'gas'):
            if 'RN_' + ph in s:
                rn = s['RN_' + ph]
                rec['RN_' + ph] = dict(mean=float(rn.mean()),
                                       min=float(rn.min()),
                                       max=float(rn.max()))
        rec['RN_series'] = {k: s[k].tolist() for k in s if k == 't' or
                            k.startswith('RN_')}
    return rec, snaps


def front_position(arrays):
    """Largest x of the liquid (the surge front of the column)."""
    x = arrays['liquid'].get('x')
    return float(np.percentile(x, 99.5)) if len(x) else 0.0


def machine():
    import pysph
    import numpy
    import scipy
    return dict(cpus=os.cpu_count(), python=platform.python_version(),
                platform=platform.platform(), pysph=pysph.__version__,
                numpy=numpy.__version__, scipy=scipy.__version__,
                omp_num_threads=os.environ.get('OMP_NUM_THREADS'))


def make_scene(name, size, tf=None):
    """The scene ``name`` at ``size``, with the end time ``tf`` if given."""
    scene = SCENES[name](size)
    if tf is not None:
        k = scene['base'].index('--tf')
        scene['base'][k + 1] = scene['tf'] = tf
    return scene


def turn_worker(job, turns, scene_key, openmp, pfreq, steps):
    """One accuracy-cost run of an interleaved pass (in a process of its
    own, :func:`in_turns`); returns its record."""
    label, args, out = job
    rec, _ = run_one(make_scene(*scene_key), label, args, out, openmp,
                     pfreq, turns, steps)
    return rec



def _function_from_file(path, name):
    """Function ``name`` of the script at ``path`` (a benchmark script is
    no importable module, so a process of its own loads it by path)."""
    import importlib.util
    mod_name = '_bench_' + os.path.splitext(os.path.basename(path))[0]
    if mod_name not in sys.modules:
        spec = importlib.util.spec_from_file_location(mod_name, path)
        mod = importlib.util.module_from_spec(spec)
        sys.modules[mod_name] = mod
        spec.loader.exec_module(mod)
    return getattr(sys.modules[mod_name], name)


def _in_turn(worker, k, job, turns, queue, args):
    """Process target of :func:`in_turns`: ``worker(job, (turns, k),
    *args)``, its record or its traceback put on ``queue``."""
    try:
        if isinstance(worker, tuple):
            worker = _function_from_file(*worker)
        queue.put((job[0], worker(job, (turns, k), *args), None))
    except BaseException:       # reported by the parent
        import traceback
        turns.leave(k)
        queue.put((job[0], None, traceback.format_exc()))


def in_turns(worker, jobs, args, name='accuracy_cost'):
    """Each of ``jobs`` (tuples whose first item is a label) in a process
    of its own, the processes stepping in turns (:class:`Turns`):
    ``worker(job, (turns, k), *args)`` for the k-th job, a module-level
    function that makes the run with those turns and returns its record
    (or ``(script path, function name)`` for a function of a script).
    Returns {label: record}; raises RuntimeError naming the first run
    that failed (the others run to their end)."""
    import multiprocessing as mp
    import queue as queue_mod
    ctx = mp.get_context('spawn')     # no OpenMP state inherited
    turns = Turns(len(jobs), ctx)
    queue = ctx.Queue()
    procs = [ctx.Process(target=_in_turn, name=job[0], args=(
        worker, k, job, turns, queue, args)) for k, job in enumerate(jobs)]
    for pr in procs:
        pr.start()
    failed, recs, reported = [], {}, set()
    while len(reported) < len(jobs):
        try:
            label, rec, err = queue.get(timeout=5.0)
        except queue_mod.Empty:
            # A run whose process died without a word (a crash in compiled
            # code) leaves the ring, so that the others go on.
            for k, (job, pr) in enumerate(zip(jobs, procs)):
                if job[0] not in reported and not pr.is_alive() and \
                        queue.empty():
                    turns.leave(k)
                    reported.add(job[0])
                    failed.append('%s: its process ended with exit code %s'
                                  % (job[0], pr.exitcode))
            continue
        reported.add(label)
        if err is not None:
            failed.append('%s:\n%s' % (label, err))
        else:
            recs[label] = rec
            print('%s: %s finished' % (name, label), flush=True)
    for pr in procs:
        pr.join()
    if failed:
        raise RuntimeError('interleaved run failed: ' + failed[0])
    return recs


#: The parts of a step, as PySPH's profile names them (level 0 entries).
PARTS = (('equations', 'acceleration_eval_0'),
         ('domain update', 'Integrator.update_domain'),
         ('neighbour search', 'nnps.update'),
         ('post-step tools', 'Solver.post_step_callback'))


def parts_per_step(out, loop_wall, steps):
    """Milliseconds per step of each of :data:`PARTS`, the rest of the
    loop and the whole step, from the ``profile_info.csv`` that a run with
    PySPH's ``--profile`` wrote in ``out``; ``loop_wall`` is the stepping
    loop's wall time over ``steps`` steps."""
    with open(os.path.join(out, 'profile_info.csv')) as fp:
        rows = [r for r in csv.DictReader(fp) if r['level'] == '0']
    total = {r['function']: float(r['time']) for r in rows}
    ms = {}
    for label, name in PARTS:
        ms[label] = 1e3 * total.get(name, 0.0) / steps
    ms['rest of the loop'] = 1e3 * loop_wall / steps - sum(ms.values())
    ms['step'] = 1e3 * loop_wall / steps
    return ms


