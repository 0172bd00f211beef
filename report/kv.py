"""Contact loss and the K_V peak of a survey (docs/model.md, section 5).

The windowed K_V itself and the peak of a K_V table are :mod:`dynamics.kv`, shared
by the integrator's runs, the Poincare runs' choice of speed and the report.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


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


def _greater_bounds(x: list[float]) -> tuple[list[int], list[int]]:
    """For each sample, the nearest index left (-1 if none) and right (n if none) of it
    whose value is strictly greater (monotonic stacks, one pass each)."""
    n = len(x)
    left, right, stack = [-1] * n, [n] * n, []
    for i, v in enumerate(x):
        while stack and x[stack[-1]] <= v:
            stack.pop()
        left[i] = stack[-1] if stack else -1
        stack.append(i)
    stack = []
    for i in range(n - 1, -1, -1):
        while stack and x[stack[-1]] <= x[i]:
            stack.pop()
        right[i] = stack[-1] if stack else n
        stack.append(i)
    return left, right


def _range_min(x: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """``min(x[lo[k] : hi[k] + 1])`` for every ``k`` (a sparse table of minima)."""
    levels = [x]
    while 2 ** len(levels) <= len(x):
        prev, w = levels[-1], 2 ** (len(levels) - 1)
        levels.append(np.minimum(prev[:-w], prev[w:]))
    span = hi - lo + 1
    k = np.floor(np.log2(span)).astype(int)
    out = np.empty(len(lo))
    for level in np.unique(k):
        sel = k == level
        table = levels[level]
        out[sel] = np.minimum(table[lo[sel]], table[hi[sel] - 2**level + 1])
    return out


def prominent_peaks(x: np.ndarray, prominence: float) -> np.ndarray:
    """Indices of the local maxima of ``x`` at least ``prominence`` above their bases.

    ``scipy.signal.find_peaks(x, prominence=prominence)[0]``, the same rules (a plateau's
    peak is its middle sample, rounded down; the end samples are no peaks; a peak's
    prominence is its height above the higher of the lowest points on either side
    before a higher sample), without importing scipy.signal (~0.5 s of a report job's
    start-up). tests/test_report.py compares the two.
    """
    arr = np.asarray(x, float)
    v = arr.tolist()
    n = len(v)
    peaks = []
    i = 1
    while i < n - 1:
        if v[i - 1] < v[i]:
            ahead = i + 1
            while ahead < n - 1 and v[ahead] == v[i]:
                ahead += 1
            if v[ahead] < v[i]:
                peaks.append((i + ahead - 1) // 2)
                i = ahead
        i += 1
    if not peaks:
        return np.array([], dtype=np.intp)
    left, right = _greater_bounds(v)
    p = np.array(peaks, dtype=np.intp)
    lo = np.array([left[j] + 1 for j in peaks], dtype=np.intp)
    hi = np.array([right[j] - 1 for j in peaks], dtype=np.intp)
    base = np.maximum(_range_min(arr, lo, p), _range_min(arr, p, hi))
    return p[arr[p] - base >= prominence]


def kv_peaks(table: dict, prominence: float = 0.02, n_max: int = 6) -> list[int]:
    """Indices of the strongest local K_V peaks of a survey table (prominence in K_V units)."""
    kv = np.nan_to_num(np.asarray(table["kv"], float), nan=1.0)
    idx = prominent_peaks(kv, prominence)
    if idx.size == 0:
        idx = np.array([int(np.argmax(kv))])
    return sorted(idx[np.argsort(kv[idx])[::-1][:n_max]].tolist(), key=lambda i: -kv[i])
