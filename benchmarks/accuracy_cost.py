"""What accuracy costs in time: uniform and adaptive runs side by side.

Runs, in one invocation, three uniform levels (the finest is the
reference) and adaptive runs with C_r = 1.05, 1.1, 1.2 (the interface at
the finest level; the gas coarsening to the coarsest, and in the deep pool
the liquid too) to the same end time.  By default (``--interleave 100``)
each run has a process of its own and the runs step in turns of 100
steps, one at a time, so that a slow spell of a shared machine falls on
all of them alike; only a run's own turns are timed.  ``--interleave 0``
makes them one after another in this process.  Records for each: wall
and CPU time, steps, particle-steps (sum over steps of the particle
count), time-averaged and min/max R_N per phase, splits and merges, and
the error against the reference:

* ``interface``: mean distance between the run's liquid--gas interface and
  the reference's at the same times (colour function of the liquid on a
  common grid, :mod:`pysph_adaptive.metrics`), averaged over the compared
  times;
* the scene's measured quantities (``crown_height_mm`` and
  ``crown_width_mm`` for ``wet``, ``spread_radius_mm`` for ``dry``, the
  crown and ``cavity_depth_mm`` for ``pool``): the mean absolute
  difference over the
  compared times where both runs define them, and ``*_rel_final``, the
  relative error at the end time; for ``column``, ``front``, the relative
  error of the surge-front position;
* ``perimeter_ratio``: interface length over the reference's on the same
  grid (above 1: a rougher, noisier interface; used for Eq. 8 vs Eq. 9
  with ``--h-compare``);
* ``roughness``: the run's own interface noise, with no reference: the
  interface length over that of the colour function smoothed on the
  finest spacing, minus one (``metrics.interface_roughness``), averaged
  over the compared times (the reference's own is in its row);
* mass drift per phase (relative).

Efficiency = (speed-up vs the reference) / (particle-steps of the
reference / particle-steps of the run): 1 means the run costs exactly its
particle count.

Scenes:

* ``wet`` (default; ``examples/drop_impact_wet.py``).  ``--paper``: the
  paper's 20 x 10 mm domain, uniform Levels 0-3 of Table 1 and adaptive
  Level 3 -> 0, to 2 ms (does not finish on two cores).  ``--quick``: an 8 x 4 mm domain with Levels 0/1/2
  = 0.2/0.1/0.05 mm (reference Level 2), to 0.25 ms.
* ``dry``: one drop on a dry wall (``examples/drop_impact_dry.py``),
  sizes as ``wet`` (``--quick`` to 0.25 ms, compared at 10 times; see
  :func:`dry_scene`); ``--paper`` runs to 1.5 ms.
* ``pool``: a deep pool (``examples/drop_impact_pool.py``), both phases
  adapting with the same C_r; ``--quick``: 8 x 6 mm with a 3 mm deep pool
  to 0.25 ms; ``--paper``: 20 x 20 mm with a 10 mm pool, to 2 ms.
* ``column``: a liquid column collapsing in a gas-filled tank
  (``pysph_adaptive.testing.BoxScene``); Levels 1/2/3 = 8/4/2 mm; the
  adaptive runs coarsen the gas from 2 to 4 mm.

Usage::

    python benchmarks/accuracy_cost.py --openmp           # wet, quick
    python benchmarks/accuracy_cost.py --scene pool --openmp
    python benchmarks/accuracy_cost.py --scene column --openmp
    python benchmarks/accuracy_cost.py --tiny             # a few steps

Writes ``benchmarks/results/accuracy_cost_<scene>_<size>.json`` and
``docs/accuracy_cost_<scene>_<size>.png``.
"""
import argparse
import json
import os
import platform
import shutil
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, 'examples'))


from pysph.solver.tools import Tool  # noqa: E402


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
    from pysph_adaptive.testing import BoxScene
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
    from pysph_adaptive.scenes.drop_impact import D, LEVEL_SPACING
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
    from pysph_adaptive.scenes.drop_impact import D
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
    from pysph_adaptive.scenes.drop_impact import D
    return drop_scene(size, 'drop_impact_dry', 'DropImpactDry', 4 * D,
                      paper_tf=1.5e-3, quick_outputs=10)


def pool_scene(size):
    """A deep pool (Sec. 4.3, Table 4), both phases adapting with the same
    C_r: at quick size 8 x 6 mm with a 3 mm deep pool (three diameters,
    the paper's is ten) to 0.25 ms; the paper's 20 x 20 mm with a 10 mm
    pool to 2 ms."""
    from pysph_adaptive.scenes.drop_impact import D
    return drop_scene(size, 'drop_impact_pool', 'DropImpactPool', 6 * D,
                      quick_film=3 * D, adapt_liquid=True)


SCENES = {'column': column_scene, 'wet': wet_scene, 'dry': dry_scene,
          'pool': pool_scene}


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


def extrapolate(rec, tf):
    """Scale a run stopped after ``--max-steps`` to the end time ``tf``
    by the time it reached; marks every scaled number as extrapolated."""
    scale = tf / rec['t_reached']
    rec['extrapolated'] = dict(
        factor=scale, measured_wall_time=rec['wall_time'],
        measured_steps=rec['steps'],
        measured_particle_steps=rec['particle_steps'],
        note='wall time, CPU time, steps and particle-steps scaled by '
        'tf / t_reached from the first %d steps; particle counts after '
        'those steps are assumed to hold' % rec['steps'])
    for k in ('wall_time', 'cpu_time', 'steps', 'particle_steps',
              'all_particle_steps'):
        if k in rec:
            rec[k] = rec[k] * scale


def front_position(arrays):
    """Largest x of the liquid (the surge front of the column)."""
    x = arrays['liquid'].get('x')
    return float(np.percentile(x, 99.5)) if len(x) else 0.0


def relative_error(a, r):
    """|a - r| / |r|; NaN where either is undefined (e.g. no crown yet)."""
    if not (np.isfinite(a) and np.isfinite(r)) or r == 0:
        return float('nan')
    return abs(a - r) / abs(r)


def errors(scene, rec, snaps, ref_rec, ref_snaps):
    """Errors of one run against the reference run at the reference's
    output times (the first, initial, output is skipped)."""
    from pysph_adaptive.metrics import (colour_grid, grid, interface_length,
                                        interface_roughness,
                                        mean_interface_distance)
    x0, x1, y0, y1 = scene['extent']
    gx, gy = grid(x0, x1, y0, y1, scene['cell'])
    finest = min(scene['spacing'].values())
    periodic = scene['periodic_x'] is not None
    by_t = {round(s['solver_data']['t'], 12): s for s in snaps}
    meas = {round(m['t'], 12): m for m in rec['measures']}
    dist, front, rough, noise, times = [], [], [], [], []
    quantity = {}
    for ref, ref_m in zip(ref_snaps[1:], ref_rec['measures'][1:]):
        t = round(ref['solver_data']['t'], 12)
        if t not in by_t:
            continue
        times.append(t)
        a, r = by_t[t]['arrays'], ref['arrays']
        ca = colour_grid(a['liquid'], gx, gy, scene['periodic_x'])
        ma = ca > 0.5
        mr = colour_grid(r['liquid'], gx, gy, scene['periodic_x']) > 0.5
        noise.append(interface_roughness(ca, scene['cell'], finest, periodic))
        dist.append(mean_interface_distance(ma, mr, scene['cell']))
        rough.append(interface_length(ma, 1.0) /
                     max(interface_length(mr, 1.0), 1.0))
        if scene['front'] is not None:
            fr = scene['front'](r)
            front.append(abs(scene['front'](a) - fr) / max(fr, 1e-30))
        for k, v in ref_m.items():
            if k != 't':
                quantity.setdefault(k, []).append((meas[t][k], v))

    def mean(v):
        v = [e for e in v if np.isfinite(e)]
        return float(np.mean(v)) if v else float('nan')
    out = dict(interface=mean(dist) if dist else float('nan'),
               interface_final=float(dist[-1]) if dist else float('nan'),
               front=mean(front),
               perimeter_ratio=mean(rough),
               roughness=mean(noise),
               compared_times=len(dist), times=times)
    # Each measured quantity: the mean absolute difference over the compared
    # times where both runs define it (before the impact a crown height is
    # about 0, so a relative error there means nothing), and the relative
    # error at the last compared time.
    for k, pairs in quantity.items():
        out[k] = mean([abs(a - r) for a, r in pairs])
        out[k + '_rel_final'] = relative_error(*pairs[-1])
    return out


def machine():
    import pysph
    import numpy
    import scipy
    return dict(cpus=os.cpu_count(), python=platform.python_version(),
                platform=platform.platform(), pysph=pysph.__version__,
                numpy=numpy.__version__, scipy=scipy.__version__,
                omp_num_threads=os.environ.get('OMP_NUM_THREADS'))


def plot(result, fname):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(11, 4.2))
    # one colour per run in both panels
    colour = {r['label']: 'C%d' % (k % 10)
              for k, r in enumerate(result['runs'])}
    for r in result['runs']:
        if r['label'] == result['reference']:
            continue
        mk = 'o' if r['label'].startswith('uniform') else 's'
        ax.loglog(r['wall_time'], r['error']['interface'] * 1e3, mk,
                  color=colour[r['label']], label=r['label'])
    ax.set_xlabel('wall time (s)')
    ax.set_ylabel('mean interface distance to %s (mm)' % result['reference'])
    # plain numbers at 1, 2, 5 x 10^k: the default labels of the minor
    # ticks overlap when an axis spans less than a decade or two
    from matplotlib.ticker import FormatStrFormatter, LogLocator, NullFormatter
    for axis in (ax.xaxis, ax.yaxis):
        axis.set_major_locator(LogLocator(subs=(1.0, 2.0, 5.0)))
        axis.set_major_formatter(FormatStrFormatter('%g'))
        axis.set_minor_formatter(NullFormatter())
    ax.grid(alpha=0.3, which='both')
    ax.legend(fontsize=8)
    ax.set_title('Cost of accuracy (%s, %s)' % (result['scene'],
                                                result['size']))
    for r in result['runs']:
        s = r.get('RN_series')
        for ph, ls in (('gas', '-'), ('liquid', '--')):
            if s and 'RN_' + ph in s:
                ax2.plot(np.array(s['t']), 100 * np.array(s['RN_' + ph]),
                         ls, color=colour[r['label']],
                         label=r['label'] + ' ' + ph)
    ax2.set_xlabel('t (s)')
    ax2.set_ylabel('R_N (%%) vs %s' % result['reference'])
    ax2.set_ylim(bottom=0)
    ax2.grid(alpha=0.3)
    if ax2.lines:           # no R_N curves without an adaptive run
        ax2.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(fname, dpi=130)
    plt.close(fig)


def make_scene(name, size, tf=None):
    """The scene ``name`` at ``size``, with the end time ``tf`` if given."""
    scene = SCENES[name](size)
    if tf is not None:
        k = scene['base'].index('--tf')
        scene['base'][k + 1] = scene['tf'] = tf
    return scene


def _turn_worker(job, turns, scene_key, openmp, pfreq, steps):
    """One run of an interleaved pass (in a process of its own)."""
    label, args, out = job
    rec, _ = run_one(make_scene(*scene_key), label, args, out, openmp,
                     pfreq, turns, steps)
    return rec


def _in_turn(worker, k, job, turns, queue, args):
    """Process target of :func:`in_turns`: ``worker(job, (turns, k),
    *args)``, its record or its traceback put on ``queue``."""
    try:
        queue.put((job[0], worker(job, (turns, k), *args), None))
    except BaseException:       # reported by the parent
        import traceback
        turns.leave(k)
        queue.put((job[0], None, traceback.format_exc()))


def in_turns(worker, jobs, args, name='accuracy_cost'):
    """Each of ``jobs`` (tuples whose first item is a label) in a process
    of its own, the processes stepping in turns (:class:`Turns`):
    ``worker(job, (turns, k), *args)`` for the k-th job, a module-level
    function that makes the run with those turns and returns its record.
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


def run_pass(scene_key, jobs, opts, rep):
    """Make the runs ``jobs`` (label, arguments, output directory): one
    after another in this process, or with ``opts.interleave`` > 0 each in
    a process of its own, in turns of that many steps (:func:`in_turns`).
    Returns {label: (record, snapshots)}."""
    from pysph.solver.utils import get_files, load
    pfreq = 10 ** 9
    done = {}
    if opts.interleave <= 0 or len(jobs) == 1:
        scene = make_scene(*scene_key)
        for label, args, out in jobs:
            print('accuracy_cost: running %s (pass %d of %d) ...'
                  % (label, rep + 1, opts.repeat), flush=True)
            done[label] = run_one(scene, label, args, out, opts.openmp,
                                  pfreq)
        return done
    print('accuracy_cost: pass %d of %d: %s, in turns of %d steps ...'
          % (rep + 1, opts.repeat, ', '.join(j[0] for j in jobs),
             opts.interleave), flush=True)
    recs = in_turns(_turn_worker, jobs, (scene_key, opts.openmp, pfreq,
                                         opts.interleave))
    # Read the output once every run has finished: nothing beside a run's
    # steps.
    for label, _, out in jobs:
        done[label] = (recs[label], [load(f) for f in get_files(out, 'run')])
    return done


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    p.add_argument('--scene', choices=sorted(SCENES), default='wet')
    size = p.add_mutually_exclusive_group()
    size.add_argument('--quick', dest='size', action='store_const',
                      const='quick')
    size.add_argument('--paper', dest='size', action='store_const',
                      const='paper')
    size.add_argument('--tiny', dest='size', action='store_const',
                      const='tiny', help='a few steps (machinery check)')
    p.add_argument('--openmp', action='store_true')
    p.add_argument('--only', default=None,
                   help='comma-separated labels to run (default: all)')
    p.add_argument('--h-compare', action='store_true',
                   help='also run adaptive C_r = 1.1 with the Eq. (8) '
                   'h-update (Fig. 8), and the middle uniform level with '
                   'Eq. (8) and with constant h (Fig. 9); compare their '
                   'roughness')
    p.add_argument('--tf', type=float, default=None,
                   help='end time (s) instead of the scene\'s (quick wet '
                   'film 0.25 ms; Fig. 8 is at 1 ms, Fig. 9 at 2 ms); the '
                   'compared times divide it evenly')
    p.add_argument('--max-steps', type=int, default=0,
                   help='EXTRAPOLATION: run every case for this many steps '
                   'only and scale its wall time, steps and particle-steps '
                   'by tf / (time reached); no errors are computed.  For '
                   'the paper size, which does not finish on two cores.')
    p.add_argument('--repeat', type=int, default=1,
                   help='passes over all runs (default 1, so that the quick '
                   'wet film takes under 30 min; later passes alternate the '
                   'order); the wall time of a run is its fastest pass')
    p.add_argument('--interleave', type=int, default=100, metavar='STEPS',
                   help='make the runs of a pass in turns of STEPS steps '
                   'each, one run stepping at a time, so that a slow spell '
                   'of the machine falls on all of them alike (default '
                   '100; 0: one run after another)')
    p.add_argument('--keep-output', action='store_true',
                   help='keep the runs\' PySPH output (default: deleted)')
    p.add_argument('--outputs', type=int, default=None,
                   help='number of compared times (default 4; the dry '
                   'wall at quick size 7)')
    p.add_argument('--results', default=os.path.join(HERE, 'results'))
    p.add_argument('--plot-dir', default=os.path.join(ROOT, 'docs'))
    opts = p.parse_args(argv)
    opts.size = opts.size or 'quick'
    if opts.interleave < 0:
        p.error('--interleave must be >= 0 steps (0: one run after '
                'another), got %d' % opts.interleave)
    if opts.repeat < 1:
        p.error('--repeat must be >= 1, got %d' % opts.repeat)
    if opts.tf is not None and not opts.tf > 0:
        p.error('--tf must be > 0, got %g' % opts.tf)
    scene_key = (opts.scene, opts.size, opts.tf)
    scene = make_scene(*scene_key)
    if opts.outputs is None:
        opts.outputs = scene.get('outputs', 4)
    if opts.outputs < 1:
        p.error('--outputs must be >= 1, got %d' % opts.outputs)
    work = tempfile.mkdtemp(prefix='accuracy_cost_')
    runs = list(scene['runs'])
    if opts.h_compare:
        base = dict(runs)['adaptive Cr=1.1']
        runs.append(('adaptive Cr=1.1 eq8', base + ['--h-update', 'eq8']))
        # Fig. 9: a uniform run with each h-update (Eq. 9 is the default)
        mid = sorted(scene['spacing'])[1]
        uniform = dict(runs)['uniform L%d' % mid]
        for h in ('eq8', 'constant'):
            runs.append(('uniform L%d %s' % (mid, h),
                         uniform + ['--h-update', h]))
    if opts.only:
        keep = opts.only.split(',')
        runs = [r for r in runs if r[0] in keep or r[0] == scene['reference']]
    results, snaps = [], {}
    refl = scene['reference']
    order = sorted(runs, key=lambda r: r[0] != refl)
    recs = {}
    for rep in range(opts.repeat):
        # Later passes run in reverse order, so that a slow spell of the
        # shared machine does not always fall on the same runs.
        jobs = []
        for label, args in (order if rep % 2 == 0 else order[::-1]):
            out = os.path.join(work, '%s_%d' % (
                label.replace(' ', '_').replace('=', ''), rep))
            if opts.max_steps:
                extra = ['--max-steps', opts.max_steps]
            else:    # output at common times
                extra = ['--output-at-times', ','.join(
                    '%.10g' % (scene['tf'] * (k + 1) / opts.outputs)
                    for k in range(opts.outputs))]
            jobs.append((label, args + extra, out))
        done = run_pass(scene_key, jobs, opts, rep)
        for label, _, _ in jobs:
            rec, s = done[label]
            if opts.max_steps:
                extrapolate(rec, scene['tf'])
            print('accuracy_cost: %s: %.1f s wall, %d steps, %.3g '
                  'particle-steps' % (label, rec['wall_time'], rec['steps'],
                                      rec['particle_steps']), flush=True)
            if label not in recs:       # the first pass gives the results
                recs[label] = rec
                snaps[label] = s
                rec['wall_times'] = []
                rec['cpu_times'] = []
            recs[label]['wall_times'].append(rec['wall_time'])
            recs[label]['cpu_times'].append(rec['cpu_time'])
    if opts.keep_output:
        print('accuracy_cost: run output kept in', work)
    else:
        shutil.rmtree(work, ignore_errors=True)
    # Wall time of a run: the fastest of its passes (the least disturbed
    # by other work on the machine); every pass is recorded.
    for label, _ in order:
        rec = recs[label]
        rec['wall_time'] = min(rec['wall_times'])
        rec['cpu_time'] = min(rec['cpu_times'])
        results.append(rec)
    ref = next(r for r in results if r['label'] == refl)
    for r in results:
        if opts.max_steps:      # no common output times: no errors
            r['error'] = dict(interface=float('nan'))
        else:
            r['error'] = errors(scene, r, snaps[r['label']], ref,
                                snaps[refl])
        r['speedup_vs_reference'] = ref['wall_time'] / r['wall_time']
        ideal = ref['particle_steps'] / max(r['particle_steps'], 1)
        r['ideal_speedup'] = ideal
        r['efficiency'] = r['speedup_vs_reference'] / ideal
        # The same with every real particle counted: the walls (and
        # bodies) are not coarsened, so they cost the adaptive runs a
        # larger share of their time; this ideal is what perfect scaling
        # with the particles actually computed would give.
        ideal_all = ref['all_particle_steps'] / max(
            r['all_particle_steps'], 1)
        r['ideal_speedup_all_particles'] = ideal_all
        r['efficiency_all_particles'] = r['speedup_vs_reference'] / ideal_all
        # The paper's speed-up of the same C_r against its Level 3; ours
        # is against this size's reference (Level 2 at quick size), so the
        # two compare like with like only at --paper.
        r['paper_speedup'] = PAPER_SPEEDUP.get(opts.scene, {}).get(
            r['label'])
    result = dict(scene=opts.scene, size=opts.size, openmp=opts.openmp,
                  tf=scene['tf'], spacing=scene['spacing'], reference=refl,
                  domain_mm=scene['domain_mm'],
                  adapting_phases=list(scene.get('adapts', ('gas',))),
                  machine=machine(), runs=results)
    os.makedirs(opts.results, exist_ok=True)
    tag = opts.size + ('_extrapolated' if opts.max_steps else '')
    result['extrapolated'] = bool(opts.max_steps)
    fname = os.path.join(opts.results, 'accuracy_cost_%s_%s.json'
                         % (opts.scene, tag))
    with open(fname, 'w') as fp:
        json.dump(result, fp, indent=1)
    print('accuracy_cost: wrote', fname)
    names = sorted(k + '_rel_final' for k in ref['measures'][0] if k != 't')
    print('%-18s %9s %7s %12s %8s %9s %8s %10s %10s %10s' % (
        'run', 'wall(s)', 'steps', 'part-steps', 'speedup', 'ideal',
        'effic.', 'eff.(all)', 'iface(mm)', 'roughness') + ''.join(
            ' %14s' % n for n in names))
    for r in results:
        print('%-18s %9.1f %7d %12.4g %8.2f %9.2f %8.2f %10.2f %10.4f %10.4f'
              % (r['label'], r['wall_time'], r['steps'], r['particle_steps'],
                 r['speedup_vs_reference'], r['ideal_speedup'],
                 r['efficiency'], r['efficiency_all_particles'],
                 r['error']['interface'] * 1e3,
                 r['error'].get('roughness', np.nan)) + ''.join(
                     ' %14.3g' % r['error'].get(n, np.nan) for n in names))
    if opts.plot_dir and not opts.max_steps:
        os.makedirs(opts.plot_dir, exist_ok=True)
        png = os.path.join(opts.plot_dir, 'accuracy_cost_%s_%s.png'
                           % (opts.scene, tag))
        plot(result, png)
        print('accuracy_cost: wrote', png)
    return result


if __name__ == '__main__':
    main()
