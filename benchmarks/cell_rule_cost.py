"""How the fine-cell search's cell size costs a run: the cost-model rule
against the division rule, side by side.

Usage::

    python benchmarks/cell_rule_cost.py [--size quick|paper] [--openmp]
        [--steps 300] [--repeat 2] [--restart-file FILE] [--uniform]
        [--tag NAME]

``FineCellNNPS`` (``pysph_adaptive/fine_cell_nnps.pyx``) bins the
particles into cells smaller than the coarsest support.  ``--nnps-cell-rule
divide`` divides that support by floor(h_max / h_min) (at most 8), so one
particle with a small h (a split child whose h is below its level's)
shrinks every cell of the run; ``cost`` (the default) takes the size of
least modelled query cost over all particles' h.  The neighbours are the
same either way.

This script runs the wet film's adaptive C_r = 1.2 run (``--size quick``:
the accuracy-cost benchmark's 8 x 4 mm, Level 2 -> 0; ``paper``: 20 x 10
mm, Level 3 -> 1) with each rule, and with ``--uniform`` the finest
uniform level too, for ``--steps`` steps from the start or from
``--restart-file`` (a state of a run made with the same size's options).
The runs of a pass step in turns of ``--interleave`` steps, each in a
process of its own (``accuracy_cost.in_turns``), so that the shared
host's slow spells fall on both rules alike; ``--repeat`` passes, the
fastest counts.  Only the stepping loop is timed.  Prints seconds per
step and the ratio cost / divide per run, and writes
``benchmarks/results/cell_rule_cost_<size>[_<tag>].json``.
"""
import argparse
import json
import os
import shutil
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

from accuracy_cost import _turn_worker, in_turns, machine  # noqa: E402

RULES = ('cost', 'divide')


def runs_for(size, uniform):
    """{label: scene arguments} of the runs timed at ``size``."""
    fine, coarse = (3, 1) if size == 'paper' else (2, 0)
    runs = {'adaptive Cr=1.2': ['--adaptive', '--level', fine,
                                '--coarsest-level', coarse, '--cr-gas', 1.2,
                                '--cr-liquid', 1.0]}
    if uniform:
        runs['uniform L%d' % fine] = ['--no-adaptive', '--level', fine]
    return runs


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    p.add_argument('--size', choices=('quick', 'paper', 'tiny'),
                   default='quick')
    p.add_argument('--openmp', action='store_true')
    p.add_argument('--steps', type=int, default=300)
    p.add_argument('--repeat', type=int, default=2)
    p.add_argument('--interleave', type=int, default=20,
                   help='Steps per turn (>= 1).')
    p.add_argument('--restart-file', default=None,
                   help='Start every run from this output file.')
    p.add_argument('--uniform', action='store_true',
                   help='Also time the finest uniform level.')
    p.add_argument('--tag', default='')
    p.add_argument('--results', default=os.path.join(HERE, 'results'))
    o = p.parse_args(argv)
    if o.steps < 1 or o.repeat < 1 or o.interleave < 1:
        p.error('--steps, --repeat and --interleave must be >= 1')
    if o.restart_file is not None and not os.path.isfile(o.restart_file):
        p.error('--restart-file: no such file %r' % o.restart_file)
    extra = ['--no-monitor']
    first = 0
    if o.restart_file is not None:
        from pysph.solver.utils import load
        # PySPH's --max-steps counts from the run's start.
        first = int(load(o.restart_file)['solver_data']['count'])
        extra += ['--restart-file', os.path.abspath(o.restart_file)]
    extra += ['--max-steps', first + o.steps]
    runs = runs_for(o.size, o.uniform)
    work = tempfile.mkdtemp(prefix='cell_rule_cost_')
    times = {(r, rule): [] for r in runs for rule in RULES}
    steps = {}
    try:
        for rep in range(o.repeat):
            jobs = []
            for r, args in runs.items():
                for rule in (RULES if rep % 2 == 0 else RULES[::-1]):
                    jobs.append(('%s %s' % (r, rule),
                                 [str(a) for a in args + extra] +
                                 ['--nnps-cell-rule', rule],
                                 os.path.join(work, '%s_%s_%d' % (
                                     r.replace(' ', '_').replace('=', ''),
                                     rule, rep))))
            recs = in_turns(_turn_worker, jobs,
                            (('wet', o.size), o.openmp, 10 ** 9,
                             o.interleave), name='cell_rule_cost')
            for r in runs:
                for rule in RULES:
                    rec = recs['%s %s' % (r, rule)]
                    if rec['status'] != 'finished':
                        raise RuntimeError('%s %s: %s' % (r, rule,
                                                          rec['status']))
                    n = rec['steps'] - first
                    times[(r, rule)].append(rec['wall_time'] / n)
                    steps[(r, rule)] = n
                    print('%-18s %-7s pass %d: %.4f s per step'
                          % (r, rule, rep + 1, times[(r, rule)][-1]),
                          flush=True)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    rows = []
    print('\n%-18s %12s %12s %10s' % ('run', 'cost s/step', 'divide s/step',
                                      'ratio'))
    for r in runs:
        a, b = min(times[(r, 'cost')]), min(times[(r, 'divide')])
        rows.append(dict(run=r, cost=a, divide=b, ratio=a / b,
                         steps=steps[(r, 'cost')],
                         cost_times=times[(r, 'cost')],
                         divide_times=times[(r, 'divide')]))
        print('%-18s %12.4f %12.4f %10.3f' % (r, a, b, a / b))
    res = dict(size=o.size, steps=o.steps, repeat=o.repeat,
               interleave=o.interleave, openmp=o.openmp,
               restart_file=(os.path.basename(o.restart_file)
                             if o.restart_file else None),
               rows=rows, machine=machine())
    os.makedirs(o.results, exist_ok=True)
    name = 'cell_rule_cost_%s%s.json' % (o.size, '_' + o.tag if o.tag else '')
    fname = os.path.join(o.results, name)
    with open(fname, 'w') as fp:
        json.dump(res, fp, indent=1)
    print('wrote', fname)


if __name__ == '__main__':
    main()
