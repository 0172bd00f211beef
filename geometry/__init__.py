"""Spur-gear tooth geometry: involute, rack-generated fillet, tip relief, pair kinematics.

Public API (SI units: metres, radians):

- :class:`Gear`, :class:`GearPair`, :class:`Relief` dataclasses; :func:`build_pair`
  (from a default-filled ``geometry`` config section), :func:`pair_from_params`
  (validates first) and :func:`pair_from_json` (from ``results/geometry/pair.json``).
- Flank sampling: :func:`flank_points`, :func:`flank_normals`, :func:`relief`,
  :func:`roll_of_point`, :func:`flank_rolls`, :func:`tooth_profile`,
  :func:`tooth_rotation`, :func:`sector_teeth_indices`.
- Polygons: :func:`sector_polygon`, :func:`tooth_polygon`.
- Mesh kinematics and the unloaded transmission error: :func:`gear_angles`,
  :func:`to_pair_frame`, :func:`line_of_action`, :func:`contact_state`, :func:`unloaded_te`.
"""

from geometry.gear import (
    Gear,
    GearPair,
    Relief,
    build_pair,
    pair_from_json,
    pair_from_params,
    pair_summary,
)
from geometry.kinematics import (
    contact_state,
    gear_angles,
    gear_center,
    line_of_action,
    theta_a,
    theta_b_conjugate,
    to_pair_frame,
    unloaded_te,
)
from geometry.polygons import sector_outline, sector_polygon, tooth_polygon
from geometry.profile import (
    SEGMENTS,
    ToothProfile,
    flank_normals,
    flank_points,
    flank_rolls,
    relief,
    roll_of_point,
    sector_teeth_indices,
    tip_corner_roll,
    tooth_profile,
    tooth_rotation,
)
from geometry.rack import fillet_points, fillet_xy_phi, root_points, tip_centre_trochoid

__all__ = [
    "SEGMENTS",
    "Gear",
    "GearPair",
    "Relief",
    "ToothProfile",
    "build_pair",
    "contact_state",
    "fillet_points",
    "fillet_xy_phi",
    "flank_normals",
    "flank_points",
    "flank_rolls",
    "gear_angles",
    "gear_center",
    "line_of_action",
    "pair_from_json",
    "pair_from_params",
    "pair_summary",
    "relief",
    "roll_of_point",
    "root_points",
    "sector_outline",
    "sector_polygon",
    "sector_teeth_indices",
    "theta_a",
    "theta_b_conjugate",
    "tip_centre_trochoid",
    "tip_corner_roll",
    "to_pair_frame",
    "tooth_polygon",
    "tooth_profile",
    "tooth_rotation",
    "unloaded_te",
]
