"""Small dense unilateral contact problem with one rigid-body unknown.

Unknowns: hat pressures ``p >= 0`` at the candidate points and the rigid
approach ``q`` of the mobile body (a hub rotation, or a translation). With gap
``g = g0 - q a + C p``: ``g >= 0``, ``p >= 0``, ``p g = 0`` and the equilibrium
``m . p = load``. Coulomb friction with a known sliding sense enters ``C`` and
``m`` linearly (so ``C`` is not symmetric). Solved by block principal pivoting
(an active-set Newton method), falling back to single pivots if it cycles;
:func:`solve_contact_batch` takes the same steps for many problems that share ``C``,
``a`` and ``m`` at once, and gives the derivatives with respect to the load on each
converged active set (:func:`set_holds`: whether that set still holds at another load).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class ContactSolution:
    p: np.ndarray
    q: float
    gap: np.ndarray
    active: np.ndarray
    iterations: int


class ContactError(RuntimeError):
    """The active-set iteration did not converge."""


def solve_contact(
    g0: np.ndarray,
    C: np.ndarray,
    a: np.ndarray,
    m: np.ndarray,
    load: float,
    active0: np.ndarray | None = None,
    max_iter: int = 200,
) -> ContactSolution:
    """Solve the contact problem described in the module docstring."""
    g0 = np.asarray(g0, float)
    n = g0.size
    q0 = float(np.min(g0 / a))
    if load <= 0.0:
        return ContactSolution(np.zeros(n), q0, g0 - q0 * a, np.zeros(n, bool), 0)
    scale_g = max(float(np.max(np.abs(np.diag(C)))) * load / max(float(np.sum(m)), 1e-300), 1e-15)
    tol_g = 1e-9 * scale_g
    if active0 is not None and np.any(active0):
        S = np.array(active0, bool)
    else:
        S = np.zeros(n, bool)
        S[np.argmin(g0 / a)] = True
    single = False
    seen = set()
    for it in range(1, max_iter + 1):
        idx = np.nonzero(S)[0]
        k = idx.size
        A = np.zeros((k + 1, k + 1))
        A[:k, :k] = C[np.ix_(idx, idx)]
        A[:k, k] = -a[idx]
        A[k, :k] = m[idx]
        rhs = np.concatenate([-g0[idx], [load]])
        try:
            sol = np.linalg.solve(A, rhs)
        except np.linalg.LinAlgError:
            sol = np.linalg.lstsq(A, rhs, rcond=None)[0]
        p = np.zeros(n)
        p[idx] = sol[:k]
        q = float(sol[k])
        gap = g0 - q * a + C[:, idx] @ sol[:k]
        pscale = max(float(np.max(np.abs(p))), 1e-300)
        bad_p = S & (p < -1e-10 * pscale)
        bad_g = (~S) & (gap < -tol_g)
        if not bad_p.any() and not bad_g.any():
            p = np.where(S, np.maximum(p, 0.0), 0.0)
            return ContactSolution(p, q, gap, S.copy(), it)
        key = S.tobytes()
        if key in seen:
            single = True
        seen.add(key)
        if single:
            # Murty's rule: change the lowest-index violator only (finite termination)
            j = np.nonzero(bad_p | bad_g)[0][0]
            S[j] = not S[j]
        else:
            S = (S & ~bad_p) | bad_g
        if not S.any():
            S[np.argmin(gap / a)] = True
    raise ContactError(f"contact active set did not converge in {max_iter} iterations")


@dataclass
class BatchSolution:
    """Solutions of many contact problems that share ``C``, ``a`` and ``m`` (one per row).

    ``dq``, ``dp`` and ``dgap`` are the derivatives of ``q``, ``p`` and the gaps with
    respect to the load on each row's converged active set: with that set fixed the
    problem is linear, so they are exact as long as the set holds.
    """

    p: np.ndarray  # (B, n), clipped at zero as solve_contact returns it
    p_raw: np.ndarray  # (B, n), the active set's solution before clipping
    q: np.ndarray  # (B,)
    gap: np.ndarray  # (B, n)
    active: np.ndarray  # (B, n) bool
    dq: np.ndarray  # (B,)
    dp: np.ndarray  # (B, n)
    dgap: np.ndarray  # (B, n)
    iterations: np.ndarray  # (B,) int


def gap_tolerance(C: np.ndarray, m: np.ndarray, load: float) -> float:
    """The penetration tolerance of :func:`solve_contact` at ``load``."""
    scale_g = max(float(np.max(np.abs(np.diag(C)))) * load / max(float(np.sum(m)), 1e-300), 1e-15)
    return 1e-9 * scale_g


def _set_systems(C, a, m, S, g0, load):
    """The padded linear systems of active sets ``S`` (rows): the active points first in
    index order (the matrix of :func:`solve_contact`), unit rows and columns after them,
    the equilibrium last; two right-hand sides, the load case and a unit load."""
    B = S.shape[0]
    k = S.sum(axis=1)
    kmax = int(k.max())
    order = np.argsort(~S, axis=1, kind="stable")[:, :kmax]
    valid = np.arange(kmax)[None, :] < k[:, None]
    idx = np.where(valid, order, 0)
    A = np.zeros((B, kmax + 1, kmax + 1))
    both = valid[:, :, None] & valid[:, None, :]
    A[:, :kmax, :kmax] = np.where(both, C[idx[:, :, None], idx[:, None, :]], 0.0)
    A[:, :kmax, kmax] = np.where(valid, -a[idx], 0.0)
    A[:, kmax, :kmax] = np.where(valid, m[idx], 0.0)
    bi, ji = np.nonzero(~valid)
    A[bi, ji, ji] = 1.0
    rhs = np.zeros((B, kmax + 1, 2))
    rows = np.arange(B)[:, None]
    rhs[:, :kmax, 0] = np.where(valid, -g0[rows, idx], 0.0)
    rhs[:, kmax, 0] = load
    rhs[:, kmax, 1] = 1.0
    return A, rhs, idx, valid


def _solve_systems(A: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    try:
        return np.linalg.solve(A, rhs)
    except np.linalg.LinAlgError:
        # a singular set somewhere in the batch: solve row by row, as solve_contact does
        out = np.empty_like(rhs)
        for b in range(A.shape[0]):
            try:
                out[b] = np.linalg.solve(A[b], rhs[b])
            except np.linalg.LinAlgError:
                out[b] = np.linalg.lstsq(A[b], rhs[b], rcond=None)[0]
        return out


def _scatter(values: np.ndarray, idx: np.ndarray, valid: np.ndarray, n: int) -> np.ndarray:
    out = np.zeros((idx.shape[0], n))
    b, j = np.nonzero(valid)
    out[b, idx[b, j]] = values[b, j]
    return out


def solve_contact_batch(
    g0: np.ndarray,
    C: np.ndarray,
    a: np.ndarray,
    m: np.ndarray,
    load: float,
    active0: np.ndarray | None = None,
    max_iter: int = 200,
) -> BatchSolution:
    """:func:`solve_contact` for every row of ``g0`` (B, n) at once, with the same ``C``,
    ``a``, ``m`` and load: each row takes the same block pivoting steps as
    :func:`solve_contact` from the same start (``active0``, a set per row or one for all),
    and its final active set's linear system is the same, so the solutions agree to
    rounding. A row whose active sets cycle is finished by :func:`solve_contact` itself
    (its single-pivot rule), from the set reached.
    """
    g0 = np.atleast_2d(np.asarray(g0, float))
    B, n = g0.shape
    if load <= 0.0:
        raise ValueError("solve_contact_batch needs a positive load")
    tol_g = gap_tolerance(C, m, load)
    if active0 is not None:
        S = np.broadcast_to(np.asarray(active0, bool), (B, n)).copy()
    else:
        S = np.zeros((B, n), bool)
    empty = ~S.any(axis=1)
    S[np.nonzero(empty)[0], np.argmin(g0[empty] / a, axis=1)] = True
    out = BatchSolution(
        np.zeros((B, n)),
        np.zeros((B, n)),
        np.zeros(B),
        np.zeros((B, n)),
        np.zeros((B, n), bool),
        np.zeros(B),
        np.zeros((B, n)),
        np.zeros((B, n)),
        np.zeros(B, int),
    )
    todo = np.arange(B)
    seen: list[set[bytes]] = [set() for _ in range(B)]
    cycling: list[int] = []
    for it in range(1, max_iter + 1):
        if todo.size == 0:
            break
        St, gt = S[todo], g0[todo]
        A, rhs, idx, valid = _set_systems(C, a, m, St, gt, load)
        sol = _solve_systems(A, rhs)
        kmax = idx.shape[1]
        p = _scatter(sol[:, :kmax, 0], idx, valid, n)
        q = sol[:, kmax, 0]
        gap = gt - q[:, None] * a[None, :] + p @ C.T
        pscale = np.maximum(np.max(np.abs(p), axis=1), 1e-300)
        bad_p = St & (p < -1e-10 * pscale[:, None])
        bad_g = ~St & (gap < -tol_g)
        done = ~(bad_p.any(axis=1) | bad_g.any(axis=1))
        rows = todo[done]
        if rows.size:
            dp = _scatter(sol[done, :kmax, 1], idx[done], valid[done], n)
            dq = sol[done, kmax, 1]
            out.p[rows] = np.where(St[done], np.maximum(p[done], 0.0), 0.0)
            out.p_raw[rows] = p[done]
            out.q[rows] = q[done]
            out.gap[rows] = gap[done]
            out.active[rows] = St[done]
            out.dq[rows] = dq
            out.dp[rows] = dp
            out.dgap[rows] = -dq[:, None] * a[None, :] + dp @ C.T
            out.iterations[rows] = it
        left = ~done
        new = (St[left] & ~bad_p[left]) | bad_g[left]
        none = ~new.any(axis=1)
        if none.any():
            r = np.nonzero(none)[0]
            new[r, np.argmin(gap[left][r] / a, axis=1)] = True
        keep = []
        for i, b in enumerate(todo[left]):
            key = St[left][i].tobytes()
            if key in seen[b]:
                cycling.append(int(b))
            else:
                seen[b].add(key)
                keep.append(i)
        S[todo[left]] = new
        todo = todo[left][keep]
    if todo.size:
        raise ContactError(f"contact active set did not converge in {max_iter} iterations")
    for b in cycling:
        _finish_row(out, b, g0[b], C, a, m, load, S[b])
    return out


def _finish_row(out: BatchSolution, b: int, g0, C, a, m, load, start) -> None:
    """Row ``b`` solved by :func:`solve_contact` from ``start``, its derivatives from its
    final active set."""
    sol = solve_contact(g0, C, a, m, load, start)
    A, rhs, idx, valid = _set_systems(C, a, m, sol.active[None, :], g0[None, :], load)
    x = _solve_systems(A, rhs)
    kmax = idx.shape[1]
    dp = _scatter(x[:, :kmax, 1], idx, valid, g0.size)[0]
    dq = float(x[0, kmax, 1])
    out.p[b], out.q[b], out.gap[b], out.active[b] = sol.p, sol.q, sol.gap, sol.active
    out.p_raw[b] = _scatter(x[:, :kmax, 0], idx, valid, g0.size)[0]
    out.dq[b], out.dp[b] = dq, dp
    out.dgap[b] = -dq * a + C @ dp
    out.iterations[b] = sol.iterations


def set_holds(
    sol: BatchSolution, C: np.ndarray, m: np.ndarray, load: float, new_load: float
) -> np.ndarray:
    """Rows whose active set is still the solution at ``new_load`` (the acceptance test of
    :func:`solve_contact` on the set's linear solution there): for them the solve at
    ``new_load`` is ``q + (new_load - load) dq`` without a new iteration."""
    d = new_load - load
    p = sol.p_raw + d * sol.dp
    gap = sol.gap + d * sol.dgap
    pscale = np.maximum(np.max(np.abs(p), axis=1), 1e-300)
    bad_p = sol.active & (p < -1e-10 * pscale[:, None])
    bad_g = ~sol.active & (gap < -gap_tolerance(C, m, new_load))
    return ~(bad_p.any(axis=1) | bad_g.any(axis=1))
