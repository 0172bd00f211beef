"""Line-contact verification: NAFEMS FENET D3613 cylinder on a block, half model.

The same contact code as the gears: P2 bodies, condensed compliance on contact
grids, pairing along the primary body's normal with exact initial gaps, and
the small complementarity solve with the rigid approach as the extra unknown.
"""

from __future__ import annotations

from dataclasses import dataclass

import gmsh
import numpy as np
from skfem import MeshTri

from fem.condense import condense, make_grid
from fem.contact import solve_contact
from fem.elastic import make_body
from fem.gmsh_io import model_to_meshtri
from fem.material import Material
from fem.surface import Arc, Line


@dataclass
class HertzResult:
    half_width_m: float
    peak_pressure_Pa: float
    approach_m: float
    s: np.ndarray
    p: np.ndarray
    n_dofs: tuple[int, int]
    analytic_half_width_m: float
    analytic_peak_Pa: float


def hertz_line(F_per_m: float, R1: float, R2: float, E1: float, nu1: float, E2: float, nu2: float):
    """Plane-strain Hertz half width and peak pressure of two cylinders (R2 = inf: flat)."""
    Es = 1.0 / ((1 - nu1**2) / E1 + (1 - nu2**2) / E2)
    R = 1.0 / (1.0 / R1 + (0.0 if np.isinf(R2) else 1.0 / R2))
    a = np.sqrt(4 * F_per_m * R / (np.pi * Es))
    return a, 2 * F_per_m / (np.pi * a)


def _mesh_quarter_cylinder(R: float, h_c: float, zone: float, h_far: float):
    gmsh.model.add("cyl")
    occ = gmsh.model.occ
    c = occ.addPoint(0, R, 0)
    b = occ.addPoint(0, 0, 0)
    r = occ.addPoint(R, R, 0)
    arc = occ.addCircleArc(b, c, r)
    top = occ.addLine(r, c)
    sym = occ.addLine(c, b)
    loop = occ.addCurveLoop([arc, top, sym])
    surf = occ.addPlaneSurface([loop])
    occ.synchronize()
    _size_near_origin(h_c, zone, h_far, [arc])
    for name, tag in (("contact", arc), ("top", top), ("sym", sym)):
        gmsh.model.addPhysicalGroup(1, [tag], name=name)
    gmsh.model.addPhysicalGroup(2, [surf], name="body")
    gmsh.model.mesh.generate(2)
    return model_to_meshtri()


def _mesh_block(W: float, H: float, h_c: float, zone: float, h_far: float):
    gmsh.model.add("block")
    occ = gmsh.model.occ
    p0 = occ.addPoint(0, 0, 0)
    p1 = occ.addPoint(W, 0, 0)
    p2 = occ.addPoint(W, -H, 0)
    p3 = occ.addPoint(0, -H, 0)
    top = occ.addLine(p0, p1)
    right = occ.addLine(p1, p2)
    bottom = occ.addLine(p2, p3)
    sym = occ.addLine(p3, p0)
    surf = occ.addPlaneSurface([occ.addCurveLoop([top, right, bottom, sym])])
    occ.synchronize()
    _size_near_origin(h_c, zone, h_far, [top])
    for name, tag in (("contact", top), ("right", right), ("bottom", bottom), ("sym", sym)):
        gmsh.model.addPhysicalGroup(1, [tag], name=name)
    gmsh.model.addPhysicalGroup(2, [surf], name="body")
    gmsh.model.mesh.generate(2)
    return model_to_meshtri()


def _size_near_origin(h_c, zone, h_far, curves):
    f = gmsh.model.mesh.field
    d = f.add("Distance")
    f.setNumbers(d, "CurvesList", curves)
    f.setNumber(d, "Sampling", 2000)
    box = f.add("Box")
    f.setNumber(box, "VIn", h_c)
    f.setNumber(box, "VOut", h_far)
    f.setNumber(box, "XMin", -zone)
    f.setNumber(box, "XMax", zone)
    f.setNumber(box, "YMin", -0.6 * zone)
    f.setNumber(box, "YMax", 0.6 * zone)
    f.setNumber(box, "Thickness", 6 * zone)
    f.setAsBackgroundMesh(box)
    gmsh.option.setNumber("Mesh.MeshSizeExtendFromBoundary", 0)
    gmsh.option.setNumber("Mesh.MeshSizeFromPoints", 0)
    gmsh.option.setNumber("Mesh.MeshSizeFromCurvature", 0)


def nafems_d3613(h_contact: float = 0.25e-3, grid_ratio: float = 1.0, mu: float = 0.0):
    """Solve the NAFEMS D3613 case (SI units) and return a :class:`HertzResult`.

    ``mu`` applies a uniform Coulomb shear (block along +x); with the half model's
    symmetry plane that is only a check of the code path, not a physical case.

    Cylinder R = 50 mm, E = 70 GPa on a block E = 210 GPa, nu = 0.3,
    35 kN per mm of thickness, plane strain; half model (x >= 0).
    """
    R, F = 0.05, 35e3 / 1e-3
    mat_c, mat_b = Material(70e9, 0.3), Material(210e9, 0.3)
    zone = 9e-3
    gmsh.initialize()
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        mc, bc = _mesh_quarter_cylinder(R, h_contact, zone, 6e-3)
        mb, bb = _mesh_block(4 * R, 4 * R, h_contact, zone, 10e-3)
    finally:
        gmsh.finalize()
    # block: fixed at the bottom, symmetry x = 0 (primary, fixed body)
    block = make_body(mb, bb["bottom"], mat_b, fixed_components={"u^1": bb["sym"]})
    # cylinder: clamped on its diametral plane y = R (the rigid approach is added), symmetry x = 0
    cyl = make_body(mc, bc["top"], mat_c, fixed_components={"u^1": bc["sym"]})
    L = 8.5e-3  # inside the refined zone (half width 6.2 mm)
    s_block = Line(np.zeros(2), np.array([1.0, 0.0]), 0.0, L, outward_left=True)
    s_cyl = Arc(np.array([0.0, R]), R, -np.pi / 2, 0.0, L, outward_left=False)
    h = grid_ratio * h_contact
    gA = make_grid(block, s_block, h, "block", facets=bb["contact"])
    gB = make_grid(cyl, s_cyl, h, "cyl", facets=bc["contact"])
    cA = condense(block, [gA])
    cB = condense(cyl, [gB])
    sA = gA.s
    xA = s_block.point(sA)
    nA = s_block.normal(sA)
    sB, gap = s_cyl.intersect_line(xA, nA, sA)
    ok = (sB <= s_cyl.s_max) & (gap < 2e-3)
    idx = np.nonzero(ok)[0]
    CnA, CtA = cA.interp(np.zeros(idx.size, int), sA[idx], np.zeros(idx.size, int), sA[idx])
    CnB, CtB = cB.interp(np.zeros(idx.size, int), sB[idx], np.zeros(idx.size, int), sB[idx])
    # friction (optional): shear on the block along +x, on the cylinder opposite
    tA = s_block.tangent(sA[idx])
    tB = s_cyl.tangent(sB[idx])
    d = np.array([1.0, 0.0])
    cfA = mu * (d @ tA)
    cfB = -mu * (d @ tB)
    C = CnA + CtA * cfA[None, :] + CnB + CtB * cfB[None, :]
    # rigid approach: the cylinder translates by -q e_y
    # approach per unit q: the cylinder moving by -q e_y closes the gap by q (e_y . n_A)
    a = np.array([0.0, 1.0]) @ nA[:, idx]
    w = gA.weights()[idx]
    m = w * a
    sol = solve_contact(gap[idx], C, a, m, F / 2)
    p = sol.p
    s = sA[idx]
    a_half = _half_width(s, p)
    ah, p0 = hertz_line(F, R, np.inf, 70e9, 0.3, 210e9, 0.3)
    return HertzResult(a_half, float(p[0]), sol.q, s, p, (cyl.n_dofs, block.n_dofs), ah, p0)


def two_cylinders(
    F_per_m: float,
    R1: float,
    R2: float,
    E: float = 206e9,
    nu: float = 0.3,
    h_contact: float = 0.05e-3,
    grid_ratio: float = 1.0,
) -> HertzResult:
    """Two steel cylinders in plane-strain line contact (half models, symmetry x = 0).

    Upper cylinder: centre (0, R1), clamped on its diametral plane and moved
    rigidly by the approach; lower cylinder: centre (0, -R2), clamped on its
    diametral plane.
    """
    mat = Material(E, nu)
    a_ref, p_ref = hertz_line(F_per_m, R1, R2, E, nu, E, nu)
    zone = 2.5 * a_ref
    gmsh.initialize()
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        m1, b1 = _mesh_quarter_cylinder(R1, h_contact, zone, R1 / 8)
        m2, b2 = _mesh_quarter_cylinder(R2, h_contact, zone, R2 / 8)
    finally:
        gmsh.finalize()
    # mirror the second quarter disc into y < 0 (keep counter-clockwise triangles)
    p2 = m2.p * np.array([[1.0], [-1.0]])
    t2 = m2.t[[0, 2, 1]]
    m2 = MeshTri(p2, t2)
    sym2 = m2.facets_satisfying(lambda x: np.abs(x[0]) < 1e-12, boundaries_only=True)
    top2 = m2.facets_satisfying(lambda x: np.abs(x[1] + R2) < 1e-12, boundaries_only=True)
    upper = make_body(m1, b1["top"], mat, fixed_components={"u^1": b1["sym"]})
    lower = make_body(m2, top2, mat, fixed_components={"u^1": sym2})
    L = 1.6 * a_ref
    s_up = Arc(np.array([0.0, R1]), R1, -np.pi / 2, 0.0, L, outward_left=False)
    s_lo = Arc(np.array([0.0, -R2]), R2, np.pi / 2, -L, 0.0, outward_left=False)
    h = grid_ratio * h_contact
    # primary: the lower cylinder (fixed); its arc runs from x = +L (s = -L) to x = 0 (s = 0)
    g_lo = make_grid(lower, s_lo, h, "lower", facets=m2.boundary_facets())
    g_up = make_grid(upper, s_up, h, "upper", facets=b1["contact"])
    c_lo, c_up = condense(lower, [g_lo]), condense(upper, [g_up])
    sA = g_lo.s
    xA, nA = s_lo.point(sA), s_lo.normal(sA)
    sB, gap = s_up.intersect_line(xA, nA, -sA)
    idx = np.nonzero((sB >= 0) & (sB <= L))[0]
    z = np.zeros(idx.size, int)
    C = c_lo.interp(z, sA[idx], z, sA[idx])[0] + c_up.interp(z, sB[idx], z, sB[idx])[0]
    a = np.array([0.0, 1.0]) @ nA[:, idx]
    m = g_lo.weights()[idx] * a
    sol = solve_contact(gap[idx], C, a, m, F_per_m / 2)
    x = -sA[idx]
    order = np.argsort(x)
    x, p = x[order], sol.p[order]
    return HertzResult(
        _half_width(x, p), float(p[0]), sol.q, x, p, (upper.n_dofs, lower.n_dofs), a_ref, p_ref
    )


def _half_width(s: np.ndarray, p: np.ndarray) -> float:
    """Half width from a fit of p^2 = p0^2 (1 - s^2/a^2) to the loaded points."""
    on = p > 0
    last = np.nonzero(on)[0].max()
    use = np.arange(0, max(last - 1, 2))  # skip the two points next to the edge
    coef = np.polyfit(s[use] ** 2, p[use] ** 2, 1)
    return float(np.sqrt(-coef[1] / coef[0]))
