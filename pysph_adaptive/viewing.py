"""What users open: PySPH's viewer with the phases told apart, and VTK
files for ParaView with the simulation times.

* :func:`write_mayavi_config` writes ``mayavi_config.py`` into a run's
  output folder.  ``pysph view <output>`` runs it when it opens the
  folder: the liquid is drawn blue, the gas light grey, solids dark grey;
  ``colour_by_spacing()`` (typed in the viewer's Python shell) colours the
  fluids by ``h`` instead, ``colour_by_phase()`` goes back.
* :func:`write_vtk` (``python -m pysph_adaptive vtk <output>``) writes one
  ``.vtu`` file per output file and array (vertex cells, every output
  property, the velocity as a vector) and a ParaView ``.pvd`` index per
  array that carries each file's simulation time, which PySPH's
  ``dump_vtk`` does not (ParaView then numbers the files 0..N).  Plain
  XML, no VTK library needed.
"""
import os
from xml.sax.saxutils import quoteattr

import numpy as np

#: Colours (RGB in [0, 1]) of the phases in the viewer; solids get SOLID.
PHASE_COLOURS = {'liquid': (0.12, 0.37, 0.75), 'gas': (0.80, 0.80, 0.80)}
SOLID_COLOUR = (0.30, 0.30, 0.30)

MAYAVI_CONFIG = '''"""View of a pysph_adaptive run, executed by ``pysph view`` when it opens
this folder (written by the run; edit freely).  Liquid blue, gas light
grey, solids dark grey.  In the viewer's Python shell:
``colour_by_spacing()`` colours the fluids by the smoothing length h
(proportional to the particle spacing), ``colour_by_phase()`` goes back.
"""
PHASE_COLOURS = %(phases)r
SOLID_COLOUR = %(solid)r
FLUIDS = %(fluids)r


def _arrays():
    return [(name, pa) for name, pa in particle_arrays.items()
            if isinstance(name, str)]


def colour_by_phase():
    for name, pa in _arrays():
        pa.show_legend = False
        pa.plot.glyph.color_mode = 'no_coloring'
        pa.plot.actor.property.color = PHASE_COLOURS.get(name, SOLID_COLOUR)
    scene.scene.render()


def colour_by_spacing():
    for name, pa in _arrays():
        if name in FLUIDS:
            pa.scalar = 'h'
            pa.plot.glyph.color_mode = 'color_by_scalar'
    first = [pa for name, pa in _arrays() if name in FLUIDS]
    if first:
        first[0].show_legend = True
    scene.scene.render()


colour_by_phase()
'''


def write_mayavi_config(output_dir, fluids, solids=()):
    """Write ``mayavi_config.py`` into ``output_dir``; returns its path."""
    fname = os.path.join(output_dir, 'mayavi_config.py')
    phases = {k: v for k, v in PHASE_COLOURS.items() if k in fluids}
    with open(fname, 'w') as fp:
        fp.write(MAYAVI_CONFIG % dict(phases=phases, solid=SOLID_COLOUR,
                                      fluids=tuple(fluids)))
    return fname


def _data_array(name, values, ncomp=1):
    values = np.asarray(values)
    kind = 'Int64' if values.dtype.kind in 'iu' else 'Float64'
    text = ' '.join(repr(v) for v in values.ravel().tolist())
    return ('<DataArray type="%s" Name=%s NumberOfComponents="%d" '
            'format="ascii">%s</DataArray>\n' % (kind, quoteattr(name),
                                                 ncomp, text))


def write_vtu(fname, pa):
    """One particle array as an XML unstructured grid of vertex cells,
    with its output properties as point data."""
    n = pa.get_number_of_particles()
    x, y, z = (pa.get(c) if c in pa.properties else np.zeros(n)
               for c in 'xyz')
    props = [p for p in (pa.output_property_arrays or pa.properties)
             if p in pa.properties and p not in ('x', 'y', 'z')]
    with open(fname, 'w') as fp:
        fp.write('<?xml version="1.0"?>\n<VTKFile type="UnstructuredGrid" '
                 'version="0.1" byte_order="LittleEndian">\n'
                 '<UnstructuredGrid>\n<Piece NumberOfPoints="%d" '
                 'NumberOfCells="%d">\n<PointData>\n' % (n, n))
        for p in props:
            fp.write(_data_array(p, pa.get(p)))
        if all(c in pa.properties for c in 'uvw'):
            fp.write(_data_array('velocity', np.c_[pa.get('u'), pa.get('v'),
                                                   pa.get('w')], 3))
        fp.write('</PointData>\n<Points>\n')
        fp.write(_data_array('Points', np.c_[x, y, z], 3))
        fp.write('</Points>\n<Cells>\n')
        fp.write(_data_array('connectivity', np.arange(n, dtype=np.int64)))
        fp.write(_data_array('offsets', np.arange(1, n + 1, dtype=np.int64)))
        fp.write(_data_array('types', np.ones(n, dtype=np.int64)))
        fp.write('</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n')


def write_vtk(output_dir, vtk_dir=None):
    """VTK files of every output file in ``output_dir`` (into
    ``<output_dir>/vtk`` by default) and one ``<array>.pvd`` per array
    listing them with their simulation times.  Returns the ``.pvd``
    paths; ``ValueError`` if ``output_dir`` holds no PySPH output."""
    from pysph.solver.utils import get_files, load
    if not os.path.isdir(output_dir):
        raise ValueError('vtk: no such directory %r' % output_dir)
    files = get_files(output_dir)
    if not files:
        raise ValueError('vtk: %r holds no PySPH output files' % output_dir)
    vtk_dir = os.path.join(output_dir, 'vtk') if vtk_dir is None else vtk_dir
    os.makedirs(vtk_dir, exist_ok=True)
    entries = {}
    for k, f in enumerate(files):
        data = load(f)
        t = float(data['solver_data']['t'])
        for name, pa in data['arrays'].items():
            vtu = '%s_%05d.vtu' % (name, k)
            write_vtu(os.path.join(vtk_dir, vtu), pa)
            entries.setdefault(name, []).append((t, vtu))
    pvds = []
    for name, items in entries.items():
        pvd = os.path.join(vtk_dir, name + '.pvd')
        with open(pvd, 'w') as fp:
            fp.write('<?xml version="1.0"?>\n<VTKFile type="Collection" '
                     'version="0.1">\n<Collection>\n')
            for t, vtu in items:
                fp.write('<DataSet timestep="%r" group="" part="0" '
                         'file=%s/>\n' % (t, quoteattr(vtu)))
            fp.write('</Collection>\n</VTKFile>\n')
        pvds.append(pvd)
    return pvds
