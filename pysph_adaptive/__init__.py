"""Adaptive particle resolution for multiphase (liquid-gas) SPH on PySPH,
after Yang & Kong, "Adaptive resolution for multiphase smoothed particle
hydrodynamics"."""
__version__ = '0.1.0'

from .kernels import YangKongKernel  # noqa: F401
from .scene import (SceneEffects, PhaseProperties, default_liquid,  # noqa: F401
                    default_gas, PHASES)
from .adaptivity import AdaptivePhase  # noqa: F401
