"""Floquet multipliers of the rig with the test mesh held in contact (parametric resonance).

With the flanks in permanent contact (no free play) and the mesh phase following the
rigid rotation, the linear and paper laws make the rig a linear system with periodic
coefficients (as in :mod:`dynamics.harmonic`),

    M q'' + (C + c v v^T) q' + (K + k(tau) v v^T) q = forcing(tau),   tau = xi0 + f t.

Over one mesh period ``T = 1 / f`` its free vibration maps as ``x(T) = Phi x(0)``; the
eigenvalues of the monodromy matrix ``Phi`` are the Floquet multipliers. A multiplier
outside the unit circle means that the periodic solution in contact is unstable: a
parametric resonance of the stiffness ripple, the principal one where the mesh frequency
is about twice a mode that strains the mesh. There the response grows, at the rate
``ln |multiplier|`` per mesh period, until the flanks separate; whatever bounds it then
(the free play, the feedback of gear 11's vibration on the mesh phase) is left out here.

``Phi`` is the product of the exact exponentials of the system frozen at the middle of
``n_sub`` equal parts of the period (the exponential midpoint rule, second order in
``T / n_sub``); no time stepping, no error control.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from scipy.linalg import expm

from dynamics.assembly import RigModel


def monodromy(
    M: np.ndarray,
    K: np.ndarray,
    C: np.ndarray,
    v: np.ndarray,
    c_mesh: float,
    stiffness: Callable[[np.ndarray], np.ndarray],
    f_Hz: float,
    xi0: float = 0.0,
    n_sub: int = 400,
) -> np.ndarray:
    """Monodromy matrix over one period of ``k(xi0 + f t)`` of the state ``(q, q')``.

    Parameters
    ----------
    M
        Inertias of the coordinates (diagonal), ``(n,)``.
    K, C
        Stiffness and damping without the test mesh, ``(n, n)``.
    v
        Coupling vector of the test mesh (base radii at its coordinates), m.
    c_mesh
        Mesh damper, N s/m (acts throughout: the flanks never part).
    stiffness
        ``k(xi)``, N/m, of an array of phases (cycles, period 1).
    f_Hz
        Mesh frequency (> 0).
    n_sub
        Parts of the period (>= 1).
    """
    if not f_Hz > 0.0:
        raise ValueError(f"mesh frequency {f_Hz} Hz must be > 0")
    if n_sub < 1:
        raise ValueError(f"n_sub = {n_sub} must be >= 1")
    minv = 1.0 / np.asarray(M, float)
    n = minv.size
    vv = np.outer(v, v)
    k = np.asarray(stiffness(xi0 + (np.arange(n_sub) + 0.5) / n_sub), float)
    A = np.zeros((2 * n, 2 * n))
    A[:n, n:] = np.eye(n)
    A[n:, n:] = -minv[:, None] * (np.asarray(C, float) + c_mesh * vv)
    dt = 1.0 / (f_Hz * n_sub)
    phi = np.eye(2 * n)
    for kj in k:
        A[n:, :n] = -minv[:, None] * (np.asarray(K, float) + kj * vv)
        phi = expm(A * dt) @ phi
    return phi


def coupling_vector(model: RigModel) -> np.ndarray:
    """The test mesh's coupling vector ``v`` (m) of a rig model's free coordinates."""
    P = model.system
    v = np.zeros(P.n)
    for d, r in zip(P.mi, P.mr, strict=True):
        v[int(d)] += float(r)
    return v


def rig_multipliers(model: RigModel, f_Hz: float, n_sub: int = 400) -> np.ndarray:
    """Floquet multipliers of ``model`` (linear or paper law) held in contact at ``f_Hz``."""
    P = model.system
    phi = monodromy(
        model.M, model.K, model.C, coupling_vector(model), P.c_mesh,
        model.law.stiffness, f_Hz, P.xi0, n_sub,
    )  # fmt: skip
    return np.linalg.eigvals(phi)


def largest_multiplier(model: RigModel, f_Hz: float, n_sub: int = 400) -> float:
    """``max |multiplier|``: above 1, the mesh frequency excites a parametric resonance."""
    return float(np.max(np.abs(rig_multipliers(model, f_Hz, n_sub))))
