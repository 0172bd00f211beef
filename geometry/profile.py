"""Sampling of one tooth: relieved flanks, trochoidal fillets, root arcs and top land.

All functions take a :class:`~geometry.gear.Gear` and return SI coordinates in
the gear frame (centre at origin, tooth 0 on +y). The FE stage and the mesher
use :func:`flank_points`, :func:`flank_normals` and :func:`relief` directly.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from geometry import involute as inv_mod
from geometry.gear import Gear
from geometry.rack import fillet_points, root_points

#: Segment names of a tooth outline, in order from the left tooth-space middle
#: (polar angle +pi/z from +y, counter-clockwise side) to the right one.
SEGMENTS = (
    "root_left",
    "fillet_left",
    "flank_left",
    "tip",
    "flank_right",
    "fillet_right",
    "root_right",
)


def relief(gear: Gear, u) -> np.ndarray:
    """Tip relief (m, along the normal) at roll angles ``u``."""
    return gear.relief.amount(u)


def flank_points(gear: Gear, u, side: str = "right", relieved: bool = True) -> np.ndarray:
    """Flank points at roll angles ``u``; (n, 2) metres, gear frame."""
    v = gear.relief.amount(u) if relieved else np.zeros_like(np.atleast_1d(u), dtype=float)
    return inv_mod.relieved_xy(gear.base_radius_m, gear.psi_b, u, v, side)


def flank_normals(gear: Gear, u, side: str = "right", relieved: bool = True) -> np.ndarray:
    """Outward unit normals of the flank at roll angles ``u``; (n, 2)."""
    u = np.atleast_1d(np.asarray(u, dtype=float))
    if not relieved:
        return inv_mod.involute_normal(gear.psi_b, u, side)
    return inv_mod.relieved_normal(
        gear.base_radius_m, gear.psi_b, u, gear.relief.amount(u), gear.relief.slope(u), side
    )


def roll_of_point(gear: Gear, xy, side: str = "right", relieved: bool = True) -> np.ndarray:
    """Roll angle of flank points (inverse of :func:`flank_points`, Newton on the radius)."""
    xy = np.atleast_2d(np.asarray(xy, dtype=float))
    r = np.linalg.norm(xy, axis=1)
    rb = gear.base_radius_m
    u = inv_mod.roll_at_radius(rb, r)
    if not relieved or not gear.relief.active:
        return u
    for _ in range(30):
        p = flank_points(gear, u, side)
        rp = np.linalg.norm(p, axis=1)
        h = 1e-7
        drdu = (np.linalg.norm(flank_points(gear, u + h, side), axis=1) - rp) / h
        du = (r - rp) / drdu
        u = u + du
        if np.max(np.abs(du)) < 1e-14:
            break
    return u


def tip_corner_roll(gear: Gear) -> float:
    """Roll parameter at which the relieved flank reaches the tip circle."""
    # scipy.optimize's brentq, iterate for iterate, without its ~0.4 s import in every
    # job that builds a flank (pipeline/roots.py)
    from pipeline.roots import brentq

    ua = gear.tip_roll_rad
    if not gear.relief.active:
        return ua
    ra = gear.tip_radius_m

    def f(u):
        return float(np.linalg.norm(flank_points(gear, u)[0])) - ra

    return brentq(f, ua - 1e-9, ua + 0.2, xtol=1e-15)


def flank_rolls(gear: Gear, n: int) -> np.ndarray:
    """``n`` roll angles from the form circle to the tip, about equally spaced in arc length.

    The relief start is included as a sample so that a linear relief's kink is a node.
    """
    u0, u1 = max(gear.form_roll_rad, 0.0), tip_corner_roll(gear)
    u = np.sqrt(np.linspace(u0**2, u1**2, n))  # involute arc length ~ rb u^2 / 2
    us = gear.relief.start_roll_rad
    if gear.relief.active and u0 < us < u1:
        i = int(np.argmin(np.abs(u - us)))
        if 0 < i < n - 1:
            u[i] = us
    return u


@dataclass
class ToothProfile:
    """One tooth outline over one angular pitch (metres); arrays of equal length.

    Points run from the left tooth-space middle over the tip to the right one;
    each segment holds its own end points (junction points appear twice).
    ``roll`` is NaN and ``relief`` 0 off the flanks.
    """

    x: np.ndarray
    y: np.ndarray
    roll: np.ndarray
    relief: np.ndarray
    segment: np.ndarray

    @property
    def xy(self) -> np.ndarray:
        return np.column_stack([self.x, self.y])

    def part(self, name: str) -> np.ndarray:
        """Points of one segment, (n, 2)."""
        return self.xy[self.segment == name]


def tooth_profile(
    gear: Gear, n_flank: int = 80, n_fillet: int = 40, n_root: int = 5, n_tip: int = 9
) -> ToothProfile:
    """Sample the whole tooth outline of ``gear``."""
    u = flank_rolls(gear, n_flank)
    v = gear.relief.amount(u)
    right_flank = flank_points(gear, u, "right")
    fil_r, _ = fillet_points(gear, n_fillet, "right")
    root_r = root_points(gear, n_root, "right")
    corner = right_flank[-1]
    theta_c = math.atan2(corner[0], corner[1])  # clockwise from +y
    theta = np.linspace(-theta_c, theta_c, n_tip)
    ra = gear.tip_radius_m
    tip = np.column_stack([ra * np.sin(theta), ra * np.cos(theta)])
    tip[0], tip[-1] = corner * [-1, 1], corner

    def mirror(p):
        return p * np.array([-1.0, 1.0])

    parts = [
        ("root_left", mirror(root_r[::-1]), None, None),
        ("fillet_left", mirror(fil_r[::-1]), None, None),
        ("flank_left", mirror(right_flank), u, v),
        ("tip", tip, None, None),
        ("flank_right", right_flank[::-1], u[::-1], v[::-1]),
        ("fillet_right", fil_r, None, None),
        ("root_right", root_r, None, None),
    ]
    xs, ys, rolls, rels, segs = [], [], [], [], []
    for name, pts, roll, rel in parts:
        n = len(pts)
        xs.append(pts[:, 0])
        ys.append(pts[:, 1])
        rolls.append(np.full(n, np.nan) if roll is None else roll)
        rels.append(np.zeros(n) if rel is None else rel)
        segs.append(np.full(n, name, dtype=object))
    return ToothProfile(
        np.concatenate(xs),
        np.concatenate(ys),
        np.concatenate(rolls),
        np.concatenate(rels),
        np.concatenate(segs),
    )


def tooth_rotation(gear: Gear, k: int) -> float:
    """Rotation (rad, counter-clockwise) that carries tooth 0 onto tooth ``k``.

    Teeth are numbered clockwise: tooth 1 is on the +x side of tooth 0.
    """
    return -k * gear.angular_pitch_rad


def sector_teeth_indices(n_teeth: int) -> list[int]:
    """Tooth numbers ``-(n-1)//2 .. n//2`` of an ``n``-tooth sector."""
    return list(range(-((n_teeth - 1) // 2), n_teeth // 2 + 1))
