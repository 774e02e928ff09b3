"""Initial particle layouts shared by the scenes.

A scene describes its fluid by two region functions on points ``(n, 2)``:
``fluid(pts)`` (inside the domain and outside every solid) and
``liquid(pts)`` (the liquid part of it; the rest of the fluid is gas).
:func:`phase_points` fills them with a cell-centred lattice of the finest
spacing, or, for an adaptive phase, with the per-band lattice of
:func:`~pysph_adaptive.adaptivity.adaptive_lattice`, so that no particle
starts outside its band.
"""
import numpy as np

from .adaptivity import adaptive_lattice


def lattice(lo, hi, dx):
    """Cell-centred lattice of spacing ``dx`` filling the box ``[lo, hi]``
    (2D); returns points ``(n, 2)``."""
    nx = max(int(round((hi[0] - lo[0]) / dx)), 1)
    ny = max(int(round((hi[1] - lo[1]) / dx)), 1)
    xs = lo[0] + (np.arange(nx) + 0.5) * dx
    ys = lo[1] + (np.arange(ny) + 0.5) * dx
    x, y = np.meshgrid(xs, ys)
    return np.column_stack([x.ravel(), y.ravel()])


def phase_points(lo, hi, dx, fluid, liquid, specs, box, phases=('liquid',
                                                                'gas')):
    """Points and spacings of each phase.

    Parameters
    ----------
    lo, hi : sequence
        Corners of the box the fluid lies in.
    dx : float
        Finest (uniform) spacing.
    fluid, liquid : callable
        Region functions, see the module docstring.
    specs : dict
        :class:`~pysph_adaptive.adaptivity.AdaptivePhase` per adaptive phase.
    box : Box
        Periodicity, for the distance to the interface.
    phases : tuple
        Phases present.

    Returns
    -------
    layout : dict
        ``{phase: (points, spacing)}``, ``spacing`` a scalar or an array.
    n_uniform : dict
        Particle count per phase at uniform spacing ``dx`` (the reference
        of the relative particle number, Eq. 30).
    """
    pts = lattice(lo, hi, dx)
    pts = pts[fluid(pts)]
    is_liquid = liquid(pts)
    uniform = {'liquid': pts[is_liquid], 'gas': pts[~is_liquid]}
    layout, n_uniform = {}, {}
    for ph in phases:
        n_uniform[ph] = len(uniform[ph])
        spec = specs.get(ph)
        if spec is None:
            layout[ph] = (uniform[ph], dx)
            continue
        other = uniform['gas' if ph == 'liquid' else 'liquid']
        if ph == 'liquid':
            def inside(q):
                return fluid(q) & liquid(q)
        else:
            def inside(q):
                return fluid(q) & ~liquid(q)
        layout[ph] = adaptive_lattice(lo, hi, inside, other, spec, box)
    return layout, n_uniform


def hydrostatic_density(y, surface, rho_ref, c, g, p_above=0.0):
    r"""Density of a fluid at rest under gravity ``g`` (> 0, m/s^2) below a
    free surface at height ``surface`` with pressure ``p_above`` (above
    :math:`p_r`) on it, from the equation of state Eq. (16):
    :math:`\rho = \rho_r + (\rho_r g (y_s - y) + p_{above}) / c^2`."""
    depth = np.maximum(surface - np.asarray(y, float), 0.0)
    return rho_ref + (rho_ref * g * depth + p_above) / c**2
