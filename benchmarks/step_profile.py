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
import os
import sys
import shutil
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))

from pysph_adaptive.benchmarking import (add_step_counter,
                                         parts_per_step, small_wet,
                                         write_results)

RUNS = {'uniform L2': ['--no-adaptive', '--level', '2'],
        'adaptive Cr=1.2': ['--adaptive', '--level', '2',
                            '--coarsest-level', '0', '--cr-gas', '1.2']}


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
               particle_ratio=ratio_n)
    os.makedirs(o.results, exist_ok=True)
    fname = os.path.join(o.results, 'step_profile_%s.json' %
                         ('openmp' if o.openmp else 'serial'))
    write_results(fname, out, ['benchmarks/step_profile.py'] +
                  list(argv if argv is not None else sys.argv[1:]))
    print('wrote', fname)
    return out


if __name__ == '__main__':
    main()
