"""What users open: the viewer's configuration (executed against a stub of
the viewer's namespace, no display needed) and the VTK files with their
ParaView index, read back."""
import os
import subprocess
import sys
import xml.etree.ElementTree as ET
from types import SimpleNamespace

import numpy as np
from pysph.base.utils import get_particle_array
from pysph.solver.utils import dump

from pysph_adaptive.viewing import (PHASE_COLOURS, SOLID_COLOUR, write_mayavi_config,
                                    write_vtk)


def stub_array(name):
    glyph = SimpleNamespace(color_mode='color_by_scalar')
    prop = SimpleNamespace(color=None)
    plot = SimpleNamespace(glyph=glyph, actor=SimpleNamespace(property=prop))
    return SimpleNamespace(name=name, plot=plot, scalar='rho',
                           show_legend=True)


def test_mayavi_config_colours_phases_and_solids_apart(tmp_path):
    fname = write_mayavi_config(str(tmp_path), ['liquid', 'gas'], ['wall'])
    arrays = {n: stub_array(n) for n in ('liquid', 'gas', 'wall')}
    pas = dict(arrays)
    pas.update({k: a for k, a in enumerate(arrays.values())})
    rendered = []
    scene = SimpleNamespace(scene=SimpleNamespace(
        render=lambda: rendered.append(1)))
    ns = dict(particle_arrays=pas, scene=scene, viewer=None, mlab=None)
    exec(compile(open(fname).read(), fname, 'exec'), ns)
    colours = {n: a.plot.actor.property.color for n, a in arrays.items()}
    assert colours['liquid'] == PHASE_COLOURS['liquid']
    assert colours['gas'] == PHASE_COLOURS['gas']
    assert colours['wall'] == SOLID_COLOUR
    assert len(set(colours.values())) == 3
    assert all(a.plot.glyph.color_mode == 'no_coloring'
               for a in arrays.values())
    ns['colour_by_spacing']()
    assert arrays['liquid'].scalar == 'h' and arrays['gas'].scalar == 'h'
    assert arrays['liquid'].plot.glyph.color_mode == 'color_by_scalar'
    assert arrays['wall'].plot.glyph.color_mode == 'no_coloring'
    assert rendered


def _outputs(tmp_path):
    """Three output files of two arrays in ``tmp_path/run_output``."""
    out = tmp_path / 'run_output'
    out.mkdir()
    times = [0.0, 2.5e-4, 5.0e-4]
    for k, t in enumerate(times):
        liq = get_particle_array(name='liquid', x=np.arange(3.0) + k,
                                 y=np.zeros(3), u=np.full(3, 0.5 * k),
                                 h=np.full(3, 0.1), rho=np.full(3, 1000.0))
        gas = get_particle_array(name='gas', x=np.arange(2.0), y=np.ones(2),
                                 h=np.full(2, 0.2))
        dump(str(out / ('run_%05d.hdf5' % k)), [liq, gas],
             dict(t=t, dt=1e-6, count=k))
    return out, times


def test_vtk_files_and_pvd_index_carry_the_simulation_times(tmp_path):
    out, times = _outputs(tmp_path)
    pvds = write_vtk(str(out))
    assert sorted(os.path.basename(p) for p in pvds) == ['gas.pvd',
                                                         'liquid.pvd']
    pvd = ET.parse(str(out / 'vtk' / 'liquid.pvd')).getroot()
    sets = pvd.find('Collection').findall('DataSet')
    assert [float(d.get('timestep')) for d in sets] == times
    last = ET.parse(str(out / 'vtk' / sets[-1].get('file'))).getroot()
    piece = last.find('UnstructuredGrid/Piece')
    assert piece.get('NumberOfPoints') == '3'
    data = {d.get('Name'): np.array(d.text.split(), dtype=float)
            for d in piece.find('PointData')}
    assert np.array_equal(data['u'], np.full(3, 1.0))
    assert np.array_equal(data['rho'], np.full(3, 1000.0))
    pts = np.array(piece.find('Points/DataArray').text.split(), dtype=float)
    assert np.array_equal(pts.reshape(-1, 3)[:, 0], np.arange(3.0) + 2)


def test_vtk_command_line(tmp_path):
    out, _ = _outputs(tmp_path)
    res = subprocess.run([sys.executable, '-m', 'pysph_adaptive', 'vtk',
                          str(out)], capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    assert 'liquid.pvd' in res.stdout
    bad = subprocess.run([sys.executable, '-m', 'pysph_adaptive', 'vtk',
                          str(tmp_path / 'nowhere')], capture_output=True,
                         text=True)
    assert bad.returncode == 2 and 'no such directory' in bad.stderr
