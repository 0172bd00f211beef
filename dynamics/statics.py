"""Static states of the rig model: the loaded equilibrium and the mean loaded approach.

The torque servo leaves ``K`` singular on the branch the test mesh holds
(:func:`branch_rigid_mode`, solved with one bordering row, :func:`bordered_static`);
the twist and pair preloads keep it regular. :func:`mean_force_approach` is the
constant approach whose phase-averaged mesh force is ``M / r_b``; :func:`static_state`
the exact equilibrium at ``t = 0`` (quasi-static checks).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from dynamics.meshtable import MeshLaw
from pipeline.roots import brentq

if TYPE_CHECKING:
    from dynamics.equations import System


def branch_rigid_mode(K: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Null vector of a singular ``K`` (the branch held only by the test mesh), ``v.n = 1``."""
    w, V = np.linalg.eigh(K)
    scale = np.abs(w).max()
    null = np.flatnonzero(np.abs(w) < 1e-9 * scale)
    if len(null) != 1:
        raise ValueError(
            f"cutting the preload shaft must free exactly one branch, got {len(null)} "
            "zero-stiffness modes"
        )
    nb = V[:, null[0]]
    nb[np.abs(nb) < 1e-12 * np.abs(nb).max()] = 0.0
    if abs(float(v @ nb)) < 1e-9 * np.linalg.norm(v) * np.linalg.norm(nb):
        raise ValueError("the test mesh does not hold the branch freed by the preload shaft")
    return nb / float(v @ nb)


def bordered_static(
    K: np.ndarray, v: np.ndarray, load: np.ndarray, approach: float
) -> tuple[np.ndarray, float]:
    """``q, F`` with ``K q = load - v F`` and ``v . q = approach``."""
    n = len(v)
    A = np.zeros((n + 1, n + 1))
    A[:n, :n] = K
    A[:n, n] = v
    A[n, :n] = v
    sol = np.linalg.solve(A, np.concatenate([load, [approach]]))
    return sol[:n], float(sol[n])


def mean_force_approach(law: MeshLaw, n_phase: int = 512) -> float:
    """The constant approach ``a0`` at which the mesh force averages ``F0`` over a period.

    ``mean_xi G(xi, a0 - e(xi)) = F0``: the state the loop vibrates about once the
    speed is well above the mesh resonances (the approach then hardly follows the
    phase). Sizing the preload there makes the mean running mesh force ``M / r_b``;
    sizing at the mean of ``lste`` instead leaves it off by the covariance of the
    stiffness and the transmission error (~2 % with the FE tables).
    """
    xi = (np.arange(n_phase) + 0.5) / n_phase
    e = law.excitation(xi)
    F0 = law.static_force_N

    def excess(a: float) -> float:
        s = a - e
        return float(np.mean(np.where(s > 0, law.force(xi, np.maximum(s, 0.0)), 0.0))) - F0

    lo = float(e.min())
    hi = float(law.lste(xi).max())
    while excess(hi) < 0:
        hi += hi - lo
    return brentq(excess, lo, hi, xtol=1e-15, rtol=1e-13)


def rest_contact_mode(system: System, law: MeshLaw, q: np.ndarray) -> int:
    """Contact mode of the rig at rest at angles ``q`` (the free coordinates, rad).

    From the drive-flank compression ``s = a - e(xi)`` at ``t = 0``: 1 drive contact
    (``s >= 0``), -1 back-side contact (``s <= -2 b``), 0 flanks apart.
    """
    P = system
    s = float(P.mr @ q[P.mi] - law.excitation(P.xi0 + P.pgain * q[P.pidx]))
    return 1 if s >= 0 else (-1 if s <= -2 * P.half_backlash else 0)


def static_state(system: System, K: np.ndarray, v: np.ndarray, law: MeshLaw):
    """Static equilibrium at ``t = 0`` (zero velocities) and its contact mode.

    Twist preload (``K`` regular): ``q = K^-1 (T - v F)`` so the approach is
    ``a = A - B F``; the force solves ``F = G(xi, a - e(xi))`` (``xi`` moves with
    ``q_11``: a few fixed-point passes). Torque preload (``K`` singular on the
    branch the test mesh holds): statics fixes ``F``; the approach solves
    ``G(xi, a - e(xi)) = F``.
    """
    P = system
    w = np.linalg.eigvalsh(K)
    if np.min(np.abs(w)) < 1e-9 * np.max(np.abs(w)):
        nb = branch_rigid_mode(K, v)
        F = float(P.load @ nb)
        if F <= 0.0:
            raise ValueError("the torque preload pulls the test teeth apart (F <= 0)")
        q, _ = bordered_static(K, v, P.load, float(law.lste(0.0)))
        for _ in range(20):
            xi = P.xi0 + P.pgain * q[P.pidx]
            e = float(law.excitation(xi))
            s_top = max(float(law.lste(xi)) - e, F / law.stiffness.mean()) * 4.0 + 1e-9
            s = brentq(lambda s_, xi=xi: float(law.force(xi, s_)) - F, 0.0, s_top, xtol=1e-16)
            q_new, _ = bordered_static(K, v, P.load, e + s)
            done = np.max(np.abs(q_new - q)) <= 1e-13 * np.max(np.abs(q_new))
            q = q_new
            if done:
                break
        return np.concatenate([q, np.zeros_like(q)]), 1
    P = system
    Kinv_T = np.linalg.solve(K, P.load)
    Kinv_v = np.linalg.solve(K, v)
    A, B = float(v @ Kinv_T), float(v @ Kinv_v)
    F = 0.0
    for _ in range(20):
        q = Kinv_T - Kinv_v * F
        xi = P.xi0 + P.pgain * q[P.pidx]
        s0 = A - float(law.excitation(xi))
        if s0 <= 0.0:
            F_new = 0.0
        else:
            F_new = brentq(
                lambda f, xi=xi, s0=s0: float(law.force(xi, s0 - B * f)) - f, 0.0, s0 / B
            )
        if abs(F_new - F) <= 1e-12 * max(1.0, abs(F_new)):
            F = F_new
            break
        F = F_new
    q = Kinv_T - Kinv_v * F
    y0 = np.concatenate([q, np.zeros_like(q)])
    return y0, (1 if F > 0.0 else 0)
