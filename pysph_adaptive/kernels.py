"""Smoothing kernels of Yang & Kong.

References
----------
.. [YangKong] X. Yang, S.-C. Kong, "Adaptive resolution for multiphase
   smoothed particle hydrodynamics".
.. [Yang2014] X. Yang, M. Liu, S. Peng, Comput. Fluids 92 (2014) 199-208.
"""
from math import pi

#: Normalisation of the Yang-Kong kernel, sigma_d, for d = 1, 2, 3.  The 2D
#: value is the 1/(3 pi) of Eq. (5); the 1D and 3D values make the kernel
#: integrate to one (int f(s) ds = 7/2 in 1D, 3 pi in 2D, 62 pi/15 in 3D).
YANG_KONG_SIGMA = {1: 1.0 / 7.0, 2: 1.0 / (3.0 * pi), 3: 15.0 / (62.0 * pi)}


class YangKongKernel(object):
    r"""**Yang-Kong kernel** -- Eq. (5) of Yang & Kong.

    .. math::
        W(s, h) = \frac{\sigma_d}{h^d}
        \begin{cases} s^3 - 6 s + 6, & 0 \le s < 1 \\
                      (2 - s)^3,    & 1 \le s < 2 \\
                      0,            & 2 \le s \end{cases},
        \qquad s = r/h

    with :math:`\sigma_2 = 1/(3\pi)` (Eq. 5), :math:`\sigma_1 = 1/7` and
    :math:`\sigma_3 = 15/(62\pi)`.  The kernel has a non-zero slope at the
    origin (:math:`f'(0) = -6`), which is what keeps close pairs apart and
    avoids the tensile instability [Yang2014]_.

    The class follows PySPH's kernel interface (``kernel``, ``gradient``,
    ``gradient_h``, ``dwdq``, ``get_deltap``, ``radius_scale``) so that
    PySPH compiles it; pass an instance as ``Solver(kernel=...)``.
    """

    def __init__(self, dim=2):
        if dim not in (1, 2, 3):
            raise ValueError("YangKongKernel: dim must be 1, 2 or 3, got %r"
                             % (dim,))
        self.radius_scale = 2.0
        self.dim = dim
        self.fac = YANG_KONG_SIGMA[dim]

    def get_deltap(self):
        # Particle spacing over h for the kernel width 2h = 3 ds of Eq. (10).
        return 2.0 / 3.0

    def kernel(self, xij=[0., 0, 0], rij=1.0, h=1.0):
        h1 = 1. / h
        s = rij * h1
        if self.dim == 1:
            fac = self.fac * h1
        elif self.dim == 2:
            fac = self.fac * h1 * h1
        else:
            fac = self.fac * h1 * h1 * h1
        if s >= 2.0:
            val = 0.0
        elif s >= 1.0:
            tmp = 2.0 - s
            val = tmp * tmp * tmp  # Eq. (5), 1 <= s < 2
        else:
            val = s * s * s - 6.0 * s + 6.0  # Eq. (5), 0 <= s < 1
        return val * fac

    def dwdq(self, rij=1.0, h=1.0):
        h1 = 1. / h
        s = rij * h1
        if self.dim == 1:
            fac = self.fac * h1
        elif self.dim == 2:
            fac = self.fac * h1 * h1
        else:
            fac = self.fac * h1 * h1 * h1
        if s >= 2.0:
            val = 0.0
        elif s >= 1.0:
            tmp = 2.0 - s
            val = -3.0 * tmp * tmp
        else:
            val = 3.0 * s * s - 6.0
        return val * fac

    def gradient(self, xij=[0., 0, 0], rij=1.0, h=1.0, grad=[0., 0, 0]):
        h1 = 1. / h
        if rij > 1e-12:
            wdash = self.dwdq(rij, h)
            tmp = wdash * h1 / rij
        else:
            tmp = 0.0
        grad[0] = tmp * xij[0]
        grad[1] = tmp * xij[1]
        grad[2] = tmp * xij[2]

    def gradient_h(self, xij=[0., 0, 0], rij=1.0, h=1.0):
        h1 = 1. / h
        s = rij * h1
        if self.dim == 1:
            fac = self.fac * h1
        elif self.dim == 2:
            fac = self.fac * h1 * h1
        else:
            fac = self.fac * h1 * h1 * h1
        if s >= 2.0:
            w = 0.0
            dw = 0.0
        elif s >= 1.0:
            tmp = 2.0 - s
            w = tmp * tmp * tmp
            dw = -3.0 * tmp * tmp
        else:
            w = s * s * s - 6.0 * s + 6.0
            dw = 3.0 * s * s - 6.0
        return -fac * h1 * (s * dw + self.dim * w)


def shepard_kernel(dim):
    """The cubic spline of Eq. (18) of Yang & Kong, used by the Shepard filter.

    PySPH's ``CubicSpline`` is exactly Eq. (18): in 2D both are
    :math:`\\frac{5}{14\\pi h^2}[(2-s)^3 - 4(1-s)^3]` for :math:`s<1` and
    :math:`\\frac{5}{14\\pi h^2}(2-s)^3` for :math:`1 \\le s < 2` (checked in
    ``tests/test_kernels.py``).
    """
    from pysph.base.kernels import CubicSpline
    return CubicSpline(dim=dim)
