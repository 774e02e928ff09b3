"""Initial particle layouts shared by the scenes.

A scene describes its fluid by two region functions on points ``(n, dim)``:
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
    (2D or 3D, from the length of ``lo``); returns points ``(n, dim)``."""
    n = [max(int(round((b - a) / dx)), 1) for a, b in zip(lo, hi)]
    axes = [a + (np.arange(k) + 0.5) * dx for a, k in zip(lo, n)]
    if len(axes) == 2:
        x, y = np.meshgrid(*axes)
        return np.column_stack([x.ravel(), y.ravel()])
    grid = np.meshgrid(*axes, indexing='ij')
    return np.column_stack([g.ravel() for g in grid])


def phase_points(lo, hi, dx, fluid, liquid, specs, box, phases=('liquid',
                                                                'gas'),
                 parity_axes=()):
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
    parity_axes : tuple
        Axes along which every band's lattice keeps the finest lattice's
        column count modulo 2 (``adaptive_lattice``).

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
        layout[ph] = adaptive_lattice(lo, hi, inside, other, spec, box,
                                      dim=len(lo), parity_axes=parity_axes)
    return layout, n_uniform


def hydrostatic_density(y, surface, rho_ref, c, g, p_above=0.0):
    r"""Density of a fluid at rest under gravity ``g`` (> 0, m/s^2) below a
    free surface at height ``surface`` with pressure ``p_above`` (above
    :math:`p_r`) on it, from the equation of state Eq. (16):
    :math:`\rho = \rho_r + (\rho_r g (y_s - y) + p_{above}) / c^2`."""
    depth = np.maximum(surface - np.asarray(y, float), 0.0)
    return rho_ref + (rho_ref * g * depth + p_above) / c**2


def tank_walls(lo, hi, dx, dx_far=None, fine_layers=4, thickness=None,
               top=True):
    """Solid frame around the box ``[lo, hi]`` (2D or 3D, y up): points
    and spacings.

    The ``fine_layers`` layers next to the fluid have the fluid's finest
    spacing ``dx``; further out, up to ``thickness`` (default: the kernel
    support 3 ``dx_far`` of the coarsest fluid spacing ``dx_far``), the
    spacing is ``dx_far``, so coarse fluid particles near a wall still see
    a full kernel support of solid without a fine lattice that thick.
    ``top=False`` leaves the top open.
    """
    dx_far = dx if dx_far is None else max(dx_far, dx)
    t_fine = fine_layers * dx
    thickness = max(thickness if thickness is not None else 3 * dx_far,
                    t_fine)
    lo = np.asarray(lo, float)
    hi = np.asarray(hi, float)
    up = np.ones(len(lo))
    up[1] = 1.0 if top else 0.0
    side = np.arange(len(lo)) != 1

    def frame(inner_lo, inner_hi, outer_lo, outer_hi, ds):
        pts = lattice(outer_lo, outer_hi, ds)
        inside = np.all((pts > inner_lo) & (pts < inner_hi), axis=1)
        if not top:
            inside |= (pts[:, 1] > inner_lo[1]) & np.all(
                (pts[:, side] > inner_lo[side]) &
                (pts[:, side] < inner_hi[side]), axis=1)
        return pts[~inside]

    fine = frame(lo, hi, lo - t_fine, hi + t_fine * up, dx)
    pts, ds = [fine], [np.full(len(fine), dx)]
    if thickness > t_fine + 1e-12 * thickness:
        # outer lattice aligned to the fine frame's outer edge
        n = int(np.ceil((thickness - t_fine) / dx_far))
        t_out = t_fine + n * dx_far
        coarse = frame(lo - t_fine, hi + t_fine * up,
                       lo - t_out, hi + t_out * up, dx_far)
        pts.append(coarse)
        ds.append(np.full(len(coarse), dx_far))
    return np.concatenate(pts), np.concatenate(ds)


def disk(centre, radius, dx):
    """Points filling a disk on concentric rings of spacing ``dx`` (a
    smooth solid surface); returns points ``(n, 2)``."""
    pts = []
    r = radius - 0.5 * dx
    while r > 0.25 * dx:
        n = max(int(round(2 * np.pi * r / dx)), 1)
        a = 2 * np.pi * (np.arange(n) + 0.5) / n
        pts.append(np.column_stack([centre[0] + r * np.cos(a),
                                    centre[1] + r * np.sin(a)]))
        r -= dx
    if r > -0.25 * dx:
        pts.append(np.array([centre], float))
    return np.concatenate(pts)


def relax_lattice(arrays, fluids, solids, kernel, dim=2, iterations=200,
                  coeff=0.1, max_fraction=0.05, h_update=()):
    r"""Even out the seams of a per-band lattice before the run starts.

    Where two band lattices of :func:`phase_points` meet, the particles'
    volumes do not tile space: :math:`\sum_j V_j \nabla_i \bar W_{ij}` is
    far from zero there.  The pressure term of Eq. (12) sums
    :math:`p_i + p_j` against that gradient, so in a liquid at rest under
    a hydrostatic gauge pressure every seam pushes its particles with an
    acceleration of order :math:`2 (p - p_b) / (\rho h)` -- many times
    gravity -- and the whole tank rings at its acoustic period from the
    first step.

    This moves the fluid particles of ``fluids`` down the gradient of the
    particle concentration (both phases and the ``solids`` counted as
    filled space, the sum of
    :class:`~pysph_adaptive.equations.ShiftConcentrationGradient`), a
    shift :math:`\delta\mathbf r_i = -A\, h_i^2 \nabla C_i` with
    :math:`|\delta\mathbf r_i| \le f_{max} h_i` per pass, ``iterations``
    passes.  Mass and velocity are untouched (h too, unless ``h_update``
    is given); the caller sets the densities.  Solids stay put.  It is
    :class:`~pysph_adaptive.equations.ParticleShift` with :math:`A h^2`
    in place of :math:`A h c \Delta t`.

    ``h_update`` are the scheme's smoothing-length equations (the
    neighbour count and Eq. 8 or 9, writing ``h_new``); with them every
    pass also sets :math:`h_i` to its update, so the run's first step does
    not change the kernels of a relaxed lattice and undo the balance.

    Returns ``(before, after)``: the root mean square of
    :math:`h_i |\nabla C_i|` over the fluid particles before the first and
    after the last pass.
    """
    from pysph.sph.equation import Group
    from pysph.tools.sph_evaluator import SPHEvaluator
    from .equations import (ShiftConcentrationGradient,
                            ShiftConcentrationGradientSolid)
    if int(iterations) != iterations or iterations < 0:
        raise ValueError('relax iterations must be an integer >= 0, got %r'
                         % (iterations,))
    if not (coeff > 0 and 0 < max_fraction <= 0.5):
        raise ValueError('relax coeff must be > 0 and max_fraction in '
                         '(0, 0.5], got %r, %r' % (coeff, max_fraction))
    fluids, solids = list(fluids), list(solids)
    eqs = [ShiftConcentrationGradient(dest=f, sources=fluids) for f in fluids]
    if solids:
        eqs += [ShiftConcentrationGradientSolid(dest=f, sources=solids)
                for f in fluids]
    eqs += list(h_update)
    # Named: an unnamed group's running count enters the code (a compile).
    ev = SPHEvaluator(arrays, [Group(equations=eqs, name='relax_lattice')],
                      dim=dim, kernel=kernel)
    moving = [pa for pa in arrays if pa.name in fluids]
    axes = 'xyz'[:dim]

    def gradient_rms():
        ev.update()
        ev.evaluate(0.0, 0.0)
        g2 = np.concatenate([
            pa.h ** 2 * sum(pa.get('sh' + a) ** 2 for a in axes)
            for pa in moving])
        return float(np.sqrt(g2.mean())) if len(g2) else 0.0

    before = after = gradient_rms()
    for it in range(int(iterations)):
        for pa in moving:
            h = pa.h
            shift = [-coeff * h * h * pa.get('sh' + a) for a in axes]
            size = np.sqrt(sum(s * s for s in shift))
            cap = max_fraction * h
            scale = np.where(size > cap, cap / np.maximum(size, 1e-300), 1.0)
            for a, s in zip(axes, shift):
                pa.get(a)[:] += scale * s
            if h_update:
                pa.h[:] = pa.h_new
        after = gradient_rms()
    for pa in moving:
        for a in 'xyz':
            pa.get('sh' + a)[:] = 0.0
    return before, after
