"""Strain-gauge grids on the root fillet: location on the tooth outline and mesh facets.

Default: the gauge grid (length 1 mm) is centred at the point of the loaded-side
(left) root fillet where the fillet tangent makes 30 deg with the tooth centre
line (the ISO 6336-3 critical section of external gears), at mid face width.
"""

from __future__ import annotations

import numpy as np

from geometry.gear import Gear
from geometry.profile import tooth_profile, tooth_rotation
from geometry.rack import rotate


def gauge_strip(gear: Gear, k: int, tangent_angle_deg: float, length_m: float) -> np.ndarray:
    """Polyline (n, 2) of the gauge grid on the left fillet of tooth ``k`` (gear frame)."""
    prof = tooth_profile(gear, n_flank=200, n_fillet=400, n_root=50)
    sel = np.isin(prof.segment, ["root_left", "fillet_left", "flank_left"])
    xy = prof.xy[sel]
    seg = prof.segment[sel]
    keep = np.ones(len(xy), bool)
    keep[1:] = np.linalg.norm(np.diff(xy, axis=0), axis=1) > 1e-12
    xy, seg = xy[keep], seg[keep]
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(xy, axis=0), axis=1))])
    t = np.gradient(xy, s, axis=0)
    ang = np.degrees(np.arccos(np.clip(np.abs(t[:, 1]) / np.linalg.norm(t, axis=1), 0, 1)))
    fil = np.nonzero(seg == "fillet_left")[0]
    # angle decreases from 90 deg (root) to the involute's along the fillet
    order = np.argsort(ang[fil])
    sc = float(np.interp(tangent_angle_deg, ang[fil][order], s[fil][order]))
    ss = np.linspace(sc - length_m / 2, sc + length_m / 2, 41)
    pts = np.column_stack([np.interp(ss, s, xy[:, 0]), np.interp(ss, s, xy[:, 1])])
    keep = np.ones(len(pts), bool)
    keep[1:] = np.linalg.norm(np.diff(pts, axis=0), axis=1) > 1e-12
    return rotate(pts[keep], tooth_rotation(gear, k))


def strip_facets(mesh, strip: np.ndarray, candidates: np.ndarray, tol: float = 2e-6) -> np.ndarray:
    """Boundary facets whose mid points lie on the gauge polyline (within ``tol``)."""
    cand = np.asarray(candidates)
    mid = mesh.p[:, mesh.facets[:, cand]].mean(axis=1).T  # (n, 2)
    ok = np.ones(len(strip), bool)
    ok[1:] = np.linalg.norm(np.diff(strip, axis=0), axis=1) > 1e-12
    strip = strip[ok]
    a, b = strip[:-1], strip[1:]
    ab = b - a
    t = np.clip(np.einsum("nij,ij->ni", mid[:, None, :] - a[None], ab) / np.sum(ab**2, 1), 0, 1)
    proj = a[None] + t[..., None] * ab[None]
    d = np.min(np.linalg.norm(proj - mid[:, None, :], axis=2), axis=1)
    out = cand[d < tol]
    if out.size == 0:
        raise ValueError("no mesh facets found on the gauge grid")
    return out
