"""Periodic steady state of the linear and paper mesh models by harmonic balance (Hill's method).

At constant speed and in permanent contact, the linear law ``F = k(xi) (a - e(xi))
+ c a'`` makes the rig a linear system with periodic coefficients:

    M q'' + (C + c v v^T) q' + (K + k(tau) v v^T) q = load + v k(tau) e(tau),

``tau = xi0 + f t`` the rigid mesh phase (cycles). Its periodic solution
``q = sum_n Q_n exp(i n w t)`` is found directly, without integrating through
the transient. With ``D_n = -(n w)^2 M + i n w (C + c v v^T) + K + k_mean v v^T``
(nonsingular for both servo laws, the mean mesh stiffness holds the branch the
torque servo frees) the stiffness ripple ``kappa = k - k_mean`` couples the
harmonics only through the scalar approach ``A_n = v . Q_n`` (a rank-one mesh),

    A_n + h_n sum_m kappa_(n-m) A_m = v . D_n^-1 b_n,    h_n = v . D_n^-1 v,

a ``(2H + 1)``-square system; ``Q_n = D_n^-1 (b_n - v sum_m kappa_(n-m) A_m)``.

The ``paper`` law is the same form (``k = k_secant``, ``e = lste``), so the method
applies unchanged; with ``preload: pair`` the load is the pair ``F0 v``.

This is an independent reference for the time integration at a steady speed
(tests/test_harmonic.py): no time stepping, no error control, no events. It
neglects the feedback of gear 11's vibration on the mesh phase (the integrator's
``pgain``), so compare it with a model whose ``system.pgain`` is 0. Truncation:
``n_harmonics`` response harmonics and the stiffness and excitation splines
sampled at ``n_fft`` phases.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from dynamics.assembly import RigModel
from dynamics.meshtable import LINEAR_KERNEL


@dataclass(frozen=True)
class PeriodicResponse:
    """The periodic solution: harmonics ``Q_n`` of the free coordinates (SI units)."""

    f_mesh_Hz: float
    xi0: float
    harmonics: np.ndarray  # n = -H..H
    Q: np.ndarray  # (2H + 1, n_free) complex, rad
    stiffness: object  # k(xi) (PeriodicSpline)
    excitation: object  # e(xi)
    v: np.ndarray  # coupling vector (m)
    c_mesh: float

    def state(self, t: np.ndarray | float) -> np.ndarray:
        """``(q, q')`` at times ``t``: shape ``(len(t), 2 n_free)``."""
        t = np.atleast_1d(np.asarray(t, float))
        w = 2.0 * math.pi * self.f_mesh_Hz
        ph = np.exp(1j * w * np.outer(t, self.harmonics))  # (nt, 2H + 1)
        q = (ph @ self.Q).real
        qd = (ph @ (1j * w * self.harmonics[:, None] * self.Q)).real
        return np.hstack([q, qd])

    def approach(self, t: np.ndarray | float) -> np.ndarray:
        """Approach ``a = v . q`` (m)."""
        n = len(self.v)
        return self.state(t)[:, :n] @ self.v

    def one_period(self, n_points: int = 1024) -> tuple[np.ndarray, ...]:
        """``(t, a, F)`` on ``n_points`` uniform times over one mesh period, by FFT."""
        if n_points <= 2 * len(self.harmonics):
            raise ValueError(f"n_points = {n_points} must exceed 2 (2H + 1)")
        w = 2.0 * math.pi * self.f_mesh_Hz
        A = self.Q @ self.v
        spec = np.zeros(n_points, complex)
        spec[self.harmonics % n_points] = A
        a = np.fft.ifft(spec).real * n_points
        spec[self.harmonics % n_points] = 1j * w * self.harmonics * A
        ad = np.fft.ifft(spec).real * n_points
        t = np.arange(n_points) / (n_points * self.f_mesh_Hz)
        xi = self.xi0 + self.f_mesh_Hz * t
        F = self.stiffness(xi) * (a - self.excitation(xi)) + self.c_mesh * ad
        return t, a, F

    def mesh_force(self, t: np.ndarray | float) -> np.ndarray:
        """Mesh force ``k(xi) (a - e(xi)) + c a'`` (N) at the rigid phase."""
        y = self.state(t)
        n = len(self.v)
        xi = self.xi0 + self.f_mesh_Hz * np.atleast_1d(np.asarray(t, float))
        a, ad = y[:, :n] @ self.v, y[:, n:] @ self.v
        return self.stiffness(xi) * (a - self.excitation(xi)) + self.c_mesh * ad


@dataclass(frozen=True)
class _Terms:
    """What the balance needs of a model, the same at every speed."""

    v: np.ndarray  # the mesh's direction in the rig's coordinates
    harm: np.ndarray  # the harmonics -H..H
    g: np.ndarray  # harmonics of k e
    T: np.ndarray  # kappa_(n - m): the stiffness ripple, its mean left out
    Cm: np.ndarray  # damping with the mesh's
    Km: np.ndarray  # stiffness with the mesh's mean, D_0


def _terms(model: RigModel, n_harmonics: int, n_fft: int) -> _Terms:
    """The checks of a harmonic balance and its speed-independent terms."""
    P = model.system
    if model.law.model not in LINEAR_KERNEL:
        raise ValueError(
            f"harmonic balance needs a law linear in the compression {LINEAR_KERNEL}, "
            f"got {model.law.model!r}"
        )
    if P.alpha != 0.0:
        raise ValueError("harmonic balance needs a constant speed (alpha = 0)")
    if n_fft <= 4 * n_harmonics:
        raise ValueError(f"n_fft = {n_fft} must exceed 4 n_harmonics = {4 * n_harmonics}")
    v = np.zeros(P.n)
    for d, r in zip(P.mi, P.mr, strict=True):
        v[int(d)] += float(r)
    k_of, e_of = model.law.stiffness, model.law.excitation
    tau = P.xi0 + np.arange(n_fft) / n_fft
    k_tau = k_of(tau)
    kk = np.fft.fft(k_tau) / n_fft
    gg = np.fft.fft(k_tau * e_of(tau)) / n_fft
    # phases measured from xi0: the harmonic m of f(xi0 + f t) is c_m exp(i m w t)
    H = int(n_harmonics)
    harm = np.arange(-H, H + 1)
    T = kk[(harm[:, None] - harm[None, :]) % n_fft]
    np.fill_diagonal(T, 0.0)
    return _Terms(
        v=v,
        harm=harm,
        g=gg[harm % n_fft],
        T=T,
        Cm=model.C + P.c_mesh * np.outer(v, v),
        Km=model.K + kk[0].real * np.outer(v, v),
    )


def periodic_response(
    model: RigModel, f_mesh_Hz: float, n_harmonics: int = 100, n_fft: int = 4096
) -> PeriodicResponse:
    """Periodic steady state of ``model`` (linear law, constant speed) at ``f_mesh_Hz``.

    Parameters
    ----------
    model
        A constant-speed model (``system.alpha == 0``) with the linear mesh law.
    f_mesh_Hz
        Mesh frequency (Hz).
    n_harmonics
        ``H``: mesh harmonics of the response kept (``-H..H``).
    n_fft
        Phases at which ``k`` and ``k e`` are sampled (``> 4 H``).
    """
    P = model.system
    z = _terms(model, n_harmonics, n_fft)
    if not f_mesh_Hz > 0.0:
        raise ValueError(f"f_mesh_Hz must be > 0, got {f_mesh_Hz}")
    v, harm, H = z.v, z.harm, int(n_harmonics)
    w = 2.0 * math.pi * f_mesh_Hz
    hw = (harm * w)[:, None, None]
    D = -(hw**2) * np.diag(model.M)[None] + 1j * hw * z.Cm[None] + z.Km[None]  # (2H + 1, n, n)
    Dinv_v = np.linalg.solve(D, np.broadcast_to(v.astype(complex), (2 * H + 1, P.n))[..., None])[
        ..., 0
    ]
    Dinv_load = np.linalg.solve(D[H], np.asarray(P.load, float).astype(complex))
    hn = Dinv_v @ v
    r = hn * z.g
    r[H] += v @ Dinv_load
    A = np.linalg.solve(np.eye(2 * H + 1) + hn[:, None] * z.T, r)
    Q = Dinv_v * (z.g - z.T @ A)[:, None]
    Q[H] += Dinv_load
    return PeriodicResponse(
        f_mesh_Hz=float(f_mesh_Hz),
        xi0=float(P.xi0),
        harmonics=harm,
        Q=Q,
        stiffness=model.law.stiffness,
        excitation=model.law.excitation,
        v=v,
        c_mesh=float(P.c_mesh),
    )


@dataclass(frozen=True)
class PeriodicCurve:
    """Steady-state figures of the periodic solution at each of ``f_mesh_Hz`` (SI units)."""

    f_mesh_Hz: np.ndarray
    max_force_N: np.ndarray  # peak of k (a - e) + c a' over the mesh period
    approach_ptp_m: np.ndarray  # peak-to-peak of the approach a
    min_compression_m: np.ndarray  # least a - e (< 0: the flanks would separate)


def periodic_curve(
    model: RigModel,
    f_mesh_Hz: np.ndarray,
    n_harmonics: int = 100,
    n_fft: int = 4096,
    n_points: int | None = None,
    chunk: int = 16,
    progress: Callable[[int], object] | None = None,
) -> PeriodicCurve:
    """:func:`periodic_response` at every frequency of ``f_mesh_Hz``, reduced to its peaks.

    The same equations, solved the same way, with what does not depend on the frequency
    computed once: the spline samples and their FFTs, the ripple matrix ``kappa_(n-m)``,
    the static part ``D_0^-1 load``, and the phases of the ``n_points`` samples over a
    period (default ``max(1024, 4 (2H + 1))``, as :meth:`PeriodicResponse.one_period`).
    ``D_-n`` is the complex conjugate of ``D_n`` (real ``M``, ``C``, ``K``), so only
    ``n >= 0`` is solved, ``chunk`` frequencies per batched solve; ``progress(k)`` is
    called after each batch of ``k`` frequencies.
    """
    P = model.system
    z = _terms(model, n_harmonics, n_fft)
    freqs = np.asarray(f_mesh_Hz, float)
    if not np.all(freqs > 0.0):
        raise ValueError(f"f_mesh_Hz must be > 0, got {freqs[~(freqs > 0.0)][0]}")
    H = int(n_harmonics)
    n_pts = n_points or max(1024, 4 * (2 * H + 1))
    if n_pts <= 2 * (2 * H + 1):
        raise ValueError(f"n_points = {n_pts} must exceed 2 (2H + 1)")
    n, v, harm, g, T = P.n, z.v, z.harm, z.g, z.T
    k_of, e_of = model.law.stiffness, model.law.excitation
    eye = np.eye(2 * H + 1)
    Cm, Km = z.Cm.astype(complex), z.Km.astype(complex)
    m_diag = np.diag(model.M)
    # D_0 = Km: the static part of the response, the same at every speed
    Dinv_load = np.linalg.solve(Km, np.asarray(P.load, float).astype(complex))
    static_approach = v @ Dinv_load
    # the samples over one period: xi0 + j / n_pts at t_j = j / (n_pts f)
    xi = P.xi0 + np.arange(n_pts) / n_pts
    k_xi, e_xi = k_of(xi), e_of(xi)
    pos = np.arange(H + 1)  # n = 0..H, rows H..2H of the -H..H arrays
    vb = np.broadcast_to(v.astype(complex), (chunk * (H + 1), n))[..., None]
    spec = np.zeros(n_pts, complex)
    out = {name: np.empty(len(freqs)) for name in ("F", "ptp", "smin")}
    for lo in range(0, len(freqs), chunk):
        fc = freqs[lo : lo + chunk]
        hw = (2.0 * np.pi * fc[:, None] * pos[None, :]).reshape(-1)[:, None, None]
        D = -(hw**2) * m_diag[None] + 1j * hw * Cm[None] + Km[None]
        half = np.linalg.solve(D, vb[: len(hw)])[..., 0].reshape(len(fc), H + 1, n)
        for j, f in enumerate(fc):
            w = 2.0 * math.pi * f
            Dinv_v = np.concatenate([half[j, :0:-1].conj(), half[j]])
            hn = Dinv_v @ v
            r = hn * g
            r[H] += static_approach
            A = np.linalg.solve(eye + hn[:, None] * T, r)
            A_out = hn * (g - T @ A)
            A_out[H] += static_approach
            spec[harm % n_pts] = A_out
            a = np.fft.ifft(spec).real * n_pts
            spec[harm % n_pts] = 1j * w * harm * A_out
            ad = np.fft.ifft(spec).real * n_pts
            s = a - e_xi
            i = lo + j
            out["F"][i] = np.max(k_xi * s + P.c_mesh * ad)
            out["ptp"][i] = np.ptp(a)
            out["smin"][i] = np.min(s)
        if progress is not None:
            progress(len(fc))
    return PeriodicCurve(freqs, out["F"], out["ptp"], out["smin"])
