"""The fused fluid--fluid pair terms (``--pair-terms fused``) give the
reference classes' sums to round-off.

Each scene runs 20 steps (so that the flow, the artificial viscosity and
the shifting are all active), then the same state is evaluated once with
the reference classes and once fused; every rate the forces group writes
(accelerations, density rates, shift, neighbour numbers, the time-step
limit, the body force) must agree to 1e-12 of its largest value.  The
box covers the forms no scene uses by default (no continuity across
phases for the liquid, signed cross-phase pressure, the interface term;
continuity as printed is the same-phase form, which every case checks).
"""
import numpy as np
import pytest
from pysph.tools.sph_evaluator import SPHEvaluator

from pysph_adaptive.fused import FluidPairTerms, fuse_pair_terms
from pysph_adaptive.scenes import scene_class
from pysph_adaptive.testing import BoxScene, DropBox3D

TOL = 1e-12
RATES = ('au', 'av', 'aw', 'arho', 'shx', 'shy', 'shz', 'nnbr', 'hsum',
         'mumax', 'h_new', 'dt_adapt', 'fx', 'fy', 'abx', 'aby')
BOX = ['--nx', 16, '--ny', 16, '--gravity', 9.81, '--shake', 0.05,
       '--continuity-across', 'one-way', '--cross-phase-pressure', 'signed',
       '--interface-eps', 0.08, '--shift-coeff', 1.0]
CASES = {
    'dam_break_gate': (None, ['--dx', 0.006, '--dx-max', 0.024]),
    'drop_impact_wet': (None, []),
    'box': (BoxScene, BOX),
    'drop_impact_wet_volume_count': (scene_class('drop_impact_wet'), [
        '--neighbour-count', 'volume']),
}
SLOW = {
    'cylinder_water_entry': (None, ['--dx', 0.008, '--dx-max', 0.032]),
    'drop_impact_pool': (None, ['--cr-gas', 1.2, '--cr-liquid', 1.2]),
    'drop_impact_dry': (None, ['--drops', 3]),
    'box_3d': (DropBox3D, ['--speed', 2.0]),
}


def rates_both_ways(tmp_path, name, cls, args):
    app = (cls or scene_class(name))(fname=name)
    app.setup(['-d', str(tmp_path), '-q', '--max-steps', '20',
               '--disable-output'] + [str(a) for a in args])
    app.solver.solve()
    parts = app.particles
    state = {pa.name: {p: pa.get(p).copy() for p in pa.properties}
             for pa in parts}
    scheme = app.scheme
    out = {}
    for mode in ('separate', 'fused'):
        for pa in parts:                       # the same state each time
            for p, v in state[pa.name].items():
                pa.get(p)[:] = v
        scheme.pair_terms = mode
        groups = scheme.get_equations()
        if mode == 'fused':
            assert any(isinstance(e, FluidPairTerms)
                       for g in groups for e in g.equations)
        SPHEvaluator(parts, groups, dim=app.solver.dim,
                     kernel=app.solver.kernel).evaluate(app.solver.t,
                                                        app.solver.dt)
        out[mode] = {(pa.name, p): pa.get(p).copy() for pa in parts
                     for p in RATES if p in pa.properties}
    return out['separate'], out['fused']


def assert_same_rates(ref, fused):
    checked = 0
    for key, a in ref.items():
        b = fused[key]
        scale = np.abs(a).max()
        assert np.all(np.isfinite(b)), key
        err = np.abs(a - b).max() / scale if scale > 0 else np.abs(b).max()
        assert err <= TOL, (key, err)
        checked += scale > 0
    assert checked >= 8


@pytest.mark.parametrize('name', list(CASES))
def test_fused_pair_terms_equal_the_reference_classes(tmp_path, name):
    assert_same_rates(*rates_both_ways(tmp_path, name, *CASES[name]))


@pytest.mark.slow
@pytest.mark.parametrize('name', list(SLOW))
def test_fused_pair_terms_equal_the_reference_classes_slow(tmp_path, name):
    assert_same_rates(*rates_both_ways(tmp_path, name, *SLOW[name]))


def test_fusing_keeps_the_solid_terms_and_their_order():
    from pysph_adaptive import equations as eq
    fluids = ['liquid', 'gas']
    refs = [eq.ContinuityEquation(dest='gas', sources=['gas']),
            eq.ContinuityOtherPhase(dest='gas', sources=['liquid']),
            eq.ContinuitySolid(dest='gas', sources=['wall']),
            eq.MomentumPressure(dest='gas', sources=fluids, p_b=3.0),
            eq.MonaghanArtificialViscosity(dest='gas', sources=fluids),
            eq.NeighbourCount(dest='gas', sources=fluids + ['wall']),
            eq.Gravity(dest='gas', sources=None, gy=-9.81)]
    out = fuse_pair_terms(refs, fluids)
    fused = [e for e in out if isinstance(e, FluidPairTerms)]
    assert [e.sources for e in fused] == [['gas'], ['liquid']]
    by_source = {e.sources[0]: e for e in fused}
    assert by_source['gas'].continuity == 1
    assert by_source['liquid'].continuity == 2
    assert all(e.p_b == 3.0 and e.count == 1 for e in fused)
    kept = [type(e).__name__ for e in out if not isinstance(e,
                                                            FluidPairTerms)]
    assert kept == ['ContinuitySolid', 'NeighbourCount', 'Gravity']
    assert out[-2].sources == ['wall']
