"""Measures of a run's liquid--gas interface, for comparing resolutions.

The liquid region of a run is where the SPH colour function of its liquid
particles,

.. math:: c(\\mathbf{x}) = \\sum_j V_j W(\\mathbf{x} - \\mathbf{x}_j, h_j),
   \\qquad V_j = m_j / \\rho_j,

(cubic spline, Eq. 18) exceeds 1/2 on a common grid.  Two runs are compared
by the area of the symmetric difference of their liquid regions divided by
the length of the reference interface: the **mean interface distance**
(m).  It is zero for identical interfaces and equals the offset for a
shifted straight interface.

A run's interface noise is measured on its own, without a reference, by
the **interface roughness** (:func:`interface_roughness`): the length of
the c = 1/2 contour over the length of the same contour after c is
smoothed with a Gaussian of a given width (``benchmarks/accuracy_cost.py``
uses the finest particle spacing), minus one.  Wiggles shorter than the width add to the first
length and not to the second; the interface's large-scale shape, which
differs between runs for physical reasons, cancels.  It is about zero for
an interface smooth on that scale (a circle of radius R: about
(w / R)^2 / 2) and grows with the amplitude and number of short wiggles.
"""
import numpy as np
from scipy.spatial import cKDTree


def _cubic_spline(q, dim):
    """Eq. (18) without the 1/h^dim factor, in 2D or 3D."""
    w = np.where(q < 1.0, (2.0 - q)**3 - 4.0 * (1.0 - q)**3,
                 np.where(q < 2.0, (2.0 - q)**3, 0.0))
    return w * (5.0 / (14.0 * np.pi) if dim == 2 else 1.0 / (4.0 * np.pi))


def colour_function(x, y, m, rho, h, gx, gy, box_x=None):
    """The 2D liquid colour function on grid points ``gx, gy`` (flat).

    ``box_x`` = (xmin, xmax) makes x periodic.
    """
    pts = np.column_stack([np.asarray(x, float), np.asarray(y, float)])
    grid = np.column_stack([np.ravel(gx), np.ravel(gy)])
    vol = np.asarray(m) / np.asarray(rho)
    h = np.asarray(h, float)
    c = np.zeros(len(grid))
    if not len(pts):
        return c
    if box_x is not None:
        L = box_x[1] - box_x[0]
        lo_y = min(pts[:, 1].min(), grid[:, 1].min())
        ext = max(pts[:, 1].max(), grid[:, 1].max()) - lo_y
        boxsize = [L, 3 * ext + 1.0]
        shift = np.array([box_x[0], lo_y])
        pts = np.mod(pts - shift, boxsize)
        grid = np.mod(grid - shift, boxsize)
    else:
        boxsize = None
    tree = cKDTree(pts, boxsize=boxsize)
    gtree = cKDTree(grid, boxsize=boxsize)
    sdm = tree.sparse_distance_matrix(gtree, 2.0 * h.max(),
                                      output_type='coo_matrix')
    q = sdm.data / h[sdm.row]
    w = _cubic_spline(q, 2) / h[sdm.row]**2
    np.add.at(c, sdm.col, vol[sdm.row] * w)
    return c


def colour_grid(pa_like, gx, gy, box_x=None):
    """The liquid colour function of a ParticleArray (or a dict of arrays:
    both have ``get``) on the grid ``gx, gy``, with their shape."""
    get = pa_like.get
    c = colour_function(get('x'), get('y'), get('m'), get('rho'), get('h'),
                        gx, gy, box_x)
    return c.reshape(np.shape(gx))


def liquid_mask(pa_like, gx, gy, box_x=None):
    """Boolean grid of the liquid region (colour function > 1/2)."""
    return colour_grid(pa_like, gx, gy, box_x) > 0.5


def contour_length(field, cell, level=0.5):
    """Length of the ``level`` contour of a grid field with square cells of
    side ``cell`` (marching squares, as matplotlib draws contours)."""
    import contourpy
    lines = contourpy.contour_generator(
        z=np.asarray(field, float), line_type='Separate').lines(level)
    return cell * float(sum(np.hypot(*np.diff(seg, axis=0).T).sum()
                            for seg in lines))


def interface_roughness(c, cell, width, periodic_x=False):
    """Interface roughness of a colour-function grid ``c`` (index [iy, ix],
    square cells of side ``cell``): the c = 1/2 contour length over that of
    c smoothed by a Gaussian of standard deviation ``width`` (m), minus one
    (module docstring).  ``periodic_x`` wraps the smoothing in x.  NaN if
    the smoothed field has no interface."""
    from scipy.ndimage import gaussian_filter
    if not width > 0:
        raise ValueError('width must be > 0, got %r' % width)
    smooth = gaussian_filter(np.asarray(c, float), width / cell,
                             mode=('nearest', 'wrap' if periodic_x else
                                   'nearest'))
    ref = contour_length(smooth, cell)
    if ref == 0.0:
        return float('nan')
    return contour_length(c, cell) / ref - 1.0


def interface_length(mask, cell):
    """Length (2D) or area (3D) of the boundary of a boolean grid region:
    the count of cell edges (faces) between inside and outside times
    ``cell`` (``cell**2``)."""
    mask = np.asarray(mask)
    edges = sum(np.count_nonzero(np.diff(mask, axis=a))
                for a in range(mask.ndim))
    return edges * cell ** (mask.ndim - 1)


def mean_interface_distance(mask, ref_mask, cell):
    """Area (2D) or volume (3D) of the symmetric difference over the
    reference interface's length (area), in m: the mean distance between
    the two interfaces."""
    length = interface_length(ref_mask, cell)
    if length == 0:
        return 0.0
    return np.count_nonzero(mask != ref_mask) * cell ** np.ndim(mask) / length


def colour_grid_3d(pa_like, lo, hi, cell, periodic=(None, None, None),
                   chunk=200000):
    """The 3D liquid colour function (module docstring; cubic spline in
    3D, :math:`W = w(q) / (4 \pi h^3)`) of a ParticleArray (or a dict of
    arrays) on the cell-centred grid of ``cell`` filling ``[lo, hi]``,
    index ``[ix, iy, iz]``.  ``periodic`` gives, per axis, the
    ``(lo, hi)`` of the domain's period, or ``None``; the grid may be a
    part of the domain.  The grid is done ``chunk`` points at a time to
    bound the memory."""
    get = pa_like.get
    pts = np.column_stack([get(c) for c in 'xyz']).astype(float)
    vol = get('m') / get('rho')
    h = np.asarray(get('h'), float)
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    axes = [np.arange(a + 0.5 * cell, b, cell) for a, b in zip(lo, hi)]
    shape = tuple(len(a) for a in axes)
    gpts = np.column_stack([g.ravel() for g in
                            np.meshgrid(*axes, indexing='ij')])
    c = np.zeros(len(gpts))
    if not len(pts):
        return c.reshape(shape)
    # cKDTree wraps every axis of a box; a non-periodic axis gets a box
    # three times the extent, so nothing wraps across it.
    base = np.minimum(pts.min(axis=0), lo)
    span = np.maximum(pts.max(axis=0), hi) - base
    box = np.array([3 * span[a] + 1.0 if per is None else per[1] - per[0]
                    for a, per in enumerate(periodic)])
    shift = np.array([base[a] if per is None else per[0]
                      for a, per in enumerate(periodic)])
    tree = cKDTree(np.mod(pts - shift, box), boxsize=box)
    for k in range(0, len(gpts), chunk):
        g = np.mod(gpts[k:k + chunk] - shift, box)
        sdm = tree.sparse_distance_matrix(cKDTree(g, boxsize=box),
                                          2.0 * h.max(),
                                          output_type='coo_matrix')
        q = sdm.data / h[sdm.row]
        w = _cubic_spline(q, 3) / h[sdm.row]**3
        np.add.at(c[k:k + chunk], sdm.col, vol[sdm.row] * w)
    return c.reshape(shape)


def grid(xmin, xmax, ymin, ymax, cell):
    """Cell-centred grid points (``gx``, ``gy`` 2D arrays, index [iy, ix])."""
    xs = np.arange(xmin + 0.5 * cell, xmax, cell)
    ys = np.arange(ymin + 0.5 * cell, ymax, cell)
    return np.meshgrid(xs, ys)



def axis_interface_y(r, y, vol, h, phase, dim=2, step_fraction=0.05):
    """Height of the lowest point on an axis where marked liquid dominates.

    ``r, y, vol, h`` are the fluid particles' (both phases') distances
    from the axis, heights, volumes m/rho and smoothing lengths; ``phase``
    is 2 for the marked liquid (a drop), 1 for other liquid, 0 for gas.
    Along the axis the kernel-weighted volume fractions (cubic spline,
    Eq. 18, each particle's own h) are sampled every ``step_fraction`` of
    the smallest h:

    .. math:: \\phi(y) = \\frac{\\sum_{liquid} V_j W_j}{\\sum_{fluid} V_j W_j},
       \\qquad c(y) = \\frac{\\sum_{marked} V_j W_j}{\\sum_{liquid} V_j W_j}.

    The answer is the lowest sample with both, and the liquid's colour
    :math:`\\sum_{liquid} V_j W_j`, >= 1/2, less half a sample: the marked
    liquid's surface facing gas or a wall (where the colour falls to 1/2;
    the fractions alone would run on below a wall, which has no fluid), or
    its boundary with the other liquid (midway between their rows).

    Unlike the lowest marked particle within a window of the axis, this
    does not jump by a spacing when that particle drifts sideways out of
    the window, and a gas particle on the axis inside the liquid (one of
    several within the kernel's support) does not cut the liquid.  NaN
    where no marked liquid is within a support of the axis.
    """
    r, y = np.asarray(r, float), np.asarray(y, float)
    vol, h = np.asarray(vol, float), np.asarray(h, float)
    phase = np.asarray(phase)
    near = r < 2.0 * h
    if not (near & (phase == 2)).any():
        return np.nan
    r, y, vol, h, phase = r[near], y[near], vol[near], h[near], phase[near]
    step = step_fraction * h.min()
    top = y[phase == 2].max()
    ys = np.arange(top, y.min() - 2.0 * h.max(), -step)
    q = np.hypot(r[None, :], ys[:, None] - y[None, :]) / h[None, :]
    vw = vol * _cubic_spline(q, dim) / h**dim
    fluid = vw.sum(axis=1)
    liquid = vw[:, phase > 0].sum(axis=1)
    marked = vw[:, phase == 2].sum(axis=1)
    inside = ((liquid >= 0.5) & (liquid >= 0.5 * fluid)
              & (marked >= 0.5 * liquid))
    if not inside.any():
        return np.nan
    return ys[np.nonzero(inside)[0].max()] - 0.5 * step
