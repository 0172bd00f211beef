"""Flank surfaces of the gear sectors: the relieved involute, parametrised by arc length.

The mesh follows the relieved profile, so the contact grids, hat loads, probes
and the pairing all use it too: the initial gap is then simply the distance
between the two relieved flanks along the normal, exact for any relief.
"""

from __future__ import annotations

import numpy as np

from fem.surface import Surface
from geometry.gear import Gear
from geometry.profile import (
    flank_normals,
    flank_points,
    roll_of_point,
    tip_corner_roll,
    tooth_rotation,
)
from geometry.rack import rotate


class InvoluteFlank(Surface):
    """Relieved involute flank of tooth ``k`` of ``gear`` (gear frame).

    ``s`` is the arc length of the relieved curve, offset so that it equals the
    involute's ``rb u^2 / 2`` at the form circle.
    """

    def __init__(self, gear: Gear, k: int, side: str = "left", n_table: int = 4001):
        self.gear, self.k, self.side = gear, k, side
        self.rb = gear.base_radius_m
        self.rot = tooth_rotation(gear, k)
        u0 = max(gear.form_roll_rad, 0.0)
        u1 = tip_corner_roll(gear)
        self._u = np.linspace(u0, u1, n_table)
        xy = flank_points(gear, self._u, side)
        ds = np.linalg.norm(np.diff(xy, axis=0), axis=1)
        self._s = 0.5 * self.rb * u0**2 + np.concatenate([[0.0], np.cumsum(ds)])
        self.s_min, self.s_max = float(self._s[0]), float(self._s[-1])
        self.outward_left = False

    def u_of_s(self, s):
        return np.interp(np.asarray(s, float), self._s, self._u)

    def s_of_u(self, u):
        u = np.asarray(u, float)
        # linear extrapolation outside the table keeps Newton iterations smooth
        slope0 = (self._s[1] - self._s[0]) / (self._u[1] - self._u[0])
        slope1 = (self._s[-1] - self._s[-2]) / (self._u[-1] - self._u[-2])
        s = np.interp(u, self._u, self._s)
        s = np.where(u < self._u[0], self._s[0] + (u - self._u[0]) * slope0, s)
        return np.where(u > self._u[-1], self._s[-1] + (u - self._u[-1]) * slope1, s)

    def _u_ext(self, s):
        s = np.atleast_1d(np.asarray(s, float))
        slope0 = (self._u[1] - self._u[0]) / (self._s[1] - self._s[0])
        slope1 = (self._u[-1] - self._u[-2]) / (self._s[-1] - self._s[-2])
        u = np.interp(s, self._s, self._u)
        u = np.where(s < self._s[0], self._u[0] + (s - self._s[0]) * slope0, u)
        return np.where(s > self._s[-1], self._u[-1] + (s - self._s[-1]) * slope1, u)

    def point(self, s):
        return rotate(flank_points(self.gear, self._u_ext(s), self.side), self.rot).T

    def normal(self, s):
        return rotate(flank_normals(self.gear, self._u_ext(s), self.side), self.rot).T

    def tangent(self, s):
        n = self.normal(s)
        # towards the tip: for the left flank the outward normal turned clockwise
        t = np.array([n[1], -n[0]]) if self.side == "left" else np.array([-n[1], n[0]])
        return t

    def param(self, x):
        xy = rotate(np.asarray(x, float).T, -self.rot)
        return self.s_of_u(roll_of_point(self.gear, xy, self.side))

    def relief(self, s) -> np.ndarray:
        return self.gear.relief.amount(self.u_of_s(s))
