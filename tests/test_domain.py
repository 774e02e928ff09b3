"""The fast ghost removal and creation of :mod:`pysph_adaptive.domain`
give PySPH's result, bit for bit."""
import numpy as np
import pytest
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
    fast, a, b = _fast_and_stock(run, tmp_path, monkeypatch, testing,
                                 BoxScene, STATIC)
    assert fast.domain.manager.fallbacks == 0
    assert fast.adaptivity_tool().n_split + fast.adaptivity_tool().n_merge > 0
    for name in ('liquid', 'gas'):
        _same(a[name], b[name])


def _fast_and_stock(run, tmp_path, monkeypatch, module, cls, args):
    """Run ``cls`` with this package's domain manager and again with
    PySPH's (patched into ``module``); returns the first app and both
    runs' last arrays."""
    fast = run(cls(fname='w'), tmp_path / 'fast', *args)
    assert isinstance(fast.domain.manager, domain.FastGhostDomainManager)
    monkeypatch.setattr(module, 'domain_manager', DomainManager)
    stock = run(cls(fname='w'), tmp_path / 'stock', *args)
    assert not isinstance(stock.domain.manager,
                          domain.FastGhostDomainManager)
    last = [load(get_files(str(tmp_path / d), 'w')[-1])['arrays']
            for d in ('fast', 'stock')]
    return fast, last[0], last[1]


CONFIGS = [dict(periodic_in_x=True), dict(periodic_in_y=True),
           dict(periodic_in_x=True, periodic_in_y=True),
           dict(mirror_in_y=True), dict(mirror_in_x=True),
           dict(periodic_in_x=True, mirror_in_y=True)]


def _ghosted(manager_cls, seed, **kw):
    """400 gas particles, some outside the box, h varying 2:1, after three
    domain updates with moves in between."""
    rng = np.random.default_rng(seed)
    x, y = rng.uniform(-0.02, 1.02, (2, 400))
    pa = make_fluid('gas', x, y, 0.05, default_gas(100.0))
    pa.u[:], pa.v[:] = rng.normal(size=(2, 400))
    pa.h[:] *= 1 + rng.random(400)
    dm = DomainManager(xmin=0, xmax=1, ymin=0, ymax=1, **kw)
    dm.manager = manager_cls(xmin=0, xmax=1, ymin=0, ymax=1,
                             backend=dm.backend, **kw)
    LinkedListNNPS(dim=2, particles=[pa], radius_scale=2.0, domain=dm)
    for _ in range(3):
        pa.x[:pa.num_real_particles] += 0.03
        pa.y[:pa.num_real_particles] -= 0.02
        dm.update()
    return pa


@pytest.mark.parametrize('kw', CONFIGS, ids=[
    '+'.join(sorted(c)) for c in CONFIGS])
def test_vectorised_ghosts_are_pysph_ghosts(kw):
    """The same real particles (box-wrapped) and the same ghosts, bit for
    bit and in PySPH's order.  Periodic in x with a mirror in y (the drop
    scenes): the same ghost rows, but PySPH's compiled module orders the
    mirrored periodic ghosts differently, so the rows are compared as
    sets.  Mirror in x is not vectorised and falls back to PySPH."""
    from pysph.base.nnps_base import CPUDomainManager
    ref = _ghosted(CPUDomainManager, 4, **kw)
    pa = _ghosted(domain.FastGhostDomainManager, 4, **kw)
    assert pa.get_number_of_particles() > 1.5 * pa.num_real_particles
    if not ('periodic_in_x' in kw and 'mirror_in_y' in kw):
        _same(pa, ref)
        return
    assert pa.num_real_particles == ref.num_real_particles
    names = sorted(pa.properties)
    n = pa.num_real_particles

    def rows(a):
        m = np.stack([a.get(p, only_real_particles=False).astype(float)
                      for p in names], axis=1)
        g = m[n:]
        return m[:n], g[np.lexsort(g.T[::-1])]
    (ra, ga), (rb, gb) = rows(pa), rows(ref)
    assert np.array_equal(ra, rb) and np.array_equal(ga, gb)


def test_wet_film_run_is_unchanged_by_the_vectorised_ghosts(run, tmp_path,
                                                             monkeypatch):
    """Periodic sides and a mirror top: with neighbours sorted by gid (so
    that the ghosts' order does not matter) an adaptive run is bitwise the
    run with PySPH's domain manager."""
    import pysph_adaptive.scenes.drop_impact as drop
    from pysph_adaptive.scenes.drop_impact_wet import D, DropImpactWet

    class SmallWet(DropImpactWet):
        width = 8 * D
        height = 4 * D
    args = ['--adaptive', '--level', 2, '--coarsest-level', 0, '--cr-gas',
            1.2, '--tf', 1, '--max-steps', 60, '--pfreq', 60, '--no-monitor',
            '--sort-gids']
    _, a, b = _fast_and_stock(run, tmp_path, monkeypatch, drop, SmallWet,
                              args)
    for name in ('liquid', 'gas'):
        for prop in ('x', 'y', 'u', 'v', 'rho', 'h', 'm'):
            assert np.array_equal(a[name].get(prop), b[name].get(prop)), \
                (name, prop)


def test_wet_film_run_is_unchanged_by_the_lazy_wrap(run, tmp_path,
                                                    monkeypatch):
    """After the corrector the integrator only box-wraps and drops the
    ghosts (the next predictor's update makes them): the run is bitwise
    the run that remakes them after both stages, with the neighbours in
    their unsorted order, through splits and the Shepard filter -- and it
    makes the ghosts about half as often."""
    from pysph_adaptive.scenes.drop_impact_wet import D, DropImpactWet
    from pysph_adaptive.integrator import RestartablePECIntegrator

    class SmallWet(DropImpactWet):
        width = 8 * D
        height = 4 * D
    args = ['--adaptive', '--level', 2, '--coarsest-level', 0, '--cr-gas',
            1.1, '--tf', 1, '--max-steps', 60, '--pfreq', 60, '--no-monitor']
    updates = []
    orig = domain.FastGhostDomainManager.update

    def counted(self):
        updates[-1] += 1
        return orig(self)
    monkeypatch.setattr(domain.FastGhostDomainManager, 'update', counted)
    out = {}
    for how in ('lazy', 'eager'):
        if how == 'eager':
            monkeypatch.setattr(RestartablePECIntegrator, 'wrap_domain',
                                lambda self: self.update_domain())
        updates.append(0)
        app = run(SmallWet(fname='w'), tmp_path / how, *args)
        out[how] = load(get_files(str(tmp_path / how), 'w')[-1])['arrays']
    assert app.adaptivity_tool().n_split > 0
    lazy, eager = updates
    assert eager >= 120 and lazy < 0.6 * eager
    for name in ('liquid', 'gas'):
        _same(out['lazy'][name], out['eager'][name])
