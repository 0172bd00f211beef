"""Gear-body mesher (gmsh, linear triangles) handing a scikit-fem ``MeshTri`` to the FE stage.

Two bodies (config key ``fem.body``):

- ``whole`` (default): the whole gear, all ``z`` teeth (numbers
  ``k = -(z-1)//2 .. z//2``), from the bore circle to the tips. Its only
  boundaries are the tooth outlines and the bore, so the boundary conditions
  at the bore are the real ones and nothing depends on where a model is cut.
- ``sector``: ``n`` teeth (``k = -(n-1)//2 .. n//2``) bounded by two free
  radial cuts through the middles of the outer tooth spaces and the bore arc:
  the paper's model, kept for comparison (its free cuts let the sector bend
  as a wedge clamped at the bore, which softens the mesh; see docs/choices.md).

Tooth 0 is on +y, tooth ``k`` is tooth 0 turned clockwise by ``k`` pitches.
The outline is made of the tooth outlines of :mod:`geometry.profile`; each
boundary piece is a gmsh spline through the profile points; the pieces are

- ``flank_left_{k}``, ``flank_right_{k}``: the involute flanks (form circle to tip),
- ``tip_{k}``: the top land,
- ``root_{k}``: fillets and root arcs on both sides of tooth ``k`` (to the
  tooth-space middles),
- ``bore`` and, for a sector, ``sides`` (the two radial cuts),

and every gauge grid is a piece of its own (on the root surface), so that the
mesh has nodes at its ends and facets exactly on it. Sizes: a Distance +
Threshold field gives ``h_contact`` on the drive (left) flanks and left root
of the teeth that can be in contact, and on the gauge grids, growing to
``h_coarse`` elsewhere. After meshing, the nodes on the flanks are moved onto
the analytic (relieved) involute and the top-land nodes onto the tip circle, so
the FE sees the exact profile.

gmsh runs without GUI and without terminal output and is always finalised
(when this module initialised it).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import gmsh
import numpy as np
from skfem import MeshTri

from fem.gmsh_io import current_meshtri, facets_of_groups
from geometry.gear import GearPair
from geometry.profile import (
    flank_points,
    roll_of_point,
    sector_teeth_indices,
    tooth_profile,
    tooth_rotation,
)
from geometry.rack import fillet_points, rotate


class MeshInputError(ValueError):
    """An argument of :func:`mesh_body` is outside what can be meshed (raised before meshing)."""


@dataclass
class SectorMesh:
    """A meshed gear body (sector or whole gear) in metres, gear frame (centre at origin,
    tooth 0 on +y)."""

    mesh: MeshTri
    #: facet indices (into ``mesh.facets``) per boundary name (see the module docstring)
    boundaries: dict[str, np.ndarray]
    #: facet indices of each gauge grid
    gauges: dict[str, np.ndarray] = field(default_factory=dict)
    #: ``n_elements``, ``n_nodes``, ``min_angle_deg``, ``max_angle_deg``, ``h_flank_mean_m``,
    #: ``mesh_time_s``
    quality: dict[str, float] = field(default_factory=dict)
    gear: str = "a"
    teeth: list[int] = field(default_factory=list)


@dataclass
class _Piece:
    name: str  # boundary group
    xy: np.ndarray
    gauge: str | None = None
    kind: str = ""  # flank / tip / root


def body_teeth(pair: GearPair, gear: str, n_teeth: int | None) -> list[int]:
    """Tooth numbers of a body: an ``n_teeth`` sector, or the whole gear (``None``)."""
    return sector_teeth_indices(pair.gear(gear).teeth if n_teeth is None else n_teeth)


def contact_teeth(pair: GearPair, gear: str, n_teeth: int | None) -> list[int]:
    """Teeth of ``gear`` whose drive flank can touch over a mesh cycle (incl. the entering pair).

    Pair ``j`` (tooth ``j`` of a, tooth ``-j`` of b) is in the path of contact for
    ``xi - eps <= j <= xi``; with the entering pair ``j = 1`` that is
    ``j = -floor(eps) .. 1``. ``n_teeth`` is the sector size, ``None`` the whole gear.
    """
    eps = pair.transverse_contact_ratio
    js = range(-math.floor(eps), 2)
    ks = [j if gear == "a" else -j for j in js]
    teeth = body_teeth(pair, gear, n_teeth)
    return sorted(k for k in ks if k in teeth)


def check_inputs(pair, gear, n_teeth, bore_radius_m, h_contact_m, h_coarse_m) -> None:
    """Refuse a body the mesher cannot build (:class:`MeshInputError`), before gmsh runs.

    ``n_teeth`` is the sector size, or ``None`` for the whole gear.
    """
    if gear not in ("a", "b"):
        raise MeshInputError(f"gear = {gear!r} is not allowed: must be 'a' or 'b'")
    g = pair.gear(gear)
    need = math.ceil(pair.transverse_contact_ratio) + 1
    if n_teeth is None:
        pass
    elif not isinstance(n_teeth, int | np.integer) or n_teeth < need:
        raise MeshInputError(
            f"n_teeth = {n_teeth!r} is not allowed: must be an integer >= {need} "
            f"(ceil(contact ratio {pair.transverse_contact_ratio:.3f}) + 1)"
        )
    elif n_teeth > g.teeth // 2:
        raise MeshInputError(
            f"n_teeth = {n_teeth} is not allowed: must be <= {g.teeth // 2} (half the gear)"
        )
    rim = g.root_radius_m - bore_radius_m
    if not (0 < bore_radius_m and rim > 0):
        raise MeshInputError(
            f"bore_radius_m = {bore_radius_m!r} is not allowed: must be in "
            f"(0, {g.root_radius_m:.6g}) (root radius)"
        )
    if not (h_contact_m > 0 and math.isfinite(h_contact_m)):
        raise MeshInputError(f"h_contact_m = {h_contact_m!r} is not allowed: must be > 0")
    # At least about four elements across the top land and through the fillet.
    h_max = min(g.top_land_relieved_m, g.cutter_tip_radius_m) / 2
    if h_contact_m > h_max:
        raise MeshInputError(
            f"h_contact_m = {h_contact_m!r} is not allowed: mesh size larger than the tooth "
            f"allows, must be <= {h_max:.6g} m (half of min(top land, cutter tip radius))"
        )
    if not (h_coarse_m >= h_contact_m and math.isfinite(h_coarse_m)):
        raise MeshInputError(
            f"h_coarse_m = {h_coarse_m!r} is not allowed: must be >= h_contact_m = {h_contact_m!r}"
        )
    if h_coarse_m > rim / 2:
        raise MeshInputError(
            f"bore_radius_m = {bore_radius_m!r} leaves a rim of {rim * 1e3:.4g} mm under the "
            f"root radius {g.root_radius_m * 1e3:.4f} mm: must be <= "
            f"{(g.root_radius_m - 2 * h_coarse_m) * 1e3:.4f} mm (two coarse elements of "
            f"h_coarse_m = {h_coarse_m:g} m across the rim)"
        )


def _tooth_pieces(
    pair: GearPair, gear: str, n_teeth: int | None, h_contact_m: float
) -> list[_Piece]:
    g = pair.gear(gear)
    pts = pair.params["profile_points"]
    # Enough profile points that the splines follow the curves closely between nodes.
    n_flank = max(int(pts["flank"]), int(6e-3 / h_contact_m))
    prof = tooth_profile(g, n_flank=n_flank, n_fillet=max(int(pts["fillet"]), 60), n_root=5)
    # teeth beyond +-2 carry neither contact nor gauges and get h_coarse elements: a
    # lighter spline is enough there (fewer gmsh points for a whole gear)
    far = tooth_profile(g, n_flank=24, n_fillet=20, n_root=3)
    pieces: list[_Piece] = []
    for k in body_teeth(pair, gear, n_teeth):
        p_k = prof if abs(k) <= 2 else far
        xy = rotate(p_k.xy, tooth_rotation(g, k))
        seg = p_k.segment

        def part(*names, xy=xy, seg=seg):
            p = np.vstack([xy[seg == n] for n in names])
            keep = np.ones(len(p), dtype=bool)
            keep[1:] = np.linalg.norm(np.diff(p, axis=0), axis=1) > 1e-13
            return p[keep]

        pieces.append(_Piece(f"root_{k}", part("root_left", "fillet_left"), kind="root_left"))
        pieces.append(_Piece(f"flank_left_{k}", part("flank_left"), kind="flank"))
        pieces.append(_Piece(f"tip_{k}", part("tip"), kind="tip"))
        pieces.append(_Piece(f"flank_right_{k}", part("flank_right"), kind="flank"))
        pieces.append(_Piece(f"root_{k}", part("fillet_right", "root_right"), kind="root_right"))
    return pieces


def _arclength(xy: np.ndarray) -> np.ndarray:
    return np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(xy, axis=0), axis=1))])


def gauge_centre(pair: GearPair, gear: str, gauge: dict[str, Any]) -> np.ndarray:
    """Centre of a gauge grid on the root surface (gear frame, metres).

    ``gauge`` keys: ``tooth`` (k), and either ``tangent_angle_deg`` (the left-fillet
    point whose tangent makes that angle with the tooth centre line, the FE
    stage's convention, ``fem.gauges.tangent_angle_deg``; 30 is the ISO 6336-3
    critical section) or ``angle_deg`` (polar
    angle of the point from the tooth centre line, positive towards the right
    flank); ``side`` (``"left"`` default, for ``tangent_angle_deg``).
    """
    g = pair.gear(gear)
    k = int(gauge["tooth"])
    if "angle_deg" in gauge:
        theta = math.radians(float(gauge["angle_deg"]))
        side = "right" if theta > 0 else "left"
        xy, _ = fillet_points(g, 2000, "right")
        polar = np.arctan2(xy[:, 0], xy[:, 1])  # clockwise from +y, increasing along the fillet
        rf = g.root_radius_m
        if not polar[0] <= abs(theta) <= math.pi / g.teeth:
            raise MeshInputError(
                f"gauge angle_deg = {gauge['angle_deg']!r} is not on the root surface: |angle| "
                f"must be in [{math.degrees(polar[0]):.4f}, "
                f"{math.degrees(math.pi / g.teeth):.4f}] deg"
            )
        if abs(theta) <= polar[-1]:
            c = np.array(
                [np.interp(abs(theta), polar, xy[:, 0]), np.interp(abs(theta), polar, xy[:, 1])]
            )
        else:
            c = rf * np.array([math.sin(abs(theta)), math.cos(abs(theta))])
    else:
        tang = float(gauge["tangent_angle_deg"])
        side = gauge.get("side", "left")
        xy, _ = fillet_points(g, 4000, "right")  # from the form circle down to the root
        t = np.gradient(xy, axis=0)
        ang = np.degrees(np.arccos(np.clip(np.abs(t[:, 1]) / np.linalg.norm(t, axis=1), 0, 1)))
        lo, hi = float(ang.min()), float(ang.max())
        if not lo <= tang <= hi:
            raise MeshInputError(
                f"gauge tangent_angle_deg = {tang!r} is not on the fillet: must be in "
                f"[{lo:.3f}, {hi:.3f}] deg"
            )
        order = np.argsort(ang)
        c = np.array(
            [np.interp(tang, ang[order], xy[order, 0]), np.interp(tang, ang[order], xy[order, 1])]
        )
    if side == "left":
        c = c * np.array([-1.0, 1.0])
    return rotate(c[None, :], tooth_rotation(g, k))[0]


def _cut_gauges(pieces: list[_Piece], pair, gear, gauges: Sequence[dict[str, Any]]) -> list[_Piece]:
    """Split the root pieces at the gauge-grid ends; gauge pieces carry the gauge name."""
    if not gauges:
        return pieces
    outline = np.vstack([pieces[0].xy] + [p.xy[1:] for p in pieces[1:]])
    s_all = _arclength(outline)
    # Arc-length range of each piece on the outline.
    starts, s0 = [], 0.0
    for p in pieces:
        starts.append(s0)
        s0 += _arclength(p.xy)[-1]
    cuts = []
    for i, gdef in enumerate(gauges):
        name = gdef.get("name", f"gauge_{i}")
        missing = [key for key in ("tooth", "length_m") if key not in gdef]
        if "angle_deg" not in gdef and "tangent_angle_deg" not in gdef:
            missing.append("tangent_angle_deg (or angle_deg)")
        if missing:
            raise MeshInputError(f"gauge {name}: missing {', '.join(missing)}")
        length = float(gdef["length_m"])
        if not length > 0:
            raise MeshInputError(f"gauge {name}: length_m = {length!r} is not allowed: must be > 0")
        k = gdef["tooth"]
        if k not in sector_teeth_indices(
            len({p.name for p in pieces if p.name.startswith("tip_")})
        ):
            raise MeshInputError(f"gauge {name}: tooth = {k!r} is not a tooth of the body")
        c = gauge_centre(pair, gear, gdef)
        j = int(np.argmin(np.linalg.norm(outline - c, axis=1)))
        # Refine the centre's arc length by projecting on the neighbouring chords.
        sc = s_all[j]
        best = np.inf
        for a in (max(j - 1, 0), min(j, len(outline) - 2)):
            d = outline[a + 1] - outline[a]
            tt = float(np.clip((c - outline[a]) @ d / (d @ d), 0, 1))
            dist = np.linalg.norm(outline[a] + tt * d - c)
            if dist < best:
                best, sc = dist, s_all[a] + tt * np.linalg.norm(d)
        if best > 1e-6:
            raise RuntimeError(f"gauge {name}: centre is {best:.3g} m off the sector outline")
        cuts.append((sc - length / 2, sc + length / 2, name))
    cuts.sort()
    for (_, a1, n0), (b0, _, n1) in zip(cuts, cuts[1:], strict=False):
        if b0 < a1:
            raise MeshInputError(f"gauge grids {n0} and {n1} overlap")
    out: list[_Piece] = []
    for p, s_start in zip(pieces, starts, strict=True):
        s_loc = s_start + _arclength(p.xy)
        s_lo, s_hi = s_loc[0], s_loc[-1]
        inside = [(max(a, s_lo), min(b, s_hi), n) for a, b, n in cuts if a < s_hi and b > s_lo]
        if not inside:
            out.append(p)
            continue
        if p.kind == "tip":
            raise MeshInputError(
                f"gauge grid {inside[0][2]} reaches onto {p.name}: shorten length_m or move it "
                "onto the root surface"
            )
        marks = [s_lo]
        for a, b, _ in inside:
            marks += [a, b]
        marks.append(s_hi)
        labels = []
        for *_, n in inside:
            labels += [None, n]
        labels.append(None)
        for (m0, m1), lab in zip(zip(marks[:-1], marks[1:], strict=True), labels, strict=True):
            if m1 - m0 < 1e-9:
                continue
            sel = (s_loc > m0 + 1e-12) & (s_loc < m1 - 1e-12)
            ends = [
                np.array([np.interp(m, s_loc, p.xy[:, 0]), np.interp(m, s_loc, p.xy[:, 1])])
                for m in (m0, m1)
            ]
            xy = np.vstack([ends[0], p.xy[sel], ends[1]])
            out.append(_Piece(p.name, xy, gauge=lab, kind=p.kind))
    return out


def _project_flanks(
    mesh: MeshTri, pair: GearPair, gear: str, boundaries: dict[str, np.ndarray]
) -> None:
    """Move the flank nodes onto the analytic relieved involute, tip nodes onto the tip circle."""
    g = pair.gear(gear)
    for name, facets in boundaries.items():
        if name.startswith("tip_"):
            nodes = np.unique(mesh.facets[:, facets])
            q = mesh.p[:, nodes]
            mesh.p[:, nodes] = q * (g.tip_radius_m / np.linalg.norm(q, axis=0))
            continue
        if not name.startswith("flank_"):
            continue
        side = "left" if name.startswith("flank_left") else "right"
        k = int(name.rsplit("_", 1)[1])
        nodes = np.unique(mesh.facets[:, facets])
        local = rotate(mesh.p[:, nodes].T, -tooth_rotation(g, k))
        u = roll_of_point(g, local * ([-1, 1] if side == "left" else [1, 1]), "right")
        exact = rotate(flank_points(g, u, side), tooth_rotation(g, k))
        mesh.p[:, nodes] = exact.T


def _angles(mesh: MeshTri) -> np.ndarray:
    p, t = mesh.p, mesh.t
    ang = []
    for i in range(3):
        a, b, c = p[:, t[i]], p[:, t[(i + 1) % 3]], p[:, t[(i + 2) % 3]]
        u, v = b - a, c - a
        cosv = np.sum(u * v, axis=0) / np.linalg.norm(u, axis=0) / np.linalg.norm(v, axis=0)
        ang.append(np.degrees(np.arccos(np.clip(cosv, -1, 1))))
    return np.array(ang)


def mesh_sector(
    pair: GearPair,
    gear: str,
    n_teeth: int,
    bore_radius_m: float,
    h_contact_m: float = 0.125e-3,
    h_coarse_m: float = 2.0e-3,
    gauges: Sequence[dict[str, Any]] | None = None,
    refine_teeth: Sequence[int] | None = None,
) -> SectorMesh:
    """Mesh the ``n_teeth`` free-cut sector of gear ``gear`` (:func:`mesh_body`)."""
    return mesh_body(
        pair, gear, bore_radius_m, h_contact_m, h_coarse_m, gauges, refine_teeth, n_teeth
    )


def mesh_body(
    pair: GearPair,
    gear: str,
    bore_radius_m: float,
    h_contact_m: float = 0.125e-3,
    h_coarse_m: float = 2.0e-3,
    gauges: Sequence[dict[str, Any]] | None = None,
    refine_teeth: Sequence[int] | None = None,
    n_teeth: int | None = None,
) -> SectorMesh:
    """Mesh gear ``gear`` ('a' or 'b'), whole or as a sector, with linear triangles.

    Parameters
    ----------
    pair
        The gear pair (:func:`geometry.pair_from_json`).
    gear
        ``"a"`` or ``"b"``.
    n_teeth
        ``None``: the whole gear. Else the teeth of a free-cut sector
        (>= ceil(contact ratio) + 1, <= half the gear).
    bore_radius_m
        Bore radius (the FE clamps / ties the bore).
    h_contact_m, h_coarse_m
        Element size on the refined curves, and far from them.
    gauges
        Gauge grids: dicts with ``tooth``, ``tangent_angle_deg`` or ``angle_deg``,
        ``length_m`` and optionally ``name`` (default ``gauge_{i}``); see
        :func:`gauge_centre`. Each becomes a named piece of the root surface.
    refine_teeth
        Teeth whose left (drive) flank and left root get ``h_contact``; default
        :func:`contact_teeth`.

    Raises
    ------
    MeshInputError
        Before any meshing, if an argument cannot be meshed.
    """
    import time

    t_start = time.perf_counter()
    check_inputs(pair, gear, n_teeth, bore_radius_m, h_contact_m, h_coarse_m)
    gauges = list(gauges or [])
    pieces = _cut_gauges(_tooth_pieces(pair, gear, n_teeth, h_contact_m), pair, gear, gauges)
    refine = contact_teeth(pair, gear, n_teeth) if refine_teeth is None else list(refine_teeth)
    teeth = body_teeth(pair, gear, n_teeth)
    whole = n_teeth is None
    if whole:
        # the outline closes on itself: the last tooth space middle is the first one
        gap = float(np.linalg.norm(pieces[-1].xy[-1] - pieces[0].xy[0]))
        if gap > 1e-9:
            raise RuntimeError(f"whole-gear outline does not close ({gap:.3g} m)")

    own = not gmsh.isInitialized()
    if own:
        gmsh.initialize(interruptible=False)
    model_name = f"body_{gear}_{id(pieces)}"
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.model.add(model_name)
        geo = gmsh.model.geo
        first_tag = last_tag = None
        curves: list[tuple[_Piece, int]] = []
        for n_piece, piece in enumerate(pieces):
            tags = []
            for i, q in enumerate(piece.xy):
                if i == 0 and last_tag is not None:
                    tags.append(last_tag)
                    continue
                if whole and n_piece == len(pieces) - 1 and i == len(piece.xy) - 1:
                    tags.append(first_tag)
                    continue
                tags.append(geo.addPoint(float(q[0]), float(q[1]), 0.0))
            if first_tag is None:
                first_tag = tags[0]
            ctag = geo.addSpline(tags) if len(tags) > 2 else geo.addLine(tags[0], tags[1])
            curves.append((piece, ctag))
            last_tag = tags[-1]
        centre = geo.addPoint(0.0, 0.0, 0.0)
        if whole:
            # bore: a hole of four quarter arcs (gmsh arcs must be < pi)
            bp = [
                geo.addPoint(
                    bore_radius_m * math.cos(i * math.pi / 2),
                    bore_radius_m * math.sin(i * math.pi / 2),
                    0.0,
                )
                for i in range(4)
            ]
            bore_arcs = [geo.addCircleArc(bp[i], centre, bp[(i + 1) % 4]) for i in range(4)]
            loop = geo.addCurveLoop([c for _, c in curves])
            hole = geo.addCurveLoop(bore_arcs)
            geo.addPlaneSurface([loop, hole])
            sides: list[int] = []
        else:
            start_xy, end_xy = pieces[0].xy[0], pieces[-1].xy[-1]
            a_r = math.atan2(end_xy[1], end_xy[0])
            a_l = math.atan2(start_xy[1], start_xy[0])
            if a_l < a_r:
                a_l += 2 * math.pi
            a_m = (a_r + a_l) / 2
            bores = [
                geo.addPoint(bore_radius_m * math.cos(a), bore_radius_m * math.sin(a), 0.0)
                for a in (a_r, a_m, a_l)
            ]
            side_r = geo.addLine(last_tag, bores[0])
            bore_arcs = [
                geo.addCircleArc(bores[0], centre, bores[1]),
                geo.addCircleArc(bores[1], centre, bores[2]),
            ]
            side_l = geo.addLine(bores[2], first_tag)
            loop = geo.addCurveLoop([c for _, c in curves] + [side_r, *bore_arcs, side_l])
            geo.addPlaneSurface([loop])
            sides = [side_l, side_r]
        geo.synchronize()

        groups: dict[str, list[int]] = {}
        gauge_curves: dict[str, list[int]] = {}
        for piece, c in curves:
            groups.setdefault(piece.name, []).append(c)
            if piece.gauge:
                gauge_curves.setdefault(piece.gauge, []).append(c)
        groups["bore"] = bore_arcs
        if sides:
            groups["sides"] = sides
        # no gmsh physical groups: the facets are collected from the curve tags directly
        # (adding ~230 named groups cost a fifth of the whole-gear meshing time)

        fine = [
            c
            for piece, c in curves
            if piece.gauge
            or (
                piece.kind in ("flank", "root_left")
                and piece.name
                in {f"flank_left_{k}" for k in refine} | {f"root_{k}" for k in refine}
                and (piece.kind != "flank" or piece.name.startswith("flank_left"))
            )
        ]
        fld = gmsh.model.mesh.field
        dist = fld.add("Distance")
        fld.setNumbers(dist, "CurvesList", fine)
        fld.setNumber(dist, "Sampling", max(50, int(8e-3 / h_contact_m)))
        thr = fld.add("Threshold")
        fld.setNumber(thr, "InField", dist)
        fld.setNumber(thr, "SizeMin", h_contact_m)
        fld.setNumber(thr, "SizeMax", h_coarse_m)
        # A band of about three fine elements under the surface (Hertz zone), then growth.
        fld.setNumber(thr, "DistMin", 3 * h_contact_m)
        fld.setNumber(thr, "DistMax", 3 * h_contact_m + 2 * h_coarse_m)
        fld.setAsBackgroundMesh(thr)
        gmsh.option.setNumber("Mesh.MeshSizeExtendFromBoundary", 0)
        gmsh.option.setNumber("Mesh.MeshSizeFromPoints", 0)
        gmsh.option.setNumber("Mesh.MeshSizeFromCurvature", 0)
        gmsh.option.setNumber("Mesh.Algorithm", 6)
        gmsh.model.mesh.generate(2)
        mesh, tag_to_index = current_meshtri()
        boundaries = facets_of_groups(mesh, tag_to_index, groups)
        gauge_facets = facets_of_groups(mesh, tag_to_index, gauge_curves)
    finally:
        try:
            gmsh.model.remove()
        finally:
            if own:
                gmsh.finalize()

    _project_flanks(mesh, pair, gear, boundaries)
    for k in teeth:
        boundaries.setdefault(f"root_{k}", np.zeros(0, dtype=np.int64))
    empty = [n for n, f in {**boundaries, **gauge_facets}.items() if f.size == 0]
    if empty:
        raise RuntimeError(f"empty boundary groups after meshing: {empty}")
    ang = _angles(mesh)
    flank_len = []
    for k in refine:
        f = boundaries[f"flank_left_{k}"]
        d = mesh.p[:, mesh.facets[0, f]] - mesh.p[:, mesh.facets[1, f]]
        flank_len.append(np.linalg.norm(d, axis=0))
    flank_len = np.concatenate(flank_len) if flank_len else np.zeros(1)
    quality = {
        "n_elements": int(mesh.t.shape[1]),
        "n_nodes": int(mesh.p.shape[1]),
        "min_angle_deg": float(ang.min()),
        "max_angle_deg": float(ang.max()),
        "h_flank_mean_m": float(flank_len.mean()),
        "mesh_time_s": time.perf_counter() - t_start,
    }
    return SectorMesh(mesh, boundaries, gauge_facets, quality, gear, teeth)
