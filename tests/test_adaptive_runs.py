"""Adaptivity inside running (compiled) scenes."""
import os

import numpy as np
import pytest
from pysph.solver.utils import get_files, load

from pysph_adaptive.adaptivity import TOOL_PARTS
from pysph_adaptive.metrics import grid, liquid_mask, mean_interface_distance
from pysph_adaptive.testing import BoxScene

PHASES = ('liquid', 'gas')


def phase_totals(arrays):
    out = {}
    for ph in PHASES:
        pa = arrays[ph]
        m = pa.get('m')
        out[ph] = (m.sum(), np.sum(m * pa.get('u')), np.sum(m * pa.get('v')))
    return out


def test_static_interface_stops_adapting(run, tmp_path):
    """A flat interface at rest (periodic box, no gravity): after the first
    adaptation the split/merge events die out; mass per phase is exact."""
    app = run(BoxScene(fname='static'), tmp_path, '--periodic', '--nx', 24,
              '--ny', 24, '--dx', 1e-3, '--liquid-fraction', 0.3,
              '--c-liquid', 20, '--c-gas', 30, '--p-ref', 60, '--adaptive',
              '--cr-gas', 1.2, '--coarsen', 2, '--band-every', 20,
              '--max-steps', 400, '--pfreq', 400)
    tool = app.adaptivity_tool()
    steps, events = np.array(tool.event_history).T
    late = events[steps > 200].sum()
    # Measured: 0 events after step 200 (a handful in the first steps).
    assert late <= 2, 'events after step 200: %d' % late
    gas = app.particles[[pa.name for pa in app.particles].index('gas')]
    assert gas.get_number_of_particles(real=True) < app.n_reference['gas']
    files = get_files(str(tmp_path), 'static')
    first, last = (load(f)['arrays'] for f in (files[0], files[-1]))
    for ph in PHASES:
        m0 = first[ph].get('m').sum()
        assert abs(last[ph].get('m').sum() - m0) <= 1e-12 * m0


# The column collapse: liquid column (35 % of the width, 60 % of the
# height) in a closed tank of gas, under gravity.  c_g = 60 m/s with
# p_r = 200 Pa = 0.043 rho_g c_g^2 (as in the hydrostatic tank).  With
# c_g = 30 m/s, p_r = 60 Pa the adaptive run diverges at t = 0.021 s.
COLUMN = ['--liquid-fraction', 0.6, '--column', 0.35, '--gravity', 9.81,
          '--c-liquid', 20, '--c-gas', 60, '--p-ref', 200, '--tf', 0.04,
          '--pfreq', 100000]
FINE = ['--nx', 40, '--ny', 24, '--dx', 2e-3]


def test_column_collapse_adaptive_conserves_and_uses_fewer_particles(
        run, tmp_path):
    # The paper's gamma_m = 0.7 (below the hysteresis default at C_r = 1.2)
    # so that merges happen too.
    app = run(BoxScene(fname='col'), tmp_path, *COLUMN, *FINE, '--adaptive',
              '--cr-gas', 1.2, '--gamma-m', 0.7, '--coarsen', 2,
              '--band-every', 20, '--merge-every', 3)
    tool = app.adaptivity_tool()
    assert tool.n_split + tool.n_merge > 10
    # Merges only on every third step (--merge-every 3), splits on any.
    merge_steps = [s for s, n in tool.merge_history]
    assert len(merge_steps) > 1 and all(s % 3 == 0 for s in merge_steps)
    assert sum(n for s, n in tool.merge_history) == tool.n_merge
    # The timed parts cover the tool's time (the rest: the event record).
    parts = app.summary['adaptivity_times']
    assert set(parts) == set(TOOL_PARTS)
    assert all(parts[k] > 0 for k in ('bands', 'check', 'rebuild'))
    assert parts['split'] > 0 or parts['merge'] > 0
    assert 0.9 * tool.tool_time < sum(parts.values()) <= tool.tool_time
    files = get_files(str(tmp_path), 'col')
    first, last = (load(f)['arrays'] for f in (files[0], files[-1]))
    t0, t1 = phase_totals(first), phase_totals(last)
    for ph in PHASES:
        assert abs(t1[ph][0] - t0[ph][0]) <= 1e-12 * t0[ph][0]
        for name in ('x', 'y', 'u', 'v', 'rho', 'p', 'h'):
            assert np.all(np.isfinite(last[ph].get(name))), (ph, name)
    assert last['gas'].get_number_of_particles() < app.n_reference['gas']
    assert os.path.exists(os.path.join(str(tmp_path), 'results.npz'))
    res = np.load(os.path.join(str(tmp_path), 'results.npz'))
    assert res['RN_gas'].max() < 1.0 and res['RN_liquid'].min() == 1.0


def interface_errors(run, tmp_path, tf):
    """The column collapse to ``tf``: uniform 2 mm (the reference),
    adaptive (gas 2 -> 4 mm, liquid 2 mm) and uniform 4 mm; returns the
    mean interface distances of the adaptive and coarse runs to the
    reference (m) and the particle counts."""
    masks, counts = {}, {}
    column = [a if a != 0.04 else tf for a in COLUMN]
    for label, extra in (('fine', FINE),
                         ('adaptive', FINE + ['--adaptive', '--cr-gas', 1.2,
                                              '--coarsen', 2,
                                              '--band-every', 20]),
                         ('coarse', ['--dx', 4e-3, '--nx', 20, '--ny', 12])):
        out = tmp_path / label
        run(BoxScene(fname=label), out, *column, *extra)
        arrays = load(get_files(str(out), label)[-1])['arrays']
        gx, gy = grid(0, 0.08, 0, 0.048, 0.5e-3)
        masks[label] = liquid_mask(arrays['liquid'], gx, gy)
        counts[label] = sum(arrays[ph].get_number_of_particles()
                            for ph in PHASES)
    err = {k: mean_interface_distance(masks[k], masks['fine'], 0.5e-3)
           for k in ('adaptive', 'coarse')}
    print('mean interface distance: %s; particles %s' % (err, counts))
    return err, counts


def test_adaptive_beats_the_coarser_level(run, tmp_path):
    """To 0.02 s (about 10 s in all): the adaptive interface is closer to
    the fine reference than the next-coarser uniform level's, with fewer
    particles than the reference.  Measured: 0.030 mm against 0.477 mm
    (16 times closer); asserted with a margin of about 3: below 0.1 mm
    and at most a fifth of the coarse level's."""
    err, counts = interface_errors(run, tmp_path, 0.02)
    assert counts['adaptive'] < counts['fine']
    assert err['adaptive'] < 1e-4
    assert err['adaptive'] < 0.2 * err['coarse']


@pytest.mark.slow
def test_adaptive_interface_matches_uniform_fine(run, tmp_path):
    """The same to 0.04 s.  Measured: 0.103 mm against 0.623 mm (6.1
    times closer); asserted with a margin of about 1.5: below 0.15 mm and
    at most a quarter of the coarse level's."""
    err, counts = interface_errors(run, tmp_path, 0.04)
    assert counts['adaptive'] < counts['fine']
    assert err['adaptive'] < 1.5e-4
    assert err['adaptive'] < 0.25 * err['coarse']
