"""Involute function and the flank curves of a spur-gear tooth in its gear frame.

Gear frame: gear centre at the origin, tooth 0 centred on the +y axis. The
*right* flank (x > 0) is the involute of the base circle (radius ``rb``) whose
origin on the base circle lies at the polar angle ``pi/2 - psi_b`` (``psi_b`` =
half the tooth's angular thickness on the base circle) and which unwinds
counter-clockwise, i.e. towards the tooth centre line. The left flank is its
mirror image in the y axis.

The curve parameter is the **roll angle** ``u`` (the angle the generating line
has rolled off the base circle, ``u = tan(alpha_r)`` at radius
``r = rb * sqrt(1 + u^2)``). The normal of the involute at ``u`` is the line
tangent to the base circle at the polar angle ``phi = pi/2 - psi_b + u``, so the
unit vector ``d = (sin phi, -cos phi)`` is at the same time the outward normal of
the right flank and the direction of the line of action through that point.
"""

from __future__ import annotations

import numpy as np


def inv(alpha):
    """Involute function ``tan(alpha) - alpha`` (radians)."""
    return np.tan(alpha) - alpha


def inv_inverse(value: float) -> float:
    """The angle ``alpha`` in [0, pi/2) with ``inv(alpha) = value`` (Newton, to 1e-15)."""
    if value < 0:
        raise ValueError(f"inv_inverse: the involute function is >= 0, got {value}")
    # Start from the series inversion alpha ~ (3 v)^(1/3), good for small v.
    a = min((3.0 * value) ** (1.0 / 3.0), 1.5)
    for _ in range(60):
        f = np.tan(a) - a - value
        df = np.tan(a) ** 2
        step = f / df if df > 0 else 0.0
        a_new = a - step
        if a_new <= 0:
            a_new = a / 2
        if a_new >= np.pi / 2:
            a_new = (a + np.pi / 2) / 2
        if abs(a_new - a) < 1e-16:
            a = a_new
            break
        a = a_new
    return float(a)


def _side_sign(side: str) -> float:
    if side == "right":
        return 1.0
    if side == "left":
        return -1.0
    raise ValueError(f"side must be 'left' or 'right', got {side!r}")


def generating_angle(psi_b: float, u):
    """Polar angle (from +x) of the base-circle tangent point of the right flank at roll ``u``."""
    return np.pi / 2 - psi_b + np.asarray(u, dtype=float)


def involute_xy(rb: float, psi_b: float, u, side: str = "right") -> np.ndarray:
    """Points of the perfect involute flank at roll angles ``u``; shape (n, 2)."""
    u = np.atleast_1d(np.asarray(u, dtype=float))
    phi = generating_angle(psi_b, u)
    x = rb * (np.cos(phi) + u * np.sin(phi))
    y = rb * (np.sin(phi) - u * np.cos(phi))
    return np.column_stack([_side_sign(side) * x, y])


def involute_normal(psi_b: float, u, side: str = "right") -> np.ndarray:
    """Outward unit normal of the perfect involute (= line-of-action direction); (n, 2)."""
    u = np.atleast_1d(np.asarray(u, dtype=float))
    phi = generating_angle(psi_b, u)
    return np.column_stack([_side_sign(side) * np.sin(phi), -np.cos(phi)])


def involute_tangent_direction(psi_b: float, u, side: str = "right") -> np.ndarray:
    """Unit tangent ``dP/du / |dP/du|`` of the perfect involute (towards the tip); (n, 2)."""
    u = np.atleast_1d(np.asarray(u, dtype=float))
    phi = generating_angle(psi_b, u)
    return np.column_stack([_side_sign(side) * np.cos(phi), np.sin(phi)])


def base_tangent_point(rb: float, psi_b: float, u, side: str = "right") -> np.ndarray:
    """Point where the normal at roll ``u`` touches the base circle; (n, 2)."""
    u = np.atleast_1d(np.asarray(u, dtype=float))
    phi = generating_angle(psi_b, u)
    return np.column_stack([_side_sign(side) * rb * np.cos(phi), rb * np.sin(phi)])


def relieved_xy(rb: float, psi_b: float, u, v, side: str = "right") -> np.ndarray:
    """Flank with material ``v(u)`` (m) removed along the involute normal; (n, 2).

    The relieved point stays on the same base-circle tangent as the involute
    point, at distance ``rb*u - v`` from the tangent point.
    """
    v = np.atleast_1d(np.asarray(v, dtype=float))
    return involute_xy(rb, psi_b, u, side) - v[:, None] * involute_normal(psi_b, u, side)


def relieved_normal(rb: float, psi_b: float, u, v, dv_du, side: str = "right") -> np.ndarray:
    """Outward unit normal of the relieved flank ``P(u) - v(u) d(u)``; (n, 2).

    With ``t`` the unit involute tangent and ``d`` the involute normal,
    ``dP_r/du = (rb u - v) t - v' d``, hence ``n ~ (rb u - v) d + v' t``.
    """
    u = np.atleast_1d(np.asarray(u, dtype=float))
    v = np.atleast_1d(np.asarray(v, dtype=float))
    dv = np.atleast_1d(np.asarray(dv_du, dtype=float))
    d = involute_normal(psi_b, u, side)
    t = involute_tangent_direction(psi_b, u, side)
    n = (rb * u - v)[:, None] * d + dv[:, None] * t
    return n / np.linalg.norm(n, axis=1)[:, None]


def roll_at_radius(rb: float, r):
    """Roll angle of the involute point at radius ``r`` (``r >= rb``)."""
    r = np.asarray(r, dtype=float)
    return np.sqrt(np.maximum((r / rb) ** 2 - 1.0, 0.0))
