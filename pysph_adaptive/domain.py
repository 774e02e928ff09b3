"""PySPH's periodic and mirror domain, with a faster removal and creation
of ghosts.

Before every neighbour search, PySPH's ``CPUDomainManager`` removes the
ghost particles of the previous step and creates new ones.  Its removal
goes through ``ParticleArray.remove_particles``, which indexes a numpy
array at Python speed for every removed particle and every property:
about 85 ns per ghost per property.  With the package's 42 fluid
properties and the wet film's periodic sides and mirror top (a third of the
gas particles have a ghost), that was 4.8 ms per update at 3,200 fluid
particles, as long as the whole evaluation of the equations
(measured in docs/benchmarks.md).

The ghosts are always the last particles of an array: PySPH appends them
after the real ones, and every insertion or removal of ours aligns the
array, which moves the real particles first.  Removing them is then a
truncation of every property array.  :class:`FastGhostDomainManager`
checks that the ghosts are indeed at the end (one vectorised comparison)
and truncates; otherwise it falls back to PySPH's removal.  The result is
the same particles in the same order, bit for bit
(``tests/test_domain.py``).

PySPH's ghost *creation* makes one ``ParticleArray`` per boundary and
array and appends it, a fixed cost of about 1.6 ms per update at the wet
film's quick size whatever the ghost count.
:meth:`FastGhostDomainManager.update` makes the same ghosts in compiled
code (``ghosts.pyx``): one pass per boundary to find them, one row copy
per property (0.46 ms per update at that size, against 1.32 ms for the
numpy version it replaced and about 1.7 ms for PySPH's;
``benchmarks/ghost_cost.py``).
"""
import numpy as np
from pysph.base.nnps import DomainManager
from pysph.base.nnps_base import CPUDomainManager
from pysph.base.particle_array import get_ghost_tag

GHOST = get_ghost_tag()


def remove_trailing_ghosts(pa):
    """Remove the ghost particles of ``pa``: truncate the arrays when the
    ghosts are exactly its last particles, else PySPH's general removal.
    Returns ``True`` if truncated, ``False`` if it fell back, ``None`` if
    there were no ghosts."""
    tag = pa.get_carray('tag').get_npy_array()
    n = len(tag)
    ghost = tag == GHOST
    n_ghost = int(np.count_nonzero(ghost))
    if n_ghost == 0:
        return None
    n_keep = n - n_ghost
    if ghost[n_keep:].all():
        pa.resize(n_keep)
        pa.align_particles()          # recounts the real particles
        return True
    pa.remove_tagged_particles(GHOST)
    return False


class FastGhostDomainManager(CPUDomainManager):
    """``CPUDomainManager`` whose ghost removal truncates the arrays
    (:func:`remove_trailing_ghosts`) and whose ghost creation is
    vectorised (:meth:`update`).  ``fallbacks`` counts the removals that
    found ghosts before a real particle and used PySPH's."""

    fallbacks = 0

    def _remove_ghosts(self):
        for wrapper in self.pa_wrappers:
            if remove_trailing_ghosts(wrapper.pa) is False:
                self.fallbacks += 1

    def _vectorised(self):
        """The cases :meth:`update` handles itself: serial, periodic in x
        and/or y, mirror in y only, every property copied."""
        return (not self.in_parallel and not self.periodic_in_z
                and not self.mirror_in_x and not self.mirror_in_z
                and not (self.periodic_in_y and self.mirror_in_y)
                and all(p is None for p in self.copy_props))

    def update(self):
        """PySPH's ``CPUDomainManager.update`` -- cell size, box-wrap,
        periodic ghosts, then mirror ghosts -- with the ghosts made by numpy
        index copies instead of one ``ParticleArray`` per boundary and
        array.  The ghosts are PySPH's, with the same floating-point
        operations, so their values are the same bit for bit, and so is
        their order except for periodic x with a mirror in y, where PySPH's
        compiled module orders the mirrored periodic ghosts differently
        (``tests/test_domain.py``).  PySPH's own copying costs about 1.6 ms
        per call at the wet film's quick size whatever the ghost count
        (docs/benchmarks.md).  Other configurations go to PySPH's."""
        if not (self.is_periodic or self.is_mirror) or not \
                self._vectorised():
            return CPUDomainManager.update(self)
        self._cell_size_for_binning()
        self._remove_ghosts()
        for wrapper in self.pa_wrappers:
            self._make_ghosts(wrapper.pa)

    def _cell_size_for_binning(self):
        """PySPH's ``_compute_cell_size_for_binning`` (a ``cdef`` method,
        not reachable from here): the kernel radius times the largest h,
        over every particle including the previous ghosts."""
        hs = [w.pa.get_carray('h').get_npy_array() for w in self.pa_wrappers]
        hs = [h for h in hs if len(h)]
        hmax = max(h.max() for h in hs) if hs else -1.0
        hmin = min(h.min() for h in hs) if hs else self.dtype_max
        cell_size = self.radius_scale * hmax
        self.hmin = self.radius_scale * hmin
        if cell_size < 1e-6:
            cell_size = 1.0
        self.set_cell_size(cell_size)

    def wrap(self):
        """Box-wrap the real particles and drop the ghosts, without making
        new ones: the domain update after a step's last stage, whose ghosts
        nothing reads (:meth:`RestartablePECIntegrator.wrap_domain`); the
        next :meth:`update` makes them.  Configurations :meth:`update` does
        not vectorise get PySPH's full update."""
        if not (self.is_periodic or self.is_mirror) or not \
                self._vectorised():
            return CPUDomainManager.update(self)
        self._remove_ghosts()
        for wrapper in self.pa_wrappers:
            self._box_wrap(wrapper.pa)

    def _box_wrap(self, pa):
        """Box-wrap ``pa``'s particles, as PySPH: below the minimum first,
        then above the maximum, on the updated value.  Returns x and y."""
        x = pa.get_carray('x').get_npy_array()
        y = pa.get_carray('y').get_npy_array()
        for on, c, lo, hi, t in ((self.periodic_in_x, x, self.xmin,
                                  self.xmax, self.xtranslate),
                                 (self.periodic_in_y, y, self.ymin,
                                  self.ymax, self.ytranslate)):
            if on:
                c[c < lo] += t
                c[c > hi] -= t
        return x, y

    def _make_ghosts(self, pa):
        """Box-wrap ``pa`` and append its ghosts, found and copied in
        compiled code (``ghosts.pyx``) in PySPH's order."""
        x, y = self._box_wrap(pa)
        gh = _ghosts()
        gx, gy, src, flip = gh.ghost_entries(
            x, y, self.n_layers * self.cell_size,
            bool(self.periodic_in_x), self.xmin, self.xmax, self.xtranslate,
            bool(self.periodic_in_y), self.ymin, self.ymax, self.ytranslate,
            bool(self.mirror_in_y))
        gh.append_ghosts(pa, gx, gy, src, flip, GHOST)


def _ghosts():
    """The compiled ghost module (``ghosts.pyx``)."""
    from .compiled import load_pyx
    return load_pyx('ghosts.pyx', extra_compile_args=['-ffp-contract=off'])


def domain_manager(**kw):
    """A PySPH ``DomainManager`` (same arguments) on the CPU with the fast
    ghost removal of :class:`FastGhostDomainManager`."""
    dm = DomainManager(**kw)
    if isinstance(dm.manager, CPUDomainManager):
        kw.setdefault('backend', dm.backend)
        dm.manager = FastGhostDomainManager(**kw)
    return dm
