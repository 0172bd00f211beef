"""Poincare maps: (transmission error, its rate) once per mesh period (docs/model.md, 5)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.interpolate import CubicSpline

from dynamics.kv import mesh_phase


@dataclass
class PoincareMap:
    time_s: np.ndarray
    te_um: np.ndarray
    te_rate_um_per_s: np.ndarray
    te_span_um: float = 1.0  # peak-to-peak of the TE over the sampled part of the run
    rate_span_um_per_s: float = 1.0  # peak-to-peak of the TE rate there


def poincare_section(
    time_s: np.ndarray,
    mesh_frequency_Hz: np.ndarray,
    te_um: np.ndarray,
    skip_s: float = 0.0,
    phase_offset: float = 0.0,
) -> PoincareMap:
    """Sample TE and its rate at every whole mesh period after ``skip_s``.

    The sampling instants are where the integrated mesh phase crosses an integer
    (+ ``phase_offset``); TE and rate there come from a cubic spline through the
    samples, so the stroboscopic points do not depend on the output step.
    """
    t = np.asarray(time_s, float)
    if np.any(np.diff(t) <= 0):
        raise ValueError("time_s must increase strictly")
    if skip_s >= t[-1]:
        raise ValueError(f"transient skip {skip_s} s is longer than the run ({t[-1]} s)")
    phase = mesh_phase(t, np.broadcast_to(np.asarray(mesh_frequency_Hz, float), t.shape))
    k0 = np.ceil(np.interp(skip_s, t, phase) - phase_offset)
    k = np.arange(k0, np.floor(phase[-1] - phase_offset) + 1) + phase_offset
    ts = np.interp(k, phase, t)
    spline = CubicSpline(t, np.asarray(te_um, float))
    after = t >= skip_s
    span = float(np.ptp(np.asarray(te_um)[after]))
    rate_span = float(np.ptp(spline(t[after], 1)))
    return PoincareMap(ts, spline(ts), spline(ts, 1), span, rate_span)


def distinct_points(pmap: PoincareMap, rel_tol: float = 1e-3) -> int:
    """Number of distinct points of a map (1 for a period-1 orbit, 2 for period-2, ...).

    Points whose TE and rate differ by less than ``rel_tol`` times the peak-to-peak of
    the TE (and of its rate) over the run are counted as one point (greedy clustering).
    """
    pts = np.column_stack([pmap.te_um, pmap.te_rate_um_per_s])
    if len(pts) == 0:
        return 0
    scale = np.array([max(pmap.te_span_um, 1e-300), max(pmap.rate_span_um_per_s, 1e-300)])
    q = pts / scale
    centres: list[np.ndarray] = []
    for p in q:
        if not any(np.all(np.abs(p - c) <= rel_tol) for c in centres):
            centres.append(p)
            if len(centres) > 1000:  # a cloud (quasi-periodic or chaotic): stop counting
                break
    return len(centres)


@dataclass
class RunSection:
    """The Poincare map of one steady run and what the report says about it."""

    pmap: PoincareMap
    n_distinct: int
    mesh_frequency_Hz: float
    title: str
    summary: dict


def run_section(
    path: str, distinct_tol: float, skip_fraction: float, label: str = ""
) -> RunSection:
    """The map of the steady run ``path`` after ``skip_fraction`` of it, its distinct points."""
    from formats import history as history_file

    run = history_file.read(path, ("time_s", "mesh_frequency_Hz", "dte_um"))
    t = run.time_s
    skip = t[0] + skip_fraction * (t[-1] - t[0])
    pm = poincare_section(t, run.mesh_frequency_Hz, run.dte_um, skip_s=skip)
    n = distinct_points(pm, distinct_tol)
    f = float(np.mean(run.mesh_frequency_Hz))
    kind = "a cloud (>1000)" if n > 1000 else f"{n} distinct point(s)"
    title = (
        f"Poincare map, {run.attrs.get('mesh_model', '')} mesh, {f:.1f} Hz, "
        f"mesh damping {run.attrs.get('mesh_damping_ratio')}, {label}\n"
        f"{len(pm.time_s)} mesh periods after the transient: {kind}"
    )
    summary = {
        "mesh_frequency_Hz": f,
        "mesh_damping_ratio": run.attrs.get("mesh_damping_ratio"),
        "initial_offset_um": run.attrs.get("initial_offset_um"),
        "mesh_model": run.attrs.get("mesh_model"),
        "n_periods": len(pm.time_s),
        "n_distinct": n,
        "te_spread_um": float(np.ptp(pm.te_um)) if len(pm.te_um) else 0.0,
        "te_span_um": pm.te_span_um,
    }
    return RunSection(pm, n, f, title, summary)
