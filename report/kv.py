"""Dynamic overload factor K_V and contact loss (docs/model.md, section 5).

K_V = peak mesh force / static mesh force M / r_b, evaluated in consecutive
windows of a few mesh periods so that a survey gives a curve against mesh
frequency.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class KvCurve:
    """K_V per window of a run."""

    mesh_frequency_Hz: np.ndarray
    kv: np.ndarray
    contact_loss: np.ndarray  # fraction of the window with the teeth separated
    back_side_impacts: np.ndarray  # number of entries into back-side contact in the window


def window_edges(time_s: np.ndarray, mesh_frequency_Hz: np.ndarray, periods: int) -> np.ndarray:
    """Sample indices that split a run into windows of ``periods`` mesh periods each.

    The mesh phase is integrated from the (possibly ramping) mesh frequency, so a
    window always spans the same number of mesh periods.
    """
    if periods < 1:
        raise ValueError(f"periods = {periods} must be >= 1")
    phase = np.concatenate(
        [[0.0], np.cumsum(0.5 * (mesh_frequency_Hz[1:] + mesh_frequency_Hz[:-1]) * np.diff(time_s))]
    )
    n_windows = int(phase[-1] / periods + 1e-9)  # round-off must not drop the last window
    if n_windows < 1:
        raise ValueError(
            f"run of {phase[-1]:.2f} mesh periods is shorter than one window of {periods}"
        )
    return np.searchsorted(phase, periods * np.arange(n_windows + 1))


def windowed_kv(
    time_s: np.ndarray,
    mesh_frequency_Hz: np.ndarray,
    mesh_force_N: np.ndarray,
    static_mesh_force_N: float,
    periods: int = 10,
    contact_state: np.ndarray | None = None,
) -> KvCurve:
    """K_V = max(mesh force) / static force in consecutive windows of ``periods`` mesh periods."""
    if static_mesh_force_N <= 0:
        raise ValueError(f"static mesh force {static_mesh_force_N} N must be > 0")
    edges = window_edges(np.asarray(time_s), np.asarray(mesh_frequency_Hz), periods)
    freq, kv, loss, impacts = [], [], [], []
    state = None if contact_state is None else np.asarray(contact_state)
    for a, b in zip(edges[:-1], edges[1:], strict=True):
        if b <= a:
            continue
        freq.append(float(np.mean(mesh_frequency_Hz[a:b])))
        kv.append(float(np.max(mesh_force_N[a:b]) / static_mesh_force_N))
        if state is None:
            loss.append(0.0)
            impacts.append(0)
        else:
            s = state[a:b]
            loss.append(float(np.mean(s == 0)))
            prev = state[a - 1 : b - 1] if a > 0 else np.concatenate([[s[0]], s[:-1]])
            impacts.append(int(np.sum((s == -1) & (prev != -1))))
    return KvCurve(np.array(freq), np.array(kv), np.array(loss), np.array(impacts))


@dataclass
class Separation:
    """One interval of lost contact (state 0) or back-side contact (state -1)."""

    start_s: float
    end_s: float
    mesh_frequency_start_Hz: float
    mesh_frequency_end_Hz: float
    state: int

    @property
    def duration_s(self) -> float:
        return self.end_s - self.start_s


def separations(
    time_s: np.ndarray, mesh_frequency_Hz: np.ndarray, contact_state: np.ndarray
) -> list[Separation]:
    """Intervals in which the drive-side contact is lost (state 0 or -1)."""
    s = np.asarray(contact_state).astype(int)
    out: list[Separation] = []
    off = s != 1
    if not off.any():
        return out
    d = np.diff(np.concatenate([[0], off.astype(int), [0]]))
    starts, ends = np.flatnonzero(d == 1), np.flatnonzero(d == -1)
    for a, b in zip(starts, ends, strict=True):
        seg = s[a:b]
        state = -1 if (seg == -1).any() else 0
        e = min(b, len(time_s) - 1)
        out.append(
            Separation(
                float(time_s[a]),
                float(time_s[e]),
                float(mesh_frequency_Hz[a]),
                float(mesh_frequency_Hz[e]),
                state,
            )
        )
    return out


def separation_bands(
    seps: list[Separation], gap_Hz: float = 20.0
) -> list[tuple[float, float, float, int]]:
    """Merge separation intervals closer than ``gap_Hz`` in mesh frequency into bands.

    Returns ``(f_start_Hz, f_end_Hz, separated_time_s, back_side_impacts)`` per band.
    """
    bands: list[list[float]] = []
    for s in seps:
        lo, hi = sorted((s.mesh_frequency_start_Hz, s.mesh_frequency_end_Hz))
        if bands and lo - bands[-1][1] <= gap_Hz:
            bands[-1][1] = max(bands[-1][1], hi)
            bands[-1][2] += s.duration_s
            bands[-1][3] += int(s.state == -1)
        else:
            bands.append([lo, hi, s.duration_s, int(s.state == -1)])
    return [(b[0], b[1], b[2], int(b[3])) for b in bands]


def peak_frequency(
    kv_table: dict[str, np.ndarray], f_min_Hz: float = 0.0, f_max_Hz: float = np.inf
) -> float:
    """Mesh frequency of the strongest K_V peak of a survey table within [f_min, f_max]."""
    f = np.asarray(kv_table["mesh_frequency_Hz"])
    kv = np.asarray(kv_table["kv"])
    sel = (f >= f_min_Hz) & (f <= f_max_Hz) & np.isfinite(kv)
    if not sel.any():
        raise ValueError(f"no K_V values between {f_min_Hz} and {f_max_Hz} Hz")
    i = np.flatnonzero(sel)[np.argmax(kv[sel])]
    return float(f[i])
