"""Tip-relief calibration: the v_max giving the target secant midrange stiffness.

The relief changes only the initial gaps, not the compliance, so every v_max of
the sweep reuses the same condensed model (``compliance.npz``).
"""

from __future__ import annotations

import numpy as np

from fem.store import load_model
from fem.sweep import phases, run_positions, stiffness_stats
from formats import calibration as calibration_file


def midrange_for(fem, pair_path, model_path, v_max_um, make_pair, make_settings) -> dict:
    pair = make_pair(pair_path, v_max_um)
    model = load_model(model_path, pair, make_settings(fem))
    xis = phases(fem["calibration"]["positions_per_period"])
    res = run_positions(
        model, fem["nominal_torque_Nm"], xis, fem["contact"]["tangent_rel_step"], progress=False
    )
    return stiffness_stats(res, pair.b.base_radius_m)


def interpolate_target(v: np.ndarray, k: np.ndarray, target: float) -> float:
    """v_max where the (piecewise linear) k(v_max) curve first crosses ``target``."""
    d = k - target
    for i in range(len(v) - 1):
        if d[i] == 0:
            return float(v[i])
        if d[i] * d[i + 1] < 0:
            return float(v[i] + (v[i + 1] - v[i]) * d[i] / (d[i] - d[i + 1]))
    raise ValueError(
        f"target midrange stiffness {target} MN/m is outside the swept range "
        f"{k.min():.2f}..{k.max():.2f} MN/m: extend fem.calibration.v_max_um"
    )


def calibrate(fem, pair_path, model_path, out_csv, out_json, make_pair, make_settings) -> dict:
    """Sweep ``fem.calibration.v_max_um``, write the curve (CSV) and the interpolated v_max (JSON).

    The figure of the curve is :func:`fem.figures.calibration_figure`, its own job.
    """
    cal = fem["calibration"]
    target = cal["target_k_midrange_MN_per_m"]
    if target is None:
        from pipeline.config import ConfigError

        raise ConfigError(
            "config key fem.calibration.target_k_midrange_MN_per_m = None: the calibration is "
            "off; set a target stiffness in MN/m to run it"
        )
    v = np.array(sorted(cal["v_max_um"]), float)
    rows = [midrange_for(fem, pair_path, model_path, x, make_pair, make_settings) for x in v]
    k = np.array([r["k_midrange_MN_per_m"] for r in rows])
    calibration_file.write_curve(out_csv, v, rows)
    v_star = interpolate_target(v, k, target)
    check = midrange_for(fem, pair_path, model_path, v_star, make_pair, make_settings)
    rel = check["k_midrange_MN_per_m"] / target - 1
    result = {
        "v_max_um": round(v_star, 3),
        "target_k_midrange_MN_per_m": target,
        "k_midrange_at_v_max_MN_per_m": check["k_midrange_MN_per_m"],
        "relative_difference": rel,
        "within_5_percent": bool(abs(rel) < 0.05),
        "torque_Nm": fem["nominal_torque_Nm"],
        "note": "set geometry.gear_a/gear_b.relief.v_max_um to v_max_um",
    }
    calibration_file.write_result(out_json, result)
    return result
