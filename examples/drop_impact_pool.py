"""Launcher of the scene ``pysph_adaptive.scenes.drop_impact_pool``; run with
``--help`` for its options.  Same as ``python -m pysph_adaptive run drop_impact_pool``."""
from pysph_adaptive.scenes.drop_impact_pool import DropImpactPool

if __name__ == '__main__':
    DropImpactPool().run_scene()
