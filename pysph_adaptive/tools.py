"""Post-step tools: Shepard density re-initialisation (Eq. 17)."""
from pysph.solver.tools import Tool


class ShepardReinitialisation(Tool):
    r"""Re-initialise density with the Shepard filter every ``every`` steps.

    Eq. (17) of Yang & Kong with the cubic spline of Eq. (18), each phase
    summed over its own particles only.  Runs between steps (post-step) in
    its own compiled evaluator, so the integrator's saved state (``rho0``)
    stays consistent.  With a ``domain`` (the application's
    ``DomainManager``) the ghosts (periodic/mirror) are made first and are
    sources, as after a domain update in the step.
    """

    def __init__(self, particles, phases, dim, every=20, domain=None):
        if int(every) != every or every < 1:
            raise ValueError("every (Shepard interval) must be an integer "
                             ">= 1, got %r" % (every,))
        self.every = int(every)
        self.arrays = [pa for pa in particles if pa.name in phases]
        self.dim = dim
        self.domain = domain
        self._eval = None
        self.calls = 0
        # Compile now (set-up time), not inside the first time step.
        self._evaluator()

    def _evaluator(self):
        if self._eval is None:
            from pysph.sph.equation import Group
            from pysph.tools.sph_evaluator import SPHEvaluator
            from .equations import ShepardDensity
            from .kernels import shepard_kernel
            eqs = [Group(equations=[ShepardDensity(dest=pa.name,
                                                   sources=[pa.name])],
                         real=True, name='shepard_' + pa.name)
                   for pa in self.arrays]
            self._eval = SPHEvaluator(arrays=self.arrays, equations=eqs,
                                      dim=self.dim,
                                      kernel=shepard_kernel(self.dim))
        return self._eval

    def apply(self):
        """Run the filter now."""
        if self.domain is not None:
            self.domain.update()
        ev = self._evaluator()
        ev.update()
        ev.evaluate()
        self.calls += 1

    def post_step(self, solver):
        if solver.count % self.every == 0:
            self.apply()
