"""The accuracy-cost benchmark machinery on a tiny case (a few steps), so it
cannot rot.  Timings are recorded, never asserted."""
import json
import os
import sys

import numpy as np
import pytest

from pysph_adaptive.adaptivity import TOOL_PARTS
from pysph_adaptive.benchmarking import PARTS

from conftest import load_benchmark

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def test_accuracy_cost_tiny(tmp_path):
    accuracy_cost = load_benchmark('accuracy_cost')
    result = accuracy_cost.main(['--scene', 'column', '--tiny', '--only',
                                 'uniform L1,adaptive Cr=1.2',
                                 '--results', str(tmp_path),
                                 '--plot-dir', str(tmp_path)])
    fname = tmp_path / 'accuracy_cost_column_tiny.json'
    saved = json.loads(fname.read_text())
    assert [r['label'] for r in saved['runs']] == [
        'uniform L3', 'uniform L1', 'adaptive Cr=1.2']
    runs = {r['label']: r for r in result['runs']}
    # Level 1 (4 mm) differs from Level 3 (1 mm) even after a few steps.
    assert runs['uniform L1']['error']['interface'] > 1e-4
    for r in result['runs']:
        assert r['particle_steps'] > 0 and r['steps'] > 0
        assert abs(r['mass_drift_liquid']) < 1e-12
        assert abs(r['mass_drift_gas']) < 1e-12
    ad = runs['adaptive Cr=1.2']
    assert ad['particle_steps'] < runs['uniform L3']['particle_steps']
    assert 0 < ad['RN_gas']['mean'] < 1
    # Counted with the tank's walls, which are not coarsened, the ideal
    # speed-up is smaller, so the efficiency larger.
    assert ad['all_particle_steps'] > ad['particle_steps']
    assert 1 < ad['ideal_speedup_all_particles'] < ad['ideal_speedup']
    assert ad['efficiency_all_particles'] > ad['efficiency']
    # The tool's time, part by part, within its total.
    parts = ad['adaptivity_times']
    assert set(parts) == set(TOOL_PARTS) and parts['check'] > 0
    assert sum(parts.values()) <= ad['adaptivity_time']
    assert 'cpus' in saved['machine']
    assert (tmp_path / 'accuracy_cost_column_tiny.png').exists()


def test_accuracy_cost_wet3d_tiny(tmp_path):
    """The 3D wet film: the interface compared on a 3D grid."""
    accuracy_cost = load_benchmark('accuracy_cost')
    result = accuracy_cost.main(['--tiny', '--scene', 'wet3d', '--only',
                                 'uniform 0.2 mm,adaptive Cr=1.2',
                                 '--interleave', '0', '--outputs', '2',
                                 '--results', str(tmp_path),
                                 '--plot-dir', str(tmp_path)])
    runs = {r['label']: r for r in result['runs']}
    assert list(runs) == ['uniform 0.125 mm', 'uniform 0.2 mm',
                          'adaptive Cr=1.2']
    ref, coarse = runs['uniform 0.125 mm'], runs['uniform 0.2 mm']
    ad = runs['adaptive Cr=1.2']
    assert ref['error']['interface'] == 0.0
    # the coarse lattice's drop and film differ from the reference's by a
    # part of a spacing (measured 0.18 mm); the adaptive run's, with the
    # liquid at the reference's spacing, by far less (0.0003 mm)
    assert 0.05e-3 < coarse['error']['interface'] < 0.2e-3
    assert ad['error']['interface'] < 0.1 * coarse['error']['interface']
    assert ad['particle_steps'] < ref['particle_steps']
    for r in result['runs']:
        assert abs(r['mass_drift_liquid']) < 1e-12
        assert abs(r['mass_drift_gas']) < 1e-12


def test_accuracy_cost_wet_tiny(tmp_path):
    """The default scene (wet film, reduced domain, reference Level 2)."""
    accuracy_cost = load_benchmark('accuracy_cost')
    result = accuracy_cost.main(['--tiny', '--only', 'uniform L0,adaptive '
                                 'Cr=1.2', '--repeat', '2',
                                 '--results', str(tmp_path),
                                 '--plot-dir', str(tmp_path)])
    assert result['scene'] == 'wet' and result['reference'] == 'uniform L2'
    runs = {r['label']: r for r in result['runs']}
    assert list(runs) == ['uniform L2', 'uniform L0', 'adaptive Cr=1.2']
    ref, coarse = runs['uniform L2'], runs['uniform L0']
    # The adaptive run keeps the drop at the reference's spacing: its
    # outline is closer to the reference than the coarse level's.
    ad = runs['adaptive Cr=1.2']
    assert ad['error']['interface'] < 0.5 * coarse['error']['interface']
    # 0.2 mm against 0.05 mm: the drop's outline differs measurably.
    assert coarse['error']['interface'] > 1e-5
    assert coarse['error']['crown_width_mm'] > 0.0
    # The coarse lattice's outline is the rougher one on the finest scale
    # (measured 0.0075 against 0.0027).
    assert coarse['error']['roughness'] > 2 * ref['error']['roughness'] > 0
    for r in result['runs']:
        assert len(r['measures']) == 5          # initial + 4 compared times
        assert abs(r['mass_drift_liquid']) < 1e-12
        assert abs(r['mass_drift_gas']) < 1e-12
    for r in result['runs']:      # two passes, the faster one counts
        assert len(r['wall_times']) == 2
        assert r['wall_time'] == min(r['wall_times']) > 0
    ad = runs['adaptive Cr=1.2']
    assert ad['particle_steps'] < ref['particle_steps']
    assert 0 < ad['RN_gas']['mean'] < 1
    assert (tmp_path / 'accuracy_cost_wet_tiny.json').exists()


def test_accuracy_cost_interleaved_runs_are_the_sequential_ones(tmp_path):
    """``--interleave``: the runs of a pass step in turns, each in a process
    of its own; each run is the same as when made alone (steps, particle
    counts, splits and merges, and the measured crown at every output),
    and only its own turns are timed."""
    accuracy_cost = load_benchmark('accuracy_cost')
    res = {}
    for k in (0, 3):
        res[k] = accuracy_cost.main([
            '--tiny', '--only', 'uniform L0,adaptive Cr=1.2', '--interleave',
            str(k), '--results', str(tmp_path / str(k)), '--plot-dir', ''])
    alone = {r['label']: r for r in res[0]['runs']}
    turns = {r['label']: r for r in res[3]['runs']}
    assert list(alone) == list(turns)
    for label, a in alone.items():
        b = turns[label]
        assert a['turns'] == 1
        # the turn passes on before every step that follows 3 steps
        assert b['turns'] == 1 + (b['steps'] - 1) // 3 > 3
        for key in ('steps', 'particle_steps', 'all_particle_steps',
                    'splits', 'merges', 't_reached'):
            assert a.get(key) == b.get(key), (label, key)
        # the same measures, NaN (nothing measured yet) included
        assert json.dumps(a['measures']) == json.dumps(b['measures'])
        assert 0 < b['wall_time'] and 0 < b['cpu_time']
    # The tool's share is of the run's own turns, not of the clock time
    # through the other runs' turns.
    ad = turns['adaptive Cr=1.2']
    assert ad['adaptivity_share'] == pytest.approx(
        ad['adaptivity_time'] / ad['wall_time'])


def test_accuracy_cost_pool_and_dry_tiny(tmp_path):
    """``--scene pool`` adapts both phases with the run's C_r, and its
    interface measures leave out the coarse liquid next to the bottom wall
    (whose colour function's contour is no liquid-gas interface: with it
    the adaptive run's roughness was 0.41 against Level 2's 0.003);
    ``--scene dry`` measures the spread radius.  Each run carries the
    paper's speed-up of its C_r (Tables 3 and 4)."""
    accuracy_cost = load_benchmark('accuracy_cost')
    res = {}
    for scene in ('pool', 'dry'):
        res[scene] = accuracy_cost.main([
            '--scene', scene, '--tiny', '--only', 'adaptive Cr=1.2',
            '--interleave', '0', '--results', str(tmp_path),
            '--plot-dir', str(tmp_path)])
    assert res['pool']['adapting_phases'] == ['gas', 'liquid']
    assert res['dry']['adapting_phases'] == ['gas']
    pool = {r['label']: r for r in res['pool']['runs']}
    ref, ad = pool['uniform L2'], pool['adaptive Cr=1.2']
    assert ad['args'][ad['args'].index('--cr-liquid') + 1] == '1.2'
    # Both phases coarsened away from the interface, mass kept.
    assert 0 < ad['RN_liquid']['mean'] < 0.8
    assert 0 < ad['RN_gas']['mean'] < 0.8
    for ph in ('liquid', 'gas'):
        assert abs(ad['mass_drift_' + ph]) < 1e-12
    assert ad['paper_speedup'] == 10.2 and ref['paper_speedup'] is None
    assert ad['error']['roughness'] < 0.02
    assert set(ad['error']) >= {'crown_height_mm', 'cavity_depth_mm'}
    dry = {r['label']: r for r in res['dry']['runs']}
    assert dry['adaptive Cr=1.2']['paper_speedup'] == 6.7
    assert 'spread_radius_mm' in dry['adaptive Cr=1.2']['measures'][-1]
    # The liquid drop stays at the finest level on the dry wall.
    assert dry['adaptive Cr=1.2']['n_final_liquid'] == \
        dry['uniform L2']['n_final_liquid']
    assert (tmp_path / 'accuracy_cost_pool_tiny.png').exists()


def test_accuracy_cost_h_compare_and_end_time(tmp_path):
    """``--h-compare`` adds the Eq. (8) adaptive run and the middle uniform
    level with Eq. (8) and constant h; ``--tf`` sets the end time, and the
    runs are compared at times dividing it."""
    accuracy_cost = load_benchmark('accuracy_cost')
    result = accuracy_cost.main([
        '--tiny', '--h-compare', '--tf', '1e-6', '--outputs', '2', '--only',
        'uniform L1 eq8,uniform L1 constant', '--results', str(tmp_path),
        '--plot-dir', str(tmp_path)])
    runs = {r['label']: r for r in result['runs']}
    assert list(runs) == ['uniform L2', 'uniform L1 eq8',
                          'uniform L1 constant']
    for label, h in (('uniform L1 eq8', 'eq8'),
                     ('uniform L1 constant', 'constant')):
        args = runs[label]['args']
        assert args[args.index('--h-update') + 1] == h
    assert result['tf'] == 1e-6
    for r in runs.values():
        assert r['t_reached'] == pytest.approx(1e-6, rel=1e-6)
        assert [m['t'] for m in r['measures'][1:]] == pytest.approx(
            [5e-7, 1e-6], rel=1e-6)
        assert r['error']['compared_times'] == 2
        assert np.isfinite(r['error']['roughness'])


def test_long_run_cost_tiny(tmp_path, run):
    """The long-run cost estimate on a 6-step adaptive run of the small wet
    film: it reads the run's options, restarts from its saved states (in
    turns, each in a process of its own) and integrates the per-step cost
    over the run; ``--profile`` adds each part's share of a step."""
    long_run_cost = load_benchmark('long_run_cost')
    cls = long_run_cost.scene_class('tiny')
    run_dir = tmp_path / 'run'
    run(cls(fname='drop_impact_wet'), run_dir, '--adaptive', '--level', 2,
        '--coarsest-level', 0, '--cr-gas', 1.2, '--tf', 1e-3,
        '--max-steps', 6, '--pfreq', 2)
    # The options set by the script itself (-d, -q, --pfreq, --max-steps)
    # are dropped.
    assert long_run_cost.run_options(str(run_dir)) == [
        '--adaptive', '--level', '2', '--coarsest-level', '0', '--cr-gas',
        '1.2', '--tf', '0.001']
    result = long_run_cost.main([str(run_dir), '--size', 'tiny',
                                 '--samples', '3', '--steps', '2',
                                 '--interleave', '1',
                                 '--with', '--merge-every 3', '--profile',
                                 '--results', str(tmp_path)])
    saved = json.loads((tmp_path / 'long_run_cost_wet_paper_cr1.2.json')
                       .read_text())
    # --with appends to the run's options in every timed run
    assert saved['run_dir_options'][-2:] == ['--merge-every', '3']
    assert [s['start_iteration'] for s in saved['samples']] == [0, 2, 6]
    assert all(s['steps'] == 2 for s in saved['samples'] + saved['reference'])
    # In turns of one step, each in a process of its own: one reference
    # timing, and every run passed the turn on between its two steps.
    assert [r['label'] for r in saved['reference']] == ['reference']
    assert all(s['turns'] == 2 for s in saved['samples'] +
               saved['reference'])
    assert result['estimate']['interleave'] == 1
    assert saved['reached'] == dict(iteration=6, t=saved['reached']['t'],
                                    tf=1e-3, finished=False)
    est = result['estimate']
    # Level 2 liquid, gas coarsened to Level 0: fewer particles than the
    # uniform Level 2 reference, and the cost integrates over 6 steps.
    assert saved['samples'][0]['particles'] < \
        saved['reference'][0]['particles']
    assert 1 < est['ideal_speedup']
    assert est['adaptive_wall_time'] > 0 and est['reference_wall_time'] > 0
    assert result['logged']['segments'] == 1
    # --profile: every profiled part of every timed step took time.  The
    # rest of the loop (the step minus the parts) is not asserted positive:
    # about 1 ms per step here, it is within the milliseconds by which the
    # profiled intervals and the loop's clock differed in some 2-step runs
    # (-1.3 to -1.9 ms per step seen, in turns and one after another).
    for s in saved['samples'] + saved['reference']:
        ms = s['ms_per_step']
        assert set(ms) == {'equations', 'domain update', 'neighbour search',
                           'post-step tools', 'rest of the loop', 'step'}
        parts = [k for k in ms if k not in ('rest of the loop', 'step')]
        assert all(ms[k] > 0 for k in parts), (s['label'], str(ms))
    assert [o['iteration'] for o in result['logged']['outputs']] == [0, 2, 4,
                                                                     6]


def test_long_run_cost_times_a_finished_run(tmp_path, run):
    """A run that reached its end time: its last state, saved at the end
    time, is timed too (the timed runs step on past it); ``--interleave
    0`` times them one after another."""
    long_run_cost = load_benchmark('long_run_cost')
    run_dir = tmp_path / 'run'
    run(long_run_cost.scene_class('tiny')(fname='drop_impact_wet'), run_dir,
        '--adaptive', '--level', 2, '--coarsest-level', 0, '--cr-gas', 1.2,
        '--tf', 4e-8, '--pfreq', 1000)
    result = long_run_cost.main([str(run_dir), '--size', 'tiny',
                                 '--samples', '2', '--steps', '2',
                                 '--interleave', '0',
                                 '--results', str(tmp_path)])
    assert result['reached']['finished']
    # one after another: the reference timed before and after the samples
    assert [r['label'] for r in result['reference']] == ['reference (1)',
                                                         'reference (2)']
    assert all(r['turns'] == 0 for r in result['reference'])
    last = result['samples'][-1]
    assert last['start_iteration'] == result['reached']['iteration'] > 0
    assert last['steps'] == 2


def test_step_profile_tiny(tmp_path):
    """The step profile on 3 steps: both runs profiled, each part's time
    read from its own run (PySPH's profile adds up over runs unless
    cleared), every profiled part found and timed.  (The rest of the loop
    is the step minus the parts, so their sum is not a check.)"""
    step_profile = load_benchmark('step_profile')
    res = step_profile.main(['--steps', '3', '--results', str(tmp_path)])
    for run in res['runs'].values():
        ms = run['ms_per_step']
        for label, _ in PARTS:
            assert ms[label] > 0, label
        assert ms['equations'] < ms['step']
    assert res['particle_ratio'] > 1
    assert (tmp_path / 'step_profile_serial.json').exists()


def test_accuracy_cost_cfl_compare(tmp_path):
    """``--cfl-compare`` adds the largest-C_r adaptive run once per
    acoustic factor, with that factor and the run's own arguments, and
    tags the results file; a larger factor takes fewer steps to the same
    end time."""
    accuracy_cost = load_benchmark('accuracy_cost')
    result = accuracy_cost.main([
        '--tiny', '--cfl-compare', '0.5', '--only',
        'adaptive Cr=1.2,adaptive Cr=1.2 cfl 0.5', '--results',
        str(tmp_path), '--plot-dir', ''])
    runs = {r['label']: r for r in result['runs']}
    assert list(runs) == ['uniform L2', 'adaptive Cr=1.2',
                          'adaptive Cr=1.2 cfl 0.5']
    base, fast = runs['adaptive Cr=1.2'], runs['adaptive Cr=1.2 cfl 0.5']
    args = fast['args']
    assert float(args[args.index('--cfl-acoustic') + 1]) == 0.5
    assert args[:len(base['args']) - 2] == base['args'][:-2]
    assert fast['t_reached'] == pytest.approx(base['t_reached'], rel=1e-6)
    assert fast['steps'] < base['steps']
    assert (tmp_path / 'accuracy_cost_wet_tiny_cfl.json').exists()


@pytest.mark.parametrize('argv', [['--cfl-compare', '0'],
                                  ['--cfl-compare', '1.5'],
                                  ['--cfl-compare', 'a,b']])
def test_bad_cfl_compare_is_refused_before_any_run(argv, capsys):
    """A factor outside (0, 1], or not a number, stops with an error
    naming ``--cfl-compare`` before any run."""
    accuracy_cost = load_benchmark('accuracy_cost')
    with pytest.raises(SystemExit) as exc:
        accuracy_cost.main(argv)
    assert exc.value.code == 2
    assert '--cfl-compare' in capsys.readouterr().err


@pytest.mark.parametrize('script, argv', [
    ('accuracy_cost', ['--interleave', '-1']),
    ('long_run_cost', ['no_such_run_dir', '--interleave', '-1']),
])
def test_negative_interleave_is_refused_before_any_run(script, argv, capsys):
    """``--interleave`` below 0 stops with an error naming it and the
    allowed range, before any run is made or any file read."""
    mod = load_benchmark(script)
    with pytest.raises(SystemExit) as exc:
        mod.main(argv)
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert '--interleave must be >= 0' in err and 'got -1' in err


def test_peer_dam_break_reports_every_run(tmp_path):
    """``peer_dam_break.py``: each run in its turns reaches --tf, counts
    every particle (walls and gate too) and is set against the peer's
    time scaled to --tf; the results file records the commit."""
    peer = load_benchmark('peer_dam_break')
    peer.main(['--tf', '0.0005', '--runs', 'adaptive,adaptive separate',
               '--steps-per-turn', '20', '--results', str(tmp_path)])
    res = json.load(open(tmp_path / 'peer_dam_break_serial.json'))
    assert res['provenance']['commit']
    runs = res['runs']
    assert list(runs) == ['adaptive', 'adaptive separate']
    for r in runs.values():
        assert r['t_reached'] == pytest.approx(0.0005)
        assert r['all_particle_steps'] > r['particle_steps'] > 0
        assert r['peer_time_over_this'] == pytest.approx(
            peer.PEER['wall_time'] * 0.005 / r['wall_time'])
    # the same run either way: the fused pair terms change only round-off
    # (which may move the last step across t_f)
    assert abs(runs['adaptive']['steps'] -
               runs['adaptive separate']['steps']) <= 1
    # what they computed is compared with the adaptive run's interface
    assert runs['adaptive']['interface_vs_adaptive_m'] == 0.0
    assert 0.0 <= runs['adaptive separate']['interface_vs_adaptive_m'] < \
        1e-3
    assert 'liquid_mask' not in runs['adaptive']


def test_peer_dam_break_larger_step_takes_fewer_steps(tmp_path):
    """The ``c_l 20 cfl 0.4`` run is given both options and reaches the
    same --tf in about 1/1.6 of the default run's steps (the acoustic
    factor 0.4 over 0.25; the gas sets the step)."""
    peer = load_benchmark('peer_dam_break')
    peer.main(['--tf', '0.0005', '--runs',
               'adaptive,adaptive c_l 20 cfl 0.4', '--steps-per-turn', '20',
               '--results', str(tmp_path)])
    runs = json.load(open(tmp_path / 'peer_dam_break_serial.json'))['runs']
    base, fast = runs['adaptive'], runs['adaptive c_l 20 cfl 0.4']
    assert fast['args'] == ['--c-liquid', '20', '--cfl-acoustic', '0.4']
    assert fast['t_reached'] == pytest.approx(base['t_reached'])
    assert fast['steps'] / base['steps'] == pytest.approx(0.25 / 0.4,
                                                          rel=0.05)


def test_multirate_bound_bins_and_bounds():
    """multirate_bound.py: one step limit everywhere bounds nothing (1.0);
    limits rising 8x across a row of particles give bins that the limiter
    keeps within one of every neighbour's, and a bound above 1 that no
    bin's share can exceed (each pair at least at the coarsest rate)."""
    mb = load_benchmark('multirate_bound')
    x = np.arange(40) * 1.0
    pts = np.column_stack([x, np.zeros(40)])
    h = np.full(40, 0.75)            # 2h = 1.5: each particle's neighbour
                                     # is the next one
    same = mb.bound(pts, h, np.ones(40), max_bin=3)
    assert same['pair_bound'] == 1.0 and same['query_bound'] == 1.0
    assert same['bin_sizes'] == [40, 0, 0, 0]
    dt = np.where(x < 20, 1.0, 8.0)
    pairs = mb.neighbour_pairs(pts, h)
    b, fluid = mb.bins(dt, pairs, max_bin=3)
    assert fluid.all() and b[:20].max() == 0 and b[-1] == 3
    assert np.abs(b[pairs[:, 0]] - b[pairs[:, 1]]).max() <= 1
    assert list(b[18:24]) == [0, 0, 1, 2, 3, 3]
    # 39 pairs: 20 at bin 0, one each at 1 and 2, 17 at 3
    res = mb.bound(pts, h, dt, max_bin=3)
    assert res['pair_bound'] == pytest.approx(39 / (20 + 0.5 + 0.25
                                                    + 17 / 8), rel=1e-12)
    assert res['bin_sizes'] == [20, 1, 1, 18]
    # a wall particle (infinite limit) does not step and sets no bin
    dt_wall = np.r_[np.ones(39), np.inf]
    res = mb.bound(pts, h, dt_wall, max_bin=3)
    assert res['fluid_particles'] == 39 and res['pair_bound'] == 1.0
