"""Resuming a run from one of its output files (PySPH's
``--restart-file``).

PySPH's own restart loads only the output properties.  Here the file is
checked before anything is compiled (:func:`read_restart`), the scene is
built as usual (for its reference counts and attributes), then its arrays
are replaced by the file's, completed with every property and constant the
scheme needs, and the solver resumes at the file's time, step and dt
(:func:`resume`).  This works after split/merge changed the particle
counts.
"""
import os

from pysph.solver.utils import load

#: Properties a fluid array of a restart file must hold.
REQUIRED_FLUID = ('x', 'y', 'm', 'h', 'rho', 'u', 'v')


def read_restart(fname, phases, solids):
    """Load a restart file and check it holds the scene's arrays; raises
    ``ValueError`` naming the problem."""
    if not os.path.isfile(fname):
        raise ValueError('restart-file: no such file %r' % fname)
    try:
        data = load(fname)
        arrays = data['arrays']
        sd = data['solver_data']
        float(sd['t']), float(sd['dt']), int(sd['count'])
    except Exception as exc:
        raise ValueError('restart-file: cannot read %r as a PySPH output '
                         'file (%s: %s)' % (fname, type(exc).__name__, exc))
    expected = set(phases) | set(solids)
    if set(arrays) != expected:
        raise ValueError('restart-file: %r holds arrays %s, this scene needs'
                         ' %s' % (fname, sorted(arrays), sorted(expected)))
    for name, pa in arrays.items():
        missing = [p for p in REQUIRED_FLUID if p not in pa.properties]
        if name in phases and missing:
            raise ValueError('restart-file: array %r lacks %s'
                             % (name, missing))
    return data


def resume(app, data):
    """Replace ``app.particles`` by the restart file's arrays (in the
    scene's order, completed by the scheme) and set the solver's time,
    step and time step from it."""
    order = [pa.name for pa in app.particles]
    arrays = [data['arrays'][name] for name in order]
    app.scheme.setup_properties(arrays)
    app.particles = arrays
    sd = data['solver_data']
    app.solver.t = float(sd['t'])
    app.solver.dt = float(sd['dt']) * app.options.rescale_dt
    app.solver.count = int(sd['count'])
    integ = app.solver.integrator
    if hasattr(integ, 'resume_accelerations'):
        integ.resume_accelerations = all(
            'au' in pa.output_property_arrays for pa in arrays
            if pa.name in app.effects.phases)
