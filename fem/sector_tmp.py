"""Temporary private sector mesher (used only until ``fem.mesh`` exists).

Builds the sector outline from :func:`geometry.polygons.sector_outline`-like
sampling with gmsh lines (one physical group per tooth segment), fine on the
left (drive) flanks and fillets, coarse elsewhere. Same result layout as the
``SectorMesh`` of ``fem.mesh`` (boundaries ``bore``, ``flank_left_{k}``, ...).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import gmsh
import numpy as np
from skfem import MeshTri

from fem.gmsh_io import model_to_meshtri
from geometry.profile import sector_teeth_indices, tooth_profile, tooth_rotation
from geometry.rack import rotate


@dataclass
class SectorMeshTmp:
    mesh: MeshTri
    boundaries: dict[str, np.ndarray]
    gauges: dict[str, np.ndarray] = field(default_factory=dict)
    quality: dict = field(default_factory=dict)


def mesh_sector_tmp(
    pair,
    gear: str,
    n_teeth: int,
    bore_radius_m: float,
    h_contact_m: float,
    h_coarse_m: float,
    gauges=None,
) -> SectorMeshTmp:
    g = pair.gear(gear)
    prof = tooth_profile(g, n_flank=max(80, int(8e-3 / h_contact_m)), n_fillet=40)
    gmsh.initialize()
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.model.add("sector")
        geo = gmsh.model.geo
        pts_all, seg_all = [], []
        for k in sector_teeth_indices(n_teeth):
            xy = rotate(prof.xy, tooth_rotation(g, k))
            for name in (
                "root_left",
                "fillet_left",
                "flank_left",
                "tip",
                "flank_right",
                "fillet_right",
                "root_right",
            ):
                sel = prof.segment == name
                p = xy[sel]
                pts_all.append(p)
                seg_all.append((f"{name}_{k}", len(p)))
        # chain the segments (junction points shared)
        tags = []
        lines_by_group: dict[str, list[int]] = {}
        last = None
        for (name, _n), p in zip(seg_all, pts_all, strict=True):
            ptags = []
            for i, q in enumerate(p):
                if i == 0 and last is not None and np.linalg.norm(q - last[1]) < 1e-10:
                    ptags.append(last[0])
                    continue
                ptags.append(geo.addPoint(q[0], q[1], 0.0))
            for i in range(len(ptags) - 1):
                lt = geo.addLine(ptags[i], ptags[i + 1])
                tags.append(lt)
                lines_by_group.setdefault(name, []).append(lt)
            last = (ptags[-1], p[-1])
        first_pt = pts_all[0][0]
        first_tag = 1
        end_pt = pts_all[-1][-1]
        a_r = math.atan2(end_pt[1], end_pt[0])
        a_l = math.atan2(first_pt[1], first_pt[0])
        c = geo.addPoint(0, 0, 0)
        br = geo.addPoint(bore_radius_m * math.cos(a_r), bore_radius_m * math.sin(a_r), 0)
        bl = geo.addPoint(bore_radius_m * math.cos(a_l), bore_radius_m * math.sin(a_l), 0)
        side_r = geo.addLine(last[0], br)
        bore = geo.addCircleArc(br, c, bl)
        side_l = geo.addLine(bl, first_tag)
        loop = geo.addCurveLoop(tags + [side_r, bore, side_l])
        surf = geo.addPlaneSurface([loop])
        geo.synchronize()
        for name, ls in lines_by_group.items():
            gmsh.model.addPhysicalGroup(1, ls, name=name)
        gmsh.model.addPhysicalGroup(1, [bore], name="bore")
        gmsh.model.addPhysicalGroup(1, [side_l, side_r], name="sides")
        gmsh.model.addPhysicalGroup(2, [surf], name="sector")
        fine = [
            t
            for n, ls in lines_by_group.items()
            if n.startswith(("flank_left", "fillet_left"))
            for t in ls
        ]
        f = gmsh.model.mesh.field
        d = f.add("Distance")
        f.setNumbers(d, "CurvesList", fine)
        f.setNumber(d, "Sampling", 20)
        th = f.add("Threshold")
        f.setNumber(th, "InField", d)
        f.setNumber(th, "SizeMin", h_contact_m)
        f.setNumber(th, "SizeMax", h_coarse_m)
        f.setNumber(th, "DistMin", 2 * h_contact_m)
        f.setNumber(th, "DistMax", 2 * h_contact_m + 4 * h_coarse_m)
        f.setAsBackgroundMesh(th)
        gmsh.option.setNumber("Mesh.MeshSizeExtendFromBoundary", 0)
        gmsh.option.setNumber("Mesh.MeshSizeFromPoints", 0)
        gmsh.option.setNumber("Mesh.MeshSizeFromCurvature", 0)
        gmsh.option.setNumber("Mesh.Algorithm", 6)
        gmsh.model.mesh.generate(2)
        mesh, bnd = model_to_meshtri()
    finally:
        gmsh.finalize()
    out = {k: v for k, v in bnd.items()}
    for k in sector_teeth_indices(n_teeth):
        out[f"root_{k}"] = np.concatenate(
            [
                bnd.get(f"fillet_left_{k}", []),
                bnd.get(f"fillet_right_{k}", []),
                bnd.get(f"root_left_{k}", []),
                bnd.get(f"root_right_{k}", []),
            ]
        ).astype(int)
    return SectorMeshTmp(mesh, out, {}, {"n_elements": int(mesh.t.shape[1])})
