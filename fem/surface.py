"""Analytic contact surfaces: points, unit normals and the arc-length parameter.

A surface is parametrised by its arc length ``s`` (m). Contact grids, hat loads
and the pairing of two bodies are defined on these exact curves, never on the
chords of the mesh, so that initial gaps and curvatures are exact.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


class Surface:
    """Base class: subclasses give ``point``, ``tangent`` and ``param``.

    ``normal`` is the outward normal of the body (the tangent turned by -90 deg
    when ``outward_left`` is False, by +90 deg otherwise).
    """

    s_min: float
    s_max: float
    outward_left: bool

    def point(self, s: np.ndarray) -> np.ndarray:  # (2, n)
        raise NotImplementedError

    def tangent(self, s: np.ndarray) -> np.ndarray:  # (2, n), unit
        raise NotImplementedError

    def param(self, x: np.ndarray) -> np.ndarray:
        """Arc length of the surface point nearest to points ``x`` (2, n) near it."""
        raise NotImplementedError

    def normal(self, s: np.ndarray) -> np.ndarray:
        t = self.tangent(s)
        if self.outward_left:
            return np.array([-t[1], t[0]])
        return np.array([t[1], -t[0]])

    def distance(self, x: np.ndarray) -> np.ndarray:
        s = np.clip(self.param(x), self.s_min, self.s_max)
        return np.linalg.norm(x - self.point(s), axis=0)

    def intersect_line(
        self, p: np.ndarray, d: np.ndarray, s0: np.ndarray, iters: int = 8
    ) -> tuple[np.ndarray, np.ndarray]:
        """Where the lines ``p + t d`` (2, n) cross the surface, by Newton from ``s0``.

        Returns ``(s, t)``: the surface parameter and the signed distance along ``d``.
        """
        s = np.array(s0, dtype=float)
        for _ in range(iters):
            x = self.point(s)
            tg = self.tangent(s)
            r = x - p
            # f(s) = cross(d, x(s) - p) = 0; f'(s) = cross(d, tangent)
            f = d[0] * r[1] - d[1] * r[0]
            df = d[0] * tg[1] - d[1] * tg[0]
            s = s - f / np.where(np.abs(df) > 1e-14, df, 1e-14)
        x = self.point(s)
        t = np.sum((x - p) * d, axis=0)
        return s, t


@dataclass
class Line(Surface):
    """Straight surface ``p0 + s * direction``."""

    p0: np.ndarray
    direction: np.ndarray
    s_min: float
    s_max: float
    outward_left: bool = True

    def __post_init__(self):
        self.p0 = np.asarray(self.p0, float)
        d = np.asarray(self.direction, float)
        self.direction = d / np.linalg.norm(d)

    def point(self, s):
        s = np.atleast_1d(s)
        return self.p0[:, None] + self.direction[:, None] * s[None, :]

    def tangent(self, s):
        s = np.atleast_1d(s)
        return np.repeat(self.direction[:, None], s.size, axis=1)

    def param(self, x):
        return (x - self.p0[:, None]).T @ self.direction


@dataclass
class Arc(Surface):
    """Circular surface: centre ``c``, radius ``R``; s = R * (angle - angle0), ccw."""

    c: np.ndarray
    R: float
    angle0: float
    s_min: float
    s_max: float
    outward_left: bool = False  # ccw tangent turned by -90 deg points outward (convex body)

    def __post_init__(self):
        self.c = np.asarray(self.c, float)

    def point(self, s):
        a = self.angle0 + np.atleast_1d(s) / self.R
        return self.c[:, None] + self.R * np.array([np.cos(a), np.sin(a)])

    def tangent(self, s):
        a = self.angle0 + np.atleast_1d(s) / self.R
        return np.array([-np.sin(a), np.cos(a)])

    def param(self, x):
        a = np.arctan2(x[1] - self.c[1], x[0] - self.c[0])
        return self.R * (np.mod(a - self.angle0 + np.pi, 2 * np.pi) - np.pi)
