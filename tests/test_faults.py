"""Fault injection: a run killed mid-run, a disk that fills up, a NaN in
one particle.  Each leaves every earlier output readable, says what
happened in one line, and the last complete output restarts the run."""
import errno
import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
from pysph.solver.tools import Tool
from pysph.solver.utils import get_files, load

from pysph_adaptive.scenes.dam_break_gate import DamBreakGate

TINY = ['--dx', 0.006, '--dx-max', 0.024]


def outputs(path, fname):
    return [f for f in get_files(str(path), fname) if '_last_good_' not in f]


def restarts(run, path, fname, restart_file, steps=5):
    """The run resumes from ``restart_file`` and takes ``steps`` steps."""
    count = int(load(restart_file)['solver_data']['count'])
    app = run(DamBreakGate(fname=fname), path, *TINY, '--restart-file',
              restart_file, '--max-steps', count + steps, '--pfreq', 1000)
    assert app.solver.count == count + steps
    for pa in app.particles:
        assert np.all(np.isfinite(pa.get('x')))
    return app


def test_sigkill_leaves_earlier_outputs_readable_and_restartable(run,
                                                                 tmp_path):
    out = tmp_path / 'killed'
    cmd = [sys.executable, '-m', 'pysph_adaptive', 'run', 'dam_break_gate',
           '-d', str(out), '-q', '--pfreq', '2', '--tf', '10'] + \
        [str(a) for a in TINY]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    try:
        deadline = time.time() + 300
        while len(outputs(out, 'dam_break_gate')) < 6:
            assert proc.poll() is None, 'the run ended on its own'
            assert time.time() < deadline, 'no outputs in time'
            time.sleep(0.05)
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait()
    files = outputs(out, 'dam_break_gate')
    assert len(files) >= 6
    for f in files[:-1]:                # the newest may be half written
        load(f)
    restarts(run, tmp_path / 'resumed', 'resumed', files[-2])


def test_full_disk_stops_cleanly_and_keeps_the_last_good_output(
        run, tmp_path, monkeypatch, capsys):
    """From step 20 every output write fails as on a full disk (ENOSPC)
    after leaving a partial file (as root, a read-only directory would
    not stop the write, so the writer itself is made to fail)."""
    import pysph.solver.solver as solver_mod
    real_dump = solver_mod.dump

    def full_disk(fname, *args, **kw):
        if int(fname.rsplit('_', 1)[-1]) >= 20:
            with open(fname + '.hdf5', 'wb') as fp:
                fp.write(b'\x89HDF\r\n\x1a\n' + b'\0' * 64)   # truncated
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        return real_dump(fname, *args, **kw)
    monkeypatch.setattr(solver_mod, 'dump', full_disk)
    with pytest.raises(SystemExit) as exc:
        run(DamBreakGate(fname='dam'), tmp_path / 'full', *TINY, '--pfreq',
            10, '--max-steps', 60)
    assert exc.value.code == 4
    # (with a cold compile cache Cython's warnings come first)
    err = [line for line in capsys.readouterr().err.strip().splitlines()
           if not line.startswith('warning: ')]
    assert len(err) == 1, err
    assert 'writing step 20' in err[0] and 'No space left on device' in \
        err[0] and 'dam_00010.hdf5' in err[0]
    files = outputs(tmp_path / 'full', 'dam')
    assert [os.path.basename(f) for f in files] == ['dam_00000.hdf5',
                                                    'dam_00010.hdf5']
    for f in files:
        load(f)
    monkeypatch.setattr(solver_mod, 'dump', real_dump)
    restarts(run, tmp_path / 'resumed', 'resumed', files[-1])


class PoisonPressure(Tool):
    """Sets one liquid particle's pressure to NaN after step ``step``."""

    def __init__(self, pa, step):
        self.pa, self.step = pa, step

    def post_step(self, solver):
        if solver.count + 1 == self.step:
            self.pa.p[3] = np.nan


def test_nan_in_one_pressure_is_caught_at_the_next_check(run, tmp_path):
    app = DamBreakGate(fname='dam')
    orig = app.create_tools

    def create_tools():
        tools = orig()
        liquid = next(pa for pa in app.particles if pa.name == 'liquid')
        # before the monitor, which is the last tool
        return tools[:-1] + [PoisonPressure(liquid, 20)] + tools[-1:]
    app.create_tools = create_tools
    with pytest.raises(SystemExit) as exc:
        run(app, tmp_path, *TINY, '--pfreq', 1000, '--monitor-every', 10,
            '--max-steps', 60)
    assert exc.value.code == 3
    report = json.loads((tmp_path / 'stability_report.json').read_text())
    assert report['check'] == 'non-finite p' and report['array'] == 'liquid'
    assert report['step'] == 20 and report['count'] == 1
    good = tmp_path / report['last_good']['file']
    data = load(str(good) + '.hdf5')
    assert int(data['solver_data']['count']) == 10
    for pa in data['arrays'].values():
        assert np.all(np.isfinite(pa.get('p') if 'p' in pa.properties
                                  else pa.get('x')))
