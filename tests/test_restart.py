"""--restart-file resumes a run exactly, also after split/merge changed
the particle counts; bad restart files are refused before compiling."""
import numpy as np
import pytest
from pysph.solver.utils import get_files, load

from pysph_adaptive.testing import BoxScene

# A flat interface at rest in a periodic box: the first band refresh
# (step 20) splits and merges, so the file of step 90 has other counts
# than the start; 90 is between band refreshes (every 20 steps), so the
# restarted run must keep the file's reference spacings.
STATIC = ['--periodic', '--nx', 24, '--ny', 24, '--dx', 1e-3,
          '--liquid-fraction', 0.3, '--c-liquid', 20, '--c-gas', 30,
          '--p-ref', 60, '--adaptive', '--cr-gas', 1.2, '--gamma-m', 0.7,
          '--coarsen', 2, '--band-every', 20, '--tf', 1, '--max-steps', 300,
          '--pfreq', 90]


# reorder every 200 steps (the default: not at the restart step) and every
# 90 (at the restart step: both runs sort there, SpatialReorder.pre_step)
@pytest.mark.parametrize('reorder', ['200', '90'])
def test_restart_after_split_merge_reproduces_the_run(run, tmp_path,
                                                      reorder):
    full = run(BoxScene(fname='full'), tmp_path / 'full', *STATIC,
               '--reorder-every', reorder)
    steps, events = np.array(full.adaptivity_tool().event_history).T
    assert events[steps <= 90].sum() > 0
    files = get_files(str(tmp_path / 'full'), 'full')
    start, mid = load(files[0])['arrays'], load(files[1])['arrays']
    assert sum(len(mid[p].get('x')) != len(start[p].get('x'))
               for p in ('liquid', 'gas')) > 0
    run(BoxScene(fname='rest'), tmp_path / 'rest', *STATIC,
        '--reorder-every', reorder, '--restart-file', files[1])
    a = load(files[-1])
    b = load(get_files(str(tmp_path / 'rest'), 'rest')[-1])
    assert a['solver_data']['count'] == b['solver_data']['count'] == 300
    assert a['solver_data']['t'] == b['solver_data']['t']
    for ph in ('liquid', 'gas'):
        pa, pb = a['arrays'][ph], b['arrays'][ph]
        # the same order in memory: both runs sorted at the same steps
        assert np.array_equal(pa.get('uid'), pb.get('uid'))
        ia, ib = np.argsort(pa.get('uid')), np.argsort(pb.get('uid'))
        assert np.array_equal(pa.get('uid')[ia], pb.get('uid')[ib])
        for prop in pa.output_property_arrays:
            assert np.array_equal(pa.get(prop)[ia], pb.get(prop)[ib]), prop


def restarted(run, tmp_path, name, args, restart_index=1):
    """A scene run in full and again from its output ``restart_index``;
    returns the two last outputs and the restarted app."""
    from pysph_adaptive.scenes import scene_class
    full = run(scene_class(name)(fname='full'), tmp_path / 'full', *args)
    files = get_files(str(tmp_path / 'full'), 'full')
    rest = run(scene_class(name)(fname='rest'), tmp_path / 'rest', *args,
               '--restart-file', files[restart_index])
    a = load(files[-1])
    b = load(get_files(str(tmp_path / 'rest'), 'rest')[-1])
    assert a['solver_data']['count'] == b['solver_data']['count'] == \
        full.solver.count
    assert a['solver_data']['t'] == b['solver_data']['t']
    return a, b, rest


def differences(a, b):
    """The largest difference of every output property of every array,
    relative to its scale, and the properties that differ at all."""
    worst, differ = 0.0, []
    assert set(a['arrays']) == set(b['arrays'])
    for name, pa in a['arrays'].items():
        pb = b['arrays'][name]
        for prop in pa.output_property_arrays:
            x, y = pa.get(prop), pb.get(prop)
            assert x.shape == y.shape, (name, prop)
            if not np.array_equal(x, y):
                differ.append((name, prop))
                scale = np.abs(x).max() or 1.0
                worst = max(worst, float(np.abs(x - y).max() / scale))
    return worst, differ


# Walls, a rigid body, a moving gate, periodic and mirror boundaries;
# bands every 5 steps and merges at every pass, so that the counts change
# before the restart at step 20.
RESTART_CASES = {
    'cylinder_water_entry': ['--dx', 0.008, '--dx-max', 0.032],
    'dam_break_gate': ['--dx', 0.006, '--dx-max', 0.024],
    'drop_impact_wet': [],
}
COMMON = ['--max-steps', 60, '--pfreq', 20, '--band-every', 5,
          '--gamma-m', 0.7, '--merge-every', 1]


@pytest.mark.parametrize('name', list(RESTART_CASES))
def test_every_kind_of_scene_restarts_bitwise(run, tmp_path, name):
    """Serial: every output property of every array, solids included,
    equals the uninterrupted run's, bitwise."""
    a, b, rest = restarted(run, tmp_path, name,
                           COMMON + RESTART_CASES[name])
    worst, differ = differences(a, b)
    assert not differ, differ
    if name == 'cylinder_water_entry':      # the free body continues
        cyl = b['arrays']['cylinder']
        assert np.ptp(cyl.get('v')) == 0 and cyl.get('v')[0] < 0
    if name == 'dam_break_gate':            # the gate continues at its speed
        gate = b['arrays']['gate']
        lift = gate.get('y') - rest.gate_y0
        t = b['solver_data']['t']
        assert abs(lift.mean() - 1.0 * t) < 1e-9 * t


def test_openmp_restart_continues_the_run(run, tmp_path):
    """With --openmp (two threads) the restarted cylinder run equals the
    uninterrupted one to 1e-12 of each property's scale.  Measured:
    bitwise, as each particle's sums are made by one thread in neighbour
    order."""
    a, b, _ = restarted(run, tmp_path, 'cylinder_water_entry',
                        COMMON + RESTART_CASES['cylinder_water_entry'] +
                        ['--openmp'])
    worst, _ = differences(a, b)
    assert worst <= 1e-12, worst


@pytest.mark.parametrize('content,msg', [
    (None, 'no such file'),
    (b'not an hdf5 file', 'cannot read'),
])
def test_bad_restart_file_is_refused(run, tmp_path, capsys, content, msg):
    fname = tmp_path / 'restart.hdf5'
    if content is not None:
        fname.write_bytes(content)
    with pytest.raises(SystemExit) as exc:
        run(BoxScene(fname='bad'), tmp_path, *STATIC, '--restart-file',
            fname)
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert 'restart-file' in err and msg in err


def test_restart_file_of_another_scene_is_refused(run, tmp_path, capsys):
    run(BoxScene(fname='liq'), tmp_path, '--liquid-fraction', 1.0,
        '--max-steps', 2, '--pfreq', 1)
    other = get_files(str(tmp_path), 'liq')[-1]
    with pytest.raises(SystemExit):
        run(BoxScene(fname='two'), tmp_path / 'b', *STATIC, '--restart-file',
            other)
    assert 'this scene needs' in capsys.readouterr().err
