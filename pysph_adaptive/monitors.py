"""Run monitors: stop a diverging run cleanly, keeping its last good state.

:class:`StabilityMonitor` is a post-step tool (on by default in every
scene).  Every ``every`` steps (default: each output step) it checks

* NaN/inf in positions, velocities, density, pressure, mass, h;
* the density error :math:`\\max |\\rho-\\rho_r|/\\rho_r` per phase;
* the maximum speed against ``max_speed`` (m/s);
* fluid particles outside the domain box ``bounds`` (this also catches
  particles that crossed a bottom or side wall placed at the box edge);
* phase mixing: the fraction of a phase's particles that are *isolated*
  (no particle of their own phase inside their support :math:`2h`) and
  *enclosed* by the other phase (in 2D, no side open wider than
  ``mixing_open_angle`` without an other-phase particle within 2h): a
  liquid particle alone in the bulk of the gas or a gas particle trapped
  in the liquid.  A particle isolated at an edge (a lamella tip on a
  wall, a particle against a body) is recorded
  (``max_isolated_fraction``) but is not mixing.  In 3D every isolated
  particle counts;
* fluid particles inside a solid (in 2D: a wall, body or gate particle
  within 2.5 solid spacings on every side, ``wall_open_angle``), which
  the box bounds do not see for a moving body or a wall inside the box;
* total mass per phase, against its initial value (relative ``1e-10``);
* the particle count per phase within ``count_bounds`` times its
  initial count.

At every other step it checks the velocities alone (finite and below
``max_speed``; :meth:`StabilityMonitor.quick_check`), and a time step
that raises an error is stopped the same way
(:meth:`StabilityMonitor.stop_on_error`, called by the application).

When a check passes it keeps a copy of the particles (the last good
state).  On a violation it writes that state as an ordinary PySPH output
file ``<fname>_last_good_<step>.hdf5`` (or ``.npz``), a JSON report
``stability_report.json`` (which check, which particles, where, step and
time), prints one line and exits with status 3.  Earlier output files are
untouched.
"""
import json
import os

import numpy as np
from scipy.spatial import cKDTree
from pysph.solver.tools import Tool

from .scene import _check

#: Exit status of a run stopped by a monitor.
EXIT_STATUS = 3

CHECKED_PROPS = ('x', 'y', 'z', 'u', 'v', 'w', 'rho', 'p', 'm', 'h')

#: Default widest open angle (degrees) below which an isolated particle
#: counts as enclosed by the other phase (:func:`widest_open_angle`).  In
#: the bulk of a phase the widest angle without a neighbour within 2h is a
#: few tens of degrees; at a flat wall or a free edge it is 180 or more.
#: 120 lies between; the three dry-wall tips that were isolated had 166,
#: 173 and 178 degrees (docs/stability.md).
from .options import MIXING_OPEN_ANGLE  # noqa: E402  (the option table's)

#: Radius, in solid spacings, within which the solid particles around a
#: fluid particle are looked at, and the default widest open angle
#: (degrees) below which the fluid particle counts as inside a solid.
#: Measured on a square lattice of spacing 1 (4,000 random points inside
#: it; fluid in a slot one spacing high between two solids; fluid in a
#: square corner): within 2.5 spacings the widest open angle is at most
#: 38 degrees inside, at least 52 in the slot and 128 in the corner.
WALL_REACH = 2.5
WALL_OPEN_ANGLE = 45.0


#: Default monitor speed limit, in multiples of a scene's reference speed.
SPEED_FACTOR = 20
#: Default monitor bound on the liquid's |rho - rho_r| / rho_r.
LIQUID_DENSITY_ERROR = 0.1
#: Smallest default monitor bound on the gas's |rho - rho_r| / rho_r (see
#: :func:`default_gas_density_error`).
GAS_DENSITY_ERROR = 1.0


def default_max_speed(reference_speed, phase_props):
    """The speed limit without ``--max-speed`` (m/s): ``SPEED_FACTOR``
    (20) x the scene's reference speed, or the gas sound speed if larger
    (beyond it the weakly compressible gas model no longer holds, so a
    faster particle is a failure whatever the scene)."""
    lim = SPEED_FACTOR * reference_speed
    if 'gas' in phase_props:
        lim = max(lim, phase_props['gas'].c)
    return lim


def default_gas_density_error(reference_speed, phase_props):
    """The gas bound without ``--max-density-error``.

    An impact at speed U raises the pressure by at most the water-hammer
    pressure rho_l c_l U.  The gas next to it, at the same pressure, is
    compressed by (rho - rho_r) / rho_r = rho_l c_l U / (rho_g c_g^2)
    under the equation of state, Eq. (16): 4.3 for the drop impacts (c_l
    = 100, c_g = 300 m/s, U = 5 m/s).  A gas compressed beyond that is
    diverging, not squeezed; below it the compression can be physical (air
    trapped under a drop).  The bound is never below
    ``GAS_DENSITY_ERROR`` (1.0).
    """
    if 'liquid' not in phase_props or 'gas' not in phase_props:
        return GAS_DENSITY_ERROR
    liq, gas = phase_props['liquid'], phase_props['gas']
    if not (gas.rho_ref > 0 and gas.c > 0):
        return GAS_DENSITY_ERROR        # the scheme reports the bad value
    p_impact = liq.rho_ref * liq.c * reference_speed
    return float(max(GAS_DENSITY_ERROR,
                     p_impact / (gas.rho_ref * gas.c**2)))


def density_bounds(given, reference_speed, phase_props):
    """``{phase: bound}`` of the density monitor: ``given`` (liquid, gas)
    if not ``None``, else ``LIQUID_DENSITY_ERROR`` and
    :func:`default_gas_density_error`."""
    if given is not None:
        return dict(zip(('liquid', 'gas'), given))
    return dict(liquid=LIQUID_DENSITY_ERROR,
                gas=default_gas_density_error(reference_speed, phase_props))


def monitor_for(app):
    """The :class:`StabilityMonitor` of a scene's run, with the limits of
    its options or their defaults."""
    o = app.options
    max_speed = o.max_speed
    if max_speed is None:
        max_speed = default_max_speed(app.reference_speed(), app.phase_props)
    tol = app.max_density_error()
    return StabilityMonitor(
        app, {ph: pp.rho_ref for ph, pp in app.phase_props.items()},
        {ph: tol[ph] for ph in app.phase_props}, max_speed,
        bounds=app.fluid_bounds(), every=o.monitor_every,
        dim=app.scheme.dim, margin=0.5 * getattr(app, 'dx', 0.0),
        mixing_open_angle=o.mixing_open_angle)


def check_settings(max_speed, max_density_error, every,
                   mixing_open_angle=MIXING_OPEN_ANGLE):
    """Validate monitor limits (before any compile); raises ``ValueError``
    naming the option.  ``max_speed`` may be ``None`` (scene default)."""
    _check(0 < mixing_open_angle <= 360,
           "mixing-open-angle must be in (0, 360] degrees, got %r"
           % (mixing_open_angle,))
    _check(max_speed is None or max_speed > 0,
           "max-speed must be > 0 m/s, got %r" % (max_speed,))
    for ph, tol in max_density_error.items():
        _check(tol > 0, "max-density-error of the %s must be > 0, got %r"
               % (ph, tol))
    _check(every is None or (int(every) == every and every >= 1),
           "monitor-every must be an integer >= 1 (steps), got %r"
           % (every,))


def widest_open_angle(pos, reach, other, k=24):
    """The widest angle (degrees) around each point in ``pos`` (2D) with no
    point of ``other`` within ``reach``.

    It tells a particle *enclosed* by another phase (a liquid particle in
    the bulk of the gas: its other-phase neighbours surround it, and the
    widest open angle is a few tens of degrees) from one at an edge of the
    other phase (a lamella tip on a wall or a particle against a body: the
    side towards the wall is open, 180 degrees or more).  A point with no
    other point within reach gets 360.  Vectorised over the points; ``k``
    other points at most are considered per point.

    Parameters
    ----------
    pos : (n, 2) array
    reach : (n,) array, the search radius per point.
    other : (m, 2) array
    """
    n = len(pos)
    if n == 0:
        return np.zeros(0)
    if len(other) == 0:
        return np.full(n, 360.0)
    k = min(k, len(other))
    d, j = cKDTree(other).query(pos, k=k,
                                distance_upper_bound=float(np.max(reach)))
    d, j = d.reshape(n, k), j.reshape(n, k)
    near = d <= reach[:, None]
    jj = np.where(near, j, 0)
    ang = np.arctan2(other[jj, 1] - pos[:, 1:2], other[jj, 0] - pos[:, 0:1])
    # Far points sort last (4 pi is beyond every angle); their steps are
    # masked below.
    ang = np.sort(np.where(near, ang, 4 * np.pi), axis=1)
    count = near.sum(axis=1)
    rows = np.arange(n)
    first = ang[:, 0]
    last = ang[rows, np.maximum(count - 1, 0)]
    steps = np.diff(ang, axis=1)
    # Gaps between consecutive near points only.
    valid = np.arange(k - 1)[None, :] < (count - 1)[:, None]
    inner = np.where(valid, steps, 0.0).max(axis=1) if k > 1 else \
        np.zeros(n)
    wrap = first + 2 * np.pi - last
    gap = np.degrees(np.maximum(inner, wrap))
    return np.where(count > 0, gap, 360.0)


class StabilityViolation(SystemExit):
    """Raised (as a ``SystemExit`` with status 3) when a check fails."""

    def __init__(self, message, report):
        super(StabilityViolation, self).__init__(EXIT_STATUS)
        self.message = message
        self.report = report

    def __str__(self):
        return self.message


class StabilityMonitor(Tool):
    """Checks a running simulation and stops it cleanly on divergence.

    Parameters
    ----------
    app : pysph Application
        For ``particles``, ``output_dir`` and the file name.
    rho_ref : dict
        Reference density per fluid phase.
    max_density_error : dict
        Allowed :math:`\\max|\\rho-\\rho_r|/\\rho_r` per phase (> 0).
    max_speed : float
        Allowed speed, m/s (> 0); scenes use a multiple of their
        reference speed.
    bounds : tuple or None
        ``(lo, hi)`` of the fluid domain (per axis; use ``-inf``/``inf`` for
        an open or periodic side); a margin of one coarse spacing is
        allowed.
    max_mixed_fraction : float
        Allowed fraction of a phase's particles isolated in, and enclosed
        by, the other phase, in [0, 1].
    mixing_open_angle : float
        An isolated particle counts as enclosed when its widest open angle
        (:func:`widest_open_angle`) is below this, degrees in (0, 360];
        360 counts every isolated particle.
    wall_open_angle : float
        A fluid particle whose widest open angle to the solid arrays'
        particles is below this is inside a solid, degrees in [0, 90);
        0 turns the check off.
    count_bounds : tuple
        ``(low, high)`` factors on each phase's initial count.
    every : int or None
        Check every this many steps; ``None`` = at each output step.
    dim : int
    bulk_neighbours : float
        The density check covers particles with at least this many
        neighbours (``nnbr``, from the h update; default 14, half of
        :math:`N_r`).  A splash droplet of a few particles has no
        meaningful SPH density; the speed, bounds and NaN checks watch it.
        With constant h (no neighbour count) every particle is checked.
    """

    def __init__(self, app, rho_ref, max_density_error, max_speed,
                 bounds=None, max_mixed_fraction=0.02,
                 count_bounds=(0.05, 20.0), every=None, dim=2,
                 margin=0.0, bulk_neighbours=14.0,
                 mixing_open_angle=MIXING_OPEN_ANGLE,
                 wall_open_angle=WALL_OPEN_ANGLE):
        _check(max_speed is not None, "max_speed must be given (m/s)")
        check_settings(max_speed, max_density_error, every,
                       mixing_open_angle)
        _check(0 <= max_mixed_fraction <= 1, "max_mixed_fraction must be in "
               "[0, 1], got %r" % (max_mixed_fraction,))
        self.app = app
        self.rho_ref = dict(rho_ref)
        self.max_density_error = dict(max_density_error)
        self.max_speed = float(max_speed)
        self.bounds = bounds
        self.margin = margin
        self.max_mixed_fraction = max_mixed_fraction
        self.mixing_open_angle = float(mixing_open_angle)
        _check(0 <= wall_open_angle < 90, "wall_open_angle must be in [0, "
               "90) degrees (0: no check), got %r" % (wall_open_angle,))
        self.wall_open_angle = float(wall_open_angle)
        self.count_bounds = count_bounds
        self.every = every
        self.dim = dim
        self.bulk_neighbours = bulk_neighbours
        self.arrays = list(app.particles)
        self.fluids = [pa for pa in self.arrays if pa.name in self.rho_ref]
        self.mass0 = {pa.name: float(np.sum(pa.m)) for pa in self.fluids}
        self.count0 = {pa.name: pa.get_number_of_particles(real=True)
                       for pa in self.fluids}
        self.extremes = {}
        self.checks = 0
        self._good = None
        self._good_data = None
        self._snapshot(None)

    # -- the checks ---------------------------------------------------------
    def check(self):
        """Return ``None`` if all is well, else a report dict."""
        self.checks += 1
        for pa in self.fluids:
            name = pa.name
            n = pa.get_number_of_particles(real=True)
            for prop in CHECKED_PROPS:
                vals = pa.get(prop)
                bad = np.flatnonzero(~np.isfinite(vals))
                if len(bad):
                    return self._report('non-finite %s' % prop, pa, bad)
            err = np.abs(pa.rho / self.rho_ref[name] - 1.0)
            if 'nnbr' in pa.properties and np.any(pa.nnbr > 0):
                err = np.where(pa.nnbr >= self.bulk_neighbours, err, 0.0)
            self._extreme(name, 'max_density_error', err.max() if n else 0)
            bad = np.flatnonzero(err > self.max_density_error[name])
            if len(bad):
                return self._report(
                    'density error %.3g > %.3g' % (err.max(),
                                                   self.max_density_error[
                                                       name]), pa, bad)
            speed = np.sqrt(pa.u**2 + pa.v**2 + pa.w**2)
            self._extreme(name, 'max_speed', speed.max() if n else 0)
            report = self._speed_report(pa, speed)
            if report is not None:
                return report
            if self.bounds is not None:
                pos = self._pos(pa)
                lo = np.asarray(self.bounds[0], float)[:self.dim] - self.margin
                hi = np.asarray(self.bounds[1], float)[:self.dim] + self.margin
                bad = np.flatnonzero(np.any((pos < lo) | (pos > hi), axis=1))
                if len(bad):
                    return self._report('particles outside the domain %s-%s'
                                        % (lo.tolist(), hi.tolist()), pa, bad)
            m = float(np.sum(pa.m))
            if abs(m - self.mass0[name]) > 1e-10 * self.mass0[name]:
                return self._report('total mass changed by %.3g (relative)'
                                    % ((m - self.mass0[name]) /
                                       self.mass0[name]), pa, np.zeros(0, int))
            lo_c, hi_c = self.count_bounds
            if not lo_c * self.count0[name] <= n <= hi_c * self.count0[name]:
                return self._report('particle count %d outside [%g, %g] x '
                                    'initial %d' % (n, lo_c, hi_c,
                                                    self.count0[name]),
                                    pa, np.zeros(0, int))
        mixed = self._mixing()
        if mixed is not None:
            return mixed
        return self._inside_solids()

    def _inside_solids(self):
        """Fluid particles inside a solid (a wall, a body, a gate): within
        ``WALL_REACH`` solid spacings around the particle every side has a
        solid particle, i.e. the widest open angle
        (:func:`widest_open_angle`) is below ``wall_open_angle``.  Beside a
        wall the fluid side is open (180 degrees), in a square corner more
        than a quarter, in a slot one spacing high at least 52 degrees on
        either side, inside a solid at most 38 (``WALL_REACH``).  A
        particle counts once it is about two spacings past the solid's
        surface.  The solids are the non-fluid arrays with a volume ``V``
        (``make_solid``), whose spacing is ``sqrt(V)``.  2D only."""
        solids = [pa for pa in self.arrays if pa.name not in self.rho_ref
                  and 'V' in pa.properties
                  and pa.get_number_of_particles(real=True)]
        if self.dim != 2 or not solids or self.wall_open_angle <= 0:
            return None
        wall = np.concatenate([self._pos(pa) for pa in solids])
        spacing = np.concatenate([np.sqrt(pa.V) for pa in solids])
        tree = cKDTree(wall)
        for pa in self.fluids:
            if not pa.get_number_of_particles(real=True):
                continue
            pos = self._pos(pa)
            d, j = tree.query(pos, k=1)
            reach = WALL_REACH * spacing[j]
            near = np.flatnonzero(d < reach)
            gap = widest_open_angle(pos[near], reach[near], wall)
            inside = near[gap < self.wall_open_angle]
            self._extreme(pa.name, 'max_inside_solids', len(inside))
            if len(inside):
                return self._report(
                    '%d %s particles inside a solid (a solid particle within'
                    ' %g spacings on every side: no side open wider than %g'
                    ' degrees)' % (len(inside), pa.name, WALL_REACH,
                                   self.wall_open_angle), pa, inside)
        return None

    def _mixing(self):
        if len(self.fluids) < 2 or self.max_mixed_fraction >= 1:
            return None
        for pa in self.fluids:
            n = pa.get_number_of_particles(real=True)
            if n < 2:
                continue
            pos = self._pos(pa)
            d, _ = cKDTree(pos).query(pos, k=2)
            alone = d[:, 1] > 2.0 * pa.h
            self._extreme(pa.name, 'max_isolated_fraction', alone.mean())
            mixed = alone.copy()
            if self.dim == 2 and self.mixing_open_angle < 360 and \
                    alone.any():
                other = np.concatenate([
                    self._pos(o) for o in self.fluids if o is not pa])
                idx = np.flatnonzero(alone)
                gap = widest_open_angle(pos[idx], 2.0 * pa.h[idx], other)
                mixed[idx] = gap < self.mixing_open_angle
            frac = mixed.mean()
            self._extreme(pa.name, 'max_mixed_fraction', frac)
            if frac > self.max_mixed_fraction:
                return self._report(
                    'phase mixing: %.2g%% of %s particles have no %s '
                    'neighbour within 2h and are enclosed by the other '
                    'phase (no side open wider than %g degrees; allowed '
                    '%.2g%%)' % (100 * frac, pa.name, pa.name,
                                 self.mixing_open_angle,
                                 100 * self.max_mixed_fraction), pa,
                    np.flatnonzero(mixed))
        return None

    def _pos(self, pa):
        return np.column_stack([pa.get(c) for c in ('x', 'y', 'z')[:self.dim]])

    def _extreme(self, phase, key, val):
        d = self.extremes.setdefault(phase, {})
        d[key] = max(d.get(key, 0.0), float(val))

    def _report(self, what, pa, idx):
        idx = np.asarray(idx, dtype=int)[:20]
        rep = dict(check=what, array=pa.name, count=int(len(idx)),
                   uid=pa.uid[idx].tolist() if 'uid' in pa.properties
                   else idx.tolist(),
                   positions=self._pos(pa)[idx].tolist())
        return rep

    # -- snapshots and stopping ------------------------------------------
    def _snapshot(self, solver):
        self._good = [pa.extract_particles(
            np.arange(pa.get_number_of_particles(real=True)))
            for pa in self.arrays]
        for src, dst in zip(self.arrays, self._good):
            dst.set_name(src.name)
            dst.set_output_arrays(src.output_property_arrays)
        if solver is None:          # the initial state
            self._good_data = dict(t=0.0, dt=0.0, count=0)
        else:
            self._good_data = dict(t=solver.t + solver.dt, dt=solver.dt,
                                   count=solver.count + 1)

    def _stop(self, solver, report):
        from pysph.solver.utils import dump
        out = getattr(self.app, 'output_dir', '.')
        report.update(step=int(solver.count + 1), t=float(solver.t +
                                                          solver.dt))
        fname = None
        if self._good is not None:
            base = os.path.join(out, '%s_last_good_%05d' % (
                getattr(self.app, 'fname', 'run'), self._good_data['count']))
            dump(base, self._good, self._good_data, detailed_output=False,
                 only_real=True)
            fname = base
            report['last_good'] = dict(self._good_data,
                                       file=os.path.basename(base))
        report['extremes'] = self.extremes
        with open(os.path.join(out, 'stability_report.json'), 'w') as fp:
            json.dump(report, fp, indent=2)
        where = ''
        if report['array']:
            where = (' in %r (%d particles, e.g. uid %s at %s)'
                     % (report['array'], report['count'], report['uid'][:3],
                        np.round(report['positions'][:1], 6).tolist()))
        msg = ('pysph_adaptive: run stopped at step %d, t = %.4g s: %s%s; '
               'last good state: %s; report: stability_report.json'
               % (report['step'], report['t'], report['check'], where,
                  fname or 'none'))
        print(msg)
        raise StabilityViolation(msg, report)

    def quick_check(self):
        """The every-step guard: non-finite or too fast velocities only
        (vectorised: 0.3 ms at 37,400 fluid particles, against about 0.1 s
        for their time step).  A run can diverge within the
        steps between two full checks -- the cylinder with p_r = 5e4 Pa
        went from 79 m/s at step 500 to a crash of the neighbour search
        before step 1000 -- and this stops it at the step it happens."""
        for pa in self.fluids:
            if not pa.get_number_of_particles(real=True):
                continue
            speed = np.sqrt(pa.u**2 + pa.v**2 + pa.w**2)
            if np.all(speed <= self.max_speed):       # False for NaN too
                continue
            finite = np.isfinite(speed)
            if not finite.all():
                return self._report('non-finite velocity', pa,
                                    np.flatnonzero(~finite))
            self._extreme(pa.name, 'max_speed', speed.max())
            return self._speed_report(pa, speed)
        return None

    def _speed_report(self, pa, speed):
        """The report for particles of ``pa`` faster than ``max_speed``,
        or ``None``."""
        bad = np.flatnonzero(speed > self.max_speed)
        if not len(bad):
            return None
        return self._report('speed %.3g m/s > %.3g m/s'
                            % (speed.max(), self.max_speed), pa, bad)

    def stop_on_error(self, solver, exc):
        """Stop cleanly when the time step itself raised (e.g. PySPH's
        neighbour search giving up on particles that flew far away): the
        last good state and a report are written as for a failed check."""
        report = dict(check='the time step failed: %s: %s'
                      % (type(exc).__name__, str(exc).strip()[:200]),
                      array='', count=0, uid=[], positions=[])
        self._stop(solver, report)

    def post_step(self, solver):
        every = self.every or getattr(solver, 'pfreq', 100)
        if (solver.count + 1) % every:
            report = self.quick_check()
            if report is not None:
                self._stop(solver, report)
            return
        report = self.check()
        if report is not None:
            self._stop(solver, report)
        self._snapshot(solver)
