"""The fast ghost removal of :mod:`pysph_adaptive.domain` gives PySPH's
result, bit for bit."""
import numpy as np
from pysph.base.nnps import DomainManager, LinkedListNNPS
from pysph.solver.utils import get_files, load

from pysph_adaptive import domain, testing
from pysph_adaptive.domain import GHOST, remove_trailing_ghosts
from pysph_adaptive.scheme import make_fluid
from pysph_adaptive.scene import default_gas
from pysph_adaptive.testing import BoxScene


def _arrays_with_ghosts(seed=0):
    rng = np.random.default_rng(seed)
    x, y = rng.uniform(0, 1, (2, 300))
    pa = make_fluid('gas', x, y, 0.05, default_gas(100.0))
    pa.u[:] = rng.normal(size=300)
    dm = DomainManager(xmin=0, xmax=1, ymin=0, ymax=1, periodic_in_x=True,
                       mirror_in_y=True)
    LinkedListNNPS(dim=2, particles=[pa], radius_scale=2.0, domain=dm)
    dm.update()
    assert pa.get_number_of_particles() > pa.get_number_of_particles(
        real=True)
    return pa


def _same(a, b):
    assert a.get_number_of_particles() == b.get_number_of_particles()
    assert a.get_number_of_particles(real=True) == \
        b.get_number_of_particles(real=True)
    for name in a.properties:
        assert np.array_equal(a.get(name, only_real_particles=False),
                              b.get(name, only_real_particles=False)), name


def test_truncation_equals_pysph_removal():
    pa, ref = _arrays_with_ghosts(), _arrays_with_ghosts()
    _same(pa, ref)
    ref.remove_tagged_particles(GHOST)
    assert remove_trailing_ghosts(pa) is True
    _same(pa, ref)
    assert remove_trailing_ghosts(pa) is None           # nothing left


def test_ghost_before_a_real_particle_falls_back():
    pa, ref = _arrays_with_ghosts(1), _arrays_with_ghosts(1)
    pa.tag[3] = ref.tag[3] = GHOST     # not at the end: must fall back
    ref.remove_tagged_particles(GHOST)
    assert remove_trailing_ghosts(pa) is False
    _same(pa, ref)


STATIC = ['--periodic', '--nx', 16, '--ny', 16, '--dx', 1e-3,
          '--liquid-fraction', 0.5, '--column', 0.5, '--shake', 0.1,
          '--c-liquid', 20, '--c-gas', 60, '--p-ref', 200, '--adaptive',
          '--cr-gas', 1.2, '--coarsen', 2, '--band-every', 10,
          '--max-steps', 200, '--pfreq', 200]


def test_adaptive_periodic_run_is_unchanged(run, tmp_path, monkeypatch):
    """A periodic run with splits and merges: the same particles, bitwise,
    with PySPH's ghost removal and with the truncation."""
    fast = run(BoxScene(fname='fast'), tmp_path / 'fast', *STATIC)
    assert isinstance(fast.domain.manager, domain.FastGhostDomainManager)
    assert fast.domain.manager.fallbacks == 0
    assert fast.adaptivity_tool().n_split + fast.adaptivity_tool().n_merge > 0
    monkeypatch.setattr(testing, 'domain_manager', DomainManager)
    stock = run(BoxScene(fname='stock'), tmp_path / 'stock', *STATIC)
    assert not isinstance(stock.domain.manager,
                          domain.FastGhostDomainManager)
    a = load(get_files(str(tmp_path / 'fast'), 'fast')[-1])['arrays']
    b = load(get_files(str(tmp_path / 'stock'), 'stock')[-1])['arrays']
    for name in ('liquid', 'gas'):
        _same(a[name], b[name])
