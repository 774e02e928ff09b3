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


def linked_list_class(options):
    """The linked-list search class a run uses: the fine-cell one
    (``--nnps-cells fine``, the default) or PySPH's ``LinkedListNNPS``
    (``--nnps-cells coarsest``); ``None`` for another ``--nnps``.  The
    run's search and the Shepard filter's evaluator both take it."""
    if options.nnps != 'll':
        return None
    if options.nnps_cells == 'fine':
        return fine_cell_nnps_class()
    from pysph.base.linked_list_nnps import LinkedListNNPS
    return LinkedListNNPS


def fine_cell_nnps(app):
    """The fine-cell search of a run (``--nnps ll --nnps-cells fine``), or
    ``None`` for any other search (PySPH builds it)."""
    o = app.options
    if o.nnps != 'll' or o.nnps_cells != 'fine':
        return None
    return fine_cell_nnps_class()(
        dim=app.solver.dim, particles=app.particles,
        radius_scale=app.solver.kernel.radius_scale, domain=app.domain,
        fixed_h=app.solver.fixed_h or o.fixed_h, cache=o.cache_nnps,
        sort_gids=o.sort_gids, cell_rule=o.nnps_cell_rule)
