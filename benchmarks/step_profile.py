"""Where a time step's time goes: uniform against adaptive, per part.

Usage::

    python benchmarks/step_profile.py [--openmp] [--steps 200]

Runs, one after another in this invocation, the wet film of the
accuracy-cost benchmark's quick size (8 x 4 mm) from its initial state:
uniform Level 2 and the adaptive C_r = 1.2 run (Level 2 -> 0), each for
``--steps`` steps with PySPH's ``--profile``, and reads the
``profile_info.csv`` each writes.  Prints, per run, milliseconds per step
for the equations (``acceleration_eval``), the domain update (ghosts),
the neighbour-search update, the post-step tools (adaptivity, Shepard
filter, monitor) and the rest of the stepping loop; and the ratio of
uniform to adaptive per part beside the ratio of their particle counts.
A part whose ratio is below the particle ratio costs the adaptive run
more per particle: that is where its efficiency (docs/accuracy_cost.md)
is lost.  Writes ``benchmarks/results/step_profile_<serial|openmp>.json``.
"""
import argparse
import csv
import json
import os
import shutil
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

from accuracy_cost import add_step_counter, machine  # noqa: E402
from nnps_cost import small_wet  # noqa: E402

#: The parts of a step, as PySPH's profile names them (level 0 entries).
PARTS = (('equations', 'acceleration_eval_0'),
         ('domain update', 'Integrator.update_domain'),
         ('neighbour search', 'nnps.update'),
         ('post-step tools', 'Solver.post_step_callback'))

RUNS = {'uniform L2': ['--no-adaptive', '--level', '2'],
        'adaptive Cr=1.2': ['--adaptive', '--level', '2',
                            '--coarsest-level', '0', '--cr-gas', '1.2']}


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


def profile_run(args, steps, openmp, work):
    """One profiled run; returns (ms per step per part, fluid particles)."""
    from compyle.profile import get_profile_info
    get_profile_info().clear()        # PySPH's profile adds up over runs
    app = small_wet()(fname='prof')
    counter = add_step_counter(app)
    out = tempfile.mkdtemp(dir=work)
    argv = ['-d', out, '-q', '--tf', '1', '--max-steps', str(steps),
            '--disable-output', '--profile'] + args
    if openmp:
        argv.append('--openmp')
    app.run(argv)
    ms = parts_per_step(out, counter[0].wall, steps)
    n = counter[0].particle_steps / float(steps)
    shutil.rmtree(out, ignore_errors=True)
    return ms, n


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    p.add_argument('--openmp', action='store_true')
    p.add_argument('--steps', type=int, default=200)
    p.add_argument('--results', default=os.path.join(HERE, 'results'))
    o = p.parse_args(argv)
    if o.steps < 1:
        p.error('--steps must be >= 1')
    work = tempfile.mkdtemp(prefix='step_profile_')
    res = {}
    try:
        for label, args in RUNS.items():
            profile_run(args, 2, o.openmp, work)      # compile, untimed
        for label, args in RUNS.items():
            ms, n = profile_run(args, o.steps, o.openmp, work)
            res[label] = dict(ms_per_step=ms, fluid_particles=n)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    u, a = res['uniform L2'], res['adaptive Cr=1.2']
    ratio_n = u['fluid_particles'] / a['fluid_particles']
    print('\n%-20s %12s %14s %16s' % ('ms per step', 'uniform L2',
                                      'adaptive 1.2', 'uniform/adaptive'))
    for part in list(u['ms_per_step']):
        x, y = u['ms_per_step'][part], a['ms_per_step'][part]
        print('%-20s %12.2f %14.2f %16.2f' % (part, x, y,
                                              x / y if y > 0 else 0.0))
    print('%-20s %12.0f %14.0f %16.2f' % ('fluid particles',
                                          u['fluid_particles'],
                                          a['fluid_particles'], ratio_n))
    out = dict(steps=o.steps, openmp=o.openmp, runs=res,
               particle_ratio=ratio_n, machine=machine(),
               when=time.strftime('%Y-%m-%d'))
    os.makedirs(o.results, exist_ok=True)
    fname = os.path.join(o.results, 'step_profile_%s.json' %
                         ('openmp' if o.openmp else 'serial'))
    with open(fname, 'w') as fp:
        json.dump(out, fp, indent=1)
    print('wrote', fname)
    return out


if __name__ == '__main__':
    main()
