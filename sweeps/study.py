"""One run of the unknowns study: the FE body of its bore and gauge, then its outputs.

The FE job (``python -m sweeps study-fe``) builds the geometry and condenses the FE
body (``geometry build``, ``fem condense``) into ``results/unknowns/fe/{fe_id}/``; every
point with the same body keys reads it (:func:`sweeps.unknowns.changes_body`). The tip
reliefs, the backlash and the tooth deviations move the flanks by micrometres and change
only the unloaded gaps of the contact problem, so a point re-solves the contact with
its own gaps on its body's condensed compliance, as the turn tables of manufactured
gears do (:mod:`fem.turn`). The point job (``python -m sweeps study-point``) runs in one
process, on the stages' own functions:

- the LTCA sweep of the point's pair on the body (``fem sweep``), its mesh table and
  gauge signal over a gear turn;
- a steady run at each ``dynamics.steady.mesh_frequencies_Hz`` (K_V of the mesh force)
  and the gauges on its time history (K_V of the predicted gauge signal, the static
  gauge peak-to-peak), as ``dynamics steady`` and ``report gauges``;
- the steady-state K_V curve over the survey range by harmonic balance
  (``dynamics periodic``), whose largest in-contact value is the survey's strongest peak
  (the ramped survey's peak differs by < 0.1 % in K_V and 0.3 % in frequency at the
  default, README), refined on a finer grid beside it; the curve is kept for the
  prediction bands;
- the natural frequencies of ``analysis.uncertainty.modes`` at the FE midrange stiffness
  (``dynamics modal-table``);
- with tooth deviations (:func:`sweeps.unknowns.deviation_sets`): per realization the
  loaded mesh table over the hunting period (``fem turn``) and a steady run on it over
  ``dynamics.band.record_turns`` turns (``dynamics steady-turn``); their mean mesh-force
  K_V is ``kv_mesh_dev_{f}Hz`` (a mean rather than the band's median: it moves smoothly
  with the unknowns, which the surrogate needs).

One process instead of one per stage saves the start-up of each (imports, the numba
cache: 2-5 s each). Every output is a plain number in ``point.json``.
"""

from __future__ import annotations

import math
import time
from pathlib import Path
from typing import Any

import numpy as np

from formats import gauges as gauges_file
from formats import ltca as ltca_file
from formats.labels import number
from sweeps.point import StageError, _run
from sweeps.unknowns import deviation_sets


def output_unit(name: str) -> str:
    """Unit of an output (``-`` for a K_V)."""
    if name.endswith("_Hz"):
        return "Hz"
    if name.endswith("microstrain"):
        return "microstrain"
    return "-"


def fe_files(fe_dir: Path) -> dict[str, str]:
    """The files of an FE job that a point reads."""
    return {
        "pair": str(fe_dir / "geometry" / "pair.json"),
        "model": str(fe_dir / "fem" / "compliance.npz"),
    }


def run_fe(config: dict[str, Any], fe_dir: Path, label: str) -> dict[str, str]:
    """The FE job of a study body: geometry and the condensed FE model."""
    import json
    import sys

    g = fe_dir / "geometry"
    files = fe_files(fe_dir)
    geometry = {k: v for k, v in config["geometry"].items() if k != "figure"}
    py = [sys.executable, "-m"]
    geo_p = json.dumps({k: v for k, v in geometry.items() if k != "deviations"}, sort_keys=True)
    _run(py + ["geometry", "build", "--params", geo_p, "--out-dir", str(g)], label)
    fem_p = json.dumps(config["fem"], sort_keys=True)
    _run(py + ["fem", "condense", "--params", fem_p, "--pair", files["pair"],
               "--out", files["model"]], label)  # fmt: skip
    for name, path in files.items():
        if not Path(path).is_file():
            raise StageError(f"{label}: the FE job wrote no {name} file {path}")
    return files


def _timed(timings: dict[str, float], name: str, t0: float) -> float:
    t = time.perf_counter()
    timings[name] = round(timings.get(name, 0.0) + t - t0, 3)
    return t


def _point_fe(config: dict[str, Any], fe: dict[str, str], d: Path, timings: dict):
    """The point's pair and its LTCA on the body: (pair, model, pair.json, table, gauges)."""
    from fem.gears import FemSettings
    from fem.store import load_model
    from fem.sweep import gauge_signal, ltca_table, phases, run_positions
    from formats import pair as pair_file
    from geometry.gear import build_pair, pair_summary, strip_figure
    from pipeline.atomic import write_text

    t = time.perf_counter()
    pair = build_pair(strip_figure(config["geometry"]))
    pair_json = d / "pair.json"
    pair_file.write(pair_json, pair_summary(pair))
    fem = config["fem"]
    model = load_model(fe["model"], pair, FemSettings.from_config(fem))
    torque = float(config["dynamics"]["torque_Nm"])
    t = _timed(timings, "setup_s", t)
    res = run_positions(model, torque, phases(int(fem["positions_per_period"])),
                        fem["contact"]["tangent_rel_step"], progress=False)  # fmt: skip
    table = d / ltca_file.name(torque)
    write_text(table, ltca_table(res, pair.b.base_radius_m))
    gauges = d / gauges_file.name(torque)
    ang, sig = gauge_signal(res, pair.a.teeth, int(fem["gauges"]["count"]))
    gauges_file.write(gauges, ang, sig * 1e6)
    _timed(timings, "ltca_s", t)
    return pair, model, str(pair_json), str(table), str(gauges)


def _steady_outputs(config, pair_json, table, gauges, d: Path, timings: dict) -> dict[str, float]:
    """K_V of the mesh force and of the gauges at every steady speed; gauge peak-to-peak."""
    from dynamics.runs import steady, steady_summary, write_h5
    from report.gauges import compare_gauges

    dyn, rig = config["dynamics"], config["dynamics"]["rig_file"]
    out: dict[str, float] = {}
    for f in dyn["steady"]["mesh_frequencies_Hz"]:
        t = time.perf_counter()
        fl = number(f)
        res = steady(dyn, table, None, pair_json, rig, float(f), progress=False)
        out[f"kv_mesh_{fl}Hz"] = float(steady_summary(res)["kv"])
        h5 = d / f"steady_{fl}Hz.h5"
        write_h5(h5, res)
        t = _timed(timings, "steady_s", t)
        teeth = pair_file_teeth(pair_json)
        c = compare_gauges(gauges, str(h5), teeth, config["analysis"]["gauges"])
        out[f"kv_gauge_{fl}Hz"] = float(c.summary["dynamic"]["kv_gauge_predicted"])
        out["gauge_pp_microstrain"] = float(c.summary["static"]["fe_pp_microstrain"])
        h5.unlink()  # 100 kHz history: not kept for every point of the study
        _timed(timings, "gauges_s", t)
    return out


def pair_file_teeth(pair_json: str) -> int:
    """Teeth of gear a (the gauge gear) of a pair.json."""
    from formats.pair import teeth_a

    return teeth_a(pair_json)


def _deviation_outputs(config, pair, model, pair_json, d: Path, timings: dict) -> dict:
    """Mean mesh-force K_V over the study's manufactured pairs at every steady speed."""
    from dynamics.runs import steady, steady_summary
    from dynamics.turn import hunting_periods
    from fem.turn import turn_table
    from formats import turn_law
    from geometry.deviations import realize

    sets = deviation_sets(config)
    if not sets:
        return {}
    fem, dyn = config["fem"], config["dynamics"]
    torque, n_pos = float(dyn["torque_Nm"]), int(fem["positions_per_period"])
    turn_law.check_size(pair.a.teeth, pair.b.teeth, n_pos)
    n_periods = hunting_periods(pair_json)
    kv: dict[str, list[float]] = {}
    for devset, k in sets:
        t = time.perf_counter()
        devs = realize(pair, config["geometry"]["deviations"], devset, k)
        cols = turn_table(model, devs, torque, n_pos, fem["contact"]["tangent_rel_step"],
                          progress=False)  # fmt: skip
        path = d / turn_law.name(torque, k)
        turn_law.write(path, cols)
        t = _timed(timings, "turn_table_s", t)
        for f in dyn["steady"]["mesh_frequencies_Hz"]:
            sd = dict(dyn["steady"])
            turns = int(dyn["band"]["record_turns"])
            sd["record_s"] = max(float(sd["record_s"]), (turns + 0.01) * n_periods / float(f))
            res = steady({**dyn, "steady": sd}, None, None, pair_json, dyn["rig_file"],
                         float(f), progress=False, turn_table=str(path))  # fmt: skip
            kv.setdefault(f"kv_mesh_dev_{number(f)}Hz", []).append(float(steady_summary(res)["kv"]))
        path.unlink()  # 0.3 MB per realization: not kept for every point
        _timed(timings, "turn_steady_s", t)
    return {name: float(np.mean(v)) for name, v in kv.items()}


#: Steps of the harmonic-balance curve the peak is refined to (a peak frequency on the
#: curve's grid would move in steps, which the surrogate cannot follow).
PEAK_REFINEMENT = 10


def _refined_peak(dyn: dict, curve: dict, table: str, pair_json: str) -> tuple[float, float]:
    """K_V and mesh frequency of the strongest in-contact peak of ``curve``, refined by
    harmonic balance on a ``PEAK_REFINEMENT`` times finer grid over the steps beside it."""
    from dynamics.runs import periodic_kv

    f = curve["mesh_frequency_Hz"]
    i = int(np.argmax(np.where(curve["contact_kept"] > 0, curve["kv"], -np.inf)))
    step = float(dyn["periodic"]["resolution_Hz"])
    sv = dict(dyn["survey"])
    sv["mesh_frequency_start_Hz"] = float(f[max(i - 1, 0)])
    sv["mesh_frequency_end_Hz"] = float(f[min(i + 1, len(f) - 1)])
    per = {**dyn["periodic"], "resolution_Hz": step / PEAK_REFINEMENT}
    fine = periodic_kv({**dyn, "survey": sv, "periodic": per}, table, pair_json,
                       dyn["rig_file"], False, "linear")  # fmt: skip
    kept = np.where(fine["contact_kept"] > 0, fine["kv"], -np.inf)
    if not np.isfinite(kept).any():
        return float(curve["kv"][i]), float(f[i])
    j = int(np.argmax(kept))
    return float(fine["kv"][j]), float(fine["mesh_frequency_Hz"][j])


def run_outputs(
    config: dict[str, Any], fe: dict[str, str], out_dir: Path, label: str
) -> dict[str, Any]:
    """The outputs of one study point from its FE body's files ``fe`` (module doc)."""
    from dynamics.modal import fe_cases, modal_analysis
    from dynamics.rig import load_checked_rig
    from dynamics.runs import periodic_kv

    d = Path(out_dir)
    d.mkdir(parents=True, exist_ok=True)
    timings: dict[str, float] = {}
    dyn = config["dynamics"]
    pair, model, pair_json, table, gauges = _point_fe(config, fe, d, timings)
    out = _steady_outputs(config, pair_json, table, gauges, d, timings)
    t = time.perf_counter()
    curve = periodic_kv(dyn, table, pair_json, dyn["rig_file"], False, "linear")
    out["peak_kv"], out["peak_frequency_Hz"] = _refined_peak(dyn, curve, table, pair_json)
    t = _timed(timings, "periodic_s", t)
    mid = [c for c in fe_cases([table]) if c.name.endswith("_midrange")][0]
    freqs = modal_analysis(load_checked_rig(dyn["rig_file"]), mid.k_mesh_N_per_m).frequencies_hz
    for m in config["analysis"]["uncertainty"]["modes"]:
        out[f"mode_{m}_Hz"] = float(freqs[m - 1])
    _timed(timings, "modal_s", t)
    out.update(_deviation_outputs(config, pair, model, pair_json, d, timings))
    for key, value in out.items():
        if not math.isfinite(value):
            raise StageError(f"{label}: output {key} = {value!r} is not finite")
    return {
        "outputs": out,
        "curve": {
            "mesh_frequency_Hz": curve["mesh_frequency_Hz"].tolist(),
            "kv": curve["kv"].tolist(),
        },
        "timings_s": timings,
    }
