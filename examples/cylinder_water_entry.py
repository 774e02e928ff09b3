"""Launcher of the scene ``pysph_adaptive.scenes.cylinder_water_entry``; run with
``--help`` for its options.  Same as ``python -m pysph_adaptive run cylinder_water_entry``."""
from pysph_adaptive.scenes.cylinder_water_entry import CylinderWaterEntry

if __name__ == '__main__':
    CylinderWaterEntry().run_scene()
