"""Launcher of the scene ``pysph_adaptive.scenes.drop_impact_dry``; run with
``--help`` for its options.  Same as ``python -m pysph_adaptive run drop_impact_dry``."""
from pysph_adaptive.scenes.drop_impact_dry import DropImpactDry

if __name__ == '__main__':
    DropImpactDry().run_scene()
