"""The fluid--fluid pair terms of the scheme in one pass over the neighbours.

:class:`FluidPairTerms` evaluates, for one destination phase and one
source phase, the same sums as these reference classes of
:mod:`pysph_adaptive.equations` (one physics term each, where the
formulas and the equation numbers of Yang & Kong are documented):

* continuity, Eq. (11): :class:`~.equations.ContinuityEquation`,
  :class:`~.equations.ContinuityOtherPhase` or
  :class:`~.equations.ContinuityOtherPhaseLighter`;
* pressure, Eq. (12): :class:`~.equations.MomentumPressure` or
  :class:`~.equations.MomentumPressureNoTension`, and
  :class:`~.equations.InterfacePressureRepulsion`;
* artificial viscosity, Eqs. (12)-(14):
  :class:`~.equations.MonaghanArtificialViscosity`;
* physical viscosity, Eq. (12): :class:`~.equations.PhysicalViscosity`;
* repulsion, Eq. (15): :class:`~.equations.CloseParticleRepulsion`;
* the concentration gradient of particle shifting:
  :class:`~.equations.ShiftConcentrationGradient`;
* the raw neighbour number of Eq. (10):
  :class:`~.equations.NeighbourCount`, or by volume,
  :class:`~.equations.NeighbourCountByVolume` (the kernel estimate,
  :class:`~.equations.SmoothNeighbourCount`, stays a class of its own).

Why it is faster: PySPH calls each reference class once per pair, and
each call reads its operands from memory and adds its share to the
destination's accumulators in memory; the compiler cannot keep them in
registers because every array is a pointer that may alias another.
Here a ``loop_all`` keeps the sums in local variables over all the
neighbours, and values that several terms share are computed once per
pair: the symmetric kernel gradient of Eq. (7), ``1 / (rho_i rho_j)``,
``m_j / rho_j``, ``h_i + h_j``.  Only the order of the additions
differs from the reference classes, so the rates agree to round-off
(``tests/test_fused.py`` checks every scene's accelerations, density
rates, shift gradients and neighbour numbers against them).

The scheme uses it by default (``pair_terms='fused'``; ``--pair-terms
separate`` runs the reference classes instead):
:func:`fuse_pair_terms` builds it from the scheme's list of reference
classes, so the flags of each fused term are read off the very classes
it replaces.  Solid neighbours keep their reference classes in both
modes.
"""
from compyle.api import declare
from pysph.sph.equation import Equation

#: Continuity forms (``continuity``): none, same phase (m_j), volume
#: (rho_i m_j / rho_j), lighter (the smaller of the two).
CONTINUITY_NONE, CONTINUITY_MASS, CONTINUITY_VOLUME, CONTINUITY_LIGHTER = \
    0, 1, 2, 3
#: Neighbour numbers (``count``): none, the raw count of Eq. (10), or by
#: volume.
COUNT_NONE, COUNT_RAW, COUNT_VOLUME = 0, 1, 2


class FluidPairTerms(Equation):
    r"""**Every fluid--fluid pair term of one destination phase and one
    source phase, fused** (Eqs. (10)-(15) of Yang & Kong; see the module
    docstring for the reference class of each term).

    With the symmetric gradient
    :math:`\mathbf{g}_{ij} = \tfrac12(\nabla_i W(r_{ij}, h_i) + \nabla_i
    W(r_{ij}, h_j))` (Eq. 7) the sums are

    .. math::
        \dot\rho_i \mathrel{+}= \sum_j \tilde m_j\, \mathbf{u}_{ij}\cdot
        \mathbf{g}_{ij}, \qquad
        \dot{\mathbf{u}}_i \mathrel{+}= -\sum_j m_j \Big[\frac{p_i + p_j
        - 2p_b}{\rho_i\rho_j} + \Pi_{ij} + \chi \Big(\frac{r_c}{r_{ij}}
        \Big)^\zeta \frac{p_i + p_j + p_r}{\rho_i \rho_j}\Big]
        \mathbf{g}_{ij} + \sum_j \frac{4 m_j \mu_i \mu_j\,
        \mathbf{r}_{ij}\cdot\mathbf{g}_{ij}}{\rho_i\rho_j(\mu_i+\mu_j)
        (r_{ij}^2+\eta)}\mathbf{u}_{ij}

    each bracketed term present only when its flag is set, with the
    no-tension pressures :math:`\max(p, 0)` for ``no_tension``, the
    interface term :math:`\epsilon_I (|p_i|+|p_j|)/(\rho_i\rho_j)` when
    ``interface_eps > 0``, and :math:`\tilde m_j` the continuity form.
    Parameters are those of the reference classes.
    """

    def __init__(self, dest, sources, continuity=CONTINUITY_MASS,
                 no_tension=False, p_b=0.0, interface_eps=0.0,
                 artificial_viscosity=True, viscosity=True, repulsion=True,
                 chi=0.05, zeta=4.0, eps=0.8, p_ref=0.0, shift=False,
                 count=COUNT_NONE):
        self.continuity = int(continuity)
        self.no_tension = int(bool(no_tension))
        self.p_b = p_b
        self.interface_eps = interface_eps
        self.artificial_viscosity = int(bool(artificial_viscosity))
        self.viscosity = int(bool(viscosity))
        self.repulsion = int(bool(repulsion))
        self.chi = chi
        self.zeta = zeta
        self.eps = eps
        self.p_ref = p_ref
        self.shift = int(bool(shift))
        self.count = int(count)
        super(FluidPairTerms, self).__init__(dest, sources)

    def initialize(self, d_idx, d_arho, d_au, d_av, d_aw, d_mumax, d_shx,
                   d_shy, d_shz, d_nnbr, d_hsum):
        # The accumulators the reference classes' initialize() zero.
        d_au[d_idx] = 0.0
        d_av[d_idx] = 0.0
        d_aw[d_idx] = 0.0
        if self.continuity > 0:
            d_arho[d_idx] = 0.0
        if self.artificial_viscosity > 0:
            d_mumax[d_idx] = 0.0
        if self.shift > 0:
            d_shx[d_idx] = 0.0
            d_shy[d_idx] = 0.0
            d_shz[d_idx] = 0.0
        if self.count > 0:
            d_nnbr[d_idx] = 0.0
            d_hsum[d_idx] = 0.0

    def _get_helpers_(self):
        return [continuity_weight, pressure_sum, repulsion_sum,
                monaghan_pi, viscous_weight, count_weight]

    def loop_all(self, d_idx, d_x, d_y, d_z, d_u, d_v, d_w, d_h, d_m, d_rho,
                 d_p, d_mu, d_dsv, d_c0, d_alpha_av, d_beta_av, d_arho, d_au,
                 d_av, d_aw, d_mumax, d_shx, d_shy, d_shz, d_nnbr, d_hsum, s_x,
                 s_y, s_z, s_u, s_v, s_w, s_h, s_m, s_rho, s_p, s_mu, s_dsv,
                 s_c0, s_alpha_av, s_beta_av, NBRS, N_NBRS, SPH_KERNEL):
        k, n = declare('int', 2)
        s_idx = declare('long')
        xij = declare('matrix(3)')
        acc = declare('matrix(10)')  # arho, au, av, aw, sh x y z, nnbr, hsum
        for k in range(10):
            acc[k] = 0.0
        hi = d_h[d_idx]
        rhoi = d_rho[d_idx]
        hi1 = 1.0 / hi
        vi1 = rhoi / d_m[d_idx]        # 1 / V_i
        alpha = 0.5 * (d_alpha_av[0] + s_alpha_av[0])
        beta = 0.5 * (d_beta_av[0] + s_beta_av[0])
        csum = d_c0[0] + s_c0[0]
        mumax = d_mumax[d_idx]
        for k in range(N_NBRS):
            s_idx = NBRS[k]
            xij[0] = d_x[d_idx] - s_x[s_idx]
            xij[1] = d_y[d_idx] - s_y[s_idx]
            xij[2] = d_z[d_idx] - s_z[s_idx]
            r2 = xij[0] * xij[0] + xij[1] * xij[1] + xij[2] * xij[2]
            r = sqrt(r2)
            hj = s_h[s_idx]
            if self.count > 0 and r < 2.0 * hi:
                w = count_weight(self.count, s_m[s_idx] / s_rho[s_idx] * vi1)
                acc[7] += w  # Eq. (10)
                acc[8] += w * hj
            if r <= 1e-12:
                continue
            g = 0.5 * (SPH_KERNEL.dwdq(r, hi) * hi1  # Eq. (7), mean gradient
                       + SPH_KERNEL.dwdq(r, hj) * (1.0 / hj)) / r
            uij = d_u[d_idx] - s_u[s_idx]
            vij = d_v[d_idx] - s_v[s_idx]
            wij = d_w[d_idx] - s_w[s_idx]
            mj = s_m[s_idx]
            rhoj = s_rho[s_idx]
            pj = s_p[s_idx]
            mrr = mj / (rhoi * rhoj)
            vdotx = uij * xij[0] + vij * xij[1] + wij * xij[2]
            if self.continuity > 0:
                acc[0] += (continuity_weight(self.continuity, mj, rhoi, rhoj)
                           * g * vdotx)  # Eq. (11)
            fac = -mrr * pressure_sum(self.no_tension, d_p[d_idx], pj,
                                      self.p_b, self.interface_eps)  # Eq. (12)
            hsum = hi + hj
            eta = 0.01 * hsum * hsum / 4.0
            if self.artificial_viscosity > 0:
                muij = hsum * min(vdotx, 0.0) / (2.0 * (r2 + eta))  # Eq. (14)
                fac -= mj * monaghan_pi(muij, alpha, beta, csum, rhoi, rhoj)
                mumax = max(mumax, -muij)
            if self.repulsion > 0:
                fac -= mrr * repulsion_sum(
                    r, self.eps * 0.5 * (d_dsv[d_idx] + s_dsv[s_idx]),
                    self.chi, self.zeta, d_p[d_idx], pj,
                    self.p_ref)  # Eq. (15)
            vf = mrr * viscous_weight(self.viscosity, d_mu[d_idx],
                                      s_mu[s_idx], g * r2, r2, eta)  # Eq. (12)
            acc[1] += fac * g * xij[0] + vf * uij
            acc[2] += fac * g * xij[1] + vf * vij
            acc[3] += fac * g * xij[2] + vf * wij
            if self.shift > 0:
                for n in range(3):
                    acc[4 + n] += mrr * rhoi * g * xij[n]
        d_au[d_idx] += acc[1]
        d_av[d_idx] += acc[2]
        d_aw[d_idx] += acc[3]
        d_arho[d_idx] += acc[0]        # 0 without continuity: unchanged
        if self.artificial_viscosity > 0:
            d_mumax[d_idx] = mumax
        if self.shift > 0:
            d_shx[d_idx] += acc[4]
            d_shy[d_idx] += acc[5]
            d_shz[d_idx] += acc[6]
        if self.count > 0:
            d_nnbr[d_idx] += acc[7]
            d_hsum[d_idx] += acc[8]


def count_weight(form=1, vj_over_vi=1.0):
    """A neighbour's share of N_i for ``form`` 1 (one, the raw count of
    Eq. 10) or 2 (its volume over the counting particle's, V_j / V_i)."""
    if form == 2:
        return vj_over_vi
    return 1.0


def continuity_weight(form=1, mj=0.0, rhoi=0.0, rhoj=0.0):
    """The mass weight of Eq. (11) for ``form`` 1 (m_j), 2 (volume) or 3
    (the lighter of the two); see the continuity classes."""
    if form == 1:
        return mj
    if form == 2:
        return rhoi * mj / rhoj
    return min(mj, rhoi * mj / rhoj)


def pressure_sum(no_tension=0, pi=0.0, pj=0.0, p_b=0.0,
                 interface_eps=0.0):
    """p_i + p_j - 2 p_b of Eq. (12), each clipped at 0 if ``no_tension``,
    plus the interface term eps (|p_i| + |p_j|)."""
    if no_tension > 0:
        total = max(pi, 0.0) + max(pj, 0.0) - 2.0 * p_b
    else:
        total = pi + pj - 2.0 * p_b
    return total + interface_eps * (abs(pi) + abs(pj))


def repulsion_sum(r=0.0, rc=0.0, chi=0.0, zeta=0.0, pi=0.0, pj=0.0,
                  p_ref=0.0):
    """chi (r_c / r)^zeta (p_i + p_j + p_r) of Eq. (15) for r < r_c."""
    if r < rc:
        return chi * pow(rc / r, zeta) * (pi + pj + p_ref)
    return 0.0


def monaghan_pi(muij=0.0, alpha=0.0, beta=0.0, csum=0.0, rhoi=0.0,
                rhoj=0.0):
    """Pi_ij of Eq. (13); zero for mu_ij = 0 (particles not approaching)."""
    return (-alpha * csum * muij + 2.0 * beta * muij * muij) / (rhoi + rhoj)


def viscous_weight(on=1, mui=0.0, muj=0.0, xdotg=0.0, r2=0.0, eta=0.0):
    """4 mu_i mu_j (x_ij . g_ij) / ((mu_i + mu_j)(r^2 + eta)) of Eq. (12);
    zero when ``on`` is 0 (no physical viscosity)."""
    musum = mui + muj
    if on > 0 and musum > 0.0:
        return 4.0 * mui * muj * xdotg / (musum * (r2 + eta))
    return 0.0


def _flags(eqs, source):
    """The :class:`FluidPairTerms` keywords of the reference classes in
    ``eqs`` that have ``source`` among their sources, and the classes
    used; ``None`` when no pressure term has it (nothing to fuse)."""
    from . import equations as eq
    kw = dict(continuity=CONTINUITY_NONE, artificial_viscosity=False,
              viscosity=False, repulsion=False, shift=False,
              count=COUNT_NONE)
    used, pressure = [], False
    continuity = {eq.ContinuityEquation: CONTINUITY_MASS,
                  eq.ContinuityOtherPhase: CONTINUITY_VOLUME,
                  eq.ContinuityOtherPhaseLighter: CONTINUITY_LIGHTER}
    for e in eqs:
        if source not in (e.sources or ()):
            continue
        cls = type(e)
        if cls in continuity:
            kw['continuity'] = continuity[cls]
        elif cls in (eq.MomentumPressure, eq.MomentumPressureNoTension):
            pressure = True
            kw.update(no_tension=cls is eq.MomentumPressureNoTension,
                      p_b=e.p_b)
        elif cls is eq.InterfacePressureRepulsion:
            kw['interface_eps'] = e.eps
        elif cls is eq.MonaghanArtificialViscosity:
            kw['artificial_viscosity'] = True
        elif cls is eq.PhysicalViscosity:
            kw['viscosity'] = True
        elif cls is eq.CloseParticleRepulsion:
            kw.update(repulsion=True, chi=e.chi, zeta=e.zeta, eps=e.eps,
                      p_ref=e.p_ref)
        elif cls is eq.ShiftConcentrationGradient:
            kw['shift'] = True
        elif cls is eq.NeighbourCount:
            kw['count'] = COUNT_RAW
        elif cls is eq.NeighbourCountByVolume:
            kw['count'] = COUNT_VOLUME
        else:
            continue
        used.append(e)
    return (kw, used) if pressure else (None, [])


def fuse_pair_terms(equations, fluids):
    """``equations`` (one group's list of reference classes) with the
    fluid--fluid pair terms of each destination replaced by one
    :class:`FluidPairTerms` per fluid source, placed where the first of
    them stood.  A replaced class that also has other (solid) sources
    keeps them; every other class is kept as it is, in its order."""
    out, done = [], set()
    remaining = {id(e): list(e.sources or ()) for e in equations}
    fused_at = {}
    for dest in dict.fromkeys(e.dest for e in equations):
        mine = [e for e in equations if e.dest == dest]
        for src in fluids:
            kw, used = _flags(mine, src)
            if kw is None:
                continue
            fused_at.setdefault(id(used[0]), []).append(
                FluidPairTerms(dest=dest, sources=[src], **kw))
            for e in used:
                remaining[id(e)].remove(src)
                done.add(id(e))
    for e in equations:
        out.extend(fused_at.get(id(e), []))
        if id(e) not in done:
            out.append(e)
        elif remaining[id(e)]:
            e.sources = remaining[id(e)]
            out.append(e)
    return out
