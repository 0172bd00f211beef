"""Shapely polygons of a tooth and of the gear sector the mesher builds.

The sector of ``n`` teeth (numbers ``-(n-1)//2 .. n//2``, tooth 0 on +y) is
bounded by the tooth outlines, two radial cuts through the middles of the
outer tooth spaces, and the bore arc. The *tooth* polygon is the one-tooth
sector (one angular pitch from the bore to the outline).
"""

from __future__ import annotations

import math

import numpy as np
import shapely
from shapely.geometry import Polygon
from shapely.geometry.polygon import orient

from geometry.gear import Gear
from geometry.profile import ToothProfile, sector_teeth_indices, tooth_profile, tooth_rotation
from geometry.rack import rotate


def _dedupe(xy: np.ndarray, tol: float = 1e-13) -> np.ndarray:
    keep = np.ones(len(xy), dtype=bool)
    keep[1:] = np.linalg.norm(np.diff(xy, axis=0), axis=1) > tol
    return xy[keep]


def sector_outline(gear: Gear, n_teeth: int, profile: ToothProfile | None = None) -> np.ndarray:
    """Outer boundary of an ``n``-tooth sector, from its left (CCW) end to its right end; (n, 2)."""
    profile = profile or tooth_profile(gear)
    parts = [rotate(profile.xy, tooth_rotation(gear, k)) for k in sector_teeth_indices(n_teeth)]
    return _dedupe(np.vstack(parts))


def sector_polygon(
    gear: Gear,
    n_teeth: int,
    bore_radius_m: float,
    profile: ToothProfile | None = None,
    n_bore: int = 60,
) -> Polygon:
    """The sector as a shapely polygon (metres, counter-clockwise exterior)."""
    outer = sector_outline(gear, n_teeth, profile)
    ang_right = math.atan2(outer[-1, 1], outer[-1, 0])
    ang_left = math.atan2(outer[0, 1], outer[0, 0])
    if ang_left < ang_right:
        ang_left += 2 * math.pi
    t = np.linspace(ang_right, ang_left, n_bore)
    bore = bore_radius_m * np.column_stack([np.cos(t), np.sin(t)])
    return orient(Polygon(np.vstack([outer, bore])), sign=1.0)


def tooth_polygon(gear: Gear, bore_radius_m: float, profile: ToothProfile | None = None) -> Polygon:
    """One tooth: the one-pitch sector from the bore to the outline."""
    return sector_polygon(gear, 1, bore_radius_m, profile, n_bore=8)


def to_wkt_mm(poly: Polygon) -> str:
    """WKT of a metre polygon, written in millimetres."""
    scaled = shapely.transform(poly, lambda c: c * 1e3)
    return shapely.to_wkt(scaled, rounding_precision=9, trim=True)
