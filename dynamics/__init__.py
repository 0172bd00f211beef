"""Rig dynamics: the lumped 17-DOF torsional model, its modal analysis and time integration."""
