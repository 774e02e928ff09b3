"""PySPH's periodic and mirror domain, with a faster removal of ghosts.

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
    (:func:`remove_trailing_ghosts`).  ``fallbacks`` counts the removals
    that found ghosts before a real particle and used PySPH's."""

    fallbacks = 0

    def _remove_ghosts(self):
        for wrapper in self.pa_wrappers:
            if remove_trailing_ghosts(wrapper.pa) is False:
                self.fallbacks += 1


def domain_manager(**kw):
    """A PySPH ``DomainManager`` (same arguments) on the CPU with the fast
    ghost removal of :class:`FastGhostDomainManager`."""
    dm = DomainManager(**kw)
    if isinstance(dm.manager, CPUDomainManager):
        kw.setdefault('backend', dm.backend)
        dm.manager = FastGhostDomainManager(**kw)
    return dm
