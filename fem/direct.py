"""Direct reference solve: the full FE problem of both gears with the contact constraints.

Used by the tests to check the fast condensed method. Same candidate points and
pairing as :func:`fem.gears.setup_position`, but the loads and displacement
probes of gear b are built exactly at the paired points (no interpolation),
gear b's bore is tied to the rigid hub by a master-slave transformation with
the hub rotation as a DOF loaded by the torque, and the contact pressures are
Lagrange multipliers found by an active-set loop on the whole sparse system.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from fem.elastic import hat_loads, probe_normal, rigid_field
from fem.gears import GearModel, PositionProblem


@dataclass
class DirectResult:
    q: float
    p: np.ndarray
    active: np.ndarray
    iterations: int


def _operators(model: GearModel, prob: PositionProblem, g: str):
    """Loads (n_full x n) of unit pressure + friction and inward-normal probes (n x n_full)."""
    body = model.bodies[g]
    comp = model.comp[g]
    gi = prob.ga if g == "a" else prob.gb
    s = prob.sa if g == "a" else prob.sb
    cf = prob.ca if g == "a" else _cb(model, prob)
    F = sp.lil_matrix((body.n_full, s.size))
    P = sp.lil_matrix((s.size, body.n_full))
    F_cols, P_rows = [None] * s.size, [None] * s.size
    for k in np.unique(gi):
        idx = np.nonzero(gi == k)[0]
        grid = comp.grids[k]
        Fn = hat_loads(body, grid.surface, grid.facets, s[idx], grid.h, "normal")
        Ft = hat_loads(body, grid.surface, grid.facets, s[idx], grid.h, "tangent")
        Fk = Fn + Ft @ sp.diags(cf[idx])
        Pk = probe_normal(body, grid.surface, grid.facets, s[idx])
        for c, i in enumerate(idx):
            F_cols[i] = Fk[:, c]
            P_rows[i] = Pk[c]
    F = sp.hstack(F_cols).tocsr()
    P = sp.vstack(P_rows).tocsr()
    return F, P


def _cb(model: GearModel, prob: PositionProblem) -> np.ndarray:
    return prob.cb


def solve_direct(
    model: GearModel,
    prob: PositionProblem,
    torque_Nm: float,
    active0: np.ndarray | None = None,
    max_iter: int = 30,
) -> DirectResult:
    """Active-set Lagrange-multiplier solve of both gears (needs ``model.bodies``)."""
    A, B = model.bodies["a"], model.bodies["b"]
    FA, PA = _operators(model, prob, "a")
    FB, PB = _operators(model, prob, "b")
    # gear b: reduced DOFs = [free DOFs, hub rotation]; bore DOFs follow the rigid rotation
    t_rot = rigid_field(B, lambda x: np.array([-x[1], x[0]]))
    fixed = np.setdiff1d(np.arange(B.n_full), B.free)
    t_bore = np.zeros(B.n_full)
    t_bore[fixed] = t_rot[fixed]
    KB = B.K
    KBff = KB[B.free][:, B.free]
    kf = (KB[B.free] @ t_bore)[:, None]
    ktt = np.array([[t_bore @ (KB @ t_bore)]])
    KBr = sp.bmat([[KBff, sp.csr_matrix(kf)], [sp.csr_matrix(kf.T), ktt]]).tocsr()
    FBr = sp.vstack([FB[B.free], sp.csr_matrix(t_bore @ FB)]).tocsr()
    PBr = sp.hstack([PB[:, B.free], sp.csr_matrix((PB @ t_bore)[:, None])]).tocsr()
    KA = A.K[A.free][:, A.free]
    FAr = FA[A.free]
    PAr = PA[:, A.free]
    nA, nB = KA.shape[0], KBr.shape[0]
    Mp = torque_Nm / model.thickness_m
    n = prob.g0.size
    S = np.array(active0, bool) if active0 is not None else np.zeros(n, bool)
    if not S.any():
        S[np.argmin(prob.g0 / prob.a)] = True
    for it in range(1, max_iter + 1):
        idx = np.nonzero(S)[0]
        k = idx.size
        Kbig = sp.bmat(
            [
                [KA, None, -FAr[:, idx]],
                [None, KBr, -FBr[:, idx]],
                [PAr[idx], PBr[idx], None],
            ]
        ).tocsc()
        rhs = np.zeros(nA + nB + k)
        rhs[nA + nB - 1] = Mp
        rhs[nA + nB :] = -prob.g0[idx]
        x = spla.spsolve(Kbig, rhs)
        uA, uB, lam = x[:nA], x[nA : nA + nB], x[nA + nB :]
        p = np.zeros(n)
        p[idx] = lam
        gap = prob.g0 + PAr @ uA + PBr @ uB
        scale = max(float(np.abs(gap[idx]).max(initial=0)), 1e-9 * float(np.abs(prob.g0).max()))
        bad_p = S & (p < -1e-10 * max(float(np.abs(p).max()), 1e-300))
        bad_g = (~S) & (gap < -1e-6 * max(scale, 1e-12) - 1e-12)
        if not bad_p.any() and not bad_g.any():
            return DirectResult(float(uB[-1]), np.maximum(p, 0.0), S, it)
        S = (S & ~bad_p) | bad_g
    raise RuntimeError("direct contact solve did not converge")
