"""What a long adaptive run costs against the uniform reference, timed side by side from the run's own saved states.

Usage::

    python benchmarks/long_run_cost.py RUN_DIR [--openmp] [--samples 6] [--steps 100] [--interleave 20] [--profile]

``RUN_DIR`` holds the output of a long adaptive wet-film run, for example
the paper-size C_r = 1.2 run to 2 ms::

    python examples/drop_impact_wet.py --openmp --paper --cr-gas 1.2 --pfreq 1000 -d RUN_DIR

which takes longer than one sitting on two cores and is continued with
``--restart-file RUN_DIR/drop_impact_wet_<last>.hdf5`` (the restart is
exact, ``tests/test_restart.py``).  The wall time of such a run, gathered
over hours on a shared machine and across restarts, is not a ratio
measured side by side.  This script therefore, in one invocation:

* picks ``--samples`` saved states spread evenly over the run's
  iterations (always the first and the last);
* restarts the adaptive run from each (with the run's own options, read
  from ``RUN_DIR/drop_impact_wet.info``) and times ``--steps`` steps of its
  stepping loop (set-up and compilation are not timed);
* times the uniform reference (the same options with ``--no-adaptive``:
  Level 3 for ``--paper``) for ``--steps`` steps from its initial state;
* by default (``--interleave 20``) makes the reference and every sample
  each in a process of its own, stepping in turns of 20 steps, one at a
  time (``pysph_adaptive.benchmarking.Turns``), so that a slow spell of a shared
  machine falls on all of them alike and only a run's own turns are
  timed.  ``--interleave 0`` times them one after another in this
  process, the reference before the first sample and again after the
  last (its two timings differed by 24 % on a busy host);
* integrates the adaptive cost per step over the run's iterations
  (piecewise linear between the samples) and multiplies the reference's
  cost per step (the mean of its timings) by the adaptive run's step
  count.

The reference's step count is an **assumption**: that the uniform run
needs as many steps as the adaptive one, since both have the same finest
spacing and sound speeds and the finest particles set the time step.  At
quick size, where both ran to the end, uniform Level 2 took 9,222 steps
and the adaptive runs 8,426-9,003 (``docs/accuracy_cost.md``), so the
assumption errs by at most 9 %, in the reference's favour.  If the run has
not reached its end time yet, the figures cover the part it has run.

``--profile`` also records, for every timed run, where its step's time
goes (the parts of ``benchmarks/step_profile.py``).

``--with "OPTIONS"`` appends options to the run's own in every timed
run: ``--with "--merge-every 10"`` times the states of a run started with
merges at every step under the later default.

It also reports the run's own wall time, from the output times in
``RUN_DIR/drop_impact_wet.log`` (only intervals between outputs of one
process; steps redone after a restart count once), for information.

Writes ``benchmarks/results/long_run_cost_<tag>.json`` (``--tag``, default
``wet_paper_cr1.2``) and prints a table.
"""
import argparse
import datetime
import json
import os
import re
import shutil
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

from pysph_adaptive.benchmarking import (PARTS, in_turns,  # noqa: E402
                                         parts_per_step, run_one,
                                         wet_scene, write_results)

FNAME = 'drop_impact_wet'
#: Options of the long run that this script sets itself.
OWN_OPTIONS = {'-d': 1, '--directory': 1, '--pfreq': 1, '--restart-file': 1,
               '--max-steps': 1, '--openmp': 0, '-q': 0}


def scene_class(size):
    """The wet film (``paper``) or the small domain of the accuracy-cost
    benchmark (``tiny``, for the machinery test)."""
    if size == 'paper':
        from pysph_adaptive.scenes.drop_impact_wet import DropImpactWet
        return DropImpactWet
    return wet_scene('quick')['cls']


def run_options(run_dir):
    """The long run's command-line options, without those set here."""
    info = os.path.join(run_dir, FNAME + '.info')
    if not os.path.exists(info):
        raise SystemExit('long_run_cost: %s not found: RUN_DIR must hold the '
                         'output of a drop_impact_wet run' % info)
    with open(info) as fp:
        args = json.load(fp)['args']
    kept, skip = [], 0
    for a in args:
        if skip:
            skip -= 1
        elif a in OWN_OPTIONS:
            skip = OWN_OPTIONS[a]
        else:
            kept.append(a)
    return kept


def saved_states(run_dir):
    """``[(iteration, file)]`` of the run's outputs, by iteration."""
    from pysph.solver.utils import get_files
    files = [f for f in get_files(run_dir, FNAME) if 'last_good' not in f]
    out = []
    for f in files:
        m = re.search(r'_(\d+)\.(hdf5|npz)$', f)
        if m:
            out.append((int(m.group(1)), f))
    if len(out) < 2:
        raise SystemExit('long_run_cost: %s holds %d output files; at least '
                         'two are needed' % (run_dir, len(out)))
    return sorted(out)


def pick(states, n):
    """``n`` states spread evenly over the iterations, first and last
    included."""
    if n >= len(states):
        return list(states)
    first, last = states[0][0], states[-1][0]
    chosen = []
    for k in range(n):
        target = first + (last - first) * k / (n - 1)
        best = min(states, key=lambda s: abs(s[0] - target))
        if best not in chosen:
            chosen.append(best)
    return sorted(chosen)


LOG_LINE = re.compile(r'\|(\d{4}-\d\d-\d\d \d\d:\d\d:\d\d,\d+)\|.*Writing '
                      r'output at time ([-+.eE\d]+), iteration (\d+), '
                      r'dt = ([-+.eE\d]+)')


def logged_wall_time(run_dir):
    """The run's own wall time from its log: the sum of the intervals
    between consecutive outputs of one process at rising iterations.
    Each start of the program ("Started as:") begins a segment; a restart
    re-writes its start file, so steps redone after an interruption count
    once."""
    path = os.path.join(run_dir, FNAME + '.log')
    if not os.path.exists(path):
        return None
    entries, wall, segments, prev = [], 0.0, 0, None
    with open(path) as fp:
        for line in fp:
            if 'pysph.solver.application|Started as:' in line:
                segments += 1
                prev = None
                continue
            m = LOG_LINE.search(line)
            if not m:
                continue
            stamp = datetime.datetime.strptime(m.group(1),
                                               '%Y-%m-%d %H:%M:%S,%f')
            it = int(m.group(3))
            if prev is not None and it > prev[1]:
                wall += (stamp - prev[0]).total_seconds()
            if all(e['iteration'] != it for e in entries):
                entries.append(dict(t=float(m.group(2)), iteration=it,
                                    dt=float(m.group(4))))
            prev = (stamp, it)
    return dict(wall_time=wall, segments=segments, outputs=entries)


def time_steps(cls, label, args, steps, start, openmp, work, profile=False,
               turns=None, steps_per_turn=0):
    """Wall time per step of ``steps`` steps from iteration ``start``;
    with ``profile``, also the milliseconds per step of each part of a
    step (PySPH's ``--profile``, read as ``benchmarks/step_profile.py``
    does).  With ``turns`` (an ``pysph_adaptive.benchmarking.Turns`` and this run's
    index in it), the run steps in turns of ``steps_per_turn`` steps and
    only its own turns are timed."""
    out = os.path.join(work, label.replace(' ', '_').replace('(', '')
                       .replace(')', ''))
    scene = dict(cls=cls, base=[])
    if turns is None:
        print('long_run_cost: timing %s ...' % label, flush=True)
    if profile:
        from compyle.profile import get_profile_info
        get_profile_info().clear()     # PySPH's profile adds up over runs
    # --tf 1: a state saved at the end time, the last sample of a finished
    # run, steps on; --max-steps ends every timed run.
    rec, _ = run_one(scene, label, args + ['--max-steps', start + steps,
                                           '--tf', 1.0] +
                     (['--profile'] if profile else []), out, openmp,
                     10 ** 9, turns, steps_per_turn, read_output=False)
    done = rec['steps'] - start
    if done <= 0 or not rec['status'].startswith('finished'):
        raise SystemExit('long_run_cost: %s did not step (%s)'
                         % (label, rec['status']))
    timed = dict(label=label, start_iteration=start, steps=done,
                 wall_time=rec['wall_time'],
                 wall_per_step=rec['wall_time'] / done,
                 particle_steps=rec['particle_steps'],
                 particles=rec['particle_steps'] / done,
                 turns=rec['turns'] if turns is not None else 0)
    if profile:
        timed['ms_per_step'] = parts_per_step(out, rec['wall_time'], done)
    shutil.rmtree(out, ignore_errors=True)
    return timed


def _timed_worker(job, turns, size, openmp, work, profile, steps_per_turn):
    """One timed run of :func:`main`'s runs in turns, in a process of its
    own (``job``: label, options, steps, start iteration)."""
    label, args, steps, start = job
    return time_steps(scene_class(size), label, args, steps, start, openmp,
                      work, profile, turns, steps_per_turn)


def integrate(samples, first, last):
    """Integral of the per-step cost over iterations ``first..last``,
    piecewise linear between the samples (constant beyond them)."""
    pts = [(s['start_iteration'], s['wall_per_step'], s['particles'])
           for s in samples]
    wall = parts = 0.0
    for (i0, c0, n0), (i1, c1, n1) in zip(pts, pts[1:]):
        wall += 0.5 * (c0 + c1) * (i1 - i0)
        parts += 0.5 * (n0 + n1) * (i1 - i0)
    wall += pts[0][1] * (pts[0][0] - first) + pts[-1][1] * (last - pts[-1][0])
    parts += pts[0][2] * (pts[0][0] - first) + pts[-1][2] * (last -
                                                             pts[-1][0])
    return wall, parts


def print_profile(timed):
    """Milliseconds per step per part, and per fluid particle and step
    (ns), for each timed run."""
    parts = [label for label, _ in PARTS] + ['rest of the loop', 'step']
    print('\nms per step (ns per fluid particle-step)')
    print('%-22s' % 'timed' + ''.join('%20s' % p for p in parts))
    for s in timed:
        ms = s['ms_per_step']
        print('%-22s' % s['label'] + ''.join(
            '%20s' % ('%.2f (%.0f)' % (ms[p], 1e6 * ms[p] / s['particles']))
            for p in parts))


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    p.add_argument('run_dir', help='output directory of the long run')
    p.add_argument('--openmp', action='store_true')
    p.add_argument('--samples', type=int, default=6,
                   help='saved states to time the adaptive run from, >= 2 '
                   '(default %(default)s)')
    p.add_argument('--steps', type=int, default=100,
                   help='steps timed per sample, >= 1 (default %(default)s)')
    p.add_argument('--size', choices=('paper', 'tiny'), default='paper',
                   help='scene domain: the paper\'s (default) or the small '
                   'one of the machinery test')
    p.add_argument('--tag', default='wet_paper_cr1.2')
    p.add_argument('--with', dest='extra', default='', metavar='"OPTIONS"',
                   help='options appended to the run\'s own in every timed '
                   'run, e.g. "--merge-every 10" to time the states with a '
                   'default that changed since the run started')
    p.add_argument('--profile', action='store_true',
                   help='also record where each timed step\'s time goes '
                   '(equations, domain update, neighbour search, tools, '
                   'rest), with PySPH\'s --profile')
    p.add_argument('--interleave', type=int, default=20, metavar='STEPS',
                   help='time the reference and every sample each in a '
                   'process of its own, stepping in turns of STEPS steps, '
                   'one at a time, so that a slow spell of the machine falls '
                   'on all of them alike (default %(default)s; 0: one after '
                   'another, the reference timed before and after the '
                   'samples)')
    p.add_argument('--results', default=os.path.join(HERE, 'results'))
    opts = p.parse_args(argv)
    if opts.interleave < 0:
        p.error('--interleave must be >= 0 steps (0: one after another), '
                'got %d' % opts.interleave)
    if opts.samples < 2:
        p.error('--samples must be >= 2, got %d' % opts.samples)
    if opts.steps < 1:
        p.error('--steps must be >= 1, got %d' % opts.steps)
    cls = scene_class(opts.size)
    args = run_options(opts.run_dir) + opts.extra.split()
    states = saved_states(opts.run_dir)
    chosen = pick(states, opts.samples)
    work = tempfile.mkdtemp(prefix='long_run_cost_')
    ref_args = args + ['--no-adaptive']
    sample_jobs = [('adaptive from %d' % it, args + ['--restart-file', f],
                    opts.steps, it) for it, f in chosen]
    try:
        if opts.interleave > 0:
            jobs = [('reference', ref_args, opts.steps, 0)] + sample_jobs
            print('long_run_cost: timing %s, in turns of %d steps ...'
                  % (', '.join(j[0] for j in jobs), opts.interleave),
                  flush=True)
            recs = in_turns((os.path.abspath(__file__), '_timed_worker'), jobs, (
                opts.size, opts.openmp, work, opts.profile,
                opts.interleave), name='long_run_cost')
            refs = [recs['reference']]
            samples = [recs[j[0]] for j in sample_jobs]
        else:
            refs = [time_steps(cls, 'reference (1)', ref_args, opts.steps,
                               0, opts.openmp, work, opts.profile)]
            samples = [time_steps(cls, label, a, n, it, opts.openmp, work,
                                  opts.profile)
                       for label, a, n, it in sample_jobs]
            refs.append(time_steps(cls, 'reference (2)', ref_args,
                                   opts.steps, 0, opts.openmp, work,
                                   opts.profile))
    finally:
        shutil.rmtree(work, ignore_errors=True)
    from pysph.solver.utils import load
    first_it, last_it = states[0][0], states[-1][0]
    last = load(states[-1][1])['solver_data']
    tf = None
    for k, a in enumerate(args):
        if a == '--tf':
            tf = float(args[k + 1])
    if tf is None:
        tf = getattr(cls, 'paper', {}).get('final_time') if '--paper' in \
            args else None
    ad_wall, ad_parts = integrate(samples, first_it, last_it)
    ref_per_step = sum(r['wall_per_step'] for r in refs) / len(refs)
    ref_particles = refs[0]['particles']
    steps = last_it - first_it
    ref_wall = ref_per_step * steps
    ref_parts = ref_particles * steps
    speedup = ref_wall / ad_wall
    ideal = ref_parts / ad_parts
    result = dict(
        run_dir_options=args, openmp=opts.openmp,
        steps_per_sample=opts.steps, reached=dict(
            iteration=last_it, t=float(last['t']), tf=tf,
            finished=bool(tf is not None and float(last['t']) >= tf * (1 -
                                                                     1e-9))),
        samples=samples, reference=refs,
        estimate=dict(
            adaptive_wall_time=ad_wall, adaptive_particle_steps=ad_parts,
            reference_wall_time=ref_wall,
            reference_particle_steps=ref_parts, speedup=speedup,
            ideal_speedup=ideal, efficiency=speedup / ideal,
            interleave=opts.interleave,
            note='reference steps assumed equal to the adaptive run\'s '
            '(%d); adaptive cost integrated over the run from %d samples'
            % (steps, len(samples))),
        logged=logged_wall_time(opts.run_dir))
    os.makedirs(opts.results, exist_ok=True)
    fname = os.path.join(opts.results, 'long_run_cost_%s.json' % opts.tag)
    # the run's directory is this machine's business: recorded as RUN_DIR
    write_results(fname, result, ['benchmarks/long_run_cost.py'] + [
        'RUN_DIR' if a == opts.run_dir else a
        for a in (argv if argv is not None else sys.argv[1:])])
    print('%-22s %10s %12s %14s' % ('timed', 'iteration', 'particles',
                                    'wall/step (s)'))
    for s in refs[:1] + samples + refs[1:]:
        print('%-22s %10d %12.0f %14.4g' % (
            s['label'], s['start_iteration'], s['particles'],
            s['wall_per_step']))
    print('run reached iteration %d, t = %.4g s (end time %s)'
          % (last_it, float(last['t']), tf))
    print('estimated wall time over those %d steps: adaptive %.4g s, '
          'reference %.4g s (ASSUMED: the same step count)' % (
              steps, ad_wall, ref_wall))
    print('speed-up %.2f, ideal %.2f, efficiency %.2f' % (
        speedup, ideal, speedup / ideal))
    if opts.profile:
        print_profile(refs[:1] + samples + refs[1:])
    if result['logged']:
        print('the run\'s own logged wall time: %.4g s in %d segment(s)'
              % (result['logged']['wall_time'], result['logged']['segments']))
    print('long_run_cost: wrote', fname)
    return result


if __name__ == '__main__':
    main()
