"""What the neighbour search costs an adaptive run: cell size and NNPS choice.

Usage::

    python benchmarks/nnps_cost.py [--openmp] [--steps 200] [--repeat 2]

PySPH's linked-list search bins every particle into cells of side
``radius_scale * h_max``, the support of the coarsest particle.  In an
adaptive run whose coarsest level has 4 x the finest spacing, a fine
particle then scans 16 x as many candidates as in a uniform fine run.
This script runs, one after another in this invocation, on the wet film
of the accuracy-cost benchmark's quick size (8 x 4 mm, Level 2 = 0.05 mm):

* ``uniform``: uniform Level 2 with the stock cell size;
* ``uniform, cells x F``: the same run with the search cells made ``F``
  times larger (``--cell-factor``, default 4 = the adaptive run's
  h_max / h_min), everything else unchanged;
* ``adaptive, <nnps>``: the adaptive C_r = 1.2 run (Level 2 -> 0) with each
  of PySPH's searches given by ``--nnps`` (default ``ll fine sfc tree
  comp_tree``; ``strat_hash`` and ``esh`` were about 50 x and 2.8 x slower
  than ``ll`` here, so they are left out by default).  ``fine`` is this
  package's search with cells that follow the finest particle
  (``--nnps-cells fine``, the scenes' default; ``pysph_adaptive.nnps``);
  every other case runs with PySPH's own (``--nnps-cells coarsest``).

Each case runs ``--repeat`` times (later passes in reverse order); the
fastest pass counts.  Wall time is the whole ``app.run`` for ``--steps``
steps, compilation excluded by a first untimed run of each case.
Prints a table and writes ``benchmarks/results/nnps_cost_<serial|openmp>.json``.
"""
import argparse
import json
import os
import shutil
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, 'examples'))


def small_wet():
    from pysph_adaptive.scenes.drop_impact_wet import DropImpactWet
    from pysph_adaptive.scenes.drop_impact import D

    class SmallWet(DropImpactWet):
        width = 8 * D
        height = 4 * D
    return SmallWet


class scaled_cells:
    """Within the block, the domain manager's search cells are ``factor``
    times their stock size (ghost strips unchanged)."""

    def __init__(self, factor):
        from pysph_adaptive import domain
        self.cls, self.factor = domain.FastGhostDomainManager, factor

    def __enter__(self):
        self.orig = self.cls.update
        factor, orig = self.factor, self.orig

        def update(manager):
            orig(manager)
            manager.set_cell_size(manager.cell_size * factor)
        self.cls.update = update

    def __exit__(self, *exc):
        self.cls.update = self.orig


def run_case(case, steps, openmp, work):
    label, args, factor = case
    app = small_wet()(fname='nnps')
    out = tempfile.mkdtemp(dir=work)
    argv = ['-d', out, '-q', '--tf', '1', '--max-steps', str(steps),
            '--disable-output', '--no-monitor'] + args
    if openmp:
        argv.append('--openmp')
    if factor != 1:
        with scaled_cells(factor):
            t0 = time.perf_counter()
            app.run(argv)
    else:
        t0 = time.perf_counter()
        app.run(argv)
    wall = time.perf_counter() - t0
    n = sum(app.summary['particles'][p] for p in ('liquid', 'gas'))
    shutil.rmtree(out, ignore_errors=True)
    return wall, n


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    p.add_argument('--openmp', action='store_true')
    p.add_argument('--steps', type=int, default=200)
    p.add_argument('--repeat', type=int, default=2)
    p.add_argument('--cell-factor', type=float, default=4.0)
    p.add_argument('--nnps', nargs='+', default=['ll', 'fine', 'sfc',
                                                  'tree', 'comp_tree'])
    p.add_argument('--results', default=os.path.join(HERE, 'results'))
    o = p.parse_args(argv)
    if o.steps < 1 or o.repeat < 1 or not o.cell_factor >= 1:
        p.error('--steps and --repeat must be >= 1, --cell-factor >= 1')
    stock = ['--nnps-cells', 'coarsest']
    uniform = ['--no-adaptive', '--level', '2'] + stock
    adaptive = ['--adaptive', '--level', '2', '--coarsest-level', '0',
                '--cr-gas', '1.2']
    cases = [('uniform', uniform, 1),
             ('uniform, cells x %g' % o.cell_factor, uniform, o.cell_factor)]
    cases += [('adaptive, %s' % n, adaptive + (
        ['--nnps', 'll', '--nnps-cells', 'fine'] if n == 'fine' else
        ['--nnps', n] + stock), 1) for n in o.nnps]
    work = tempfile.mkdtemp(prefix='nnps_cost_')
    walls = {c[0]: [] for c in cases}
    counts = {}
    try:
        for case in cases:                      # compile, untimed
            run_case(case, 2, o.openmp, work)
        for rep in range(o.repeat):
            for case in (cases if rep % 2 == 0 else cases[::-1]):
                w, n = run_case(case, o.steps, o.openmp, work)
                walls[case[0]].append(w)
                counts[case[0]] = n
                print('%-28s pass %d: %.2f s' % (case[0], rep + 1, w),
                      flush=True)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    best = {k: min(v) for k, v in walls.items()}
    rows = []
    for label, _, _ in cases:
        us = 1e6 * best[label] / (o.steps * counts[label])
        rows.append(dict(case=label, fluid_particles=counts[label],
                         wall_time=best[label], wall_times=walls[label],
                         us_per_particle_step=us))
    base_u = best['uniform']
    base_a = best.get('adaptive, ll', best[cases[2][0]])
    print('\n%-28s %9s %8s %14s %s' % ('case', 'particles', 'wall s',
                                        'us/particle-step', 'ratio'))
    for r in rows:
        ref = base_u if r['case'].startswith('uniform') else base_a
        r['time_vs_reference'] = r['wall_time'] / ref
        print('%-28s %9d %8.2f %14.2f %8.2f' % (
            r['case'], r['fluid_particles'], r['wall_time'],
            r['us_per_particle_step'], r['time_vs_reference']))
    print('(ratio: wall time over uniform for the uniform rows, over '
          "'adaptive, ll' for the adaptive rows)")
    import platform
    import pysph
    res = dict(steps=o.steps, repeat=o.repeat, openmp=o.openmp,
               cell_factor=o.cell_factor, rows=rows,
               machine=dict(cpus=os.cpu_count(), python=platform.
                            python_version(), pysph=pysph.__version__,
                            omp_threads=os.environ.get('OMP_NUM_THREADS')))
    os.makedirs(o.results, exist_ok=True)
    fname = os.path.join(o.results, 'nnps_cost_%s.json' %
                         ('openmp' if o.openmp else 'serial'))
    with open(fname, 'w') as fp:
        json.dump(res, fp, indent=1)
    print('wrote', fname)


if __name__ == '__main__':
    main()
