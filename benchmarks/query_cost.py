"""What one neighbour query costs, uniform against adaptive, per third of gas.

Usage::

    python benchmarks/query_cost.py [--repeat 5]

Builds, in this invocation, the quick wet film (8 x 4 mm) after its first
step, uniform Level 2 and adaptive C_r = 1.2 (Level 2 -> 0), and times the
gas-from-gas neighbour queries of the fine-cell search
(``pysph_adaptive/fine_cell_nnps.pyx``) in compiled code (PySPH's
``NeighborCache.find_all_neighbors``, one thread), separately for the
finest, middle and coarsest third of the gas by h (h / h_min below 1.3,
1.3-2.5, above 2.5; the thirds are copied into arrays of their own, which
query the whole gas).  Each figure is the fastest of ``--repeat`` sweeps.
Prints nanoseconds per query and neighbours per query, and writes
``benchmarks/results/query_cost_serial.json``.

The per-query cost is what the equations pay on top of their pair terms:
PySPH queries the neighbours of every particle, for every source array,
in every force evaluation (``docs/benchmarks.md``, "Neighbour search").
"""
import argparse
import json
import os
import shutil
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

from accuracy_cost import machine  # noqa: E402
from nnps_cost import small_wet  # noqa: E402

#: The thirds of the gas, by h / h_min.
THIRDS = (('finest', 0.0, 1.3), ('middle', 1.3, 2.5), ('coarsest', 2.5, 1e9))

STATES = {'uniform L2': ['--no-adaptive', '--level', '2'],
          'adaptive Cr=1.2': ['--adaptive', '--level', '2',
                              '--coarsest-level', '0', '--cr-gas', '1.2']}


def state(args, work):
    """The particle arrays and domain of the quick wet film after one
    step with ``args``."""
    app = small_wet()(fname='q')
    app.run(['-d', tempfile.mkdtemp(dir=work), '-q', '--tf', '1',
             '--max-steps', '1', '--disable-output', '--no-monitor'] + args)
    return app


def time_thirds(app, repeat):
    """{third: (ns per query, neighbours per query, queries)} for the gas
    from the gas, with the fine-cell search."""
    from pysph.base.nnps_base import NeighborCache
    from pysph.base.utils import get_particle_array
    from pysph_adaptive.nnps import fine_cell_nnps_class
    gas = [pa for pa in app.particles if pa.name == 'gas'][0]
    n = gas.get_number_of_particles(real=True)
    x, y, h = gas.x[:n], gas.y[:n], gas.h[:n]
    parts = list(app.particles)
    rows = []
    for name, lo, hi in THIRDS:
        sel = (h >= lo * h.min()) & (h < hi * h.min())
        if sel.any():
            parts.append(get_particle_array(name='q_' + name, x=x[sel],
                                            y=y[sel], h=h[sel]))
            rows.append(name)
    nnps = fine_cell_nnps_class()(
        dim=2, particles=parts, radius_scale=app.solver.kernel.radius_scale,
        domain=app.domain)
    nnps.update()
    src = [pa.name for pa in parts].index('gas')
    out = {}
    for k, name in enumerate(rows):
        dst = len(app.particles) + k
        cache = NeighborCache(nnps, dst, src)
        nnps.set_context(src, dst)
        best = float('inf')
        for r in range(repeat):
            cache.update()
            t0 = time.perf_counter()
            cache.find_all_neighbors()
            best = min(best, time.perf_counter() - t0)
        m = parts[dst].get_number_of_particles()
        found = _found(nnps, src, dst, m)
        out[name] = dict(ns_per_query=1e9 * best / m,
                         neighbours_per_query=found / m, queries=int(m))
    return out


def _found(nnps, src, dst, m):
    """Neighbours found over all ``m`` queries (through PySPH's API)."""
    from cyarray.carray import UIntArray
    nb = UIntArray()
    total = 0
    for i in range(m):
        nnps.get_nearest_particles(src, dst, i, nb)
        total += nb.length
    return total


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    p.add_argument('--repeat', type=int, default=5)
    p.add_argument('--results', default=os.path.join(HERE, 'results'))
    o = p.parse_args(argv)
    if o.repeat < 1:
        p.error('--repeat must be >= 1')
    from pysph.base.nnps_base import (get_number_of_threads,
                                      set_number_of_threads)
    threads = get_number_of_threads()
    set_number_of_threads(1)
    work = tempfile.mkdtemp(prefix='query_cost_')
    rows = []
    try:
        _run(o, work, rows)
    finally:
        set_number_of_threads(threads)
        shutil.rmtree(work, ignore_errors=True)
    os.makedirs(o.results, exist_ok=True)
    path = os.path.join(o.results, 'query_cost_serial.json')
    with open(path, 'w') as fp:
        json.dump(dict(rows=rows, repeat=o.repeat, machine=machine(),
                       threads=1, when=time.strftime('%Y-%m-%d')), fp,
                  indent=1)
    print('wrote', path)
    return rows


def _run(o, work, rows):
    for label, args in STATES.items():
        app = state(args, work)
        res = time_thirds(app, o.repeat)
        rows.append(dict(state=label, thirds=res))
        print('%-16s ' % label + '  '.join(
            '%s: %.0f ns, %.1f nbrs (%d)' % (
                k, v['ns_per_query'], v['neighbours_per_query'],
                v['queries']) for k, v in res.items()), flush=True)


if __name__ == '__main__':
    main()
