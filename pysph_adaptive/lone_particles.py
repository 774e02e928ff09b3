r"""Lone gas particles: one-particle bubbles absorbed into the gas (not in
Yang & Kong).

A drop that meets a wall or a liquid surface traps the air cushion under
it; the thinning film of air can leave single gas particles inside the
liquid.  A bubble of one particle has no gas around it to carry its
pressure: its density follows the continuity equation of Eq. (11) while
the much heavier liquid around it sets its motion, and in the drop
scenes it was compressed until it stopped the run (at 0.025 mm, the dry
wall at 0.112 ms and the wet film at 1.23 ms with the liquid shifted at
A_l = 0.1: a 7.8-fold compression of one particle, whose pressure, 6
times the liquid's around it, did not expand it).  Physically such a
bubble is below the resolution; what matters is that the gas's mass and
momentum stay where they belong.

:class:`LoneParticleAbsorption` looks every ``every`` steps for particles
of a phase with no particle of the same phase within their kernel support
2h, nor within two of their own spacings (:func:`lone_particles`: a
particle whose h has shrunk beside a fine wall is not a bubble), and
merges each into the nearest particle of that phase that is not lone
itself (:func:`absorb`).  The receiver keeps
its position and density: the lone particle's mass joins it at the
receiver's density (its volume grows by ``m_lone / rho_receiver``, its
h by the d-th root of the mass ratio), and the velocity is mass-weighted.
So the phase's mass and linear momentum are exact, as in a merge (Eq.
22); the centre of mass moves by the lone particle's mass times the
distance, which is that of a bubble rising to the nearest gas.  Where the
phase adapts, the heavier receiver is split at the next split pass
(Eq. 21) if it exceeds its band's mass.
"""
import time

import numpy as np
from scipy.spatial import cKDTree
from pysph.solver.tools import Tool

from .adaptivity import LENGTH_PROPS, POSITION_PROPS
from .domain import remove_trailing_ghosts
from .scene import _check


def lone_particles(points, h, box=None, spacing=None):
    """Indices of the particles (rows of ``points``, (n, dim)) whose
    nearest other particle lies farther than their support radius ``2 h``
    -- and, given their own ``spacing`` (the d-th root of m/rho), farther
    than two of it.  The second condition keeps a particle whose h has
    shrunk below its spacing (a coarse particle beside a fine wall, whose
    raw neighbour count fills with wall: docs/parameters.md) from being
    taken for a bubble while its neighbours sit one spacing away.
    ``box``: an :class:`~pysph_adaptive.adaptivity.Box` for periodic
    sides (minimum image)."""
    points = np.asarray(points, float)
    if len(points) < 2:
        return np.zeros(0, int)
    if box is not None:
        (p,), boxsize = box.trees_coords(points)
    else:
        p, boxsize = points, None
    reach = 2.0 * np.asarray(h, float)
    if spacing is not None:
        reach = np.maximum(reach, 2.0 * np.asarray(spacing, float))
    d, _ = cKDTree(p, boxsize=boxsize).query(
        p, k=2, distance_upper_bound=float(reach.max()) * (1 + 1e-12))
    return np.flatnonzero(d[:, 1] > reach)


def receivers(points, lone, box=None):
    """For each index in ``lone``, the nearest particle of ``points`` that
    is not itself in ``lone``; ``-1`` where every particle is lone."""
    points = np.asarray(points, float)
    lone = np.asarray(lone, int)
    others = np.setdiff1d(np.arange(len(points)), lone)
    if len(lone) == 0 or len(others) == 0:
        return np.full(len(lone), -1, int)
    if box is not None:
        (p,), boxsize = box.trees_coords(points)
    else:
        p, boxsize = points, None
    _, j = cKDTree(p[others], boxsize=boxsize).query(p[lone], k=1)
    return others[j]


def absorb(props, lone, into, dim):
    r"""Merge particle ``lone[i]`` into ``into[i]`` in place on ``props``
    (the caller removes the ``lone`` rows); several lone particles may go
    into one receiver.

    .. math:: m_r' = m_r + \sum m_l, \quad
              \mathbf{u}_r' = (m_r \mathbf{u}_r + \sum m_l \mathbf{u}_l)
              / m_r', \quad \rho_r' = \rho_r, \quad
              h_r' = h_r (m_r'/m_r)^{1/d}

    Mass and linear momentum of the phase are conserved to round-off; the
    receiver's position, density and other properties are its own.
    """
    lone = np.asarray(lone, int)
    into = np.asarray(into, int)
    _check(len(lone) == len(into), "absorb: lone and into differ in length")
    _check(not np.isin(into, lone).any(),
           "absorb: a receiver is itself being absorbed")
    if len(lone) == 0:
        return
    m = props['m']
    m_add = np.zeros(len(m))
    np.add.at(m_add, into, m[lone])
    r = np.unique(into)
    m_new = m[r] + m_add[r]
    for c in ('u', 'v', 'w')[:dim]:
        mom = np.zeros(len(m))
        np.add.at(mom, into, m[lone] * props[c][lone])
        props[c][r] = (m[r] * props[c][r] + mom[r]) / m_new
    for c in LENGTH_PROPS:
        if c in props:
            props[c][r] *= (m_new / m[r]) ** (1.0 / dim)
    m[r] = m_new


class LoneParticleAbsorption(Tool):
    """Post-step tool: every ``every`` steps, absorb the lone particles of
    each array in ``phases`` (:func:`lone_particles`, :func:`absorb`) and
    rebuild the neighbour search if any were.  Records the number
    absorbed per phase (``n_absorbed``), the mass they carried
    (``mass_absorbed``) and the tool's wall time (``tool_time``)."""

    def __init__(self, app, phases, dim, box, every=20):
        _check(int(every) == every and every >= 1,
               "lone-gas-every: the interval must be an integer >= 1 "
               "(0 turns the tool off), got %r" % (every,))
        self.app = app
        self.dim = dim
        self.box = box
        self.every = int(every)
        self.arrays = [pa for pa in app.particles if pa.name in phases]
        self.n_absorbed = dict.fromkeys((pa.name for pa in self.arrays), 0)
        self.mass_absorbed = dict.fromkeys(self.n_absorbed, 0.0)
        self.history = []               # (step, t, phase, uids)
        self.tool_time = 0.0

    def _points(self, pa, n):
        return np.column_stack([pa.get(c)[:n]
                                for c in POSITION_PROPS[:self.dim]])

    def apply(self, step=0, t=0.0):
        """Absorb the lone particles now; returns how many."""
        total = 0
        for pa in self.arrays:
            n = pa.get_number_of_particles(real=True)
            pts = self._points(pa, n)
            spacing = (pa.get('m')[:n] / pa.get('rho')[:n]) ** (
                1.0 / self.dim)
            lone = lone_particles(pts, pa.get('h')[:n], self.box, spacing)
            if not len(lone):
                continue
            into = receivers(pts, lone, self.box)
            ok = into >= 0
            lone, into = lone[ok], into[ok]
            if not len(lone):
                continue
            remove_trailing_ghosts(pa)
            props = {k: pa.get_carray(k).get_npy_array()
                     for k in pa.properties}
            self.history.append((int(step), float(t), pa.name,
                                 props['uid'][lone].tolist()))
            self.mass_absorbed[pa.name] += float(props['m'][lone].sum())
            absorb(props, lone, into, self.dim)
            pa.remove_particles(lone)
            self.n_absorbed[pa.name] += len(lone)
            total += len(lone)
        if total:
            nnps = getattr(self.app, 'nnps', None)
            if nnps is not None:
                nnps.update_domain()
                nnps.update()
        return total

    def summary(self, solver):
        """``(dict, text)`` for the run's summary."""
        n = sum(self.n_absorbed.values())
        return (dict(lone_absorbed=dict(self.n_absorbed),
                     lone_mass_absorbed=dict(self.mass_absorbed),
                     lone_tool_time=self.tool_time),
                ', %d lone gas particles absorbed' % n)

    def post_step(self, solver):
        step = solver.count + 1
        if step % self.every == 0:
            t0 = time.perf_counter()
            self.apply(step, solver.t + solver.dt)
            self.tool_time += time.perf_counter() - t0
