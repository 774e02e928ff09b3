"""Independent references for the scenes' measured quantities.

Each function is a published theory with no free parameter, evaluated for
the scene's own geometry, or published measurements of the scene's case,
so that a simulation can be held against something it was not tuned
to.  ``benchmarks/validate.py`` compares the scenes with them and
``docs/validation.md`` reports the errors.

* Dam break over a wet bed (Sec. 4.5): the bore of Stoker's (1957)
  shallow-water solution, :func:`stoker_wet_bed`.
* Water entry of a cylinder (Sec. 4.4): the momentum theory of von
  Karman (1929) and Wagner (1932) with buoyancy and gravity,
  :func:`cylinder_entry`; the two added-mass laws bound each other.
* Drop impact on liquid (Sec. 4.1, 4.3): the drop--liquid interface
  moves at half the impact speed, :func:`equal_density_interface`.
* Drop impact on a dry wall (Sec. 4.2): the wetted half-width of a
  cylinder striking a flat surface, Wagner's 2D law
  :math:`c = 2\\sqrt{R U t}`, :func:`wetted_halfwidth`, which the
  lamella's tip must run ahead of.

* Column collapse (the 3D scene ``column_collapse_3d``): the surge
  front measured by Martin & Moyce (1952) for the n^2 = 2 column,
  :func:`martin_moyce_front` -- experimental data, read from their
  Fig. 3 by the PySPH project (``pysph.examples.db_exp_data``, part of
  the installed PySPH).

* Water entry of a cylinder, experiment: the half-buoyant cylinder's
  penetration measured by Greenhow & Lin (1983), with the delta-plus SPH
  and boundary-element solutions of Sun et al. (2018),
  :func:`greenhow_lin_penetration` -- read from Sun et al.'s figure by a
  third party; the data files in ``pysph_adaptive/data`` name the source.

The dam-break experiment the paper compares with (Janosi et al. 2004) is
published as figures only; no digitised numbers of it are kept here.
"""
import os
import numpy as np


def stoker_wet_bed(h_up, h_down, g=9.81):
    r"""Bore of the instantaneous dam break over a wet bed (Stoker 1957).

    Upstream depth ``h_up`` at rest, downstream depth ``h_down`` at rest.
    A rarefaction joins the upstream state to a uniform middle state
    :math:`(h_m, u_m)` with :math:`u_m = 2(\sqrt{g h_{up}} -
    \sqrt{g h_m})`; a bore of speed :math:`S` joins it to the downstream
    state, with mass and momentum across it,
    :math:`S = \sqrt{g h_m (h_m + h_{down}) / (2 h_{down})}` and
    :math:`u_m = S (1 - h_{down}/h_m)`.

    Returns ``(h_m, u_m, S)`` in m, m/s, m/s.
    """
    from scipy.optimize import brentq
    if not 0 < h_down < h_up:
        raise ValueError('need 0 < h_down < h_up, got %r, %r'
                         % (h_down, h_up))

    def bore_speed(hm):
        return np.sqrt(g * hm * (hm + h_down) / (2 * h_down))

    def mismatch(hm):
        return (bore_speed(hm) * (1 - h_down / hm) -
                2 * (np.sqrt(g * h_up) - np.sqrt(g * hm)))
    hm = brentq(mismatch, h_down * (1 + 1e-12), h_up, xtol=1e-15,
               rtol=4 * np.finfo(float).eps)
    s = bore_speed(hm)
    return hm, s * (1 - h_down / hm), s


def segment_area(radius, depth):
    """Area of a circle of ``radius`` below a line ``depth`` above its
    lowest point (0 <= depth <= 2 radius; clipped outside)."""
    d = np.clip(depth, 0.0, 2 * radius)
    r = radius
    return r**2 * np.arccos((r - d) / r) - (r - d) * np.sqrt(
        np.maximum(2 * r * d - d**2, 0.0))


def added_mass(radius, depth, rho, law='von-karman'):
    r"""Added mass per unit length of a circle entering water to
    ``depth`` (its lowest point below the undisturbed surface): that of a
    flat plate of the wetted half-width :math:`c`,
    :math:`m_a = \pi \rho c^2 / 2`.  ``'von-karman'``: :math:`c` where the
    circle cuts the undisturbed surface, :math:`c^2 = 2 R d - d^2`;
    ``'wagner'``: the water piled up against the body,
    :math:`c^2 = 4 R d`.  Both stop growing at :math:`c = R` (half
    immersion for von Karman), where :math:`m_a = \pi\rho R^2/2`, the
    value of a half-immersed circle under a free surface with
    :math:`\phi = 0`."""
    d = np.maximum(depth, 0.0)
    if law == 'von-karman':
        c2 = np.where(d < radius, 2 * radius * d - d**2, radius**2)
    elif law == 'wagner':
        c2 = np.minimum(4 * radius * d, radius**2)
    else:
        raise ValueError("law must be 'von-karman' or 'wagner', got %r"
                         % (law,))
    return 0.5 * np.pi * rho * c2


def cylinder_entry(t, radius, rho_body, rho_water, u0, g=9.81,
                   law='von-karman'):
    r"""Penetration and speed of a free cylinder entering water.

    Momentum of the body and its added mass :math:`m_a(d)` (see
    :func:`added_mass`) changes under gravity and buoyancy, downward
    positive:

    .. math::
        \frac{d}{dt}\left[(m + m_a) V\right] =
        m g - \rho_w g A(d), \qquad \frac{dd}{dt} = V

    with :math:`m = \rho_b \pi R^2` and :math:`A(d)` the immersed area
    (:func:`segment_area`).  Valid while the added-mass law holds, to
    about half immersion (:math:`d \le R`); later the cavity behind the
    body, which the model has not, changes both terms.

    Returns ``(depth, speed)`` at the times ``t`` (s, from entry).
    """
    from scipy.integrate import solve_ivp
    t = np.asarray(t, float)
    m = rho_body * np.pi * radius**2
    dd = 1e-7 * radius

    def rhs(_, y):
        d, v = y
        ma = added_mass(radius, d, rho_water, law)
        dma = (added_mass(radius, d + dd, rho_water, law) -
               added_mass(radius, max(d - dd, 0.0), rho_water, law)) / (
                   d + dd - max(d - dd, 0.0))
        force = m * g - rho_water * g * segment_area(radius, d)
        return [v, (force - dma * v * v) / (m + ma)]
    if not t.size or t.max() <= 0:
        return np.zeros_like(t), np.full_like(t, u0)
    ts, back = np.unique(t, return_inverse=True)
    sol = solve_ivp(rhs, (0.0, float(ts[-1])), [0.0, u0], t_eval=ts,
                    rtol=1e-9, atol=1e-12, max_step=1e-4)
    return sol.y[0][back], sol.y[1][back]


def wetted_halfwidth(t, radius, speed, law='wagner'):
    r"""Half-width of the wetted region of a circle of ``radius`` that hits
    a flat surface at ``speed``, ``t`` after contact: ``'wagner'``,
    :math:`c = 2\sqrt{R U t}` (Wagner 1932, 2D); ``'geometric'``, where
    the undisturbed circle cuts the surface,
    :math:`c = \sqrt{2 R U t - (U t)^2}`.  Wagner's is where the drop's
    surface turns into the lamella it ejects; the lamella's tip runs ahead
    of it.  Both hold while :math:`U t \lesssim R`."""
    t = np.maximum(np.asarray(t, float), 0.0)
    d = speed * t
    if law == 'wagner':
        return 2 * np.sqrt(radius * d)
    if law == 'geometric':
        return np.sqrt(np.maximum(2 * radius * d - d**2, 0.0))
    raise ValueError("law must be 'wagner' or 'geometric', got %r" % (law,))


def equal_density_interface(t, speed):
    r"""Depth below the undisturbed surface of the interface between a
    drop and the liquid it strikes when both have the same density, ``t``
    after contact: :math:`U t / 2`.  By symmetry the contact point moves
    at half the impact speed: in the acoustic stage of a weakly
    compressible liquid the two sides have the same impedance
    :math:`\rho c`, and in the incompressible limit the same density, so
    that each side is decelerated (accelerated) by the same pressure.
    Holds while the drop is still round near the axis, :math:`U t
    \lesssim R`, and, over a layer, before the layer's bottom is felt."""
    return 0.5 * speed * np.maximum(np.asarray(t, float), 0.0)


def band_error(value, lo, hi):
    """Relative distance of ``value`` outside the band ``[lo, hi]``
    (0 inside), relative to the band's upper edge."""
    value, lo, hi = (np.asarray(a, float) for a in (value, lo, hi))
    out = np.maximum(np.maximum(lo - value, value - hi), 0.0)
    return out / np.abs(hi)


def martin_moyce_front():
    r"""Surge front of a collapsing water column of width ``a`` and height
    2a (Martin & Moyce 1952, Phil. Trans. R. Soc. A 244, 312-324, Fig. 3,
    n^2 = 2), as read from their figure by the PySPH project
    (``pysph.examples.db_exp_data``).

    Returns ``{label: (T, Z)}`` for their two column sizes, a = 1.125 in
    and 2.25 in, with :math:`T = t \sqrt{2 g / a}` and
    :math:`Z = x_{front} / a` (x from the column's back wall); the spread
    between the two is the experiment's scatter.
    """
    from pysph.examples.db_exp_data import (get_martin_moyce_1,
                                            get_martin_moyce_2)
    return {'a = 1.125 in': get_martin_moyce_1(),
            'a = 2.25 in': get_martin_moyce_2()}


DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'data')

#: The series of :func:`greenhow_lin_penetration`: data file per label.
CYLINDER_SERIES = {
    'experiment': 'greenhow_lin_1983_half_buoyant.csv',
    'sph': 'sun_2018_half_buoyant_sph.csv',
    'bem': 'sun_2018_half_buoyant_bem.csv',
}


def greenhow_lin_penetration(series='experiment', diameter=0.11, g=9.81):
    r"""Penetration of the half-buoyant cylinder (D = 0.11 m, 500 kg/m^3,
    entering at 2.955 m/s), in SI units.

    ``series`` is ``'experiment'`` (Greenhow & Lin 1983, six points over
    the first 0.12 s), ``'sph'`` (Sun et al. 2018, delta-plus SPH at
    D/dx = 200) or ``'bem'`` (the boundary-element solution Sun et al.
    plot).  The files hold the dimensionless :math:`t \sqrt{g/D}` and
    :math:`(y_0 - y)/D` of the figure they were read from; this returns
    ``(t, depth)`` in s and m, t from first contact, sorted in t.  The
    points were digitised by a third party from Sun et al.'s figure (the
    files' headers name it): their reading error is not known, so a
    comparison reports the error at each point, not a fitted curve.
    """
    if series not in CYLINDER_SERIES:
        raise ValueError('series must be one of %s, got %r'
                         % (sorted(CYLINDER_SERIES), series))
    data = np.loadtxt(os.path.join(DATA, CYLINDER_SERIES[series]),
                      delimiter=',', ndmin=2)
    data = data[np.argsort(data[:, 0])]
    return data[:, 0] / np.sqrt(g / diameter), data[:, 1] * diameter
