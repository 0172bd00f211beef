"""FRF of the dynamic transmission error against the TE excitation, and pole identification.

H1 = S_xy / S_xx by Welch's method (scipy.signal.csd / welch). The poles come
from the least-squares complex-frequency (LSCF, "PolyMAX"-family) estimator of
sdypy-EMA (a maintained modal-analysis package, imported as ``sdypy.EMA``), run
for increasing model order; when sdypy-EMA is not installed, :func:`lscf_poles`
(the same least-squares common-denominator fit, written out here) is used, so
the stage never depends on the extra package to run. The stabilization test
(frequency and damping within a relative tolerance of a pole at the previous
order) is done here so that the criterion is explicit and documented.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import signal


@dataclass
class Frf:
    """An H1 estimate with its coherence."""

    frequency_Hz: np.ndarray
    h1: np.ndarray  # complex
    coherence: np.ndarray


def h1_estimate(
    x: np.ndarray, y: np.ndarray, fs_Hz: float, resolution_Hz: float, detrend: str = "constant"
) -> Frf:
    """H1 = S_xy / S_xx of output ``y`` to input ``x`` (Welch, Hann window, 50 % overlap).

    ``resolution_Hz`` sets the segment length (nperseg = fs / resolution).
    """
    nperseg = int(round(fs_Hz / resolution_Hz))
    if nperseg < 8 or nperseg > len(x):
        raise ValueError(
            f"FRF resolution {resolution_Hz} Hz needs {nperseg} samples per segment; "
            f"the record has {len(x)} samples at {fs_Hz} Hz"
        )
    kw = dict(fs=fs_Hz, nperseg=nperseg, noverlap=nperseg // 2, detrend=detrend)
    f, sxx = signal.welch(x, **kw)
    _, syy = signal.welch(y, **kw)
    _, sxy = signal.csd(x, y, **kw)  # scipy: conj(X) * Y, so H1 = Sxy / Sxx
    with np.errstate(divide="ignore", invalid="ignore"):
        h1 = sxy / sxx
        coh = np.abs(sxy) ** 2 / (sxx * syy)
    return Frf(f, h1, np.nan_to_num(coh))


@dataclass
class PoleTable:
    """Poles per model order with their stability flags."""

    order: np.ndarray
    frequency_Hz: np.ndarray
    damping_ratio: np.ndarray
    stable_frequency: np.ndarray  # bool
    stable: np.ndarray  # bool: frequency and damping stable


def identify_poles(
    frf: Frf,
    f_min_Hz: float,
    f_max_Hz: float,
    max_order: int,
    freq_tol: float = 0.01,
    damping_tol: float = 0.05,
    backend: str = "auto",
) -> PoleTable:
    """LSCF poles of ``frf`` in [f_min, f_max] for model orders 2, 4, ..., 2 * max_order.

    Only physical poles (0 < zeta < 1, frequency inside the band) are kept. A pole is
    frequency-stable when a pole of the previous order lies within ``freq_tol``
    (relative), and stable when its damping also lies within ``damping_tol``.
    ``backend``: ``"sdypy"`` (sdypy-EMA's LSCF), ``"own"`` (:func:`lscf_poles`, the same
    least-squares common-denominator fit written out here) or ``"auto"`` (sdypy-EMA when
    installed).
    """
    if not 0 <= f_min_Hz < f_max_Hz:
        raise ValueError(f"need 0 <= f_min_Hz < f_max_Hz, got {f_min_Hz}, {f_max_Hz}")
    if backend not in ("auto", "sdypy", "own"):
        raise ValueError(f"backend {backend!r} must be 'auto', 'sdypy' or 'own'")
    use_sdypy = backend == "sdypy"
    if backend == "auto":
        try:
            import sdypy.EMA  # noqa: F401

            use_sdypy = True
        except ImportError:
            use_sdypy = False
    if use_sdypy:
        per_order = _poles_sdypy(frf, f_min_Hz, f_max_Hz, max_order)
    else:
        per_order = _poles_own(frf, f_min_Hz, f_max_Hz, max_order)
    rows: list[tuple[int, float, float, bool, bool]] = []
    prev: tuple[np.ndarray, np.ndarray] | None = None
    for k, (fp, xi) in enumerate(per_order):
        order = 2 * (k + 1)
        fp, xi = np.asarray(fp, float), np.asarray(xi, float)
        ok = (fp >= f_min_Hz) & (fp <= f_max_Hz) & (xi > 0) & (xi < 1)
        fp, xi = fp[ok], xi[ok]
        order_idx = np.argsort(fp)
        fp, xi = fp[order_idx], xi[order_idx]
        for fi, zi in zip(fp, xi, strict=True):
            sf = sd = False
            if prev is not None and prev[0].size:
                j = int(np.argmin(np.abs(prev[0] - fi)))
                sf = abs(prev[0][j] - fi) <= freq_tol * fi
                sd = sf and abs(prev[1][j] - zi) <= damping_tol * zi
            rows.append((order, float(fi), float(zi), sf, sd))
        prev = (fp, xi)
    if not rows:
        return PoleTable(*(np.empty(0) for _ in range(3)), np.empty(0, bool), np.empty(0, bool))
    a = list(zip(*rows, strict=True))
    return PoleTable(
        np.array(a[0], int),
        np.array(a[1]),
        np.array(a[2]),
        np.array(a[3], bool),
        np.array(a[4], bool),
    )


def _poles_sdypy(frf: Frf, f_min_Hz: float, f_max_Hz: float, max_order: int):
    """(frequency_Hz, damping) arrays per order 2, 4, ..., 2 max_order from sdypy-EMA's LSCF."""
    from sdypy import EMA

    keep = frf.frequency_Hz <= f_max_Hz
    model = EMA.Model(
        frf=np.nan_to_num(frf.h1[keep])[None, :],
        freq=frf.frequency_Hz[keep],
        lower=f_min_Hz,
        upper=f_max_Hz,
        pol_order_high=int(max_order),
        frf_form="receptance",
    )
    model.get_poles(method="lscf", show_progress=False)
    return list(zip(model.pole_freq, model.pole_xi, strict=True))


def lscf_poles(frequency_Hz: np.ndarray, h: np.ndarray, order: int, f_max_Hz: float) -> np.ndarray:
    """Continuous-time poles of a least-squares common-denominator fit of one FRF.

    Discrete-time model on the unit circle, ``z_k = exp(i w_k T)`` with
    ``T = 1 / (2 f_max)``: ``H(z) = B(z) / A(z)`` with real polynomial coefficients of
    degree ``order`` and ``a_order = 1``; the linearised residual ``B - H A`` is
    minimised (real and imaginary parts stacked). Poles ``s = ln(z_root) / T``.
    """
    T = 0.5 / f_max_Hz
    z = np.exp(1j * 2 * np.pi * np.asarray(frequency_Hz) * T)
    powers = z[:, None] ** np.arange(order + 1)[None, :]
    A = np.hstack([powers, -h[:, None] * powers[:, :order]])
    rhs = h * powers[:, order]
    # scale each column so lstsq sees a well-balanced matrix
    M = np.vstack([A.real, A.imag])
    scale = np.linalg.norm(M, axis=0)
    scale[scale == 0] = 1.0
    theta, *_ = np.linalg.lstsq(M / scale, np.concatenate([rhs.real, rhs.imag]), rcond=None)
    theta /= scale
    a = np.concatenate([theta[order + 1 :], [1.0]])
    roots = np.roots(a[::-1])
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.log(roots.astype(complex)) / T


def _poles_own(frf: Frf, f_min_Hz: float, f_max_Hz: float, max_order: int):
    sel = (frf.frequency_Hz >= f_min_Hz) & (frf.frequency_Hz <= f_max_Hz)
    f, h = frf.frequency_Hz[sel], np.nan_to_num(frf.h1[sel])
    out = []
    for n in range(2, 2 * max_order + 1, 2):
        s = lscf_poles(f, h, n, f_max_Hz)
        s = s[np.isfinite(s) & (s.imag > 0)]
        wn = np.abs(s)
        out.append((wn / (2 * np.pi), -s.real / np.maximum(wn, 1e-300)))
    return out


@dataclass
class IdentifiedMode:
    frequency_Hz: float
    damping_ratio: float
    n_stable: int  # number of model orders at which the pole was stable


def identified_modes(
    poles: PoleTable, freq_tol: float = 0.01, min_fraction: float = 0.3
) -> list[IdentifiedMode]:
    """Cluster the stable poles by frequency; keep clusters stable in >= ``min_fraction`` of orders.

    A physical mode keeps reappearing as the order grows; spurious (noise) poles do
    not. Each kept cluster gives the median frequency and damping.
    """
    if poles.order.size == 0:
        return []
    n_orders = len(np.unique(poles.order))
    f = poles.frequency_Hz[poles.stable]
    z = poles.damping_ratio[poles.stable]
    o = poles.order[poles.stable]
    idx = np.argsort(f)
    f, z, o = f[idx], z[idx], o[idx]
    modes: list[IdentifiedMode] = []
    start = 0
    for i in range(1, len(f) + 1):
        if i == len(f) or f[i] - f[i - 1] > freq_tol * f[i - 1]:
            n = len(np.unique(o[start:i]))
            if n >= max(2, min_fraction * n_orders):
                modes.append(
                    IdentifiedMode(float(np.median(f[start:i])), float(np.median(z[start:i])), n)
                )
            start = i
    return modes
