"""Tip-relief calibration: the v_max giving the target secant midrange stiffness.

The relief changes only the initial gaps, not the compliance, so every v_max of
the sweep reuses the same condensed model (``compliance.npz``).
"""

from __future__ import annotations

import io

import numpy as np

from fem.store import load_model
from fem.sweep import phases, run_positions, stiffness_stats
from pipeline.atomic import savefig, write_json, write_text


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


def calibrate(fem, pair_path, model_path, out_csv, out_json, out_png, make_pair, make_settings):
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
    buf = io.StringIO()
    buf.write(
        "v_max_um,k_midrange_MN_per_m,k_min_MN_per_m,k_max_MN_per_m,k_mean_MN_per_m,lste_pp_um\n"
    )
    for x, r in zip(v, rows, strict=True):
        buf.write(
            f"{x:.6g},{r['k_midrange_MN_per_m']:.6f},{r['k_min_MN_per_m']:.6f},"
            f"{r['k_max_MN_per_m']:.6f},{r['k_mean_MN_per_m']:.6f},{r['lste_pp_um']:.6f}\n"
        )
    write_text(out_csv, buf.getvalue())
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
    write_json(out_json, result)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(v, k, "o-", label="FE secant midrange")
    ax.axhline(target, color="k", ls="--", lw=1, label=f"target {target} MN/m")
    ax.plot(
        [v_star],
        [check["k_midrange_MN_per_m"]],
        "r*",
        ms=12,
        label=f"v_max = {v_star:.1f} um ({rel * 100:+.2f} %)",
    )
    ax.set_xlabel("tip relief v_max (um)")
    ax.set_ylabel("midrange secant stiffness (MN/m)")
    ax.set_title(f"Tip-relief calibration at {fem['nominal_torque_Nm']:g} N m")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    savefig(fig, out_png, dpi=fem["figures"]["dpi"])
    plt.close(fig)
    return result
