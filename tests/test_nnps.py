"""The fine-cell neighbour search returns PySPH's neighbours."""
import numpy as np
import pytest
from cyarray.carray import UIntArray
from pysph.base.nnps import DomainManager, LinkedListNNPS
from pysph.base.utils import get_particle_array
from pysph.solver.utils import get_files, load

from pysph_adaptive.nnps import fine_cell_nnps_class


def _arrays(seed, n=3000):
    """Three arrays in a 1 x 0.5 box: one with h 0.01 on the left half and
    0.04 on the right (a 4:1 spacing jump, +-10 %), one with h in
    [0.02, 0.04], and a sparse one, h 0.01, in a strip along the bottom
    and a patch at the top right (most cells empty of it: the search's
    skip of empty blocks and columns)."""
    rng = np.random.default_rng(seed)
    x, y = rng.random(n), 0.5 * rng.random(n)
    h = np.where(x < 0.5, 0.01, 0.04) * (1 + 0.1 * rng.random(n))
    a = get_particle_array(name='a', x=x, y=y, h=h)
    m = n // 2
    b = get_particle_array(name='b', x=rng.random(m), y=0.5 * rng.random(m),
                           h=0.02 + 0.02 * rng.random(m))
    k = n // 10
    cx = np.concatenate([rng.random(k), 0.8 + 0.1 * rng.random(k // 4)])
    cy = np.concatenate([0.03 * rng.random(k),
                         0.4 + 0.05 * rng.random(k // 4)])
    c = get_particle_array(name='c', x=cx, y=cy, h=np.full(len(cx), 0.01))
    return [a, b, c]


def _neighbours(nnps, arrays):
    out = {}
    nb = UIntArray()
    for s in range(len(arrays)):
        for d in range(len(arrays)):
            for i in range(arrays[d].get_number_of_particles()):
                nnps.get_nearest_particles(s, d, i, nb)
                out[s, d, i] = sorted(nb.get_npy_array().tolist())
    return out


@pytest.mark.parametrize('rule', ['cost', 'divide'])
@pytest.mark.parametrize('periodic', [False, True], ids=['box', 'periodic'])
def test_fine_cells_find_the_linked_list_neighbours(periodic, rule):
    arrays = _arrays(1)
    kw = dict(xmin=0, xmax=1, ymin=0, ymax=0.5, periodic_in_x=True)

    def search(cls, **extra):
        dm = DomainManager(**kw) if periodic else None
        return cls(dim=2, particles=arrays, radius_scale=2.0, domain=dm,
                   **extra)
    ll = search(LinkedListNNPS)
    ref = _neighbours(ll, arrays)
    fine = search(fine_cell_nnps_class(), cell_rule=rule)
    if rule == 'divide':
        # 0.044 / 0.01 -> the coarse cell is divided 4 times per side.
        assert fine.divisions == 4
        assert fine.n_cells > 10 * ll.n_cells
    else:
        assert ll.cell_size / 8 <= fine.cell_size < ll.cell_size
        assert fine.n_cells > 3 * ll.n_cells
    got = _neighbours(fine, arrays)
    assert got == ref
    assert sum(len(v) for v in got.values()) > 10 * len(got)
    # A second update without a domain update keeps the cells.
    cells = fine.cell_size
    fine.update()
    assert fine.cell_size == cells and _neighbours(fine, arrays) == ref


@pytest.mark.parametrize('fraction', [1.0, 0.61, 0.37, 0.2, 0.13])
def test_any_cell_size_finds_the_linked_list_neighbours(fraction):
    """The cell size only changes the cost: cells of any fraction of the
    coarsest support (not a whole division of it) give PySPH's
    neighbours."""
    arrays = _arrays(2)
    ll = LinkedListNNPS(dim=2, particles=arrays, radius_scale=2.0)
    fine = fine_cell_nnps_class()(dim=2, particles=arrays, radius_scale=2.0,
                                  fixed_cell=fraction * ll.cell_size)
    assert fine.cell_size == pytest.approx(fraction * ll.cell_size)
    assert _neighbours(fine, arrays) == _neighbours(ll, arrays)


def _model_cost(h, cell, visit=8.0, h_over_dx=1.5, rs=2.0):
    """The query-cost model of fine_cell_nnps.pyx (``_histogram_cost``),
    summed over particles of smoothing lengths ``h`` (exact h, no
    histogram)."""
    blk = 2 * np.ceil(rs * h / cell) + 1
    return (blk ** 2 * (visit + (cell * h_over_dx / h) ** 2)).sum()


def test_cost_rule_picks_a_cheap_cell_and_ignores_outliers():
    """The cost rule's cell is within 3 % of the modelled cost of the best
    of a fine sweep of sizes (its histogram rounds h up to bin edges), is
    cheaper than PySPH's cell by the model, and a few particles with a
    small h (split children below their level's h) leave it where it was,
    where the division rule shrinks every cell."""
    arrays = _arrays(3)
    h = np.concatenate([pa.h for pa in arrays])
    coarse = 2.0 * h.max()
    fine = fine_cell_nnps_class()(dim=2, particles=arrays, radius_scale=2.0)
    sweep = np.linspace(coarse / 8, coarse, 2000)
    best = min(_model_cost(h, c) for c in sweep)
    got = _model_cost(h, fine.cell_size)
    assert got <= 1.03 * best
    assert got < 0.9 * _model_cost(h, coarse)
    cell = fine.cell_size
    # Five particles with 0.4 times the smallest h.
    arrays[0].h[:5] = 0.4 * h.min()
    kept = fine_cell_nnps_class()(dim=2, particles=arrays, radius_scale=2.0)
    assert kept.cell_size == pytest.approx(cell, rel=0.05)
    shrunk = fine_cell_nnps_class()(dim=2, particles=arrays,
                                    radius_scale=2.0, cell_rule='divide')
    assert shrunk.cell_size < 0.6 * cell
    assert _neighbours(kept, arrays) == _neighbours(shrunk, arrays)


def test_cost_rule_follows_a_changing_h():
    """After the particles' h grows by half, a domain update gives cells
    half as large again (a new choice: the h range moved by more than the
    allowed drift), with PySPH's neighbours."""
    arrays = _arrays(4)
    dm = DomainManager(xmin=0, xmax=1, ymin=0, ymax=0.5, periodic_in_x=True)
    fine = fine_cell_nnps_class()(dim=2, particles=arrays, radius_scale=2.0,
                                  domain=dm)
    cell = fine.cell_size
    for pa in arrays:
        pa.h[:] *= 1.5
    dm.update()
    fine.update()
    assert fine.cell_size == pytest.approx(1.5 * cell, rel=0.02)
    ll = LinkedListNNPS(dim=2, particles=arrays, radius_scale=2.0,
                        domain=DomainManager(xmin=0, xmax=1, ymin=0,
                                             ymax=0.5, periodic_in_x=True))
    assert _neighbours(fine, arrays) == _neighbours(ll, arrays)


def test_cell_rule_is_checked():
    with pytest.raises(ValueError, match='cell_rule'):
        fine_cell_nnps_class()(dim=2, particles=_arrays(1)[:1],
                               radius_scale=2.0, cell_rule='fastest')


def test_uniform_h_keeps_pysph_cells():
    pa = get_particle_array(name='a', x=np.linspace(0, 1, 50),
                            y=np.zeros(50), h=np.full(50, 0.03))
    ll = LinkedListNNPS(dim=2, particles=[pa], radius_scale=2.0)
    fine = fine_cell_nnps_class()(dim=2, particles=[pa], radius_scale=2.0)
    assert fine.divisions == 1 and fine.cell_size == ll.cell_size
    assert _neighbours(fine, [pa]) == _neighbours(ll, [pa])


@pytest.mark.parametrize('openmp', [[], ['--openmp']], ids=['serial',
                                                            'openmp'])
def test_adaptive_run_is_bitwise_the_same_with_either_search(run, tmp_path,
                                                             openmp):
    """With neighbours sorted by gid (PySPH's --sort-gids) the two searches
    give the same neighbour order, so an adaptive run is bitwise equal;
    also when the fine-cell run uses OpenMP (each particle's sum is still
    in one thread, in the same order)."""
    from pysph_adaptive.scenes.drop_impact_wet import D, DropImpactWet

    class SmallWet(DropImpactWet):
        width = 8 * D
        height = 4 * D
    last = {}
    for cells in ('coarsest', 'fine'):
        out = tmp_path / cells
        app = run(SmallWet(fname='w'), out, '--adaptive', '--level', 2,
                  '--coarsest-level', 0, '--cr-gas', 1.2, '--tf', 1,
                  '--max-steps', 20, '--pfreq', 20, '--no-monitor',
                  '--sort-gids', '--nnps-cells', cells,
                  *(openmp if cells == 'fine' else []))
        kind = type(app.nnps).__name__
        assert kind == ('FineCellNNPS' if cells == 'fine' else
                        'LinkedListNNPS')
        last[cells] = load(get_files(str(out), 'w')[-1])['arrays']
    for ph in ('liquid', 'gas'):
        a, b = last['coarsest'][ph], last['fine'][ph]
        for prop in ('x', 'y', 'u', 'v', 'rho', 'h'):
            assert np.array_equal(a.get(prop), b.get(prop)), (ph, prop)


@pytest.mark.parametrize('seed,squash', [(1, 1.0), (2, 1.0), (3, 0.08)])
def test_window_maximum_is_the_brute_force_one(seed, squash):
    """The largest h within R cells of each cell (the bound on a query's
    reach) equals a brute-force maximum filter of the cells' largest h,
    for every array (R = 1 and 4: lines of several blocks of 2R + 1 cells,
    clipped at both ends; with ``squash`` < 1 the box is a strip whose
    columns are shorter than one window)."""
    from scipy.ndimage import maximum_filter
    arrays = _arrays(seed)
    for pa in arrays:
        pa.y[:] *= squash
    # The division rule's cells: the smallest, so that R reaches 4.
    fine = fine_cell_nnps_class()(dim=2, particles=arrays, radius_scale=2.0,
                                  cell_rule='divide')
    ncx, ncy = fine.ncells_per_dim.get(0), fine.ncells_per_dim.get(1)
    reaches = []
    for i, pa in enumerate(arrays):
        hm = fine.cell_hmaxs[i].get_npy_array().reshape(ncy, ncx)
        R = int(np.ceil(2.0 * pa.h.max() / fine.cell_size))
        want = maximum_filter(hm, size=2 * R + 1, mode='constant', cval=0.0)
        got = fine.window_hmaxs[i].get_npy_array().reshape(ncy, ncx)
        reaches.append(R)
        assert hm.max() > 0
        assert np.array_equal(got, want), i
    assert min(reaches) == 1 and max(reaches) >= 4
    if squash < 1:
        assert ncy < 2 * max(reaches) + 1


def test_shepard_filter_with_fine_cells_is_pysph_s():
    """The Shepard filter's evaluator with the fine-cell search gives the
    densities of PySPH's linked list (to round-off: the same neighbours,
    in another order), on a gas with a 4:1 spacing jump and disordered
    positions and densities, which the filter changes."""
    from pysph_adaptive.scene import default_gas
    from pysph_adaptive.scheme import make_fluid
    from pysph_adaptive.tools import ShepardReinitialisation
    fine_cls = fine_cell_nnps_class()
    rho = {}
    for name, factory in (('ll', None), ('fine', fine_cls)):
        rng = np.random.default_rng(7)
        fx, fy = np.mgrid[0.005:0.5:0.01, 0.005:0.5:0.01]
        cx, cy = np.mgrid[0.52:1.0:0.04, 0.02:0.5:0.04]
        x = np.concatenate([fx.ravel(), cx.ravel()])
        y = np.concatenate([fy.ravel(), cy.ravel()])
        dx = np.concatenate([np.full(fx.size, 0.01), np.full(cx.size, 0.04)])
        x += 0.2 * dx * rng.uniform(-1, 1, len(x))
        y += 0.2 * dx * rng.uniform(-1, 1, len(x))
        pa = make_fluid('gas', x, y, dx, default_gas(100.0))
        pa.rho[:] *= 1 + 0.05 * rng.uniform(-1, 1, len(x))
        tool = ShepardReinitialisation([pa], ['gas'], 2, every=1,
                                       nnps_factory=factory)
        want_cls = fine_cls if factory else LinkedListNNPS
        assert type(tool._evaluator().nnps) is want_cls
        rho0 = pa.rho.copy()
        tool.apply()
        assert np.abs(pa.rho / rho0 - 1).max() > 1e-3
        rho[name] = pa.rho.copy()
    assert np.allclose(rho['fine'], rho['ll'], rtol=1e-13, atol=0)


@pytest.mark.parametrize('rule', ['cost', 'divide'])
def test_cell_rule_option_reaches_both_searches(run, tmp_path, rule):
    """``--nnps-cell-rule`` sets the rule of the run's search and of the
    Shepard filter's."""
    from pysph_adaptive.scheme import _shepard_nnps_factory
    from pysph_adaptive.testing import BoxScene
    app = run(BoxScene(fname='b'), tmp_path, '--adaptive', '--coarsen', 2,
              '--tf', 1, '--max-steps', 2, '--no-monitor',
              '--nnps-cell-rule', rule)
    assert app.nnps.cell_rule == rule
    assert _shepard_nnps_factory(app).keywords['cell_rule'] == rule


def test_bad_cell_rule_option_is_refused(run, tmp_path, capsys):
    from pysph_adaptive.testing import BoxScene
    with pytest.raises(SystemExit):
        run(BoxScene(fname='b'), tmp_path, '--nnps-cell-rule', 'fastest')
    assert '--nnps-cell-rule' in capsys.readouterr().err
