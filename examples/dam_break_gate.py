"""Launcher of the scene ``pysph_adaptive.scenes.dam_break_gate``; run with
``--help`` for its options.  Same as ``python -m pysph_adaptive run dam_break_gate``."""
from pysph_adaptive.scenes.dam_break_gate import DamBreakGate

if __name__ == '__main__':
    DamBreakGate().run_scene()
