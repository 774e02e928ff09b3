"""How much multi-rate stepping by resolution level could save, from a run's own saved states.

Usage::

    python benchmarks/multirate_bound.py RUN_DIR [--samples 6] [--max-bin 3] [--periodic-x W]

Multi-rate (individual, block) time stepping gives every fluid particle
the step its own stable limit allows, rounded down to dt_0 2^b with dt_0
the smallest limit of all (bin b = 0 steps every sub-step, bin b every
2^b-th), with the time-step limiter of Saitoh & Makino (2009, ApJ 697,
L99) so that no particle's bin exceeds its neighbours' by more than one.
A pair of particles has to be evaluated when the finer of the two
steps, that is 2^-min(b_i, b_j) of the sub-steps; with the pair's
impulse applied to both alike, momentum stays conserved.  This script
does not step anything: it reads the per-particle limits the run wrote
(``dt_adapt``, :class:`~pysph_adaptive.equations.TimeStepLimit`) at
``--samples`` saved states spread evenly over the run and reports, for
each, what the uniform step (every pair at every sub-step) costs over
what multi-rate stepping would cost:

* ``pair_bound``: in pair evaluations (fluid-fluid pairs at the finer
  particle's rate, fluid-solid pairs at the fluid particle's);
* ``query_bound``: in neighbour queries (a destination is queried when
  any of its pairs is due).

Both are upper bounds on the speed-up of the force evaluation: they leave
out the cost of the bookkeeping, of the neighbour-search update and the
domain update (each sub-step), of the tools, and any loss of accuracy; a
step, of which the force evaluation is a part (PySPH's ``--profile``),
gains less than ``pair_bound``.  Neighbours are pairs closer than 2 max(h_i, h_j), the
support the neighbour search of the scheme uses.  ``--periodic-x W``
wraps x with period W (the drop scenes: 0.02 m).  The result, with the
commit and the command, goes to
``benchmarks/results/multirate_bound_<tag>.json``.
"""
import argparse
import os
import sys

import numpy as np

from pysph_adaptive.benchmarking import write_results

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def load_state(fname):
    """Positions (x, y, z; z = 0 in 2D), h, per-particle dt limits and the
    time of one saved state.  Fluid arrays carry ``dt_adapt``; solids,
    which do not step, get an infinite limit."""
    from pysph.solver.utils import load
    data = load(fname)
    xs, hs, dts = [], [], []
    for pa in data['arrays'].values():
        n = pa.get_number_of_particles()
        xs.append(np.column_stack([pa.get(a) for a in 'xyz']))
        hs.append(pa.get('h'))
        dts.append(pa.get('dt_adapt') if 'dt_adapt' in pa.properties
                   else np.full(n, np.inf))
    return (np.vstack(xs), np.concatenate(hs), np.concatenate(dts),
            float(data['solver_data']['t']))


def neighbour_pairs(pts, h, period_x=None):
    """Unordered pairs (i, j) closer than 2 max(h_i, h_j)."""
    from scipy.spatial import cKDTree
    q = pts - pts.min(axis=0)
    box = None
    if period_x:
        q[:, 0] = np.mod(pts[:, 0], period_x)
        box = np.r_[period_x, q[:, 1:].max(axis=0) + 4 * h.max() + 1.0]
    tree = cKDTree(q, boxsize=box)
    pairs = tree.query_pairs(2.0 * h.max(), output_type='ndarray')
    d = q[pairs[:, 0]] - q[pairs[:, 1]]
    if period_x:
        d[:, 0] -= period_x * np.round(d[:, 0] / period_x)
    r = np.sqrt(np.sum(d * d, axis=1))
    keep = r < 2.0 * np.maximum(h[pairs[:, 0]], h[pairs[:, 1]])
    return pairs[keep]


def bins(dt, pairs, max_bin):
    """Bins b = floor(log2(dt / dt_0)) of the fluid particles, at most
    ``max_bin``, limited to one above the smallest neighbour's
    (Saitoh & Makino); solids get ``max_bin`` (they do not step)."""
    fluid = np.isfinite(dt)
    b = np.full(len(dt), max_bin, dtype=int)
    b[fluid] = np.clip(np.floor(np.log2(dt[fluid] / dt[fluid].min())),
                       0, max_bin).astype(int)
    ff = pairs[fluid[pairs[:, 0]] & fluid[pairs[:, 1]]]
    while True:
        lim = b.copy()
        np.minimum.at(lim, ff[:, 0], b[ff[:, 1]] + 1)
        np.minimum.at(lim, ff[:, 1], b[ff[:, 0]] + 1)
        lim = np.minimum(lim, b)
        if np.array_equal(lim, b):
            return b, fluid
        b = lim


def bound(pts, h, dt, max_bin, period_x=None):
    """The pair and query bounds of one state, and the bins' sizes."""
    pairs = neighbour_pairs(pts, h, period_x)
    b, fluid = bins(dt, pairs, max_bin)
    fi, fj = fluid[pairs[:, 0]], fluid[pairs[:, 1]]
    ff = pairs[fi & fj]
    fs = np.r_[pairs[fi & ~fj, 0], pairs[~fi & fj, 1]]
    rate_ff = 2.0 ** -np.minimum(b[ff[:, 0]], b[ff[:, 1]])
    rate_fs = 2.0 ** -b[fs]
    # both directions of a fluid-fluid pair, one of a fluid-solid pair
    uniform = 2 * len(ff) + len(fs)
    multirate = 2 * rate_ff.sum() + rate_fs.sum()
    nb = b.copy()   # a destination's finest bin over its pairs
    np.minimum.at(nb, ff[:, 0], b[ff[:, 1]])
    np.minimum.at(nb, ff[:, 1], b[ff[:, 0]])
    queries = 2.0 ** -nb[fluid]
    return dict(pair_bound=float(uniform / multirate),
                query_bound=float(fluid.sum() / queries.sum()),
                fluid_particles=int(fluid.sum()),
                bin_sizes=np.bincount(b[fluid], minlength=max_bin + 1
                                      ).tolist(),
                dt0=float(dt[fluid].min()),
                dt_max=float(dt[fluid].max()))


def saved_files(run_dir, samples):
    from pysph.solver.utils import get_files
    files = [f for f in get_files(run_dir) if f.endswith('.hdf5')]
    if not files:
        raise SystemExit('multirate_bound: no .hdf5 output in %s' % run_dir)
    idx = np.unique(np.linspace(0, len(files) - 1, samples).round()
                    .astype(int))
    return [files[k] for k in idx]


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    p.add_argument('run_dir')
    p.add_argument('--samples', type=int, default=6)
    p.add_argument('--max-bin', type=int, default=3,
                   help='Largest bin: the coarsest step is dt_0 2^max-bin '
                   '(default %(default)s).')
    p.add_argument('--periodic-x', type=float, default=None,
                   help='Period of x, m (the drop scenes: 0.02).')
    p.add_argument('--tag', default=None)
    o = p.parse_args(argv)
    if o.samples < 1 or o.max_bin < 0:
        p.error('--samples must be >= 1 and --max-bin >= 0')
    if o.periodic_x is not None and not o.periodic_x > 0:
        p.error('--periodic-x must be > 0 m, got %r' % o.periodic_x)
    states = []
    for fname in saved_files(o.run_dir, o.samples):
        pts, h, dt, t = load_state(fname)
        if not np.all(dt[np.isfinite(dt)] > 0):
            print('%s: no time-step limits yet (the initial state), skipped'
                  % os.path.basename(fname))
            continue
        res = bound(pts, h, dt, o.max_bin, o.periodic_x)
        res.update(file=os.path.basename(fname), t=t)
        states.append(res)
        print('t = %.4g s: %d fluid particles, bins %s, pair bound %.2f, '
              'query bound %.2f' % (t, res['fluid_particles'],
                                    res['bin_sizes'], res['pair_bound'],
                                    res['query_bound']), flush=True)
    tag = o.tag or os.path.basename(os.path.normpath(o.run_dir))
    out = os.path.join(ROOT, 'benchmarks', 'results',
                       'multirate_bound_%s.json' % tag)
    # the run's directory is this machine's business: RUN_DIR and its name
    args = [('RUN_DIR' if a == o.run_dir else a) for a in (
        argv if argv is not None else sys.argv[1:])]
    write_results(out, dict(max_bin=o.max_bin, states=states,
                            run_dir_name=os.path.basename(
                                os.path.normpath(o.run_dir))),
                  argv=['benchmarks/multirate_bound.py'] + args)
    print('multirate_bound: wrote', out)


if __name__ == '__main__':
    main()
