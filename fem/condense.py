"""Compliance of one body condensed onto contact grids on its surfaces.

One factorisation per body; one multi-right-hand-side solve gives the normal
approach at every grid point, and the gauge strains, for unit hat loads (normal
pressure and tangential shear) at every grid point. Loads and evaluation points
that fall between grid points are interpolated (see :meth:`Compliance.interp`).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from fem.elastic import Body, hat_loads, probe_normal, surface_facets
from fem.surface import Surface


@dataclass
class ContactGrid:
    """Equally spaced points (arc length ``s0 + h * k``) on one surface of a body."""

    surface: Surface
    facets: np.ndarray
    s0: float
    h: float
    n: int
    name: str = ""

    @property
    def s(self) -> np.ndarray:
        return self.s0 + self.h * np.arange(self.n)

    def weights(self) -> np.ndarray:
        """Integral of each hat over the surface range (the force of unit pressure, per m)."""
        s = self.s
        lo = np.clip((self.surface.s_min - s) / self.h, -1, 1)
        hi = np.clip((self.surface.s_max - s) / self.h, -1, 1)
        return self.h * (_hat_cdf(hi) - _hat_cdf(lo))


def _hat_cdf(u: np.ndarray) -> np.ndarray:
    # integral of max(0, 1-|x|) from -1 to u, u in [-1, 1]
    return np.where(u < 0, 0.5 * (1 + u) ** 2, 1 - 0.5 * (1 - u) ** 2)


def make_grid(
    body: Body,
    surface: Surface,
    h: float,
    name: str = "",
    facet_tol: float = 5e-6,
    facets: np.ndarray | None = None,
) -> ContactGrid:
    """A grid of spacing about ``h`` covering the whole ``surface`` range."""
    n = max(int(np.ceil((surface.s_max - surface.s_min) / h)) + 1, 2)
    hh = (surface.s_max - surface.s_min) / (n - 1)
    f = surface_facets(body.mesh, surface, facet_tol, facets)
    if f.size == 0:
        raise ValueError(f"no mesh facets found on contact surface {name!r}")
    return ContactGrid(surface, f, surface.s_min, hh, n, name)


@dataclass
class Compliance:
    """Condensed compliance of a body on its contact grids.

    ``Gn[i, j]``: inward normal displacement at grid point i per unit normal hat
    pressure j (m/Pa); ``Gt``: the same for a unit tangential hat traction j.
    ``En``, ``Et``: gauge strains per unit hat (1/Pa).
    """

    grids: list[ContactGrid]
    Gn: np.ndarray
    Gt: np.ndarray
    En: np.ndarray
    Et: np.ndarray
    timings: dict = field(default_factory=dict)

    @property
    def offsets(self) -> np.ndarray:
        return np.concatenate([[0], np.cumsum([g.n for g in self.grids])])

    def grid_index(self, name: str) -> int:
        return [g.name for g in self.grids].index(name)

    def _locate(self, g: np.ndarray, s: np.ndarray):
        s0 = np.array([gr.s0 for gr in self.grids])[g]
        h = np.array([gr.h for gr in self.grids])[g]
        n = np.array([gr.n for gr in self.grids])[g]
        u = (s - s0) / h
        k = np.clip(np.floor(u), 0, n - 2).astype(int)
        w = np.clip(u - k, 0.0, 1.0)
        return self.offsets[g] + k, w, h

    def interp(self, gi, si, gj, sj) -> tuple[np.ndarray, np.ndarray]:
        """Compliance between evaluation points (gi, si) and load points (gj, sj).

        The load hat at an off-grid point is the mix of its two neighbouring grid
        hats; on the same surface the evaluation point is shifted with the load,
        so that the steep near-field (Hertzian) part of the kernel is sampled on
        the grid, where it is exact. Returns (Cn, Ct), each (len(si), len(sj)).
        """
        gi, si, gj, sj = map(np.asarray, (gi, si, gj, sj))
        cj, wj, hj = self._locate(gj, sj)
        same = gi[:, None] == gj[None, :]
        out = []
        for G in (self.Gn, self.Gt):
            acc = np.zeros((si.size, sj.size))
            for col, wt, shift in ((cj, 1 - wj, -wj * hj), (cj + 1, wj, (1 - wj) * hj)):
                x = si[:, None] + np.where(same, shift[None, :], 0.0)
                ri, wi, _ = self._locate(np.broadcast_to(gi[:, None], x.shape), x)
                val = (1 - wi) * G[ri, col[None, :]] + wi * G[ri + 1, col[None, :]]
                acc += wt[None, :] * val
            out.append(acc)
        return out[0], out[1]

    def gauge_interp(self, gj, sj) -> tuple[np.ndarray, np.ndarray]:
        """Gauge strains (n_gauges x len(sj)) per unit normal / tangential hat at (gj, sj)."""
        cj, wj, _ = self._locate(np.asarray(gj), np.asarray(sj))
        En = (1 - wj) * self.En[:, cj] + wj * self.En[:, cj + 1]
        Et = (1 - wj) * self.Et[:, cj] + wj * self.Et[:, cj + 1]
        return En, Et


def condense(body: Body, grids: list[ContactGrid], gauges: np.ndarray | None = None) -> Compliance:
    """Factorise ``body`` once and condense its compliance on ``grids``.

    ``gauges`` is an optional (n_gauges, n_full) array of strain functionals.
    """
    t0 = time.perf_counter()
    P = sp.vstack([probe_normal(body, g.surface, g.facets, g.s) for g in grids]).tocsr()
    Fn = sp.hstack([hat_loads(body, g.surface, g.facets, g.s, g.h, "normal") for g in grids])
    Ft = sp.hstack([hat_loads(body, g.surface, g.facets, g.s, g.h, "tangent") for g in grids])
    ng = 0 if gauges is None else len(gauges)
    R = P.T.toarray()
    if ng:
        R = np.hstack([R, np.asarray(gauges).T])
    t1 = time.perf_counter()
    if body.factor is None:
        body.factorize()
    t2 = time.perf_counter()
    X = body.solve_free(R)  # (n_free, N + ng)
    t3 = time.perf_counter()
    Fn_f = sp.csr_matrix(Fn)[body.free]
    Ft_f = sp.csr_matrix(Ft)[body.free]
    XnT = (Fn_f.T @ X).T  # (N+ng, N)
    XtT = (Ft_f.T @ X).T
    N = P.shape[0]
    timings = {
        "assemble_s": t1 - t0,
        "factorize_s": t2 - t1,
        "solve_s": t3 - t2,
        "n_rhs": R.shape[1],
        "n_dofs": body.n_dofs,
    }
    return Compliance(grids, XnT[:N], XtT[:N], XnT[N:], XtT[N:], timings)
