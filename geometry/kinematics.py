"""Rigid kinematics of the pair and the unloaded transmission error from the relief.

Pair frame
----------
Gear a's centre at the origin, gear b's at ``(0, a_w)``. Gear a turns
counter-clockwise by ``theta_a``: its gear frame is rotated by ``theta_a``.
Gear b's gear frame is rotated by ``pi + theta_b`` about its centre (tooth 0 of
b points towards a at ``theta_b = 0``). Gear a drives with its **left** flanks
(``x < 0`` side of its teeth) against the **left** flanks of b; the line of
action runs from ``T_a = rb_a (sin aw, cos aw)`` in the direction
``e = (-cos aw, sin aw)`` to ``T_b``, and ``s`` is the distance from ``T_a``.

Tooth pair ``j`` is tooth ``j`` of a with tooth ``-j`` of b (teeth numbered
clockwise in each gear frame, see :func:`geometry.profile.tooth_rotation`).
The left flank of tooth ``k`` of a touches the line of action at the roll
``u = psi_b + aw + theta_a - 2 pi k / z_a`` and there ``s = rb_a u``.

Mesh phase
----------
``xi`` in [0, 1) is the rotation of gear a over one mesh period:
``theta_a = theta_a0 + 2 pi xi / z_a``, with ``theta_a0`` chosen so that at
``xi = 0`` pair 0 is at the start of the active path (the tip of b). Over one
cycle pair 0 runs from ``s_start`` to ``s_start + p_b`` and pair -1 from
``s_start + p_b`` on to the end of the path. ``theta_b`` is the rigid conjugate
position of the perfect involutes (zero gap on the drive side).

Unloaded transmission error (sign)
----------------------------------
``e0(xi) = rb_b * dtheta_b``, where ``dtheta_b`` is the smallest rigid rotation
of b further *towards* a (counter-clockwise, increasing ``theta_b``: the sense
of the loaded approach) from the perfect-involute conjugate position until the
first pair of relieved flanks touches. Positive ``e0`` = b must rotate further,
so the loaded transmission error tends to ``e0`` as the load -> 0.

:func:`unloaded_te` solves that rigid contact problem exactly: for every pair
and every circle about b's centre that crosses both flanks, the angle between
the two flank points on it; the minimum over circles and pairs is
``dtheta_b`` (this includes tip-corner contacts). :func:`unloaded_te_loa` is the
classical shortcut: in the conjugate position pair ``j`` has a gap along the
line of action of exactly ``g_j = v_a(u_a) + v_b(u_b)`` (the relieved point stays
on the same base tangent), and ``e0 ~ min_j g_j``. The shortcut ignores that the
relieved flanks first touch slightly off the line of action; it overestimates
``e0`` by ``(dv/dt)^2 / (2 (1/rho_a + 1/rho_b))`` (slope of the relief per arc
length, radii of curvature), about 7 % for the default parabolic relief.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from geometry.gear import GearPair


def line_of_action(pair: GearPair) -> tuple[np.ndarray, np.ndarray]:
    """``(T_a, e)``: base tangent point on gear a and unit direction towards ``T_b``."""
    aw = pair.working_pressure_angle_rad
    ta = pair.a.base_radius_m * np.array([math.sin(aw), math.cos(aw)])
    return ta, np.array([-math.cos(aw), math.sin(aw)])


def gear_center(pair: GearPair, name: str) -> np.ndarray:
    return np.zeros(2) if name == "a" else np.array([0.0, pair.center_distance_m])


def theta_a(pair: GearPair, xi) -> np.ndarray:
    """Rotation of gear a (rad, counter-clockwise) at mesh phase ``xi``."""
    a = pair.a
    theta0 = pair.contact_start_m / a.base_radius_m - a.psi_b - pair.working_pressure_angle_rad
    return theta0 + 2 * math.pi * np.asarray(xi, dtype=float) / a.teeth


def theta_b_conjugate(pair: GearPair, theta_a_rad) -> np.ndarray:
    """Rigid conjugate rotation of gear b (perfect involutes touching on the drive side)."""
    a, b = pair.a, pair.b
    aw = pair.working_pressure_angle_rad
    u_a0 = a.psi_b + aw + np.asarray(theta_a_rad, dtype=float)
    u_b0 = (pair.line_of_action_length_m - a.base_radius_m * u_a0) / b.base_radius_m
    return u_b0 - b.psi_b - aw


def gear_angles(pair: GearPair, xi) -> tuple[np.ndarray, np.ndarray]:
    """``(theta_a, theta_b)`` at mesh phase ``xi`` (rigid, unloaded, perfect involutes)."""
    ta = theta_a(pair, xi)
    return ta, theta_b_conjugate(pair, ta)


def to_pair_frame(pair: GearPair, name: str, xy, theta: float) -> np.ndarray:
    """Map gear-frame points of gear ``name`` at rotation ``theta`` into the pair frame."""
    xy = np.atleast_2d(np.asarray(xy, dtype=float))
    ang = theta if name == "a" else math.pi + theta
    c, s = math.cos(ang), math.sin(ang)
    out = np.column_stack([c * xy[:, 0] - s * xy[:, 1], s * xy[:, 0] + c * xy[:, 1]])
    return out + gear_center(pair, name)


@dataclass
class ContactState:
    """Per tooth pair ``j`` (rows) at each phase (columns) of the rigid conjugate mesh."""

    pairs: np.ndarray  # (n_pairs,) pair numbers j
    s_m: np.ndarray  # (n_pairs, n_xi) position along the line of action from T_a
    u_a: np.ndarray  # roll angle on gear a's flank (tooth j)
    u_b: np.ndarray  # roll angle on gear b's flank (tooth -j)
    in_path: np.ndarray  # bool, inside the path of contact
    gap_m: np.ndarray  # gap along the line of action from the relief


def contact_state(pair: GearPair, xi, pairs=(-2, -1, 0, 1, 2)) -> ContactState:
    """Where each tooth pair meets the line of action at phases ``xi``."""
    xi = np.atleast_1d(np.asarray(xi, dtype=float))
    a, b = pair.a, pair.b
    j = np.asarray(pairs)[:, None]
    s = pair.contact_start_m + (xi[None, :] - j) * pair.base_pitch_m
    u_a = s / a.base_radius_m
    u_b = (pair.line_of_action_length_m - s) / b.base_radius_m
    tol = 1e-12
    in_path = (s >= pair.contact_start_m - tol) & (s <= pair.contact_end_m + tol)
    gap = a.relief.amount(u_a) + b.relief.amount(u_b)
    return ContactState(np.asarray(pairs), s, u_a, u_b, in_path, gap)


def unloaded_te_loa(pair: GearPair, xi) -> np.ndarray:
    """Line-of-action shortcut ``min_j (v_a + v_b)`` of the unloaded TE (m); see module doc."""
    st = contact_state(pair, xi)
    gap = np.where(st.in_path, st.gap_m, np.inf)
    e0 = gap.min(axis=0)
    return np.where(np.isfinite(e0), e0, np.nan)


def _flank_radius_newton(gear, radius, side, u0, centre=None, theta=0.0, name="a", pair=None):
    """Roll angles of relieved flank points at distance ``radius`` from ``centre`` (vectorised)."""
    from geometry.profile import flank_points

    u = np.array(u0, dtype=float, copy=True)
    shape = u.shape

    def dist(uu, th):
        pts = flank_points(gear, uu.ravel(), side)
        if pair is not None:
            pts = _to_pair_many(pair, name, pts, th.ravel())
        c = np.zeros(2) if centre is None else centre
        return np.linalg.norm(pts - c, axis=1).reshape(shape)

    th = np.broadcast_to(np.asarray(theta, dtype=float), shape)
    h = 1e-8
    for _ in range(40):
        f = dist(u, th) - radius
        df = (dist(u + h, th) - dist(u - h, th)) / (2 * h)
        step = f / df
        u = u - step
        # converged to round-off: the steps of a roll angle of ~1 rad then stall at
        # ~1.5e-15 (the difference quotient's noise) and never reach 1e-15
        if np.max(np.abs(step)) < 1e-13:
            break
    return u


def _to_pair_many(pair: GearPair, name: str, xy: np.ndarray, theta: np.ndarray) -> np.ndarray:
    ang = theta if name == "a" else math.pi + theta
    c, s = np.cos(ang), np.sin(ang)
    out = np.column_stack([c * xy[:, 0] - s * xy[:, 1], s * xy[:, 0] + c * xy[:, 1]])
    return out + gear_center(pair, name)


def unloaded_te(pair: GearPair, xi, n_circles: int = 100) -> np.ndarray:
    """Unloaded transmission error ``e0(xi)`` (m, along the line of action; sign above).

    Exact rigid first contact of the relieved flanks (see the module docstring);
    the minimum over the circles is refined by a parabola through the three
    best samples.
    """
    from geometry.profile import flank_points, tip_corner_roll, tooth_rotation

    xi = np.atleast_1d(np.asarray(xi, dtype=float))
    a, b = pair.a, pair.b
    th_a, th_b = gear_angles(pair, xi)
    ob = gear_center(pair, "b")
    ua_lo, ua_hi = max(a.form_roll_rad, 0.0), tip_corner_roll(a)
    ub_lo, ub_hi = max(b.form_roll_rad, 0.0), tip_corner_roll(b)
    rb_lo = float(np.linalg.norm(flank_points(b, ub_lo)[0]))
    rb_hi = float(np.linalg.norm(flank_points(b, ub_hi)[0]))
    n_eps = math.ceil(pair.transverse_contact_ratio)
    best = np.full(xi.shape, np.inf)
    for j in range(-n_eps - 1, 2):
        rot_a = th_a + tooth_rotation(a, j)
        # Radii (about O_b) of gear a's flank ends at each phase.
        ends = []
        for u in (ua_lo, ua_hi):
            pts = _to_pair_many(pair, "a", np.repeat(flank_points(a, u), len(xi), axis=0), rot_a)
            ends.append(np.linalg.norm(pts - ob, axis=1))
        r_lo = np.maximum(np.minimum(ends[0], ends[1]), rb_lo)
        r_hi = np.minimum(np.maximum(ends[0], ends[1]), rb_hi)
        ok = r_hi > r_lo
        if not ok.any():
            continue
        t = np.linspace(0.0, 1.0, n_circles)
        radius = r_lo[ok, None] + (r_hi - r_lo)[ok, None] * t[None, :]
        # Gear b: roll at that radius (about its own centre), then its angle in the pair frame.
        ub = _flank_radius_newton(b, radius, "left", np.sqrt((radius / b.base_radius_m) ** 2 - 1))
        pb = flank_points(b, ub.ravel(), "left")
        ang_b = (
            np.arctan2(pb[:, 1], pb[:, 0]).reshape(radius.shape)
            + math.pi
            + th_b[ok, None]
            + tooth_rotation(b, -j)
        )
        # Gear a: roll of the point at that distance from O_b.
        guess = ua_lo + (ua_hi - ua_lo) * (1 - t)[None, :] * np.ones_like(radius)
        ua = _flank_radius_newton(
            a,
            radius,
            "left",
            guess,
            centre=ob,
            theta=rot_a[ok, None] * np.ones_like(radius),
            name="a",
            pair=pair,
        )
        pa = _to_pair_many(
            pair,
            "a",
            flank_points(a, ua.ravel(), "left"),
            (rot_a[ok, None] * np.ones_like(radius)).ravel(),
        )
        ang_a = np.arctan2(pa[:, 1] - ob[1], pa[:, 0] - ob[0]).reshape(radius.shape)
        delta = (ang_a - ang_b + math.pi) % (2 * math.pi) - math.pi
        k = np.argmin(delta, axis=1)
        dmin = delta[np.arange(len(k)), k]
        inner = (k > 0) & (k < n_circles - 1)
        idx = np.where(inner)[0]
        if idx.size:
            d0 = delta[idx, k[idx] - 1]
            d1 = delta[idx, k[idx]]
            d2 = delta[idx, k[idx] + 1]
            curv = d0 - 2 * d1 + d2
            corr = np.where(curv > 0, (d0 - d2) ** 2 / (8 * np.where(curv > 0, curv, 1.0)), 0.0)
            dmin[idx] = d1 - corr
        sub = best[ok]
        best[ok] = np.minimum(sub, dmin)
    e0 = best * b.base_radius_m
    return np.where(np.isfinite(e0), e0, np.nan)
