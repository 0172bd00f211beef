"""The steady runs behind the Poincare maps: their mesh frequency and dynamics section.

A Poincare run is a steady run (:func:`dynamics.runs.steady`, through the ``steady``
command) with the ``analysis.poincare`` settings in place of the steady run's: the mesh
model, the test-mesh damping of the map, the tolerance, the transient and record lengths,
and a sample rate that puts the once-per-period samples on the output grid. The map
itself is drawn by the report stage (``python -m report poincare``, :mod:`report.poincare`).
"""

from __future__ import annotations

from typing import Any


def mesh_frequency(frequency: str, kv_path: str | None, poincare: dict[str, Any]) -> float:
    """The run's mesh frequency (Hz): ``frequency``, or for ``"peak"`` the strongest K_V peak.

    ``kv_path``: the survey's K_V table (``kv_linear.csv``, needed for ``"peak"``), searched
    between ``poincare["peak_search_min_Hz"]`` and ``poincare["peak_search_max_Hz"]``.
    """
    if frequency != "peak":
        return float(frequency)
    from dynamics.kv import peak_frequency
    from formats import kv as kv_file

    return peak_frequency(
        kv_file.read(kv_path), poincare["peak_search_min_Hz"], poincare["peak_search_max_Hz"]
    )


def run_params(
    dynamics: dict[str, Any], poincare: dict[str, Any], zeta: float, f_Hz: float
) -> dict[str, Any]:
    """The dynamics section of a Poincare run: the steady run's, with the Poincare settings.

    The sample rate is ``samples_per_period`` x the mesh frequency so that the
    once-per-period samples fall on the output grid (no interpolation error in the map).
    """
    dyn = dict(dynamics, steady=dict(dynamics["steady"]))
    dyn["mesh_damping_ratio"] = float(zeta)
    dyn["mesh_model"] = poincare["mesh_model"]
    dyn["steady"]["sample_rate_Hz"] = poincare["samples_per_period"] * f_Hz
    dyn["steady"]["rtol"] = poincare["rtol"]
    for key in ("transient_s", "record_s"):
        if poincare[key] is not None:
            dyn["steady"][key] = poincare[key]
    return dyn
