"""What the domain update after the corrector costs: remaking the ghosts
against only box-wrapping, side by side.

Usage::

    python benchmarks/wrap_cost.py [--openmp] [--steps 150] [--repeat 3]

PySPH's predict-evaluate-correct integrator remakes the ghosts after both
stages.  The ghosts made after the corrector are read by nothing before
the next predictor remakes them, so this package's integrator only
box-wraps the particles and drops the ghosts there
(``RestartablePECIntegrator.one_timestep``; the runs are bitwise the same,
``tests/test_domain.py``).  This script runs, one after another in this
invocation, on the wet film of the accuracy-cost benchmark's quick size
(8 x 4 mm): uniform Level 2 and the adaptive C_r = 1.2 run (Level 2 -> 0),
each with the box-wrap (``wrap``) and with the ghosts remade
(``remake``, PySPH's way).  Each case runs ``--repeat`` times, later
passes in reverse order, after an untimed compiling run; the fastest pass
counts.  Only the stepping loop is timed (wall and CPU time; the CPU
time is the steadier on a shared host).  Prints the ratios wrap / remake
per run and writes ``benchmarks/results/wrap_cost_<serial|openmp>.json``.
"""
import argparse
import json
import os
import shutil
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)

from accuracy_cost import add_step_counter, machine  # noqa: E402
from nnps_cost import small_wet  # noqa: E402


class remade_ghosts:
    """Within the block the integrator remakes the ghosts after the
    corrector, as PySPH's does."""

    def __enter__(self):
        from pysph_adaptive.integrator import RestartablePECIntegrator
        self.cls = RestartablePECIntegrator
        self.orig = self.cls.wrap_domain
        self.cls.wrap_domain = lambda integrator: integrator.update_domain()

    def __exit__(self, *exc):
        self.cls.wrap_domain = self.orig


def run_case(args, how, steps, openmp, work):
    """One run; returns the stepping loop's wall and CPU time (s)."""
    app = small_wet()(fname='wrap')
    counter = add_step_counter(app)
    out = tempfile.mkdtemp(dir=work)
    argv = ['-d', out, '-q', '--tf', '1', '--max-steps', str(steps),
            '--disable-output', '--no-monitor'] + args
    if openmp:
        argv.append('--openmp')
    if how == 'remake':
        with remade_ghosts():
            app.run(argv)
    else:
        app.run(argv)
    shutil.rmtree(out, ignore_errors=True)
    return counter[0].wall, counter[0].cpu


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    p.add_argument('--openmp', action='store_true')
    p.add_argument('--steps', type=int, default=150)
    p.add_argument('--repeat', type=int, default=3)
    p.add_argument('--results', default=os.path.join(HERE, 'results'))
    o = p.parse_args(argv)
    if o.steps < 1 or o.repeat < 1:
        p.error('--steps and --repeat must be >= 1')
    runs = {'uniform L2': ['--no-adaptive', '--level', '2'],
            'adaptive Cr=1.2': ['--adaptive', '--level', '2',
                                '--coarsest-level', '0', '--cr-gas', '1.2']}
    cases = [(r, how) for r in runs for how in ('wrap', 'remake')]
    work = tempfile.mkdtemp(prefix='wrap_cost_')
    walls = {c: [] for c in cases}
    cpus = {c: [] for c in cases}
    try:
        for r, how in cases:                    # compile, untimed
            run_case(runs[r], how, 2, o.openmp, work)
        for rep in range(o.repeat):
            for r, how in (cases if rep % 2 == 0 else cases[::-1]):
                w, c = run_case(runs[r], how, o.steps, o.openmp, work)
                walls[(r, how)].append(w)
                cpus[(r, how)].append(c)
                print('%-16s %-7s pass %d: wall %.2f s, CPU %.2f s'
                      % (r, how, rep + 1, w, c), flush=True)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    rows = []
    print('\n%-16s %10s %10s %12s %12s' % ('run', 'wrap s', 'remake s',
                                           'wall ratio', 'CPU ratio'))
    for r in runs:
        a, b = min(walls[(r, 'wrap')]), min(walls[(r, 'remake')])
        ca, cb = min(cpus[(r, 'wrap')]), min(cpus[(r, 'remake')])
        rows.append(dict(run=r, wrap=a, remake=b, ratio=a / b,
                         cpu_wrap=ca, cpu_remake=cb, cpu_ratio=ca / cb,
                         wrap_times=walls[(r, 'wrap')],
                         remake_times=walls[(r, 'remake')],
                         wrap_cpu=cpus[(r, 'wrap')],
                         remake_cpu=cpus[(r, 'remake')]))
        print('%-16s %10.2f %10.2f %12.3f %12.3f' % (r, a, b, a / b,
                                                     ca / cb))
    res = dict(steps=o.steps, repeat=o.repeat, openmp=o.openmp, rows=rows,
               machine=machine())
    os.makedirs(o.results, exist_ok=True)
    fname = os.path.join(o.results, 'wrap_cost_%s.json' %
                         ('openmp' if o.openmp else 'serial'))
    with open(fname, 'w') as fp:
        json.dump(res, fp, indent=1)
    print('wrote', fname)


if __name__ == '__main__':
    main()
