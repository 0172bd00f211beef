"""Command line of the dynamics stage: the subcommands' arguments, declared keys and handlers.

Each handler reads its inputs, calls the stage's modules and writes its outputs:

- ``survey``, ``steady``, ``periodic``: :mod:`dynamics.runs` (set up by :mod:`dynamics.setup`)
- ``poincare-run``: a ``steady`` run with the Poincare settings (:mod:`dynamics.poincare`)
- ``kv-figure``: :func:`dynamics.figures.kv_figure`
- ``modal``, ``modal-table``, ``modal-frf``: :mod:`dynamics.modal`
- ``campbell``: :mod:`dynamics.campbell`
- ``compare``: :mod:`dynamics.compare`

Every handler imports what it runs inside its body, so a command's code inputs (the
import closure of its handler, pipeline/params.py) stay its own: a figure does not
rerun when the integrator changes. Example::

    python -m dynamics survey --params JSON --ltca results/fem/ltca_150Nm.csv \\
        --force-approach results/fem/force_approach.csv \\
        --geometry results/geometry/pair.json --rig data/rig_table4.yaml \\
        --case linear --out-h5 results/dynamics/survey_linear.h5 \\
        --out-kv results/dynamics/kv_linear.csv
    python -m dynamics steady ... --frequency-Hz 6533 --out-json ... --out-h5 ...
    python -m dynamics kv-figure --kv results/dynamics/kv_*.csv --out ....png
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

#: Config keys each subcommand reads; the rules pass exactly these (pipeline/params.py).
PARAMS = {
    "survey": {
        "run": "_cmd_survey",
        "keys": ["@dynamics.setup:law", "dynamics.mesh_model", "dynamics.survey"],
    },
    "steady": {
        "run": "_cmd_steady",
        "keys": [
            "@dynamics.setup:law",
            "dynamics.mesh_model",
            "dynamics.steady.rtol",
            "dynamics.steady.transient_s",
            "dynamics.steady.record_s",
            "dynamics.steady.sample_rate_Hz",
        ],
    },
    "periodic": {
        "run": "_cmd_periodic",
        "keys": [
            "@dynamics.setup:law",
            "dynamics.survey.mesh_frequency_start_Hz",
            "dynamics.survey.mesh_frequency_end_Hz",
            "dynamics.periodic",
        ],
    },
    # the steady run's keys, but those the Poincare settings replace; it runs the steady
    # command's handler
    "poincare-run": {
        "run": "_cmd_poincare_run",
        "keys": [
            "analysis.poincare.mesh_model",
            "analysis.poincare.peak_search_min_Hz",
            "analysis.poincare.peak_search_max_Hz",
            "analysis.poincare.record_s",
            "analysis.poincare.rtol",
            "analysis.poincare.samples_per_period",
            "analysis.poincare.transient_s",
            "@dynamics.cli:steady",
            "-dynamics.mesh_damping_ratio",
            "-dynamics.mesh_model",
            "-dynamics.steady.sample_rate_Hz",
            "-dynamics.steady.rtol",
        ],
        "runs": ["dynamics.cli:steady"],
    },
    # a steady run over whole turns of a turn mesh table: the steady command's keys and the
    # least number of turns recorded; it runs the steady command's handler
    "steady-turn": {
        "run": "_cmd_steady_turn",
        "keys": [
            "@dynamics.cli:steady",
            "-dynamics.steady.transient_s",
            "dynamics.band.record_turns",
            "dynamics.band.transient_s",
        ],
        "runs": ["dynamics.cli:steady"],
    },
    "kv-figure": {"run": "_cmd_kv_figure", "keys": []},
    # compiles the integrator's numba kernels into their on-disk cache (a workflow job
    # beside the FE jobs, so the integrator jobs only load it); reads no config key
    "warm": {"run": "_cmd_warm", "keys": []},
    "modal": {"run": "_cmd_modal", "keys": ["dynamics.rig_file"]},
    # rig_file: without --rig (a run by hand)
    "modal-table": {
        "run": "_cmd_modal_table",
        "keys": [
            "dynamics.rig_file",
            "dynamics.modal.k_mesh_cases_N_per_m",
            "dynamics.modal.sensitivity_threshold",
        ],
    },
    "modal-frf": {
        "run": "_cmd_modal_frf",
        "keys": [
            "dynamics.rig_file",
            "dynamics.modal.k_mesh_cases_N_per_m",
            "dynamics.modal.sensitivity_threshold",
            "dynamics.survey.mesh_frequency_start_Hz",
            "dynamics.survey.mesh_frequency_end_Hz",
        ],
    },
    "campbell": {
        "run": "_cmd_campbell",
        "keys": [
            "dynamics.modal.campbell_orders",
            "dynamics.modal.teeth",
            "dynamics.survey.mesh_frequency_start_Hz",
            "dynamics.survey.mesh_frequency_end_Hz",
        ],
    },
    # the rule passes each case's preload as a label (--preloads), the paper law's
    # from dynamics.paper_preload
    "compare": {"run": "_cmd_compare", "keys": ["dynamics.preload", "dynamics.paper_preload"]},
}


# --------------------------------------------------------------------------- runs


def _add_inputs(p: argparse.ArgumentParser, tables: bool = False) -> None:
    """The inputs of a run; ``tables``: ``--turn-table`` takes several (one run each)."""
    from pipeline.cli import add_params_argument

    add_params_argument(p, "dynamics")
    p.add_argument(
        "--ltca", default=None, help="results/fem/ltca_{torque}Nm.csv (linear model at that torque)"
    )
    p.add_argument("--force-approach", default=None, help="results/fem/force_approach.csv")
    p.add_argument("--geometry", required=True, help="results/geometry/pair.json (teeth, backlash)")
    p.add_argument("--rig", required=True, help="rig YAML, e.g. data/rig_table4.yaml")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument(
        "--turn-table",
        default=None,
        nargs="+" if tables else None,
        help="results/fem/turn/{devset}/ltca_{T}Nm_r{k}.csv: the mesh table over the hunting "
        "period of manufactured gears (linear and paper laws; replaces --ltca)"
        + ("; several: one run each, in one process" if tables else ""),
    )


def _params(args: argparse.Namespace) -> dict[str, Any]:
    from pipeline.params import parse

    return parse(args.params, f"dynamics.cli:{args.command}", "dynamics")


def _cmd_survey(args: argparse.Namespace) -> int:
    import time

    import numpy as np

    from dynamics.kv import windowed_kv
    from dynamics.runs import survey, write_h5
    from dynamics.turn import window_periods
    from formats import kv as kv_file

    params = _params(args)
    t = time.perf_counter()
    res = survey(
        params,
        args.ltca,
        args.force_approach,
        args.geometry,
        args.rig,
        args.case,
        progress=not args.no_progress,
        turn_table=args.turn_table,
    )
    sol = res.solution
    # over a hunting period the windows cover whole ones (the deviations repeat per turn)
    window = window_periods(params["survey"]["kv_window_mesh_periods"], res.setup.periods)
    kv = windowed_kv(
        res.rigid_phase,
        res.mesh_frequency_Hz,
        sol.mesh_force_N,
        res.attrs["static_mesh_force_N"],
        window,
        sol.contact_state,
    )
    write_h5(args.out_h5, res)
    kv_file.write(args.out_kv, kv.columns())
    a = res.attrs
    print(
        f"survey {args.case}: {a['n_steps']} steps ({a['steps_per_mesh_period']:.1f} per mesh "
        f"period), {a['n_events']} contact events, integration {a['wall_s']:.2f} s, total "
        f"{time.perf_counter() - t:.2f} s; K_V max {kv.kv.max():.3f} at "
        f"{kv.mesh_frequency_Hz[np.argmax(kv.kv)]:.0f} Hz; mesh law: {a['mesh_law']}",
        file=sys.stderr,
    )
    return 0


def _steady_section(args: argparse.Namespace) -> dict[str, Any]:
    """The steady command's ``--params``, parsed and checked for its ``--frequency-Hz``."""
    from pipeline.cli import check_in_section

    params = _params(args)
    check_in_section(  # the rules of a configured steady frequency (speed limit, sampling)
        params, "dynamics", "steady.mesh_frequencies_Hz", args.frequency_Hz, "--frequency-Hz"
    )
    return params


def _cmd_steady(args: argparse.Namespace) -> int:
    import json

    from dynamics.runs import steady, steady_summary, write_h5
    from formats import steady as steady_file

    # steady-turn passes its runs' section parsed and checked once per speed
    params = getattr(args, "parsed", None) or _steady_section(args)
    res = steady(
        params,
        args.ltca,
        args.force_approach,
        args.geometry,
        args.rig,
        args.frequency_Hz,
        progress=not args.no_progress,
        initial_offset_m=args.initial_offset_um * 1e-6,
        initial_multiple=getattr(args, "initial_multiple", None),
        turn_table=getattr(args, "turn_table", None),
    )
    res.attrs["case"] = args.case or params["mesh_model"]
    summary = steady_summary(res)
    if args.out_h5:
        write_h5(args.out_h5, res)
    steady_file.write(args.out_json, summary)
    print(json.dumps(summary, indent=1), file=sys.stderr)
    return 0


def _cmd_poincare_run(args: argparse.Namespace) -> int:
    """The steady run of one Poincare map: its mesh frequency resolved, then ``steady``."""
    import json

    from dynamics.poincare import mesh_frequency, run_params
    from pipeline.params import parse

    if args.x0_multiple is not None and not args.x0_multiple >= 0:
        raise SystemExit(f"error: --x0-multiple = {args.x0_multiple} must be >= 0")
    if args.frequency == "peak" and not args.kv:
        raise SystemExit("error: --frequency peak needs --kv (the survey's kv_linear.csv)")
    poincare = parse(args.analysis_params, "dynamics.cli:poincare-run", "analysis")["poincare"]
    f_Hz = mesh_frequency(args.frequency, args.kv, poincare)
    if args.frequency == "peak":
        print(f"strongest survey peak of {args.kv}: {f_Hz:.2f} Hz", file=sys.stderr)
    dynamics = run_params(_params(args), poincare, args.zeta, f_Hz)
    # the steady command's arguments; its --params (this section) is checked again there
    steady = argparse.Namespace(**vars(args))
    steady.command, steady.params = "steady", json.dumps(dynamics)
    steady.frequency_Hz, steady.initial_offset_um, steady.case = f_Hz, args.x0, "poincare"
    steady.initial_multiple = args.x0_multiple
    return _cmd_steady(steady)


def _cmd_warm(args: argparse.Namespace) -> int:
    """Compile the integrator's kernels: a 20 ms survey on the synthetic mesh tables.

    Every run (survey, steady, Poincare; every mesh model) calls the kernels with the same
    argument types, so one short run writes the whole cache. It imports only what the
    survey command imports, so its code inputs are a part of every integrator job's.
    """
    import tempfile
    import time

    from dynamics.meshtable import write_synthetic_tables
    from dynamics.runs import survey
    from formats import pair as pair_file
    from pipeline.atomic import write_json
    from pipeline.params import full_section

    p = full_section("dynamics")
    p["survey"].update(
        mesh_frequency_start_Hz=6000.0, mesh_frequency_end_Hz=6500.0, ramp_duration_s=0.02
    )
    t = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="gear-rig-warm-") as tmp:
        ltca, fa = write_synthetic_tables(tmp)
        geometry = args.geometry
        if geometry is None:
            # the run reads only the tooth count and the backlash: no geometry job to wait for
            geometry = str(Path(tmp) / "pair.json")
            pair_file.write(
                geometry, {"params": {}, "gears": {"a": {"teeth": 56}}, "backlash_mm": 0.1}
            )
        res = survey(p, str(ltca), str(fa), geometry, args.rig, "warm", progress=False)
    wall = time.perf_counter() - t
    if args.out:
        write_json(args.out, {"wall_s": round(wall, 2), "steps": int(res.attrs["n_steps"])})
    print(
        f"warm: integrator kernels compiled or loaded in {wall:.1f} s "
        f"({res.attrs['n_steps']} steps)",
        file=sys.stderr,
    )
    return 0


def _cmd_steady_turn(args: argparse.Namespace) -> int:
    """Steady runs on each ``--turn-table`` at each ``--frequency-Hz`` after
    ``band.transient_s``, recording at least ``band.record_turns`` turns.

    The runs share one process (its imports and the compiled kernels' load), each writing
    its own JSON and HDF5: the outputs are given speed by speed, the tables' order within
    each."""
    import json

    from dynamics.turn import hunting_periods

    tables = args.turn_table or []
    freqs = list(args.frequency_Hz)
    n = len(tables)
    runs = [(f, i) for f in freqs for i in range(n)]
    given = {"--out-json": args.out_json, "--out-h5": args.out_h5}
    for flag, values in given.items():
        if values is not None and len(values) != len(runs):
            raise SystemExit(
                f"error: {n} --turn-table files at {len(freqs)} --frequency-Hz but "
                f"{len(values)} {flag} files: give one per table and speed, speed by speed"
            )
    if args.case is not None and len(args.case) != n:
        raise SystemExit(
            f"error: {n} --turn-table files but {len(args.case)} --case labels: one per table"
        )
    if not n:
        raise SystemExit("error: steady-turn needs --turn-table")
    params = _params(args)
    n_periods = hunting_periods(args.geometry)
    turns = int(params["band"]["record_turns"])
    checked: dict[float, dict[str, Any]] = {}
    # table by table, so each table's law is built once for all its speeds (turn_law)
    for r, (f, i) in sorted(enumerate(runs), key=lambda run: run[1][1]):
        steady = argparse.Namespace(**vars(args))
        steady.command = "steady"
        if f not in checked:  # the steady command's checks, once per speed
            sd = dict(params["steady"])
            sd["transient_s"] = float(params["band"]["transient_s"])
            sd["record_s"] = max(float(sd["record_s"]), (turns + 0.01) * n_periods / f)
            steady.params = json.dumps(
                {**{k: v for k, v in params.items() if k != "band"}, "steady": sd}
            )
            steady.frequency_Hz = f
            checked[f] = _steady_section(steady)
        steady.parsed = checked[f]
        steady.turn_table = tables[i]
        steady.frequency_Hz = f
        steady.out_json = args.out_json[r]
        steady.out_h5 = args.out_h5[r] if args.out_h5 else None
        steady.case = args.case[i] if args.case else None
        _cmd_steady(steady)
    return 0


def _cmd_kv_figure(args: argparse.Namespace) -> int:
    from dynamics.figures import kv_figure

    kv_figure(args.kv, args.out, args.steady, args.published, args.periodic)
    return 0


def _cmd_periodic(args: argparse.Namespace) -> int:
    import time

    import numpy as np

    from dynamics.runs import periodic_kv
    from formats import kv as kv_file
    from pipeline.config import ConfigError

    if args.ltca is None:
        raise ConfigError("periodic needs --ltca (the linear law's FE table)")
    if args.turn_table:
        raise ConfigError(
            "periodic solves the mesh-periodic law of --ltca; a --turn-table is run by the "
            "steady and survey commands"
        )
    params = _params(args)
    t = time.perf_counter()
    table = periodic_kv(params, args.ltca, args.geometry, args.rig, not args.no_progress, args.case)
    kv_file.write_periodic(args.out_csv, table)
    i = int(np.argmax(np.where(table["contact_kept"] > 0, table["kv"], -np.inf)))
    print(
        f"periodic K_V: {len(table['kv'])} mesh frequencies in {time.perf_counter() - t:.1f} s; "
        f"max {table['kv'][i]:.3f} at {table['mesh_frequency_Hz'][i]:.0f} Hz (in contact); "
        f"{int(np.sum(table['contact_kept'] == 0))} with contact loss",
        file=sys.stderr,
    )
    return 0


def _register_runs(subparsers: argparse._SubParsersAction) -> None:
    """Add the run subcommands (survey, steady, periodic, poincare-run) and ``kv-figure``."""
    p = subparsers.add_parser(
        "survey",
        help="speed-ramp vibration survey -> survey_{case}.h5 and kv_{case}.csv",
        description="Integrate the rig over the mesh-frequency ramp of dynamics.survey "
        "(model dynamics.mesh_model; --case only names the outputs).",
    )
    _add_inputs(p)
    p.add_argument("--case", required=True, help="case label stored in the file, e.g. linear")
    p.add_argument("--out-h5", required=True, help="output survey HDF5")
    p.add_argument("--out-kv", required=True, help="output K_V CSV (per window)")
    p.set_defaults(func=_cmd_survey)

    q = subparsers.add_parser(
        "steady",
        help="constant-speed run -> steady_{f}Hz.json (+ .h5)",
        description="Integrate at a constant mesh frequency, discard dynamics.steady.transient_s "
        "and record dynamics.steady.record_s.",
    )
    _add_inputs(q)
    q.add_argument("--frequency-Hz", type=float, required=True, help="mesh frequency (Hz)")
    q.add_argument("--case", default=None, help="label stored in the JSON (default: mesh model)")
    q.add_argument(
        "--initial-offset-um",
        type=float,
        default=0.0,
        help="added to the initial approach (um; Poincare studies)",
    )
    q.add_argument("--out-json", required=True, help="output summary JSON")
    q.add_argument("--out-h5", default=None, help="output time history HDF5")
    q.set_defaults(func=_cmd_steady)

    q = subparsers.add_parser(
        "steady-turn",
        help="constant-speed run over whole turns of --turn-table -> steady JSON (+ .h5)",
        description="The steady command on each turn mesh table (one process), discarding "
        "dynamics.band.transient_s and with dynamics.steady.record_s lengthened to "
        "dynamics.band.record_turns whole turns where shorter.",
    )
    _add_inputs(q, tables=True)
    q.add_argument(
        "--frequency-Hz", type=float, nargs="+", required=True, help="mesh frequencies (Hz)"
    )
    q.add_argument(
        "--case", nargs="+", default=None, help="label stored in each JSON (default: mesh model)"
    )
    q.add_argument("--out-json", nargs="+", required=True, help="summary JSON per speed and table")
    q.add_argument("--out-h5", nargs="+", default=None, help="time history per speed and table")
    q.set_defaults(func=_cmd_steady_turn, initial_offset_um=0.0)

    h = subparsers.add_parser(
        "periodic",
        help="steady-state K_V curve by harmonic balance -> kv_periodic_{case}.csv",
        description="Periodic steady state of the linear or paper model at every dynamics.periodic."
        "resolution_Hz over the survey range (permanent contact; no time integration).",
    )
    _add_inputs(h)
    h.add_argument("--out-csv", required=True, help="output CSV (mesh_frequency_Hz, kv, ...)")
    h.add_argument(
        "--case",
        default="linear",
        help="mesh law: linear or paper (both linear in the compression; checked by the run)",
    )
    h.set_defaults(func=_cmd_periodic)

    c = subparsers.add_parser(
        "poincare-run",
        help="the steady run of a Poincare map -> its JSON and HDF5",
        description="A steady run at one mesh frequency (or the strongest K_V peak of --kv) "
        "with the analysis.poincare settings: mesh model, tolerance, transient and record, "
        "samples_per_period samples per mesh period; --zeta sets the test-mesh damping.",
    )
    _add_inputs(c)
    c.add_argument("--analysis-params", default=None, help="the analysis section (JSON or @FILE)")
    c.add_argument("--frequency", required=True, help="mesh frequency in Hz, or 'peak'")
    c.add_argument("--kv", default=None, help="kv_linear.csv (for --frequency peak)")
    c.add_argument("--zeta", type=float, required=True, help="test-mesh damping ratio")
    c.add_argument("--x0", type=float, default=0.0, help="initial TE offset, um")
    c.add_argument(
        "--x0-multiple",
        type=float,
        default=None,
        help="start at this multiple of the equilibrium displacement along the line of "
        "action (1 = the equilibrium; --x0 is added)",
    )
    c.add_argument("--out-json", required=True, help="output summary JSON")
    c.add_argument("--out-h5", required=True, help="output time history HDF5")
    c.set_defaults(func=_cmd_poincare_run)

    w = subparsers.add_parser(
        "warm",
        help="compile the integrator's numba kernels into their cache (a 20 ms survey)",
        description="Run a 20 ms survey on synthetic mesh tables so that the kernels' "
        "on-disk cache (dynamics/__pycache__) is written; --out: a stamp file for the workflow.",
    )
    w.add_argument(
        "--geometry", default=None, help="pair.json (default: 56 teeth, 0.1 mm backlash)"
    )
    w.add_argument("--rig", required=True, help="rig YAML, e.g. data/rig_table4.yaml")
    w.add_argument("--out", default=None, help="stamp file (JSON: the time taken)")
    w.set_defaults(func=_cmd_warm)

    r = subparsers.add_parser("kv-figure", help="figure of K_V against mesh frequency")
    r.add_argument("--kv", nargs="+", required=True, help="kv_{case}.csv files")
    r.add_argument("--steady", nargs="*", default=[], help="steady_{f}Hz.json files")
    r.add_argument("--published", default=None, help="data/published_results.yaml (measured)")
    r.add_argument("--periodic", default=None, help="kv_periodic_linear.csv (harmonic balance)")
    r.add_argument("--out", required=True, help="output figure (PNG/SVG/PDF)")
    r.set_defaults(func=_cmd_kv_figure)


# --------------------------------------------------------------------------- modal analysis


def _cmd_modal(args: argparse.Namespace) -> int:
    from dynamics.modal import modal_analysis
    from dynamics.rig import load_checked_rig
    from formats import modal as modal_file
    from pipeline.cli import check_arg
    from pipeline.params import parse

    params = parse(args.params, f"dynamics.cli:{args.command}", "dynamics")
    if args.k_mesh is not None:
        check_arg(args.k_mesh, "dynamics.modal.k_mesh_cases_N_per_m", "--k-mesh")
    rig = load_checked_rig(args.rig or params["rig_file"])
    res = modal_analysis(rig, args.k_mesh)
    rows = [
        {
            "mode": j + 1,
            "frequency_hz": float(res.frequencies_hz[j]),
            "mesh_energy_fraction": float(res.mesh_energy_fraction[j]),
        }
        for j in range(rig.n_dof)
    ]
    sys.stdout.write(modal_file.to_csv(rows, ("mode", "frequency_hz", "mesh_energy_fraction")))
    return 0


def _cmd_modal_table(args: argparse.Namespace) -> int:
    from dynamics.figures import plot_mode_shapes, plot_stiffness_sweep
    from dynamics.modal import (
        MODE_SHAPE_COLUMNS,
        configured_cases,
        fe_cases,
        modal_analysis,
        modal_rows,
        modal_summary,
        mode_shape_rows,
        stiffness_sweep,
    )
    from dynamics.rig import load_checked_rig
    from formats import modal as modal_file
    from pipeline.atomic import write_json, write_text
    from pipeline.params import parse

    params = parse(args.params, f"dynamics.cli:{args.command}", "dynamics")
    modal = params["modal"]
    rig = load_checked_rig(args.rig or params["rig_file"])
    cases = configured_cases(modal["k_mesh_cases_N_per_m"])
    if args.ltca:
        cases += fe_cases(args.ltca)
    threshold = modal["sensitivity_threshold"]
    rows = modal_rows(rig, cases, threshold)
    modal_file.write(args.out, rows)
    first = modal_analysis(rig, cases[0].k_mesh_N_per_m)
    if args.shapes_out:
        write_text(
            args.shapes_out,
            modal_file.to_csv(mode_shape_rows(cases[0].name, first), MODE_SHAPE_COLUMNS),
        )
    if args.summary_out:
        published = None
        if args.published:
            from formats import published as published_file

            published = published_file.read(args.published)["natural_frequencies_computed_Hz"]
        write_json(args.summary_out, modal_summary(rig, cases[0], threshold, published))
    if args.figure:
        fig = plot_mode_shapes(first, threshold)
        _save_figure(fig, args.figure)
    if args.sweep_figure:
        k0 = cases[0].k_mesh_N_per_m
        fig = plot_stiffness_sweep(*stiffness_sweep(rig, k0, threshold), k0, cases)
        _save_figure(fig, args.sweep_figure)
    return 0


def _cmd_modal_frf(args: argparse.Namespace) -> int:
    import numpy as np

    from dynamics.figures import plot_frf
    from dynamics.modal import FRF_COLUMNS, frf_rows, modal_analysis, te_frf
    from dynamics.rig import load_checked_rig
    from formats import modal as modal_file
    from pipeline.atomic import write_text
    from pipeline.cli import check_arg
    from pipeline.config import ConfigError
    from pipeline.params import parse

    params = parse(args.params, f"dynamics.cli:{args.command}", "dynamics")
    modal = params["modal"]
    if args.k_mesh is not None:
        check_arg(args.k_mesh, "dynamics.modal.k_mesh_cases_N_per_m", "--k-mesh")
    rig = load_checked_rig(args.rig or params["rig_file"])
    k = float(modal["k_mesh_cases_N_per_m"][0]) if args.k_mesh is None else args.k_mesh
    if not args.f_max > args.f_min > 0:
        raise ConfigError(
            f"FRF range must satisfy 0 < f_min < f_max, got {args.f_min} Hz .. {args.f_max} Hz"
        )
    f = np.linspace(args.f_min, args.f_max, args.points)
    h, force = te_frf(rig, k, f)
    write_text(args.out, modal_file.to_csv(frf_rows(f, h, force), FRF_COLUMNS))
    if args.figure:
        survey = (args.survey_start, args.survey_end) if args.survey_start else None
        fig = plot_frf(modal_analysis(rig, k), f, h, force, modal["sensitivity_threshold"], survey)
        _save_figure(fig, args.figure)
    return 0


def _save_figure(fig, path) -> None:
    """Write a handler's figure (atomically, 120 dpi) and free it."""
    import matplotlib.pyplot as plt

    from pipeline.atomic import savefig

    savefig(fig, path, dpi=120)
    plt.close(fig)


def _register_modal(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``modal``, ``modal-table`` and ``modal-frf`` subcommands."""
    from pipeline.cli import add_params_argument

    p = subparsers.add_parser(
        "modal",
        help="natural frequencies at one test-mesh stiffness, as CSV on stdout",
        description="Undamped free-free modes of the rig; prints "
        "mode,frequency_hz,mesh_energy_fraction.",
    )
    add_params_argument(p, "dynamics")
    p.add_argument(
        "--k-mesh",
        type=float,
        default=None,
        help="test-mesh stiffness, N/m (default: the rig file's)",
    )
    p.add_argument("--rig", default=None, help="rig YAML (default: dynamics.rig_file)")
    p.set_defaults(func=_cmd_modal)

    q = subparsers.add_parser(
        "modal-table",
        help="modes for all stiffness cases -> modal.csv, mode shapes, figure",
        description="Modal analysis for dynamics.modal.k_mesh_cases_N_per_m plus the "
        "min/midrange/max of each given LTCA table.",
    )
    add_params_argument(q, "dynamics")
    q.add_argument("--rig", default=None, help="rig YAML (default: dynamics.rig_file)")
    q.add_argument("--ltca", nargs="*", default=[], help="results/fem/ltca_{torque}Nm.csv tables")
    q.add_argument("--out", required=True, help="output modal.csv")
    q.add_argument("--shapes-out", default=None, help="output mode-shape CSV (first case)")
    q.add_argument("--figure", default=None, help="output mode-shape figure (PNG/SVG/PDF)")
    q.add_argument("--summary-out", default=None, help="output JSON summary of the first case")
    q.add_argument(
        "--sweep-figure",
        default=None,
        help="output figure of the frequencies against the test-mesh stiffness",
    )
    q.add_argument(
        "--published",
        default=None,
        help="published_results.yaml: compare the first case with its modes",
    )
    q.set_defaults(func=_cmd_modal_table)

    r = subparsers.add_parser(
        "modal-frf",
        help="linear FRF of DTE and mesh force to a harmonic transmission error",
        description="Steady harmonic response of the damped rig (test mesh at constant "
        "stiffness) to a transmission-error excitation e = E exp(i w t).",
    )
    add_params_argument(r, "dynamics")
    r.add_argument("--rig", default=None, help="rig YAML (default: dynamics.rig_file)")
    r.add_argument("--k-mesh", type=float, default=None,
                   help="test-mesh stiffness, N/m (default: first of "
                   "dynamics.modal.k_mesh_cases_N_per_m)")  # fmt: skip
    r.add_argument("--f-min", type=float, default=10.0, help="lowest frequency, Hz")
    r.add_argument("--f-max", type=float, default=9800.0, help="highest frequency, Hz")
    r.add_argument("--points", type=int, default=4000, help="number of frequencies")
    r.add_argument("--survey-start", type=float, default=None, help="shade from (Hz)")
    r.add_argument("--survey-end", type=float, default=None, help="shade to (Hz)")
    r.add_argument("--out", required=True, help="output modal_frf.csv")
    r.add_argument("--figure", default=None, help="output figure (PNG/SVG/PDF)")
    r.set_defaults(func=_cmd_modal_frf)


# --------------------------------------------------------------------------- Campbell diagram


def _cmd_campbell(args: argparse.Namespace) -> int:
    from dynamics.campbell import CROSSING_COLUMNS, crossing_rows, crossings
    from dynamics.figures import plot_campbell
    from formats import modal as modal_file
    from formats import pair as pair_file
    from pipeline.atomic import write_text
    from pipeline.config import ConfigError
    from pipeline.params import parse

    params = parse(args.params, "dynamics.cli:campbell", "dynamics")
    modal = params["modal"]
    if not args.f_end > args.f_start > 0:
        raise ConfigError(
            f"survey range must satisfy 0 < start < end, got start={args.f_start} Hz, "
            f"end={args.f_end} Hz"
        )
    teeth = pair_file.teeth_a(args.pair) if args.pair else int(modal["teeth"])
    cases = modal_file.read(args.modal)
    orders = modal["campbell_orders"]
    rows = crossing_rows(cases, orders, args.f_start, args.f_end, teeth)
    write_text(args.out, modal_file.to_csv(rows, CROSSING_COLUMNS))
    if args.figure:
        cr = crossings(cases[0].frequencies_hz, orders, args.f_start, args.f_end)
        fig = plot_campbell(cases, orders, args.f_start, args.f_end, teeth, cr)
        _save_figure(fig, args.figure)
    return 0


def _register_campbell(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``campbell`` subcommand."""
    from pipeline.cli import add_params_argument

    p = subparsers.add_parser(
        "campbell",
        help="Campbell diagram and order crossings from modal.csv",
        description="Crossings of the natural frequencies in modal.csv with the mesh orders "
        "dynamics.modal.campbell_orders over a mesh-frequency range.",
    )
    add_params_argument(p, "dynamics")
    p.add_argument("--modal", required=True, help="results/dynamics/modal.csv")
    p.add_argument(
        "--f-start",
        type=float,
        default=1400.0,
        help="survey start mesh frequency, Hz (default 1400)",
    )
    p.add_argument(
        "--f-end", type=float, default=9800.0, help="survey end mesh frequency, Hz (default 9800)"
    )
    p.add_argument(
        "--pair",
        default=None,
        help="results/geometry/pair.json for the tooth count of gear 11 "
        "(default: dynamics.modal.teeth)",
    )
    p.add_argument("--out", required=True, help="output campbell_crossings.csv")
    p.add_argument("--figure", default=None, help="output Campbell figure (PNG/SVG/PDF)")
    p.set_defaults(func=_cmd_campbell)


# --------------------------------------------------------------------------- case comparison


def _pairs(items: list[str]) -> dict[str, str]:
    out = {}
    for it in items:
        key, sep, val = it.partition("=")
        if not sep:
            raise SystemExit(f"error: expected KEY=PATH, got {it!r}")
        out[key] = val
    return out


def _add(p: argparse.ArgumentParser) -> None:
    p.add_argument("--kv", nargs="+", required=True, help="CASE=kv_{case}.csv")
    p.add_argument("--endurance", nargs="*", default=[], help="CASE=steady JSON at ~6533 Hz")
    p.add_argument("--quasi-static", nargs="*", default=[], help="CASE=steady JSON at 140 Hz")
    p.add_argument(
        "--sensitivity",
        nargs="+",
        action="append",
        default=[],
        metavar="ARG",
        help="CASE PARAM VALUE=kv.csv ... (repeatable)",
    )
    p.add_argument("--modal", default=None, help="results/dynamics/modal.csv")
    p.add_argument("--published", default=None, help="data/published_results.yaml")
    p.add_argument("--preloads", nargs="*", default=[], help="CASE=preload")
    p.add_argument("--out", required=True, help="output JSON")


def _cmd_compare(args: argparse.Namespace) -> int:
    from dynamics.compare import compare
    from pipeline.atomic import write_json

    sens: dict[str, dict[str, dict[float, str]]] = {}
    for spec in args.sensitivity:
        if len(spec) < 3:
            raise SystemExit(f"error: --sensitivity CASE PARAM VALUE=PATH..., got {spec}")
        case, param, *pairs = spec
        sens.setdefault(case, {})[param] = {float(k): v for k, v in _pairs(pairs).items()}
    out = compare(
        _pairs(args.kv),
        _pairs(args.endurance),
        _pairs(args.quasi_static),
        sens,
        args.modal,
        args.published,
        _pairs(args.preloads),
    )
    write_json(args.out, out)
    return 0


def _register_compare(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``compare`` subcommand."""
    p = subparsers.add_parser(
        "compare",
        help="the mesh-model cases side by side -> case_comparison.json",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    _add(p)
    p.set_defaults(func=_cmd_compare)


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add every subcommand of the dynamics stage."""
    _register_runs(subparsers)
    _register_modal(subparsers)
    _register_campbell(subparsers)
    _register_compare(subparsers)
