"""SpatialReorder: particles sorted in memory by their place in space,
every property moved together, the run unchanged but for round-off."""
import numpy as np
from pysph.base.utils import get_particle_array
from pysph.solver.utils import get_files, load

from pysph_adaptive.testing import BoxScene
from pysph_adaptive.tools import SpatialReorder, cell_order


def test_cell_order_sorts_rows_of_cells_stably():
    rng = np.random.default_rng(3)
    x, y = rng.uniform(0, 1, 500), rng.uniform(0, 1, 500)
    order = cell_order(x, y, 0.1)
    cx = np.floor((x - x.min()) / 0.1)[order]
    cy = np.floor((y - y.min()) / 0.1)[order]
    key = cy * 100 + cx
    assert np.all(np.diff(key) >= 0)
    # stable: inside a cell the original order is kept
    same = np.diff(key) == 0
    assert np.all(np.diff(order)[same] > 0)
    assert len(cell_order(x[:0], y[:0], 0.1)) == 0


def _scrambled_array(n=400, seed=1):
    rng = np.random.default_rng(seed)
    x, y = rng.uniform(0, 0.02, n), rng.uniform(0, 0.01, n)
    pa = get_particle_array(name='gas', x=x, y=y, h=np.full(n, 5e-4),
                            m=rng.uniform(1, 2, n), u=rng.normal(size=n),
                            rho=rng.uniform(1, 2, n))
    pa.add_property('uid', type='int', data=np.arange(n))
    return pa


def test_reorder_moves_every_property_together_in_place():
    pa = _scrambled_array()
    before = {p: pa.get(p).copy() for p in ('x', 'y', 'm', 'u', 'rho', 'uid')}
    buffers = {p: pa.get_carray(p).get_npy_array().ctypes.data
               for p in pa.properties}
    tool = SpatialReorder([pa], ['gas'], every=1)
    moved = tool.apply()
    assert moved > 300
    uid = pa.get('uid')
    for p, v in before.items():           # the same particle, moved whole
        assert np.array_equal(pa.get(p), v[uid]), p
    x, y = pa.get('x'), pa.get('y')
    key = (np.floor((y - y.min()) / 1e-3) * 1e6 +
           np.floor((x - x.min()) / 1e-3))
    assert np.all(np.diff(key) >= 0)      # now in cell order
    # in place: the compiled code's pointers stay valid
    assert buffers == {p: pa.get_carray(p).get_npy_array().ctypes.data
                       for p in pa.properties}
    assert tool.apply() == 0              # sorted stays sorted


STATIC = ['--periodic', '--nx', 24, '--ny', 24, '--dx', 1e-3,
          '--liquid-fraction', 0.3, '--c-liquid', 20, '--c-gas', 30,
          '--p-ref', 60, '--adaptive', '--cr-gas', 1.2, '--gamma-m', 0.7,
          '--coarsen', 2, '--band-every', 20, '--tf', 1, '--max-steps', 120,
          '--pfreq', 120]


def test_run_with_reorders_is_the_run_without_but_for_round_off(run,
                                                                 tmp_path):
    runs = {}
    for every in (0, 7):
        app = run(BoxScene(fname='r%d' % every), tmp_path / str(every),
                  *STATIC, '--reorder-every', every)
        runs[every] = (app, load(get_files(str(tmp_path / str(every)),
                                           'r%d' % every)[-1]))
    tool = next(t for t in runs[7][0].tools if isinstance(t, SpatialReorder))
    assert tool.calls == 18 and tool.moved > 0
    assert not any(isinstance(t, SpatialReorder) for t in runs[0][0].tools)
    ad = runs[0][0].adaptivity_tool()
    assert ad.n_merge > 0      # particles removed from inside the arrays
    a, b = runs[0][1]['arrays'], runs[7][1]['arrays']
    for ph in ('liquid', 'gas'):
        ia, ib = np.argsort(a[ph].get('uid')), np.argsort(b[ph].get('uid'))
        assert np.array_equal(a[ph].get('uid')[ia], b[ph].get('uid')[ib])
        # split and merge conserve mass per particle exactly either way
        assert np.array_equal(a[ph].get('m')[ia], b[ph].get('m')[ib])
        for prop in ('x', 'y', 'u', 'v', 'rho', 'm', 'h'):
            va, vb = a[ph].get(prop)[ia], b[ph].get(prop)[ib]
            scale = np.abs(va).max()
            # Measured, largest difference / scale: x, y, rho, h <= 9e-14;
            # u, v <= 4.4e-11 (speeds of a fluid at rest, small scale).
            assert np.allclose(va, vb, rtol=0, atol=1e-9 * scale), prop
        # and the order differs: the reordered run really was reordered
        assert not np.array_equal(a[ph].get('uid'), b[ph].get('uid'))
