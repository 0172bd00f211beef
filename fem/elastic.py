"""Linear elastic bodies on scikit-fem P2 triangles: stiffness, loads, probes, gauges.

All quantities are per unit thickness (the face width enters the forces only).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
from skfem import (
    Basis,
    ElementTriP1,
    ElementTriP2,
    ElementVector,
    FacetBasis,
    LinearForm,
    MeshTri,
    asm,
)
from skfem.helpers import sym_grad
from skfem.models.elasticity import linear_elasticity

from fem.material import Material
from fem.solver import Factorized
from fem.surface import Surface


@dataclass
class Body:
    """An elastic 2-D body with fixed DOFs and one factorisation of its stiffness.

    Attributes
    ----------
    mesh, basis
        scikit-fem mesh (metres) and vector P2 basis.
    free
        Indices of the unknown DOFs in the full vector (length ``n_full``; with
        generalized plane strain the last full DOF is the uniform axial strain).
    """

    mesh: MeshTri
    basis: Basis
    K: sp.csr_matrix  # full stiffness (n_full x n_full)
    free: np.ndarray
    n_full: int
    analysis: str
    factor: Factorized | None = None
    info: dict = field(default_factory=dict)

    @property
    def n_dofs(self) -> int:
        return int(self.free.size)

    def factorize(self, backend: str = "auto") -> None:
        self.factor = Factorized(self.K[self.free][:, self.free], backend)

    def solve_free(self, F_full: np.ndarray) -> np.ndarray:
        """Solve K u = F for the free DOFs; ``F_full`` (n_full,) or (n_full, m)."""
        if self.factor is None:
            self.factorize()
        return self.factor.solve(np.asarray(F_full)[self.free])

    def expand(self, u_free: np.ndarray) -> np.ndarray:
        shape = (self.n_full,) + u_free.shape[1:]
        u = np.zeros(shape)
        u[self.free] = u_free
        return u


def make_body(
    mesh: MeshTri,
    fixed_facets: np.ndarray,
    material: Material,
    analysis: str = "plane_strain",
    fixed_components: dict[str, np.ndarray] | None = None,
) -> Body:
    """Assemble a body clamped on ``fixed_facets``.

    ``fixed_components`` optionally fixes one displacement component on more
    facets (``{"u^1": facets}`` fixes x, e.g. a symmetry plane x = 0).
    """
    basis = Basis(mesh, ElementVector(ElementTriP2()), intorder=4)
    lam, mu = material.lame_2d(analysis)
    K = asm(linear_elasticity(lam, mu), basis)
    fixed = [basis.get_dofs(np.asarray(fixed_facets)).all()] if len(fixed_facets) else []
    for comp, facets in (fixed_components or {}).items():
        fixed.append(basis.get_dofs(np.asarray(facets)).all(comp))
    n = basis.N
    if analysis == "generalized_plane_strain":
        # uniform axial strain c with zero net axial force: sigma_zz = lam*tr + (lam+2mu) c
        @LinearForm
        def divv(v, w):
            return lam * (v.grad[0][0] + v.grad[1][1])

        bc = asm(divv, basis)
        area = float(asm(LinearForm(lambda v, w: v), Basis(mesh, ElementTriP1())).sum())
        K = sp.bmat([[K, bc[:, None]], [bc[None, :], np.array([[(lam + 2 * mu) * area]])]])
        n += 1
    K = sp.csr_matrix(K)
    fixed_all = np.unique(np.concatenate(fixed)) if fixed else np.array([], int)
    free = np.setdiff1d(np.arange(n), fixed_all)
    return Body(mesh, basis, K, free, n, analysis)


def surface_facets(
    mesh: MeshTri, surface: Surface, tol: float, facets: np.ndarray | None = None
) -> np.ndarray:
    """Boundary facets whose end points lie within ``tol`` of ``surface`` (inside its range)."""
    cand = mesh.boundary_facets() if facets is None else np.asarray(facets)
    p = mesh.p[:, mesh.facets[:, cand]]  # (2, 2, n)
    ok = np.ones(cand.size, bool)
    for k in range(2):
        x = p[:, k, :]
        s = surface.param(x)
        inside = (s >= surface.s_min - tol) & (s <= surface.s_max + tol)
        ok &= inside & (surface.distance(x) < tol)
    return cand[ok]


def hat_loads(
    body: Body,
    surface: Surface,
    facets: np.ndarray,
    s_grid: np.ndarray,
    h: float,
    direction: str,
) -> sp.csc_matrix:
    """Consistent nodal loads of unit hat tractions on ``surface`` (n_full x n_hats).

    Hat ``m`` is ``max(0, 1 - |s - s_m| / h)`` of a compressive pressure
    (``direction="normal"``: traction ``-n``) or of a shear traction along the
    surface tangent (``"tangent"``: traction ``+t``).
    """
    # The hats have kinks inside the facets: a composite Gauss rule keeps their
    # resultants exact to ~1e-4 wherever a hat sits relative to the element nodes.
    fb = FacetBasis(body.mesh, body.basis.elem, facets=facets, quadrature=_composite_gauss(24))
    x = np.asarray(fb.global_coordinates())  # (2, nf, nq)
    nf, nq = x.shape[1:]
    xs = x.reshape(2, -1)
    s = surface.param(xs)
    vec = -surface.normal(s) if direction == "normal" else surface.tangent(s)
    vec = vec.reshape(2, nf, nq)
    s = s.reshape(nf, nq)
    dx = fb.dx  # (nf, nq)
    # test functions dotted with the traction direction, per local basis function
    vd = np.array([np.sum(np.asarray(fb.basis[i][0]) * vec, axis=0) for i in range(fb.Nbfun)])
    smin, smax = s.min(axis=1), s.max(axis=1)
    rows, cols, vals = [], [], []
    for m, sm in enumerate(s_grid):
        hit = np.nonzero((smax > sm - h) & (smin < sm + h))[0]
        if hit.size == 0:
            continue
        w = np.clip(1.0 - np.abs(s[hit] - sm) / h, 0.0, None) * dx[hit]  # (nh, nq)
        val = np.einsum("ihq,hq->ih", vd[:, hit], w)  # (Nbfun, nh)
        rows.append(fb.element_dofs[:, hit].ravel())
        cols.append(np.full(val.size, m))
        vals.append(val.ravel())
    F = sp.coo_matrix(
        (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
        shape=(body.n_full, len(s_grid)),
    )
    return F.tocsc()


def _composite_gauss(k: int) -> tuple[np.ndarray, np.ndarray]:
    """3-point Gauss-Legendre on ``k`` equal sub-intervals of the reference facet [0, 1]."""
    g, w = np.polynomial.legendre.leggauss(3)
    edges = np.linspace(0.0, 1.0, k + 1)
    pts = (edges[:-1, None] + (g[None, :] + 1) / 2 * np.diff(edges)[:, None]).ravel()
    wts = (w[None, :] / 2 * np.diff(edges)[:, None]).ravel()
    return pts[None, :], wts


def probe_normal(
    body: Body, surface: Surface, facets: np.ndarray, s_points: np.ndarray, inward: bool = True
) -> sp.csr_matrix:
    """Rows giving the displacement at surface points along the inward normal (n_pts x n_full).

    Each exact surface point is projected onto the nearest mesh facet of the
    surface and nudged inside its element, so that chords or relief in the
    mesh do not matter.
    """
    mesh = body.mesh
    x = surface.point(s_points)
    nrm = surface.normal(s_points)
    a = mesh.p[:, mesh.facets[0, facets]]
    b = mesh.p[:, mesh.facets[1, facets]]
    ab = b - a
    L2 = np.sum(ab**2, axis=0)
    # (npts, nfacets) projection parameter and distance
    t = np.clip(((x[0][:, None] - a[0]) * ab[0] + (x[1][:, None] - a[1]) * ab[1]) / L2, 0.0, 1.0)
    px = a[0] + t * ab[0]
    py = a[1] + t * ab[1]
    d2 = (px - x[0][:, None]) ** 2 + (py - x[1][:, None]) ** 2
    j = np.argmin(d2, axis=1)
    k = np.arange(x.shape[1])
    tt = np.clip(t[k, j], 1e-6, 1 - 1e-6)
    proj = np.array([a[0, j] + tt * ab[0, j], a[1, j] + tt * ab[1, j]])
    cells = mesh.f2t[0, facets[j]]
    centroid = mesh.p[:, mesh.t[:, cells]].mean(axis=1)
    xin = proj + 1e-4 * (centroid - proj)
    P = _probe_matrix(body.basis, xin, cells)  # (2*npts, N)
    n = x.shape[1]
    sign = -1.0 if inward else 1.0
    rows = sign * (sp.diags(nrm[0]) @ P[:n] + sp.diags(nrm[1]) @ P[n:])
    return _pad(rows, body.n_full)


def _probe_matrix(basis: Basis, x: np.ndarray, cells: np.ndarray) -> sp.csr_matrix:
    # Same construction as skfem's Basis.probes, with the cells known already.
    pts = basis.mapping.invF(x[:, :, np.newaxis], tind=cells)
    phis = np.array(
        [basis.elem.gbasis(basis.mapping, pts, k, tind=cells)[0] for k in range(basis.Nbfun)]
    ).flatten()
    comp = 2
    rows = np.tile(np.arange(comp * x.shape[1], dtype=np.int32), basis.Nbfun)
    cols = basis.element_dofs[:, np.tile(cells, comp)].flatten()
    return sp.coo_matrix((phis, (rows, cols)), shape=(comp * x.shape[1], basis.N)).tocsr()


def _pad(A: sp.spmatrix, n_full: int) -> sp.csr_matrix:
    A = sp.csr_matrix(A)
    if A.shape[1] < n_full:
        A = sp.hstack([A, sp.csr_matrix((A.shape[0], n_full - A.shape[1]))]).tocsr()
    return A


def hoop_strain_functional(
    body: Body, facets: np.ndarray, centre: np.ndarray | None = None
) -> np.ndarray:
    """Row vector giving the hoop strain (about ``centre``) averaged along ``facets``."""
    c = np.zeros(2) if centre is None else np.asarray(centre, float)
    fb = FacetBasis(body.mesh, body.basis.elem, facets=np.asarray(facets), intorder=4)

    @LinearForm
    def hoop(v, w):
        dx_, dy_ = w.x[0] - c[0], w.x[1] - c[1]
        r = np.sqrt(dx_**2 + dy_**2)
        et = np.array([-dy_ / r, dx_ / r])
        e = sym_grad(v)
        return et[0] * (e[0, 0] * et[0] + e[0, 1] * et[1]) + et[1] * (
            e[1, 0] * et[0] + e[1, 1] * et[1]
        )

    length = _facet_lengths(body.mesh, facets)
    row = asm(hoop, fb) / length
    out = np.zeros(body.n_full)
    out[: row.size] = row
    return out


def _facet_lengths(mesh: MeshTri, facets: np.ndarray) -> float:
    p = mesh.p[:, mesh.facets[:, np.asarray(facets)]]
    return float(np.sum(np.linalg.norm(p[:, 1] - p[:, 0], axis=0)))


def rigid_field(body: Body, field_fn: Callable[[np.ndarray], np.ndarray]) -> np.ndarray:
    """Full DOF vector of a rigid displacement field ``field_fn(x) -> (2, n)`` (P2 nodal)."""
    u = np.zeros(body.n_full)
    xy = body.basis.doflocs
    val = field_fn(xy)
    ix, iy = body.basis.split_indices()
    u[ix] = val[0, ix]
    u[iy] = val[1, iy]
    return u
