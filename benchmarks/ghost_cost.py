"""What making the ghosts costs: PySPH's domain update against this package's compiled one, side by side.

Usage::

    python benchmarks/ghost_cost.py [--calls 200] [--repeat 3] [--paper]

Builds the wet film's state after one step (periodic sides, mirror top;
the accuracy-cost benchmark's quick domain with the adaptive C_r = 1.2
run, Level 2 -> 0, or ``--paper``: the paper's domain, Level 3 -> 1) and
times ``--calls`` domain updates (ghost removal and creation) with
PySPH's ``CPUDomainManager.update`` and with
``pysph_adaptive.domain.FastGhostDomainManager.update``, alternating,
``--repeat`` times; the fastest block of each counts.  Both make the same
ghosts (``tests/test_domain.py``).  Prints ms per update and the ratio and
writes ``benchmarks/results/ghost_cost_<quick|paper>.json``.
"""
import argparse
import json
import os
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(ROOT, 'examples'))


def wet_state(size):
    """The adaptive wet film after one step; returns the application."""
    from accuracy_cost import wet_scene
    scene = wet_scene('paper' if size == 'paper' else 'quick')
    levels = (3, 1) if size == 'paper' else (2, 0)
    app = scene['cls'](fname='ghosts')
    out = tempfile.mkdtemp(prefix='ghost_cost_')
    app.run(['-d', out, '-q', '--tf', '1', '--max-steps', '1',
             '--disable-output', '--no-monitor', '--adaptive', '--level',
             str(levels[0]), '--coarsest-level', str(levels[1]),
             '--cr-gas', '1.2'])
    return app


def main(argv=None):
    from pysph.base.nnps_base import CPUDomainManager
    p = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    p.add_argument('--calls', type=int, default=200)
    p.add_argument('--repeat', type=int, default=3)
    p.add_argument('--paper', action='store_true')
    p.add_argument('--results', default=os.path.join(HERE, 'results'))
    o = p.parse_args(argv)
    if o.calls < 1 or o.repeat < 1:
        p.error('--calls and --repeat must be >= 1')
    size = 'paper' if o.paper else 'quick'
    app = wet_state(size)
    manager = app.domain.manager
    ways = {'pysph': lambda: CPUDomainManager.update(manager),
            'compiled': manager.update}
    best = {k: float('inf') for k in ways}
    for rep in range(o.repeat):
        for name in (list(ways) if rep % 2 == 0 else list(ways)[::-1]):
            ways[name]()
            t0 = time.perf_counter()
            for _ in range(o.calls):
                ways[name]()
            best[name] = min(best[name], (time.perf_counter() - t0)
                             / o.calls)
    counts = {pa.name: [pa.num_real_particles, pa.get_number_of_particles()
                        - pa.num_real_particles] for pa in app.particles}
    res = dict(size=size, calls=o.calls, repeat=o.repeat,
               ms_per_update={k: 1e3 * v for k, v in best.items()},
               ratio=best['pysph'] / best['compiled'],
               real_and_ghost_particles=counts)
    print('real, ghost particles per array:', counts)
    for k, v in best.items():
        print('%-11s %.3f ms per update' % (k, 1e3 * v))
    print('PySPH / compiled: %.2f' % res['ratio'])
    os.makedirs(o.results, exist_ok=True)
    fname = os.path.join(o.results, 'ghost_cost_%s.json' % size)
    with open(fname, 'w') as fp:
        json.dump(res, fp, indent=1)
    print('wrote', fname)
    return res


if __name__ == '__main__':
    main()
