"""summary.json of the fem stage (its format: :mod:`formats.fem_summary`)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from fem.table import stiffness_stats, with_table
from formats import gauges as gauges_file
from formats.labels import number
from pipeline.cli import load_npz


def make_summary(
    fem: dict,
    pair,
    ltca: list[str],
    gauges: list[str],
    model_path: str,
    calibration: str | None = None,
    unloaded_te: str | None = None,
    tables: list[str] | None = None,
) -> dict:
    """The summary; with ``tables`` (ltca_{T}Nm.csv, same order as ``ltca``) every tabulated
    quantity comes from the table the dynamics reads (:func:`fem.table.with_table`)."""
    rb = pair.b.base_radius_m
    out = {"torques": {}}
    results = [
        load_npz(lp) if tables is None else with_table(load_npz(lp), tp, rb)
        for lp, tp in zip(ltca, tables or ltca, strict=True)
    ]
    for res, gp in zip(results, gauges, strict=True):
        label = number(res["torque_Nm"])
        st = stiffness_stats(res, rb)
        g = gauges_file.read(gp)
        cols = gauges_file.gauge_columns(g)
        pp = [float(np.max(g[c]) - np.min(g[c])) for c in cols]
        st["gauge_pp_microstrain"] = float(np.mean(pp))
        st["gauge_pp_each_microstrain"] = pp
        st["gauge_max_microstrain"] = float(np.max(g[cols[0]]))
        st["gauge_min_microstrain"] = float(np.min(g[cols[0]]))
        st["max_contact_pressure_MPa"] = float(np.max(res["pmax"]) / 1e6)
        st["sweep_wall_s"] = float(res["wall_s"]) if "wall_s" in res else None
        out["torques"][label] = st
    gm = fem["gauges"]
    nominal = number(fem["nominal_torque_Nm"])
    target = fem["calibration"]["target_k_midrange_MN_per_m"]  # None: no calibration
    meas = {
        "torque_Nm": fem["nominal_torque_Nm"],
        "gauge_pp_microstrain": gm["measured_pp_microstrain"],
        "published_fe_gauge_pp_microstrain": gm["published_fe_pp_microstrain"],
        "k_midrange_MN_per_m_published": target,
    }
    if nominal in out["torques"]:
        t = out["torques"][nominal]
        meas["gauge_pp_relative_difference"] = (
            t["gauge_pp_microstrain"] / gm["measured_pp_microstrain"] - 1
        )
        if target is not None:
            meas["k_midrange_relative_difference"] = t["k_midrange_MN_per_m"] / target - 1
    out["measured"] = meas
    z = load_npz(model_path)
    meta = json.loads(str(z["meta"]))
    out["model"] = {
        "timings": meta["timings"],
        "quality": meta.get("quality", {}),
        "v_max_um": pair.a.relief.v_max_m * 1e6,
        "friction_coef": fem["contact"]["friction_coef"],
        "analysis": fem["analysis"],
        "body": fem["body"],
    }
    if unloaded_te:
        geo = np.genfromtxt(unloaded_te, delimiter=",", names=True)
        z0 = results[0]
        e0_geo = np.interp(z0["xi"], geo["mesh_phase"], geo["e0_um"], period=1.0)
        out["unloaded_te_check"] = {
            "max_abs_difference_um": float(np.max(np.abs(z0["e0"] * 1e6 - e0_geo))),
            "note": "FE e0 (M -> 0, contact-grid points) vs the geometry stage's kinematic e0",
        }
    if calibration:
        out["calibration"] = json.loads(Path(calibration).read_text())
    return out
