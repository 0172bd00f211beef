"""Example: one contact solve, the NAFEMS FENET D3613 cylinder on a block.

The same contact code as the gears (gmsh mesh, scikit-fem P2 plane strain,
condensed compliance, complementarity solve) on a case with a closed form:
an E = 70 GPa cylinder of R = 50 mm pressed on an E = 210 GPa block with
35 kN per mm of thickness. Run from the repository root:

    python docs/examples/hertz_contact.py
"""

from fem.hertz import nafems_d3613

res = nafems_d3613(h_contact=0.25e-3)
print(f"dofs_cylinder_block = {res.n_dofs[0]} {res.n_dofs[1]}")
print(f"half_width_mm = {res.half_width_m * 1e3:.3f}")
print(f"analytic_half_width_mm = {res.analytic_half_width_m * 1e3:.3f}")
print(f"peak_pressure_MPa = {res.peak_pressure_Pa / 1e6:.0f}")
print(f"analytic_peak_pressure_MPa = {res.analytic_peak_Pa / 1e6:.0f}")
