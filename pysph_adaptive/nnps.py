"""Neighbour searches for runs with several particle spacings.

:func:`fine_cell_nnps_class` compiles ``fine_cell_nnps.pyx`` (a
linked-list search whose cells follow the finest particle, with a
per-cell maximum h; see that file) at first use with compyle, as PySPH
compiles its equations, and caches it in ``~/.pysph/source``.
``--nnps-cells fine`` of every scene selects it
(:meth:`pysph_adaptive.app.TwoPhaseApplication.create_nnps`).
"""
_CLASS = None


def fine_cell_nnps_class():
    """The compiled ``FineCellNNPS`` class (a ``LinkedListNNPS``)."""
    global _CLASS
    if _CLASS is None:
        from .compiled import load_pyx
        _CLASS = load_pyx('fine_cell_nnps.pyx', depends=[
            'pysph.base.nnps_base', 'pysph.base.linked_list_nnps']
        ).FineCellNNPS
    return _CLASS
