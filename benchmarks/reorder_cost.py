"""What the spatial sort of the particles in memory saves, side by side.

Usage::

    python benchmarks/reorder_cost.py [--openmp] [--repeat 2] [--tf 0.25e-3]
    python benchmarks/reorder_cost.py --run-dir RUN_DIR [--state 43000] [--steps 40]

Splitting appends the children at the end of an array and merging removes
particles from its middle, so in an adaptive run neighbours drift apart in
memory; ``pysph_adaptive.tools.SpatialReorder`` sorts each fluid array by
cell every ``--reorder-every`` steps (default 200).  This script runs, one
after another in this invocation, each case with the sort (``sorted``,
``--reorder-every 200``) and without (``as built``, ``--reorder-every
0``), later passes in reverse order, after an untimed compiling run; the
fastest pass counts.  Only the stepping loop is timed.

* Default: the adaptive C_r = 1.2 wet film of the accuracy-cost
  benchmark's quick size (8 x 4 mm, Level 2 -> 0) from its initial state
  to ``--tf``, and uniform Level 2 with ``--uniform``.
* ``--run-dir``: ``--steps`` steps from a saved state of a long run (the
  paper-size run of ``long_run_cost.py``), restarted with the run's own
  options; ``--state`` picks the iteration (default the last).  The state
  is sorted at the restart when its iteration is a multiple of 200, as the
  run itself would have been.

Prints, per case, the times, their ratio sorted / as built, and the
fraction of consecutive particles of each fluid array that lie more than
10 h_min apart at the end (the disorder the sort removes).  Writes
``benchmarks/results/reorder_cost_<quick|state>_<serial|openmp>.json``.
"""
import argparse
import json
import os
import shutil
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(ROOT, 'examples'))

from accuracy_cost import add_step_counter, machine  # noqa: E402
from nnps_cost import small_wet  # noqa: E402

HOW = {'sorted': ['--reorder-every', '200'],
       'as built': ['--reorder-every', '0']}


def disorder(app):
    """Per fluid array: the fraction of consecutive particles more than
    10 h_min apart."""
    out = {}
    for pa in app.particles:
        if pa.name not in ('liquid', 'gas'):
            continue
        n = pa.get_number_of_particles(real=True)
        x, y, h = (pa.get(k)[:n] for k in ('x', 'y', 'h'))
        if n > 1:
            d = np.hypot(np.diff(x), np.diff(y)) / h.min()
            out[pa.name] = float((d > 10).mean())
    return out


def run_case(make_app, args, openmp, work):
    """One run; returns (wall, CPU, steps, disorder at the end)."""
    app = make_app()
    counter = add_step_counter(app)
    out = tempfile.mkdtemp(dir=work)
    argv = ['-d', out, '-q', '--disable-output'] + args
    if openmp:
        argv.append('--openmp')
    app.run(argv)
    shutil.rmtree(out, ignore_errors=True)
    c = counter[0]
    return c.wall, c.cpu, int(app.solver.count), disorder(app)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    p.add_argument('--openmp', action='store_true')
    p.add_argument('--repeat', type=int, default=2)
    p.add_argument('--tf', type=float, default=0.25e-3,
                   help='end time of the quick runs (s)')
    p.add_argument('--uniform', action='store_true',
                   help='also uniform Level 2 (quick)')
    p.add_argument('--run-dir', default=None,
                   help='time --steps steps from a saved state of this run')
    p.add_argument('--state', type=int, default=None,
                   help='iteration of the saved state (default: the last)')
    p.add_argument('--steps', type=int, default=40)
    p.add_argument('--results', default=os.path.join(HERE, 'results'))
    o = p.parse_args(argv)
    if o.repeat < 1 or o.steps < 1 or not o.tf > 0:
        p.error('--repeat and --steps must be >= 1, --tf > 0')
    cases = []
    if o.run_dir:
        from long_run_cost import run_options, saved_states, scene_class
        states = dict(saved_states(o.run_dir))
        it = max(states) if o.state is None else o.state
        if it not in states:
            p.error('--state: no output of iteration %d in %s'
                    % (it, o.run_dir))
        base = run_options(o.run_dir) + ['--restart-file', states[it],
                                          '--max-steps', str(it + o.steps)]
        cls = scene_class('paper' if '--paper' in base else 'tiny')
        for how, extra in HOW.items():
            cases.append(('state %d' % it, how, lambda c=cls: c(
                fname='reorder'), base + extra))
        tag = 'state'
    else:
        runs = {'adaptive Cr=1.2': ['--adaptive', '--level', '2',
                                    '--coarsest-level', '0', '--cr-gas',
                                    '1.2']}
        if o.uniform:
            runs['uniform L2'] = ['--no-adaptive', '--level', '2']
        for r, args in runs.items():
            for how, extra in HOW.items():
                cases.append((r, how, lambda: small_wet()(fname='reorder'),
                              args + ['--tf', str(o.tf)] + extra))
        tag = 'quick'
    work = tempfile.mkdtemp(prefix='reorder_cost_')
    res = {(c[0], c[1]): dict(wall=[], cpu=[]) for c in cases}
    try:
        for run, how, make, args in cases[:2]:        # compile, untimed
            short = list(args)
            if '--max-steps' not in short:
                short += ['--max-steps', '2']
            run_case(make, short, o.openmp, work)
        for rep in range(o.repeat):
            for run, how, make, args in (cases if rep % 2 == 0
                                         else cases[::-1]):
                w, c, steps, dis = run_case(make, args, o.openmp, work)
                r = res[(run, how)]
                r['wall'].append(w)
                r['cpu'].append(c)
                r.update(steps=steps, disorder=dis)
                print('%-16s %-9s pass %d: wall %.2f s, CPU %.2f s, %d '
                      'steps, disorder %s' % (run, how, rep + 1, w, c, steps,
                                              {k: round(v, 3) for k, v in
                                               dis.items()}), flush=True)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    rows = []
    print('\n%-16s %11s %11s %12s %12s' % ('case', 'sorted s', 'as built s',
                                           'wall ratio', 'CPU ratio'))
    for run in dict.fromkeys(c[0] for c in cases):
        a, b = res[(run, 'sorted')], res[(run, 'as built')]
        row = dict(case=run, sorted=a, as_built=b,
                   wall_ratio=min(a['wall']) / min(b['wall']),
                   cpu_ratio=min(a['cpu']) / min(b['cpu']))
        rows.append(row)
        print('%-16s %11.2f %11.2f %12.3f %12.3f' % (
            run, min(a['wall']), min(b['wall']), row['wall_ratio'],
            row['cpu_ratio']))
    out = dict(repeat=o.repeat, openmp=o.openmp, rows=rows,
               machine=machine(), tf=None if o.run_dir else o.tf,
               steps=o.steps if o.run_dir else None)
    os.makedirs(o.results, exist_ok=True)
    fname = os.path.join(o.results, 'reorder_cost_%s_%s.json' % (
        tag, 'openmp' if o.openmp else 'serial'))
    with open(fname, 'w') as fp:
        json.dump(out, fp, indent=1)
    print('wrote', fname)
    return out


if __name__ == '__main__':
    main()
