"""Small dense unilateral contact problem with one rigid-body unknown.

Unknowns: hat pressures ``p >= 0`` at the candidate points and the rigid
approach ``q`` of the mobile body (a hub rotation, or a translation). With gap
``g = g0 - q a + C p``: ``g >= 0``, ``p >= 0``, ``p g = 0`` and the equilibrium
``m . p = load``. Coulomb friction with a known sliding sense enters ``C`` and
``m`` linearly (so ``C`` is not symmetric). Solved by block principal pivoting
(an active-set Newton method), falling back to single pivots if it cycles.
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
