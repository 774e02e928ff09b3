"""Launcher of the scene ``pysph_adaptive.scenes.drop_impact_wet``; run with
``--help`` for its options.  Same as ``python -m pysph_adaptive run drop_impact_wet``."""
from pysph_adaptive.scenes.drop_impact_wet import DropImpactWet

if __name__ == '__main__':
    DropImpactWet().run_scene()
