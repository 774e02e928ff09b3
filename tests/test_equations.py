"""Single equations evaluated on a few particles."""
import numpy as np
import pytest
from pysph.sph.equation import Group
from pysph.tools.sph_evaluator import SPHEvaluator

from pysph_adaptive.equations import MomentumPressure, MomentumPressureNoTension
from pysph_adaptive.kernels import YangKongKernel
from pysph_adaptive.scene import default_gas, default_liquid
from pysph_adaptive.scheme import make_fluid

DX = 1e-3


def _pair_accelerations(p_liquid, p_gas, cross):
    """x-accelerations of one liquid particle at x = 0 and one gas particle
    at x = DX, and the pair's total x-momentum rate."""
    liquid = make_fluid('liquid', [0.0], [0.0], DX, default_liquid())
    gas = make_fluid('gas', [DX], [0.0], DX, default_gas())
    liquid.p[:] = p_liquid
    gas.p[:] = p_gas
    eqs = [Group(equations=[
        MomentumPressure(dest='liquid', sources=['liquid']),
        cross(dest='liquid', sources=['gas']),
        MomentumPressure(dest='gas', sources=['gas']),
        cross(dest='gas', sources=['liquid'])])]
    ev = SPHEvaluator(arrays=[liquid, gas], equations=eqs, dim=2,
                      kernel=YangKongKernel(dim=2))
    ev.evaluate()
    a_l, a_g = liquid.au[0], gas.au[0]
    return a_l, a_g, liquid.m[0] * a_l + gas.m[0] * a_g


@pytest.mark.parametrize('p_liquid', [-2.4e4, 3e4])
def test_no_tension_cross_phase_pressure(p_liquid):
    """A liquid in tension pulls the gas particle towards it with Eq. (12)
    as printed; with the pressures clipped at zero it pushes it away (by
    the gas pressure alone).  With positive pressures the two agree.
    Both conserve the pair's momentum."""
    p_gas = 1e4
    a_l, a_g, rate = _pair_accelerations(p_liquid, p_gas, MomentumPressure)
    b_l, b_g, rate_nt = _pair_accelerations(p_liquid, p_gas,
                                            MomentumPressureNoTension)
    scale = abs(a_g) * default_gas().rho_ref * DX ** 2
    assert abs(rate) < 1e-12 * scale and abs(rate_nt) < 1e-12 * scale
    if p_liquid < 0:
        assert a_g < 0          # signed: the gas is pulled to the liquid
        assert b_g > 0          # no tension: it is pushed away
        # ... by the gas pressure alone: b_g / a_g = p_g / (p_l + p_g)
        assert np.isclose(b_g / a_g, p_gas / (p_liquid + p_gas), rtol=1e-12)
    else:
        assert np.isclose(a_g, b_g, rtol=1e-14) and np.isclose(a_l, b_l,
                                                               rtol=1e-14)
