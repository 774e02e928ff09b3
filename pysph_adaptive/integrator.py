"""Integrator steps for the Yang & Kong scheme (PySPH ``PECIntegrator``).

Predict-evaluate-correct, one force evaluation per step:

* predict to t + dt/2: u* = u0 + dt/2 a, x* = x0 + dt/2 u*, rho* = rho0 + dt/2 drho;
* evaluate a, drho at the predicted state;
* correct: u = u0 + dt a, x = x0 + dt (u0 + u)/2, rho = rho0 + dt drho.

Positions move with the particle velocity (no XSPH), so no equation is
needed for dx/dt.  The ``Shifted*`` steps add the particle shift of
:class:`~pysph_adaptive.equations.ParticleShift` to the corrected position,
for the phases a scene shifts.
"""
from pysph.sph.integrator import PECIntegrator
from pysph.sph.integrator_step import IntegratorStep


class RestartablePECIntegrator(PECIntegrator):
    """PySPH's ``PECIntegrator`` that can resume a run exactly.

    The predictor of a step uses the accelerations of the previous step's
    evaluation (at its predicted half-step state), so they are part of the
    state.  On a restart they and the per-particle time-step limits are read
    from the file, and the solver's initial evaluation (at the restart
    state, which would give different accelerations) is skipped once.
    """

    #: Set by the application when it resumes from a restart file.
    resume_accelerations = False

    def one_timestep(self, t, dt):
        """PySPH's predict-evaluate-correct step, with the domain update
        after the corrector reduced to a box-wrap (:meth:`wrap_domain`).

        PySPH remakes the ghosts after both stages.  The ghosts made after
        the corrector are read by no equation: the next evaluation follows
        the next predictor, which remakes them, and the post-step tools and
        the output read the real particles (the Shepard filter and the
        adaptivity tool make their own, ``ShepardReinitialisation``,
        ``AdaptivityTool.rebuild_nnps``).  This body runs inside PySPH's
        compiled integrator, whose ``integrator`` attribute is this
        object.
        """
        self.initialize()
        self.stage1()
        self.update_domain()
        self.do_post_stage(0.5*dt, 1)
        self.compute_accelerations()
        self.stage2()
        self.integrator.wrap_domain()
        self.do_post_stage(dt, 2)

    def wrap_domain(self):
        """Box-wrap the particles and drop the ghosts
        (``FastGhostDomainManager.wrap``), or PySPH's full domain update
        for other domain managers."""
        domain = getattr(self.nnps, 'domain', None)
        wrap = getattr(getattr(domain, 'manager', None), 'wrap', None)
        if wrap is None:
            self.update_domain()
        else:
            wrap()

    def initial_acceleration(self, t, dt):
        if self.resume_accelerations:
            self.resume_accelerations = False
            return
        super(RestartablePECIntegrator, self).initial_acceleration(t, dt)


class FluidStep(IntegratorStep):
    """Predictor-corrector step for fluid particles at constant h."""

    def initialize(self, d_idx, d_x0, d_y0, d_z0, d_x, d_y, d_z, d_u0, d_v0,
                   d_w0, d_u, d_v, d_w, d_rho0, d_rho):
        d_x0[d_idx] = d_x[d_idx]
        d_y0[d_idx] = d_y[d_idx]
        d_z0[d_idx] = d_z[d_idx]
        d_u0[d_idx] = d_u[d_idx]
        d_v0[d_idx] = d_v[d_idx]
        d_w0[d_idx] = d_w[d_idx]
        d_rho0[d_idx] = d_rho[d_idx]

    def stage1(self, d_idx, d_x0, d_y0, d_z0, d_x, d_y, d_z, d_u0, d_v0,
               d_w0, d_u, d_v, d_w, d_rho0, d_rho, d_au, d_av, d_aw, d_arho,
               dt):
        dtb2 = 0.5 * dt
        d_u[d_idx] = d_u0[d_idx] + dtb2 * d_au[d_idx]
        d_v[d_idx] = d_v0[d_idx] + dtb2 * d_av[d_idx]
        d_w[d_idx] = d_w0[d_idx] + dtb2 * d_aw[d_idx]
        d_x[d_idx] = d_x0[d_idx] + dtb2 * d_u[d_idx]
        d_y[d_idx] = d_y0[d_idx] + dtb2 * d_v[d_idx]
        d_z[d_idx] = d_z0[d_idx] + dtb2 * d_w[d_idx]
        d_rho[d_idx] = d_rho0[d_idx] + dtb2 * d_arho[d_idx]

    def stage2(self, d_idx, d_x0, d_y0, d_z0, d_x, d_y, d_z, d_u0, d_v0,
               d_w0, d_u, d_v, d_w, d_rho0, d_rho, d_au, d_av, d_aw, d_arho,
               dt):
        dtb2 = 0.5 * dt
        d_u[d_idx] = d_u0[d_idx] + dt * d_au[d_idx]
        d_v[d_idx] = d_v0[d_idx] + dt * d_av[d_idx]
        d_w[d_idx] = d_w0[d_idx] + dt * d_aw[d_idx]
        d_x[d_idx] = d_x0[d_idx] + dtb2 * (d_u0[d_idx] + d_u[d_idx])
        d_y[d_idx] = d_y0[d_idx] + dtb2 * (d_v0[d_idx] + d_v[d_idx])
        d_z[d_idx] = d_z0[d_idx] + dtb2 * (d_w0[d_idx] + d_w[d_idx])
        d_rho[d_idx] = d_rho0[d_idx] + dt * d_arho[d_idx]


class FluidVariableHStep(FluidStep):
    """:class:`FluidStep` that also applies the Eq. (8)/(9) update: the
    ``h_new`` computed during the step's evaluation becomes ``h`` at the end
    of the step, so h is updated every time step (Yang & Kong, Sec. 2)."""

    def stage2(self, d_idx, d_x0, d_y0, d_z0, d_x, d_y, d_z, d_u0, d_v0,
               d_w0, d_u, d_v, d_w, d_rho0, d_rho, d_au, d_av, d_aw, d_arho,
               d_h, d_h_new, dt):
        dtb2 = 0.5 * dt
        d_u[d_idx] = d_u0[d_idx] + dt * d_au[d_idx]
        d_v[d_idx] = d_v0[d_idx] + dt * d_av[d_idx]
        d_w[d_idx] = d_w0[d_idx] + dt * d_aw[d_idx]
        d_x[d_idx] = d_x0[d_idx] + dtb2 * (d_u0[d_idx] + d_u[d_idx])
        d_y[d_idx] = d_y0[d_idx] + dtb2 * (d_v0[d_idx] + d_v[d_idx])
        d_z[d_idx] = d_z0[d_idx] + dtb2 * (d_w0[d_idx] + d_w[d_idx])
        d_rho[d_idx] = d_rho0[d_idx] + dt * d_arho[d_idx]
        d_h[d_idx] = d_h_new[d_idx]


class PrescribedMotionStep(IntegratorStep):
    """Moves solid particles with their own (prescribed) velocity ``u, v, w``.

    Used for the lifting gate of the dam break; the velocity is set by the
    scene and not changed by the fluid.
    """

    def initialize(self, d_idx, d_x0, d_y0, d_z0, d_x, d_y, d_z):
        d_x0[d_idx] = d_x[d_idx]
        d_y0[d_idx] = d_y[d_idx]
        d_z0[d_idx] = d_z[d_idx]

    def stage1(self, d_idx, d_x0, d_y0, d_z0, d_x, d_y, d_z, d_u, d_v, d_w,
               dt):
        dtb2 = 0.5 * dt
        d_x[d_idx] = d_x0[d_idx] + dtb2 * d_u[d_idx]
        d_y[d_idx] = d_y0[d_idx] + dtb2 * d_v[d_idx]
        d_z[d_idx] = d_z0[d_idx] + dtb2 * d_w[d_idx]

    def stage2(self, d_idx, d_x0, d_y0, d_z0, d_x, d_y, d_z, d_u, d_v, d_w,
               dt):
        d_x[d_idx] = d_x0[d_idx] + dt * d_u[d_idx]
        d_y[d_idx] = d_y0[d_idx] + dt * d_v[d_idx]
        d_z[d_idx] = d_z0[d_idx] + dt * d_w[d_idx]


class RigidTranslationStep(IntegratorStep):
    """Predictor-corrector step of a rigid body's particles under the body
    acceleration ``abx, aby, abz`` of
    :class:`~pysph_adaptive.equations.RigidBodyAcceleration`.  Every
    particle of the body gets the same acceleration, so the body stays
    rigid."""

    def initialize(self, d_idx, d_x0, d_y0, d_z0, d_x, d_y, d_z, d_u0, d_v0,
                   d_w0, d_u, d_v, d_w):
        d_x0[d_idx] = d_x[d_idx]
        d_y0[d_idx] = d_y[d_idx]
        d_z0[d_idx] = d_z[d_idx]
        d_u0[d_idx] = d_u[d_idx]
        d_v0[d_idx] = d_v[d_idx]
        d_w0[d_idx] = d_w[d_idx]

    def stage1(self, d_idx, d_x0, d_y0, d_z0, d_x, d_y, d_z, d_u0, d_v0,
               d_w0, d_u, d_v, d_w, d_abx, d_aby, d_abz, dt):
        dtb2 = 0.5 * dt
        d_u[d_idx] = d_u0[d_idx] + dtb2 * d_abx[d_idx]
        d_v[d_idx] = d_v0[d_idx] + dtb2 * d_aby[d_idx]
        d_w[d_idx] = d_w0[d_idx] + dtb2 * d_abz[d_idx]
        d_x[d_idx] = d_x0[d_idx] + dtb2 * d_u[d_idx]
        d_y[d_idx] = d_y0[d_idx] + dtb2 * d_v[d_idx]
        d_z[d_idx] = d_z0[d_idx] + dtb2 * d_w[d_idx]

    def stage2(self, d_idx, d_x0, d_y0, d_z0, d_x, d_y, d_z, d_u0, d_v0,
               d_w0, d_u, d_v, d_w, d_abx, d_aby, d_abz, dt):
        dtb2 = 0.5 * dt
        d_u[d_idx] = d_u0[d_idx] + dt * d_abx[d_idx]
        d_v[d_idx] = d_v0[d_idx] + dt * d_aby[d_idx]
        d_w[d_idx] = d_w0[d_idx] + dt * d_abz[d_idx]
        d_x[d_idx] = d_x0[d_idx] + dtb2 * (d_u0[d_idx] + d_u[d_idx])
        d_y[d_idx] = d_y0[d_idx] + dtb2 * (d_v0[d_idx] + d_v[d_idx])
        d_z[d_idx] = d_z0[d_idx] + dtb2 * (d_w0[d_idx] + d_w[d_idx])


class ShiftedFluidStep(FluidStep):
    """:class:`FluidStep` whose corrected position also takes the particle
    shift ``shx, shy, shz`` of :class:`~pysph_adaptive.equations.ParticleShift`
    computed during the step's evaluation."""

    def stage2(self, d_idx, d_x0, d_y0, d_z0, d_x, d_y, d_z, d_u0, d_v0,
               d_w0, d_u, d_v, d_w, d_rho0, d_rho, d_au, d_av, d_aw, d_arho,
               d_shx, d_shy, d_shz, dt):
        dtb2 = 0.5 * dt
        d_u[d_idx] = d_u0[d_idx] + dt * d_au[d_idx]
        d_v[d_idx] = d_v0[d_idx] + dt * d_av[d_idx]
        d_w[d_idx] = d_w0[d_idx] + dt * d_aw[d_idx]
        d_x[d_idx] = d_x0[d_idx] + dtb2 * (d_u0[d_idx] + d_u[d_idx]) + d_shx[d_idx]
        d_y[d_idx] = d_y0[d_idx] + dtb2 * (d_v0[d_idx] + d_v[d_idx]) + d_shy[d_idx]
        d_z[d_idx] = d_z0[d_idx] + dtb2 * (d_w0[d_idx] + d_w[d_idx]) + d_shz[d_idx]
        d_rho[d_idx] = d_rho0[d_idx] + dt * d_arho[d_idx]


class ShiftedFluidVariableHStep(FluidVariableHStep):
    """:class:`FluidVariableHStep` with the particle shift of
    :class:`ShiftedFluidStep`.  PySPH builds each step method from its own
    source (no ``super()`` calls), so ``stage2`` is written out again."""

    def stage2(self, d_idx, d_x0, d_y0, d_z0, d_x, d_y, d_z, d_u0, d_v0,
               d_w0, d_u, d_v, d_w, d_rho0, d_rho, d_au, d_av, d_aw, d_arho,
               d_shx, d_shy, d_shz, d_h, d_h_new, dt):
        dtb2 = 0.5 * dt
        d_u[d_idx] = d_u0[d_idx] + dt * d_au[d_idx]
        d_v[d_idx] = d_v0[d_idx] + dt * d_av[d_idx]
        d_w[d_idx] = d_w0[d_idx] + dt * d_aw[d_idx]
        d_x[d_idx] = d_x0[d_idx] + dtb2 * (d_u0[d_idx] + d_u[d_idx]) + d_shx[d_idx]
        d_y[d_idx] = d_y0[d_idx] + dtb2 * (d_v0[d_idx] + d_v[d_idx]) + d_shy[d_idx]
        d_z[d_idx] = d_z0[d_idx] + dtb2 * (d_w0[d_idx] + d_w[d_idx]) + d_shz[d_idx]
        d_rho[d_idx] = d_rho0[d_idx] + dt * d_arho[d_idx]
        d_h[d_idx] = d_h_new[d_idx]
