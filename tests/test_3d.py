"""A tiny 3D run: a liquid sphere moving through gas in a periodic cube,
gas adaptive.  Splits and merges happen (asserted) and conserve mass,
momentum and each merged pair's centre of mass to 1e-12, through the
real tool; the total momentum of both phases is conserved too."""
import numpy as np
from pysph.solver.utils import get_files, load

from pysph_adaptive.testing import (ConservationProbe, DropBox3D,
                                    momentum_drift)

ARGS = ['--n', 10, '--dx', 1e-3, '--radius', 0.25, '--speed', 5,
        '--adaptive', '--cr-gas', 1.2, '--gamma-m', 0.7, '--coarsen', 2,
        '--band-every', 2, '--merge-every', 1, '--max-steps', 100,
        '--pfreq', 50]


def test_3d_drop_box_splits_merges_and_conserves(run, tmp_path):
    app = DropBox3D(fname='drop3d')
    assert app.scheme.dim == 3
    probe = ConservationProbe().attach(app)
    try:
        run(app, tmp_path, *ARGS)
    finally:
        probe.detach()
    assert app.scheme.reference_neighbours() == 113.0
    assert probe.splits > 0 and probe.merges > 0, (probe.splits,
                                                   probe.merges)
    assert probe.largest_error <= 1e-12
    files = get_files(str(tmp_path), 'drop3d')
    first, last = (load(f)['arrays'] for f in (files[0], files[-1]))
    for ph in ('liquid', 'gas'):
        m0 = first[ph].get('m').sum()
        assert abs(last[ph].get('m').sum() - m0) <= 1e-12 * m0
        for prop in ('x', 'y', 'z', 'u', 'v', 'w', 'rho', 'h'):
            assert np.all(np.isfinite(last[ph].get(prop))), (ph, prop)
    assert momentum_drift(files) <= 1e-12
    # the gas is coarser than uniform at the finest spacing
    assert last['gas'].get_number_of_particles() < app.n_reference['gas']
