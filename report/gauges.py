"""Predicted versus measured root strain-gauge signals (SPEC section 5, issue 6 item 8).

Measured K_V the rig's way: peak-to-peak gauge signal at speed / peak-to-peak at
the quasi-static 140 Hz reference.

Predicted dynamic gauge signal. The FE gives the gauge reading g(theta) over one
gear turn at the static torque. Under the dynamic load the gauge tooth sees the
instantaneous mesh force F(t) instead of the static M / r_b. Assumption (stated
in the report): the FE is linear in the load at a given mesh phase and the load
share between the pairs in contact does not change with the load, so the
mesh-induced part of the reading scales with F(t) / F_static:

    g_dyn(theta) = g_far + (g(theta) - g_far) * F(t(theta)) / F_static,

with g_far the far-field reading (median over the turn, where the tooth is out
of the mesh) and t(theta) the time at which gear 11 is at angle theta (rigid
rotation at the steady speed; gear_angle_deg = 0 taken at mesh phase 0). The
load-dependent contact ratio is ignored by this scaling: it is the linear
mesh model's view.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np


class MeasuredFileError(ValueError):
    """A user's measured-signal file is malformed."""


@dataclass
class GaugeRecord:
    """A measured multi-gauge record."""

    time_s: np.ndarray
    gauges: dict[str, np.ndarray]  # column name -> microstrain
    sample_rate_Hz: float
    path: str = ""


def read_measured_csv(
    path: str | Path,
    expected_rate_Hz: float = 100_000.0,
    rate_tol: float = 0.01,
    time_column: str = "time_s",
    min_samples: int = 16,
) -> GaugeRecord:
    """Read a measured gauge CSV: a ``time_s`` column and one column per gauge (microstrain).

    Raises
    ------
    MeasuredFileError
        Naming the file and the problem: no header / missing time column / no gauge
        column / non-numeric or NaN values / non-monotonic time / sample rate other
        than ``expected_rate_Hz`` within ``rate_tol`` (relative).
    """
    path = Path(path)
    if not path.is_file():
        raise MeasuredFileError(f"measured gauge file {path} does not exist")
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise MeasuredFileError(f"{path}: cannot read the file as text: {exc}") from None
    lines = [ln for ln in text.splitlines() if ln.strip() and not ln.startswith("#")]
    if not lines:
        raise MeasuredFileError(
            f"{path}: empty file (expected a header '{time_column},gauge_1,...')"
        )
    header = [h.strip() for h in lines[0].split(",")]
    if time_column not in header:
        raise MeasuredFileError(
            f"{path}: no '{time_column}' column in header {header}; the file needs a time "
            f"column in seconds and one column per gauge"
        )
    gauge_cols = [h for h in header if h != time_column]
    if not gauge_cols:
        raise MeasuredFileError(f"{path}: no gauge column beside '{time_column}'")
    if len(set(header)) != len(header) or "" in header:
        raise MeasuredFileError(f"{path}: empty or duplicate column names in {header}")
    rows = [ln for ln in lines[1:] if ln.strip()]
    if len(rows) < min_samples:
        raise MeasuredFileError(f"{path}: only {len(rows)} samples (need >= {min_samples})")
    try:
        data = np.loadtxt(rows, delimiter=",", ndmin=2, dtype=float)
    except ValueError as exc:
        raise MeasuredFileError(f"{path}: non-numeric or missing value ({exc})") from None
    if data.shape[0] < min_samples:
        raise MeasuredFileError(f"{path}: only {data.shape[0]} samples (need >= {min_samples})")
    if data.shape[1] != len(header):
        raise MeasuredFileError(
            f"{path}: rows have {data.shape[1]} values but the header has {len(header)} columns"
        )
    bad = ~np.isfinite(data)
    if bad.any():
        row, col = np.argwhere(bad)[0]
        raise MeasuredFileError(
            f"{path}: NaN or infinite value in column '{header[col]}' at data row {row + 1}"
        )
    t = data[:, header.index(time_column)]
    dt = np.diff(t)
    if np.any(dt <= 0):
        i = int(np.flatnonzero(dt <= 0)[0])
        raise MeasuredFileError(
            f"{path}: time is not strictly increasing at data row {i + 2} "
            f"({t[i]!r} s then {t[i + 1]!r} s)"
        )
    rate = 1.0 / float(np.median(dt))
    if abs(rate - expected_rate_Hz) > rate_tol * expected_rate_Hz:
        raise MeasuredFileError(
            f"{path}: sample rate {rate:.6g} Hz, expected {expected_rate_Hz:.6g} Hz "
            f"(within {100 * rate_tol:g} %)"
        )
    if np.max(np.abs(dt - 1.0 / rate)) > 0.5 / rate:
        raise MeasuredFileError(f"{path}: irregular sampling (a gap or jitter > half a sample)")
    gauges = {c: data[:, header.index(c)] for c in gauge_cols}
    return GaugeRecord(t, gauges, rate, str(path))


def peak_to_peak(x: np.ndarray) -> float:
    return float(np.max(x) - np.min(x))


def turn_peak_to_peak(
    time_s: np.ndarray, x: np.ndarray, turn_period_s: float | None = None
) -> float:
    """Peak-to-peak over one gear turn: median over the whole turns in the record.

    Without ``turn_period_s`` (or when the record is shorter than a turn) the
    peak-to-peak of the whole record.
    """
    if turn_period_s is None or time_s[-1] - time_s[0] < turn_period_s:
        return peak_to_peak(x)
    n = int((time_s[-1] - time_s[0]) // turn_period_s)
    edges = np.searchsorted(time_s, time_s[0] + turn_period_s * np.arange(n + 1))
    return float(
        np.median([peak_to_peak(x[a:b]) for a, b in zip(edges[:-1], edges[1:], strict=True)])
    )


def measured_kv(
    speed: GaugeRecord,
    reference: GaugeRecord,
    turn_period_speed_s: float | None = None,
    turn_period_reference_s: float | None = None,
) -> dict[str, float]:
    """K_V per gauge (and their mean under ``"mean"``) = pp at speed / pp at reference."""
    common = [c for c in speed.gauges if c in reference.gauges]
    if not common:
        raise MeasuredFileError(
            f"no gauge column common to {speed.path} {list(speed.gauges)} and "
            f"{reference.path} {list(reference.gauges)}"
        )
    out = {}
    for c in common:
        pp_s = turn_peak_to_peak(speed.time_s, speed.gauges[c], turn_period_speed_s)
        pp_r = turn_peak_to_peak(reference.time_s, reference.gauges[c], turn_period_reference_s)
        if pp_r <= 0:
            raise MeasuredFileError(f"{reference.path}: gauge '{c}' is constant (pp = 0)")
        out[c] = pp_s / pp_r
    out["mean"] = float(np.mean([out[c] for c in common]))
    return out


@dataclass
class DynamicGauge:
    gear_angle_deg: np.ndarray
    static_microstrain: np.ndarray
    dynamic_microstrain: np.ndarray  # at the passage with the largest peak-to-peak
    pp_static: float
    pp_dynamic_max: float
    pp_dynamic_median: float

    @property
    def kv_gauge(self) -> float:
        return self.pp_dynamic_max / self.pp_static


def dynamic_gauge_signal(
    gear_angle_deg: np.ndarray,
    gauge_microstrain: np.ndarray,
    time_s: np.ndarray,
    mesh_force_N: np.ndarray,
    static_mesh_force_N: float,
    mesh_frequency_Hz: float,
    n_teeth: int,
    skip_s: float = 0.0,
    max_passages: int = 200,
) -> DynamicGauge:
    """Scale the FE gauge signal by the dynamic / static mesh force along the passage.

    Every whole mesh period after ``skip_s`` is tried as the start of the gauge
    tooth's turn (the steady-state force history is extended periodically when the
    record is shorter than one turn); the passage with the largest peak-to-peak is
    returned, and the median over passages is reported beside it.
    """
    theta = np.asarray(gear_angle_deg, float)
    g = np.asarray(gauge_microstrain, float)
    g_far = float(np.median(g))
    t = np.asarray(time_s, float)
    f = np.asarray(mesh_force_N, float)
    period = 1.0 / mesh_frequency_Hz
    sel = t >= skip_s
    t, f = t[sel], f[sel]
    n_per = int((t[-1] - t[0]) // period)
    if n_per < 1:
        raise ValueError("steady-state record after the transient is shorter than a mesh period")
    # first whole mesh period after the skip (rigid rotation: phase = f_mesh * t)
    t0 = np.ceil(t[0] / period) * period
    n_per = int((t[-1] - t0) // period)
    if n_per < 1:
        raise ValueError("steady-state record holds no whole mesh period after the transient")
    rec = n_per * period
    turn = n_teeth * period
    pps, best = [], None
    for k in range(min(n_per, max_passages)):
        start = t0 + k * period
        tt = start + (theta / 360.0) * turn  # theta = 0 at mesh phase 0
        tt = t0 + (tt - t0) % rec  # periodic extension of the steady state
        ratio = np.interp(tt, t, f) / static_mesh_force_N
        gd = g_far + (g - g_far) * ratio
        pp = peak_to_peak(gd)
        pps.append(pp)
        if best is None or pp > best[0]:
            best = (pp, gd)
    return DynamicGauge(theta, g, best[1], peak_to_peak(g), float(best[0]), float(np.median(pps)))
