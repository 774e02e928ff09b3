"""Yang-Kong kernel (Eq. 5): normalisation, moments, support; Eq. (18)."""
from math import pi

import numpy as np
import pytest

from pysph_adaptive.kernels import YangKongKernel, shepard_kernel


def lattice(dim, dx, extent):
    n = int(extent / dx)
    axes = [np.arange(-n, n + 1) * dx] * dim
    pts = np.array([a.ravel() for a in np.meshgrid(*axes, indexing='ij')]).T
    return pts


def kernel_sums(kernel, dim, dx, h, x0):
    """Sums over a lattice of volume dx^dim around the point x0."""
    pts = lattice(dim, dx, 2.5 * h)
    vol = dx**dim
    w0 = 0.0
    m1 = np.zeros(dim)
    gm = np.zeros((dim, dim))
    grad = [0.0, 0.0, 0.0]
    for p in pts:
        xij = np.zeros(3)
        xij[:dim] = x0 - p
        rij = float(np.linalg.norm(xij))
        w = kernel.kernel(list(xij), rij, h)
        kernel.gradient(list(xij), rij, h, grad)
        w0 += vol * w
        m1 += vol * w * (p - x0)
        gm += vol * np.outer(x0 - p, grad[:dim])  # x_ij (x) grad_i W
    return w0, m1, gm


@pytest.mark.parametrize('dim', [1, 2, 3])
def test_zeroth_and_first_moments(dim):
    # Given a fine lattice, slightly off-centre evaluation point
    k = YangKongKernel(dim=dim)
    dx = 0.1 if dim < 3 else 0.2
    h = 1.0
    x0 = np.full(dim, 0.013)
    # When
    w0, m1, gm = kernel_sums(k, dim, dx, h, x0)
    # Then: partition of unity, zero first moment, gradient moment -I, to
    # 1e-3 in every dimension (measured in 3D at this lattice: 1.2e-4,
    # 2e-6 and 2.4e-5)
    tol = 1e-3
    assert abs(w0 - 1.0) < tol
    assert np.all(np.abs(m1) < tol)
    np.testing.assert_allclose(gm, -np.eye(dim), rtol=0, atol=tol)


def test_value_at_origin_and_support_2d():
    k = YangKongKernel(dim=2)
    h = 0.37
    assert k.kernel([0., 0, 0], 0.0, h) == pytest.approx(6.0 / (3 * pi * h**2),
                                                         rel=1e-14)
    assert k.kernel([2 * h, 0, 0], 2 * h, h) == 0.0
    assert k.kernel([1.999 * h, 0, 0], 1.999 * h, h) > 0.0
    grad = [1.0, 1.0, 1.0]
    k.gradient([2.01 * h, 0, 0], 2.01 * h, h, grad)
    assert grad == [0.0, 0.0, 0.0]
    assert k.radius_scale == 2.0


@pytest.mark.parametrize('dim', [1, 2, 3])
def test_gradient_h_matches_finite_difference(dim):
    k = YangKongKernel(dim=dim)
    for r in (0.1, 0.7, 1.3, 1.9):
        eps = 1e-6
        fd = (k.kernel([r, 0, 0], r, 1 + eps) - k.kernel([r, 0, 0], r, 1 - eps)) / (2 * eps)
        assert k.gradient_h([r, 0, 0], r, 1.0) == pytest.approx(fd, rel=1e-6)


def test_shepard_kernel_is_eq18():
    k = shepard_kernel(2)
    h = 0.5
    for s in np.linspace(0, 2.2, 23):
        r = s * h
        if s < 1:
            ref = (2 - s)**3 - 4 * (1 - s)**3
        elif s < 2:
            ref = (2 - s)**3
        else:
            ref = 0.0
        ref *= 5.0 / (14 * pi * h**2)
        assert k.kernel([r, 0, 0], r, h) == pytest.approx(ref, rel=1e-12, abs=1e-14)


def test_bad_dim():
    with pytest.raises(ValueError, match='dim'):
        YangKongKernel(dim=4)


def _linear_gradient_errors(average):
    """|grad f - (2, -1)| near a 2 : 1 spacing jump at x = 0.

    Left half spacing dx, right half 2 dx, h = 1.5 x local spacing, and
    grad f_i = sum_j V_j (f_j - f_i) grad_i W_ij with the given averaging.
    Returns (x_i, error_i) for the particles with |x|, |y| < 0.5.
    """
    k = YangKongKernel(dim=2)
    dx = 0.1
    fine = [(x, y, dx) for x in np.arange(-3, 0, dx) + dx / 2
            for y in np.arange(-3, 3, dx) + dx / 2]
    coarse = [(x, y, 2 * dx) for x in np.arange(0, 3, 2 * dx) + dx
              for y in np.arange(-3, 3, 2 * dx) + dx]
    x, y, s = np.array(fine + coarse).T
    vol = s**2
    h = 1.5 * s
    f = 2 * x - y
    grad = [0.0, 0.0, 0.0]
    out = []
    for i in np.where((np.abs(x) < 0.5) & (np.abs(y) < 0.5))[0]:
        g = np.zeros(2)
        near = (x - x[i])**2 + (y - y[i])**2 < (2 * h.max())**2
        for j in np.where(near)[0]:
            xij = [x[i] - x[j], y[i] - y[j], 0.0]
            rij = float(np.hypot(xij[0], xij[1]))
            if average == 'hernquist_katz':   # Eq. (7)
                k.gradient(xij, rij, h[i], grad)
                gi = np.array(grad[:2])
                k.gradient(xij, rij, h[j], grad)
                gw = 0.5 * (gi + np.array(grad[:2]))
            else:                             # kernel of the mean h
                k.gradient(xij, rij, 0.5 * (h[i] + h[j]), grad)
                gw = np.array(grad[:2])
            g += vol[j] * (f[j] - f[i]) * gw
        out.append((x[i], np.abs(g - [2.0, -1.0]).max()))
    return np.array(out)


def test_symmetric_gradient_across_spacing_jump():
    """Eq. (7) reproduces a linear gradient across a 2 : 1 jump in spacing.

    Stated tolerance: uncorrected SPH gradients are first order at a jump in
    spacing; measured max error is 0.226 (10 % of |grad f| = 2.24), so the
    bound is 12 %.  Away from the jump (|x| > 0.35) the estimate is within
    1.5 % (measured 1.1 %).  The h-averaged kernel is worse (measured 15 %).
    """
    gnorm = np.hypot(2.0, 1.0)
    hk = _linear_gradient_errors('hernquist_katz')
    hbar = _linear_gradient_errors('mean_h')
    assert hk[:, 1].max() < 0.12 * gnorm, hk[:, 1].max()
    assert hk[np.abs(hk[:, 0]) > 0.35, 1].max() < 0.015 * gnorm
    assert hk[:, 1].max() < hbar[:, 1].max()
