"""Neighbour searches for runs with several particle spacings.

:func:`fine_cell_nnps_class` compiles ``fine_cell_nnps.pyx`` (a
linked-list search whose cells follow the finest particle, with a
per-cell maximum h; see that file) at first use with compyle, as PySPH
compiles its equations, and caches it in ``~/.pysph/source``.
``--nnps-cells fine`` of every scene selects it
(:meth:`pysph_adaptive.app.TwoPhaseApplication.create_nnps`).
"""
import os

_CLASS = None


def fine_cell_nnps_class():
    """The compiled ``FineCellNNPS`` class (a ``LinkedListNNPS``)."""
    global _CLASS
    if _CLASS is None:
        from os.path import dirname, expanduser, join

        import pysph.base
        from compyle.ext_module import ExtModule, get_platform_dir
        src_file = join(dirname(os.path.abspath(__file__)),
                        'fine_cell_nnps.pyx')
        with open(src_file) as fp:
            src = fp.read()
        root = expanduser(join('~', '.pysph', 'source', get_platform_dir()))
        ext = ExtModule(src, root=root, depends=[
            'pysph.base.nnps_base', 'pysph.base.linked_list_nnps'],
            extra_inc_dirs=[dirname(pysph.base.__file__)])
        _CLASS = ext.load().FineCellNNPS
    return _CLASS
