"""``python -m pysph_adaptive``: list, run, options."""
import subprocess
import sys

from pysph_adaptive.options import markdown_table
from pysph_adaptive.scenes import SCENES


def cli(*args):
    return subprocess.run([sys.executable, '-m', 'pysph_adaptive'] +
                          list(args), capture_output=True, text=True)


def test_list_names_every_scene():
    out = cli('list')
    assert out.returncode == 0
    for name in SCENES:
        assert name in out.stdout


def test_run_refuses_an_unknown_scene_and_a_bad_option(tmp_path):
    out = cli('run', 'drop_impact_moon')
    assert out.returncode == 2
    assert 'unknown scene' in out.stderr and 'drop_impact_wet' in out.stderr
    out = cli('run', 'dam_break_gate', '-d', str(tmp_path), '--cr-gas', '2')
    assert out.returncode == 2
    assert out.stderr.strip().splitlines()[-1].startswith(
        'error: --cr-gas (adaptive number C_r of the gas')
    assert not list(tmp_path.glob('*.hdf5'))


def test_run_passes_options_to_the_scene():
    out = cli('run', 'cylinder_water_entry', '--help')
    assert out.returncode == 0
    assert '--body-density' in out.stdout and '--cr-gas' in out.stdout


def test_options_prints_the_table():
    out = cli('options')
    assert out.returncode == 0 and out.stdout == markdown_table()
