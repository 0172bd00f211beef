"""Command line of the fem stage: ``python -m fem <subcommand> --params JSON ...``."""

from __future__ import annotations

import argparse
import copy
import json
import sys
import time

import numpy as np

from pipeline.cli import add_params_argument, check_arg, check_chunk
from pipeline.cli import parse_params as cli_params
from pipeline.params import parse

#: Config keys each subcommand reads; the rules pass exactly these (pipeline/params.py).
PARAMS = {
    "condense": {"run": "cmd_condense", "keys": ["@fem.cli:settings"]},
    "sweep": {
        "run": "cmd_sweep",
        "keys": ["@fem.cli:settings", "fem.positions_per_period", "fem.contact.tangent_rel_step"],
    },
    "gather": {"run": "cmd_gather", "keys": []},
    "turn": {
        "run": "cmd_turn",
        "keys": ["@fem.cli:settings", "fem.positions_per_period", "fem.contact.tangent_rel_step"],
    },
    "gauges": {"run": "cmd_gauges", "keys": ["fem.gauges.count"]},
    "force-approach": {
        "run": "cmd_force_approach",
        "keys": [
            "@fem.cli:settings",
            "fem.force_approach",
            "fem.nominal_torque_Nm",
            "fem.positions_per_period",
        ],
    },
    "summary": {
        "run": "cmd_summary",
        "keys": [
            "fem.analysis",
            "fem.body",
            "fem.calibration.target_k_midrange_MN_per_m",
            "fem.contact.friction_coef",
            "fem.gauges.measured_pp_microstrain",
            "fem.gauges.published_fe_pp_microstrain",
            "fem.nominal_torque_Nm",
        ],
    },
    "calibrate": {
        "run": "cmd_calibrate",
        "keys": [
            "@fem.cli:settings",
            "fem.calibration",
            "fem.contact.tangent_rel_step",
            "fem.nominal_torque_Nm",
        ],
    },
    "calibration-figure": {"run": "cmd_calibration_figure", "keys": ["fem.figures.dpi"]},
    "figures": {
        "run": "cmd_figures",
        "keys": [
            "fem.calibration.target_k_midrange_MN_per_m",
            "fem.figures",
            "fem.gauges.measured_pp_microstrain",
            "fem.nominal_torque_Nm",
        ],
    },
    # the analytic preview (by hand, --geometry/--config sections go on the schema defaults)
    "preview": {
        "run": "cmd_preview",
        "keys": ["fem.material", "fem.analysis", "fem.nominal_torque_Nm"],
    },
    # not a subcommand: the FE settings every solve reads (FemSettings.from_config)
    "settings": {
        "run": None,
        "keys": [
            "fem.analysis",
            "fem.body",
            "fem.solver",
            "fem.material",
            "fem.mesh",
            "fem.contact.grid_ratio",
            "fem.contact.friction_coef",
            "fem.contact.window_um",
            "fem.gauges.tangent_angle_deg",
            "fem.gauges.length_mm",
        ],
    },
}


def parse_params(text: str | None, section: str, command: str = "") -> dict:
    """``--params`` of one subcommand: exactly the keys it declares in PARAMS."""
    return parse(text, f"fem.cli:{command}", section)


def _pair(path: str, v_max_um: float | None = None):
    from geometry.gear import pair_from_params
    from pipeline.cli import InputFileError
    from pipeline.config import parse_json, read_text

    doc = parse_json(read_text(path, "geometry pair file (--pair)"), str(path))
    if not isinstance(doc, dict) or not isinstance(doc.get("params"), dict):
        raise InputFileError(f"{path}: not a geometry pair.json (no 'params' mapping)")
    params = copy.deepcopy(doc["params"])
    if v_max_um is not None:
        for g in ("gear_a", "gear_b"):
            params[g]["relief"]["v_max_um"] = float(v_max_um)
    return pair_from_params(params)


def _settings(fem: dict):
    from fem.gears import FemSettings

    return FemSettings.from_config(fem)


def _npz_save(path: str, data: dict) -> None:
    from pipeline.atomic import atomic_path

    with atomic_path(path) as tmp:
        with open(tmp, "wb") as fh:
            np.savez(fh, **data)


def _load_npz(path: str) -> dict:
    from pipeline.cli import load_npz  # a truncated file: a message naming it, not a traceback

    return load_npz(path)


def cmd_condense(a) -> None:
    from fem.checks import check_against_geometry
    from fem.gears import build_model
    from fem.store import save_model

    fem = parse_params(a.params, "fem", "condense")
    pair = _pair(a.pair)
    check_against_geometry(fem, pair)
    model = build_model(pair, _settings(fem))
    save_model(model, a.out)
    print(json.dumps(model.timings, default=str))


def cmd_sweep(a) -> None:
    from fem.store import load_model
    from fem.sweep import chunk_phases, run_positions

    fem = parse_params(a.params, "fem", "sweep")
    # The arguments a rule fills from the config pass the config's rules too.
    check_arg(a.torque, "fem.torques_Nm", "--torque")
    check_chunk(a.chunk, a.chunks)
    pair = _pair(a.pair)
    model = load_model(a.model, pair, _settings(fem))
    xis = chunk_phases(fem["positions_per_period"], a.chunks, a.chunk)
    t0 = time.perf_counter()
    res = run_positions(model, a.torque, xis, fem["contact"]["tangent_rel_step"])
    res["wall_s"] = np.array(time.perf_counter() - t0)
    _npz_save(a.out, res)


def cmd_turn(a) -> None:
    from fem.store import load_model
    from fem.turn import turn_tables
    from formats import deviations as deviations_file
    from formats import turn_law

    fem = parse_params(a.params, "fem", "turn")
    check_arg(a.torque, "fem.nominal_torque_Nm", "--torque")
    if len(a.deviations) != len(a.out):
        raise SystemExit(
            f"error: {len(a.deviations)} --deviations files but {len(a.out)} --out files:"
            " give one table per deviation set, in the same order"
        )
    pair = _pair(a.pair)
    turn_law.check_size(pair.a.teeth, pair.b.teeth, fem["positions_per_period"])
    teeth = {"a": pair.a.teeth, "b": pair.b.teeth}
    devs = [deviations_file.read(p, teeth) for p in a.deviations]
    model = load_model(a.model, pair, _settings(fem))
    t0 = time.perf_counter()
    tables = turn_tables(
        model, devs, a.torque, fem["positions_per_period"], fem["contact"]["tangent_rel_step"]
    )
    for out, cols in zip(a.out, tables, strict=True):
        turn_law.write(out, cols)
    print(f"{len(tables)} turn tables in {time.perf_counter() - t0:.2f} s", file=sys.stderr)


def cmd_gather(a) -> None:
    from fem.sweep import ltca_table, merge
    from pipeline.atomic import write_text

    pair = _pair(a.pair)
    res = merge([_load_npz(p) for p in a.chunks])
    write_text(a.out_csv, ltca_table(res, pair.b.base_radius_m))
    _npz_save(a.out_npz, res)


def cmd_gauges(a) -> None:
    from fem.sweep import gauge_signal
    from formats import gauges as gauges_file

    fem = parse_params(a.params, "fem", "gauges")
    pair = _pair(a.pair)
    res = _load_npz(a.ltca)
    ang, sig = gauge_signal(res, pair.a.teeth, fem["gauges"]["count"])
    gauges_file.write(a.out, ang, sig * 1e6)


def cmd_force_approach(a) -> None:
    from fem.store import load_model
    from fem.sweep import force_approach, phases
    from formats import force_approach as force_approach_file

    fem = parse_params(a.params, "fem", "force-approach")
    pair = _pair(a.pair)
    model = load_model(a.model, pair, _settings(fem))
    fa = fem["force_approach"]
    loads = np.linspace(0, fa["max_factor"] * fem["nominal_torque_Nm"], fa["n_loads"])
    rows = force_approach(model, phases(fem["positions_per_period"]), loads)
    force_approach_file.write(a.out, rows)


#: The tables the dynamics reads: the summary and figures take their numbers from them.
TABLE_HELP = "ltca_{torque}Nm.csv, same order as --ltca: the tabulated quantities from it"


def cmd_summary(a) -> None:
    from fem.summary import make_summary
    from formats import fem_summary as fem_summary_file

    fem = parse_params(a.params, "fem", "summary")
    pair = _pair(a.pair)
    summary = make_summary(
        fem, pair, a.ltca, a.gauges, a.model, a.calibration, a.unloaded_te, a.table
    )
    fem_summary_file.write(a.out, summary)


def cmd_calibrate(a) -> None:
    from fem.calibration import calibrate

    fem = parse_params(a.params, "fem", "calibrate")
    calibrate(fem, a.pair, a.model, a.out_csv, a.out_json, _pair, _settings)


def cmd_calibration_figure(a) -> None:
    from fem.figures import calibration_figure

    fem = parse_params(a.params, "fem", "calibration-figure")
    calibration_figure(a.curve, a.result, a.out_png, fem["figures"]["dpi"])


def cmd_figures(a) -> None:
    from fem.figures import all_figures

    fem = parse_params(a.params, "fem", "figures")
    pair = _pair(a.pair)
    all_figures(fem, pair, a.model, a.ltca, a.gauges, a.out_dir, a.reference, a.table)


def cmd_preview(a) -> None:
    from fem.analytic import CONTACT_MODELS, cycle_table, preview, preview_text
    from geometry.gear import pair_from_params
    from pipeline.atomic import write_json, write_text
    from pipeline.config import ConfigError, read_mapping

    if a.config:  # a whole config file: its geometry and fem sections
        from pipeline.params import full_section

        conf = read_mapping(a.config)
        a.params = a.params or json.dumps(full_section("fem", conf.get("fem") or {}))
        a.geometry = a.geometry or json.dumps(conf.get("geometry") or {})
    fem = parse_params(a.params, "fem", "preview")
    pair = _pair(a.pair) if a.pair else pair_from_params(cli_params(a.geometry, "geometry"))
    torque = fem["nominal_torque_Nm"] if a.torque is None else a.torque
    if not torque > 0:
        raise ConfigError(f"--torque = {torque!r} N m is not allowed: must be > 0")
    if a.phases < 2:
        raise ConfigError(f"--phases = {a.phases} is not allowed: must be >= 2")
    if a.contact not in CONTACT_MODELS:
        raise ConfigError(f"--contact = {a.contact!r}: must be one of {CONTACT_MODELS}")
    summary, cyc = preview(pair, fem, float(torque), a.phases, a.contact)
    print(preview_text(summary))
    if a.out_csv:
        write_text(a.out_csv, cycle_table(cyc))
    if a.out_json:
        write_json(a.out_json, summary)


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m fem", description=__doc__)
    sub = p.add_subparsers(dest="cmd", required=True)

    def add(name, func, help_):
        s = sub.add_parser(name, help=help_, description=help_)
        add_params_argument(s, "fem")
        s.add_argument("--pair", required=True, help="results/geometry/pair.json")
        s.set_defaults(func=func)
        return s

    s = add(
        "condense", cmd_condense, "mesh both gears, factorise once, condense on the contact grids"
    )
    s.add_argument("--out", required=True, help="compliance .npz")
    s = add("sweep", cmd_sweep, "LTCA over the roll positions of one chunk at one torque")
    s.add_argument("--model", required=True, help="compliance .npz from 'condense'")
    s.add_argument("--torque", type=float, required=True, help="torque on gear b, N m")
    s.add_argument("--chunk", type=int, default=0, help="chunk index, 0-based")
    s.add_argument("--chunks", type=int, default=1, help="number of position chunks")
    s.add_argument("--out", required=True, help="chunk result .npz")
    s = add("gather", cmd_gather, "merge position chunks of one torque; write ltca_{torque}Nm.csv")
    s.add_argument("--chunks", nargs="+", required=True, help="chunk .npz files")
    s.add_argument("--out-csv", required=True)
    s.add_argument("--out-npz", required=True)
    s = add(
        "turn",
        cmd_turn,
        "loaded mesh table over the hunting period of a pair with tooth deviations",
    )
    s.add_argument("--model", required=True, help="compliance .npz from 'condense'")
    s.add_argument(
        "--deviations",
        nargs="+",
        required=True,
        help="results/geometry/deviations/*.csv, one or more (the model is loaded once)",
    )
    s.add_argument("--torque", type=float, required=True, help="torque on gear b, N m")
    s.add_argument(
        "--out",
        nargs="+",
        required=True,
        help="results/fem/turn/{devset}/ltca_{T}Nm_r{k}.csv, one per --deviations file",
    )
    s = add("gauges", cmd_gauges, "gauge signals over a full turn by superposition")
    s.add_argument("--ltca", required=True, help="ltca_{torque}Nm.npz")
    s.add_argument("--out", required=True, help="gauges_{torque}Nm.csv")
    s = add("force-approach", cmd_force_approach, "force-approach law F(xi, delta), loads 0..max")
    s.add_argument("--model", required=True)
    s.add_argument("--out", required=True, help="force_approach.csv")
    s = add(
        "summary", cmd_summary, "summary.json: stiffness statistics, LSTE, gauge pp vs measured"
    )
    s.add_argument("--ltca", nargs="+", required=True, help="ltca_{torque}Nm.npz, one per torque")
    s.add_argument("--table", nargs="+", default=None, help=TABLE_HELP)
    s.add_argument("--gauges", nargs="+", required=True, help="gauges_{torque}Nm.csv, same order")
    s.add_argument("--model", required=True)
    s.add_argument("--calibration", default=None, help="calibration.json (optional)")
    s.add_argument("--unloaded-te", default=None, help="geometry's unloaded_te.csv (optional)")
    s.add_argument("--out", required=True)
    s = add(
        "calibrate", cmd_calibrate, "sweep the tip relief v_max; interpolate the target stiffness"
    )
    s.add_argument("--model", required=True)
    s.add_argument("--out-csv", required=True)
    s.add_argument("--out-json", required=True)
    help_ = "figure of the tip-relief calibration (from calibrate's CSV and JSON)"
    s = sub.add_parser("calibration-figure", help=help_, description=help_)
    add_params_argument(s, "fem")
    s.add_argument("--curve", required=True, help="calibration.csv")
    s.add_argument("--result", required=True, help="calibration.json")
    s.add_argument("--out-png", required=True)
    s.set_defaults(func=cmd_calibration_figure)
    s = add(
        "figures", cmd_figures, "figures: meshes, pressures, stiffness/TE, load sharing, gauges"
    )
    s.add_argument("--model", required=True)
    s.add_argument("--ltca", nargs="+", required=True)
    s.add_argument("--table", nargs="+", default=None, help=TABLE_HELP)
    s.add_argument("--gauges", nargs="+", required=True)
    s.add_argument("--out-dir", required=True)
    s.add_argument("--reference", default=None, help="analytic mesh cycle CSV of 'preview'")
    s = sub.add_parser(
        "preview",
        help="seconds-fast analytic mesh stiffness (potential energy) and ISO 6336-1",
        description="Analytic mesh stiffness over the mesh cycle (potential energy with the "
        "Sainsot fillet foundation, static load sharing with the tip relief) and ISO 6336-1 "
        "Method B c', c_gamma_alpha; no FE.",
    )
    add_params_argument(s, "fem")
    s.add_argument("--pair", default=None, help="results/geometry/pair.json (else --geometry)")
    s.add_argument(
        "--geometry",
        default=None,
        help="the 'geometry' config section as JSON text or @FILE, when no --pair is given",
    )
    s.add_argument("--config", default=None, help="config.yaml: its geometry and fem sections")
    s.set_defaults(func=cmd_preview)
    s.add_argument("--torque", type=float, default=None, help="N m on gear b; default nominal")
    s.add_argument("--phases", type=int, default=128, help="mesh phases over one cycle")
    s.add_argument("--contact", default="yang_sun", help="yang_sun (default) or weber")
    s.add_argument("--out-csv", default=None, help="mesh cycle table (optional)")
    s.add_argument("--out-json", default=None, help="summary JSON (optional)")
    return p


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        args.func(args)
    except Exception as exc:  # a clear one-line message for config errors
        from pipeline.config import ConfigError

        try:  # the mesher's own input check (raised before meshing)
            from fem.mesh import MeshInputError
        except ImportError:  # pragma: no cover
            MeshInputError = ConfigError  # noqa: N806
        from formats.table import ContractError  # a result file it reads (fem/table.py)

        if isinstance(exc, ConfigError | MeshInputError | ContractError):
            print(f"error: {exc}", file=sys.stderr)
            return 2
        raise
    return 0
