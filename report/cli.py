"""Command line of the report stage: ``python -m report <subcommand> --help``.

Every subcommand takes ``--params`` (the ``analysis`` config section, or
``report`` for ``summary``) and explicit input/output paths, so a figure can be
rebuilt by hand exactly as the Snakemake rule builds it.
"""

from __future__ import annotations

import argparse
import logging
import sys
from pathlib import Path

import numpy as np

log = logging.getLogger("report")

#: Config keys each subcommand reads; the rules pass exactly these (pipeline/params.py).
PARAMS = {
    "kv": {
        "run": "cmd_kv",
        "keys": [
            "analysis.kv_window_periods",
            "analysis.steady_skip_fraction",
            "analysis.contact_loss_merge_Hz",
            "analysis.iso6336",
            "analysis.gauges.published_kv",
            "dynamics.torque_Nm",
        ],
    },
    "peak-frequency": {
        "run": "cmd_peak",
        "keys": ["analysis.poincare.peak_search_min_Hz", "analysis.poincare.peak_search_max_Hz"],
    },
    "frf": {"run": "cmd_frf", "keys": ["analysis.frf"]},
    "poincare": {
        "run": "cmd_poincare",
        "keys": ["analysis.poincare.distinct_tol", "analysis.poincare.skip_fraction"],
    },
    # the steady run's keys, but those the Poincare settings replace
    "poincare-run": {
        "run": "cmd_poincare_run",
        "keys": [
            "analysis.poincare.mesh_model",
            "analysis.poincare.peak_search_min_Hz",
            "analysis.poincare.peak_search_max_Hz",
            "analysis.poincare.record_s",
            "analysis.poincare.rtol",
            "analysis.poincare.samples_per_period",
            "analysis.poincare.transient_s",
            "@dynamics.runs:steady",
            "-dynamics.mesh_damping_ratio",
            "-dynamics.mesh_model",
            "-dynamics.steady.sample_rate_Hz",
            "-dynamics.steady.rtol",
        ],
        "runs": ["dynamics.runs:steady"],
    },
    "waterfall": {"run": "cmd_waterfall", "keys": ["analysis.waterfall"]},
    "sensitivity": {"run": "cmd_sensitivity", "keys": []},
    # the measured files' paths are inputs of the rule (--measured-speed, -reference)
    "gauges": {
        "run": "cmd_gauges",
        "keys": [
            "analysis.gauges",
            "-analysis.gauges.measured_speed_csv",
            "-analysis.gauges.measured_reference_csv",
        ],
    },
    "summary": {"run": "cmd_summary", "keys": []},
    "synthetic": {"run": "cmd_synthetic", "keys": []},
}


def _params(args, section: str = "analysis") -> dict:
    from pipeline.params import parse

    return parse(args.params, f"report.cli:{args.command}", section)


def _labelled(items: list[str] | None) -> dict[str, str]:
    """``label=path`` arguments -> {label: path}."""
    out = {}
    for it in items or []:
        if "=" not in it:
            raise SystemExit(f"error: expected LABEL=PATH, got {it!r}")
        k, v = it.split("=", 1)
        out[k] = v
    return out


def _save(fig, path: str | None, dpi: int = 120) -> None:
    import matplotlib.pyplot as plt

    from pipeline.atomic import savefig

    if path:
        savefig(fig, path, dpi=dpi)
    plt.close(fig)


# ----------------------------------------------------------------------------- K_V


def iso_curve(pair_path: str | None, iso_params: dict, f_Hz: np.ndarray):
    """ISO 6336-1 Method B K_V over ``f_Hz`` and the SDOF resonance, or None.

    When ``report/iso6336.py`` (or ``pair.json``) is absent the overlay is skipped
    with a log line.
    """
    try:
        from report import iso6336
    except ImportError:
        log.warning("report/iso6336.py not present: ISO 6336 K_V overlay skipped")
        return None
    if pair_path is None or not Path(pair_path).exists():
        log.warning("no pair.json given: ISO 6336 K_V overlay skipped")
        return None
    try:
        return iso6336.report_overlay(pair_path, iso_params, np.asarray(f_Hz, float))
    except AttributeError:
        log.warning("report.iso6336 has no report_overlay(pair_path, params, f_Hz): ISO skipped")
        return None


def _steady_kv(path: str, periods: int, skip_fraction: float) -> tuple[float, float, dict]:
    from report.io import read_run
    from report.kv import windowed_kv

    run = read_run(path)
    t = run.time_s
    keep = t >= t[0] + skip_fraction * (t[-1] - t[0])
    c = windowed_kv(
        t[keep],
        run.mesh_frequency_Hz[keep],
        run.mesh_force_N[keep],
        run.static_mesh_force_N,
        periods,
        run.contact_state[keep],
    )
    f = float(np.mean(run.mesh_frequency_Hz))
    return f, float(np.max(c.kv)), run.attrs


def cmd_kv(args) -> int:
    from formats.kv import read as read_kv
    from formats.table import write as write_table
    from report import figures
    from report.io import read_run
    from report.kv import separation_bands, separations

    p = _params(args)
    from pipeline.cli import check_arg  # the rule passes dynamics.torque_Nm: the same rule

    check_arg(args.torque_Nm, "dynamics.torque_Nm", "--torque-Nm")
    curves = {k: read_kv(v) for k, v in _labelled(args.kv).items()}
    bands, band_rows = (
        {},
        {k: [] for k in ("case", "f_start_Hz", "f_end_Hz", "separated_s", "back_side_impacts")},
    )
    for label, path in _labelled(args.survey).items():
        run = read_run(path, ("time_s", "mesh_frequency_Hz", "contact_state"))
        b = separation_bands(
            separations(run.time_s, run.mesh_frequency_Hz, run.contact_state),
            p["contact_loss_merge_Hz"],
        )
        bands[label] = b
        for lo, hi, dur, n in b:
            for k, v in zip(band_rows, (label, lo, hi, dur, n), strict=True):
                band_rows[k].append(v)
        log.info("%s: %d contact-loss band(s)", label, len(b))
    steady, srows = (
        [],
        {"mesh_frequency_Hz": [], "kv": [], "mesh_model": [], "mesh_damping_ratio": []},
    )
    for path in args.steady or []:
        f, kv, attrs = _steady_kv(path, p["kv_window_periods"], p["steady_skip_fraction"])
        steady.append((f, kv, f"{f:.0f} Hz"))
        srows["mesh_frequency_Hz"].append(f)
        srows["kv"].append(kv)
        srows["mesh_model"].append(attrs.get("mesh_model", ""))
        srows["mesh_damping_ratio"].append(attrs.get("mesh_damping_ratio", ""))
    fmax = max([float(np.nanmax(c["mesh_frequency_Hz"])) for c in curves.values()] + [1.0])
    fmin = min([float(np.nanmin(c["mesh_frequency_Hz"])) for c in curves.values()] + [fmax])
    iso_params = dict(p["iso6336"], torque_Nm=args.torque_Nm)
    if args.rig:
        iso_params["rig_file"] = args.rig
    iso = iso_curve(args.pair, iso_params, np.linspace(fmin, fmax, 400))
    if args.out_iso:
        from pipeline.atomic import write_json

        info = {"available": iso is not None, "params": iso_params}
        if iso is not None:
            info["resonance_mesh_frequency_Hz"] = iso[2]
            info["kv_at_steady"] = {
                f"{f:g}": float(np.interp(f, iso[0], iso[1])) for f, _, _ in steady
            }
            info["kv_max"] = float(np.max(iso[1]))
        write_json(args.out_iso, info)
    fig = figures.kv_figure(
        curves,
        bands,
        steady,
        iso,
        measured=[(6533.0, p["gauges"]["published_kv"], "measured (rig)")],
        title=args.title or "",
    )
    _save(fig, args.out_fig)
    if args.out_steady:
        write_table(args.out_steady, srows)
    if args.out_contact:
        write_table(args.out_contact, band_rows)
    return 0


def cmd_peak(args) -> int:
    from formats.kv import read as read_kv
    from report.kv import peak_frequency

    p = _params(args)
    f = peak_frequency(
        read_kv(args.kv), p["poincare"]["peak_search_min_Hz"], p["poincare"]["peak_search_max_Hz"]
    )
    print(f"{f:.6g}")
    return 0


# ----------------------------------------------------------------------------- FRF


def cmd_frf(args) -> int:
    from formats.table import write as write_table
    from report import figures
    from report.frf import h1_estimate, identified_modes, identify_poles
    from report.io import read_modal, read_run

    p = _params(args)["frf"]
    run = read_run(args.survey, ("time_s", "mesh_frequency_Hz", "dte_um", "excitation_um"))
    frf = h1_estimate(run.excitation_um, run.dte_um, run.sample_rate_Hz, p["resolution_Hz"])
    poles = identify_poles(
        frf,
        p["f_min_Hz"],
        p["f_max_Hz"],
        p["max_model_order"],
        p["stability_frequency_tol"],
        p["stability_damping_tol"],
        p["backend"],
    )
    modes = identified_modes(poles, p["stability_frequency_tol"], p["min_stable_fraction"])
    modal = read_modal(args.modal)["frequency_Hz"] if args.modal else np.empty(0)
    title = f"{args.case} mesh model" if args.case else ""
    _save(
        figures.frf_figure(
            frf,
            p["f_min_Hz"],
            p["f_max_Hz"],
            modal,
            f"FRF DTE / TE excitation (H1), survey, {title}",
        ),
        args.fig_frf,
    )
    _save(
        figures.stabilization_figure(
            frf,
            poles,
            modes,
            p["f_min_Hz"],
            p["f_max_Hz"],
            modal,
            f"Stabilization diagram (LSCF), {title}",
        ),
        args.fig_stab,
    )
    sel = frf.frequency_Hz <= p["f_max_Hz"]
    if args.out_frf:
        write_table(
            args.out_frf,
            {
                "frequency_Hz": frf.frequency_Hz[sel],
                "h1_real": frf.h1.real[sel],
                "h1_imag": frf.h1.imag[sel],
                "h1_abs": np.abs(frf.h1[sel]),
                "coherence": frf.coherence[sel],
            },
        )
    if args.out_modes:
        nearest = [
            float(modal[np.argmin(np.abs(modal - m.frequency_Hz))]) if modal.size else np.nan
            for m in modes
        ]
        write_table(
            args.out_modes,
            {
                "identified_frequency_Hz": [m.frequency_Hz for m in modes],
                "identified_damping_ratio": [m.damping_ratio for m in modes],
                "stable_orders": [m.n_stable for m in modes],
                "nearest_modal_frequency_Hz": nearest,
                "relative_difference": [
                    (m.frequency_Hz - n) / n if n else np.nan
                    for m, n in zip(modes, nearest, strict=True)
                ],
            },
        )
    log.info("identified %d modes: %s", len(modes), [round(m.frequency_Hz) for m in modes])
    return 0


# ----------------------------------------------------------------------------- Poincare


def cmd_poincare(args) -> int:
    from formats.table import write as write_table
    from report import figures
    from report.io import read_run
    from report.poincare import distinct_points, poincare_section

    p = _params(args)["poincare"]
    run = read_run(args.steady, ("time_s", "mesh_frequency_Hz", "dte_um"))
    t = run.time_s
    skip = t[0] + p["skip_fraction"] * (t[-1] - t[0])
    pm = poincare_section(t, run.mesh_frequency_Hz, run.dte_um, skip_s=skip)
    n = distinct_points(pm, p["distinct_tol"])
    f = float(np.mean(run.mesh_frequency_Hz))
    kind = "a cloud (>1000)" if n > 1000 else f"{n} distinct point(s)"
    title = (
        f"Poincare map, {run.attrs.get('mesh_model', '')} mesh, {f:.1f} Hz, "
        f"mesh damping {run.attrs.get('mesh_damping_ratio')}, {args.label or ''}\n"
        f"{len(pm.time_s)} mesh periods after the transient: {kind}"
    )
    _save(figures.poincare_figure(pm, title), args.out_fig)
    if args.out_csv:
        write_table(
            args.out_csv,
            {"time_s": pm.time_s, "dte_um": pm.te_um, "dte_rate_um_per_s": pm.te_rate_um_per_s},
        )
    if args.out_json:
        from pipeline.atomic import write_json

        write_json(
            args.out_json,
            {
                "mesh_frequency_Hz": f,
                "mesh_damping_ratio": run.attrs.get("mesh_damping_ratio"),
                "initial_offset_um": run.attrs.get("initial_offset_um"),
                "mesh_model": run.attrs.get("mesh_model"),
                "n_periods": len(pm.time_s),
                "n_distinct": n,
                "te_spread_um": float(np.ptp(pm.te_um)) if len(pm.te_um) else 0.0,
                "te_span_um": pm.te_span_um,
            },
        )
    return 0


def cmd_poincare_run(args) -> int:
    """Resolve the mesh frequency ('peak' = strongest K_V peak) and call the integrator.

    The steady run's sample rate is set to ``samples_per_period`` x the mesh frequency so
    that the once-per-period samples fall on the output grid (no interpolation error in
    the map).
    """
    import json
    import subprocess

    from formats.kv import read as read_kv
    from report.kv import peak_frequency

    a = _params(args)["poincare"]
    if args.frequency == "peak":
        if not args.kv:
            raise SystemExit("error: --frequency peak needs --kv kv_linear.csv")
        f = peak_frequency(read_kv(args.kv), a["peak_search_min_Hz"], a["peak_search_max_Hz"])
        log.info("strongest survey peak of %s: %.2f Hz", args.kv, f)
    else:
        f = float(args.frequency)
    from pipeline.params import parse

    dyn = parse(args.dynamics_params, "report.cli:poincare-run", "dynamics")
    dyn["mesh_damping_ratio"] = float(args.zeta)
    dyn["mesh_model"] = a["mesh_model"]
    dyn["steady"]["sample_rate_Hz"] = a["samples_per_period"] * f
    dyn["steady"]["rtol"] = a["rtol"]
    for key in ("transient_s", "record_s"):
        if a[key] is not None:
            dyn["steady"][key] = a[key]
    cmd = [
        sys.executable,
        "-m",
        "dynamics",
        "steady",
        "--params",
        json.dumps(dyn),
        "--geometry",
        args.geometry,
        "--rig",
        args.rig,
        "--frequency-Hz",
        repr(f),
        "--initial-offset-um",
        repr(float(args.x0)),
        "--case",
        "poincare",
        "--out-json",
        args.out_json,
        "--out-h5",
        args.out_h5,
        "--no-progress",
    ]
    if args.ltca:
        cmd += ["--ltca", args.ltca]
    if args.force_approach:
        cmd += ["--force-approach", args.force_approach]
    log.info("running %s", " ".join(cmd[:4]))
    return subprocess.run(cmd).returncode


# ----------------------------------------------------------------------------- waterfall


def cmd_waterfall(args) -> int:
    from report import figures
    from report.io import read_modal, read_run
    from report.waterfall import waterfall

    p = _params(args)["waterfall"]
    name = f"accel_{args.element}_rad_per_s2"
    run = read_run(args.survey, ("time_s", "mesh_frequency_Hz", name))
    wf = waterfall(
        run.time_s,
        run.mesh_frequency_Hz,
        getattr(run, name),
        run.sample_rate_Hz,
        p["window_s"],
        p["max_frequency_Hz"],
    )
    modal = read_modal(args.modal)["frequency_Hz"] if args.modal else np.empty(0)
    title = f"Waterfall of gear {args.element} angular acceleration, {args.case or ''} survey"
    _save(figures.waterfall_figure(wf, p["orders"], modal, title), args.out_fig)
    return 0


# ----------------------------------------------------------------------------- sensitivity

SENS_UNITS = {"mesh_damping_ratio": "", "te_amplitude_scale": "x", "torque_Nm": " N m"}


def cmd_sensitivity(args) -> int:
    from formats.kv import read as read_kv
    from formats.table import write as write_table
    from report import figures

    curves = [(float(k), read_kv(v)) for k, v in _labelled(args.kv).items()]
    fig = figures.sensitivity_figure(
        args.param,
        SENS_UNITS.get(args.param, ""),
        curves,
        f"Sensitivity of the survey K_V to {args.param}",
    )
    _save(fig, args.out_fig)
    if args.out_csv:
        rows = {"value": [], "kv_max": [], "mesh_frequency_at_max_Hz": [], "contact_loss_max": []}
        for v, t in sorted(curves, key=lambda c: c[0]):
            i = int(np.nanargmax(t["kv"]))
            rows["value"].append(v)
            rows["kv_max"].append(float(t["kv"][i]))
            rows["mesh_frequency_at_max_Hz"].append(float(t["mesh_frequency_Hz"][i]))
            rows["contact_loss_max"].append(float(np.nanmax(t["contact_loss"])))
        write_table(args.out_csv, rows)
    return 0


# ----------------------------------------------------------------------------- gauges


def cmd_gauges(args) -> int:
    from formats.table import read as read_table
    from pipeline.atomic import write_json
    from report import figures
    from report.gauges import dynamic_gauge_signal, read_measured_csv
    from report.io import read_json, read_run

    p = _params(args)["gauges"]
    fem = read_table(args.fem_gauges, ("gear_angle_deg",))
    col = (
        p["gauge_column"]
        if p["gauge_column"]
        else sorted(c for c in fem if c.startswith("gauge_"))[0]
    )
    if col not in fem:
        raise SystemExit(f"error: {args.fem_gauges}: no column {col!r}")
    angle, g = fem["gear_angle_deg"], fem[col]
    order = np.argsort(angle)
    angle, g = angle[order], g[order]
    teeth = 56
    if args.pair:
        from formats.pair import teeth_a

        teeth = teeth_a(args.pair)
    run = read_run(args.steady, ("time_s", "mesh_frequency_Hz", "mesh_force_N"))
    f_mesh = float(np.mean(run.mesh_frequency_Hz))
    t = run.time_s
    dyn = dynamic_gauge_signal(
        angle,
        g,
        t,
        run.mesh_force_N,
        run.static_mesh_force_N,
        f_mesh,
        teeth,
        skip_s=t[0] + p["steady_skip_fraction"] * (t[-1] - t[0]),
    )
    out = {
        "gauge_column": col,
        "n_teeth": teeth,
        "static": {
            "torque_Nm": p["torque_Nm"],
            "fe_pp_microstrain": dyn.pp_static,
            "measured_pp_microstrain": p["published_pp_microstrain"],
            "measured_source": "published (data/published_results.yaml)",
        },
        "dynamic": {
            "mesh_frequency_Hz": f_mesh,
            "kv_mesh_force": float(
                np.max(run.mesh_force_N[t >= t[0] + p["steady_skip_fraction"] * (t[-1] - t[0])])
                / run.static_mesh_force_N
            ),
            "kv_gauge_predicted": dyn.kv_gauge,
            "kv_gauge_predicted_median_passage": dyn.pp_dynamic_median / dyn.pp_static,
            "pp_dynamic_microstrain": dyn.pp_dynamic_max,
            "kv_measured": p["published_kv"],
            "measured_source": "published (data/published_results.yaml)",
            "assumption": "mesh-induced gauge strain scales with F_dyn(t)/F_static along the "
            "gauge tooth's passage (linear FE, load share independent of the load)",
        },
    }
    if bool(args.measured_speed) != bool(args.measured_reference):
        raise SystemExit(
            "error: give both --measured-speed and --measured-reference, or neither "
            f"(got {args.measured_speed!r} and {args.measured_reference!r})"
        )
    if args.measured_speed:
        from report.gauges import measured_gauges, overlay_figure

        rate = p["measured_sample_rate_Hz"]
        spd = read_measured_csv(args.measured_speed, rate)
        ref = read_measured_csv(args.measured_reference, rate)
        rows, meas = measured_gauges(spd, ref, teeth, p)
        del spd, ref  # the averages hold what the figure needs
        out["measured"] = meas
        out["dynamic"]["kv_measured"] = meas["kv"]
        out["dynamic"]["kv_measured_ci"] = meas["kv_ci"]
        out["dynamic"]["kv_measured_per_gauge"] = {k: v["kv"] for k, v in meas["per_gauge"].items()}
        out["dynamic"]["measured_source"] = f"{args.measured_speed} / {args.measured_reference}"
        # the speed of the record (its file header or the config), for the summary's labels
        first = next(iter(meas["per_gauge"].values()))
        out["dynamic"]["kv_measured_mesh_frequency_Hz"] = first["speed"]["mesh_frequency_Hz"]
        out["static"]["measured_pp_microstrain"] = meas["static_pp_microstrain"]
        out["static"]["measured_pp_ci_microstrain"] = meas["static_pp_ci_microstrain"]
        out["static"]["measured_source"] = args.measured_reference
        for sec in ("static", "dynamic"):
            out[sec]["measured_confidence_level"] = p["confidence_level"]
            out[sec]["measured_turns"] = {
                "reference": min(g.reference.n_turns for g in rows),
                "speed": min(g.speed.n_turns for g in rows),
            }
        fig = overlay_figure(
            angle,
            g,
            dyn.dynamic_microstrain,
            rows,
            meas["per_gauge"][rows[0].name]["speed"]["mesh_frequency_Hz"],
            meas["per_gauge"][rows[0].name]["reference"]["mesh_frequency_Hz"],
            f"Root gauges: measured (order-domain average) vs FE ({col}) at {p['torque_Nm']:g} N m "
            f"and x dynamic load at {f_mesh:.0f} Hz",
        )
    else:
        fig = figures.gauge_figure(
            angle,
            g,
            dyn.dynamic_microstrain,
            [],
            f"Root gauge ({col}): FE static {p['torque_Nm']:g} N m and dynamic load at "
            f"{f_mesh:.0f} Hz",
        )
    _save(fig, args.out_fig)
    for sec in ("static", "dynamic"):
        d = out[sec]
        pred = d.get("fe_pp_microstrain", d.get("kv_gauge_predicted"))
        meas = d.get("measured_pp_microstrain", d.get("kv_measured"))
        d["relative_difference"] = (pred - meas) / meas if meas else None
    if args.fem_summary:
        out["fem_summary"] = read_json(args.fem_summary).get("torques", {})
    write_json(args.out_json, out)
    return 0


# ----------------------------------------------------------------------------- summary


def cmd_summary(args) -> int:
    from formats.pair import teeth_a
    from report.summary import build_summary

    text = build_summary(
        published=args.published,
        modal=args.modal,
        fem_summary=args.fem_summary,
        gauges=args.gauges,
        steady_kv=args.steady_kv,
        frf_modes=_labelled(args.frf_modes),
        kv=_labelled(args.kv),
        iso=args.iso,
        campbell=args.campbell,
        poincare=args.poincare,
        sensitivity=_labelled(args.sensitivity),
        teeth=teeth_a(args.pair) if args.pair else 56,
        periodic=args.periodic,
        stiffness_reference=args.stiffness_reference,
        stiffness_fe_ltca=args.fe_ltca[0] if args.fe_ltca else None,
        pair=args.pair,
        case_comparison=args.case_comparison,
    )
    from pipeline.atomic import write_text

    write_text(args.out, text)
    return 0


def cmd_synthetic(args) -> int:
    from report.synthetic import write_tree

    write_tree(args.out, args.duration)
    return 0


# ----------------------------------------------------------------------------- parser


def build_parser() -> argparse.ArgumentParser:
    from pipeline.cli import add_params_argument

    parser = argparse.ArgumentParser(prog="python -m report", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)

    q = sub.add_parser("kv", help="K_V vs mesh frequency, contact loss, steady K_V, ISO overlay")
    add_params_argument(q, "analysis")
    q.add_argument("--kv", nargs="+", required=True, help="LABEL=kv_{case}.csv")
    q.add_argument("--survey", nargs="*", help="LABEL=survey_{case}.h5 (contact-loss bands)")
    q.add_argument("--steady", nargs="*", help="steady_{f}Hz.h5 files")
    q.add_argument("--pair", default=None, help="results/geometry/pair.json (ISO 6336 overlay)")
    q.add_argument("--rig", default=None, help="rig YAML (test-gear inertias for ISO 6336)")
    q.add_argument("--torque-Nm", type=float, default=150.0, help="torque of the ISO rating")
    q.add_argument("--out-iso", default=None, help="JSON of the ISO 6336 results")
    q.add_argument("--title", default=None)
    q.add_argument("--out-fig", required=True)
    q.add_argument("--out-steady", default=None, help="CSV of steady-state K_V")
    q.add_argument("--out-contact", default=None, help="CSV of contact-loss bands")
    q.set_defaults(func=cmd_kv)

    q = sub.add_parser("peak-frequency", help="print the mesh frequency of the strongest K_V peak")
    add_params_argument(q, "analysis")
    q.add_argument("--kv", required=True, help="kv_linear.csv")
    q.set_defaults(func=cmd_peak)

    q = sub.add_parser("frf", help="H1 FRF of DTE / TE excitation and stabilization diagram")
    add_params_argument(q, "analysis")
    q.add_argument("--survey", required=True)
    q.add_argument("--modal", default=None, help="results/dynamics/modal.csv")
    q.add_argument("--case", default="")
    q.add_argument("--fig-frf", required=True)
    q.add_argument("--fig-stab", required=True)
    q.add_argument("--out-frf", default=None)
    q.add_argument("--out-modes", default=None)
    q.set_defaults(func=cmd_frf)

    q = sub.add_parser("poincare", help="Poincare map of a steady-state run")
    add_params_argument(q, "analysis")
    q.add_argument("--steady", required=True)
    q.add_argument("--label", default="")
    q.add_argument("--out-fig", required=True)
    q.add_argument("--out-csv", default=None)
    q.add_argument("--out-json", default=None, help="map summary (distinct points, spread)")
    q.set_defaults(func=cmd_poincare)

    q = sub.add_parser("poincare-run", help="steady run for a Poincare map (calls dynamics)")
    add_params_argument(q, "analysis")
    q.add_argument("--dynamics-params", default=None, help="the dynamics section (JSON)")
    q.add_argument("--frequency", required=True, help="mesh frequency in Hz, or 'peak'")
    q.add_argument("--kv", default=None, help="kv_linear.csv (for --frequency peak)")
    q.add_argument("--zeta", type=float, required=True, help="test-mesh damping ratio")
    q.add_argument("--x0", type=float, default=0.0, help="initial TE offset, um")
    q.add_argument("--geometry", required=True)
    q.add_argument("--rig", required=True)
    q.add_argument("--ltca", default=None)
    q.add_argument("--force-approach", default=None)
    q.add_argument("--out-h5", required=True)
    q.add_argument("--out-json", required=True)
    q.set_defaults(func=cmd_poincare_run)

    q = sub.add_parser("waterfall", help="waterfall of the angular acceleration over a survey")
    add_params_argument(q, "analysis")
    q.add_argument("--survey", required=True)
    q.add_argument("--modal", default=None)
    q.add_argument("--case", default="")
    q.add_argument("--element", type=int, choices=(11, 12), default=11)
    q.add_argument("--out-fig", required=True)
    q.set_defaults(func=cmd_waterfall)

    q = sub.add_parser("sensitivity", help="K_V curves for the values of one parameter")
    q.add_argument("--param", required=True)
    q.add_argument("--kv", nargs="+", required=True, help="VALUE=kv csv")
    q.add_argument("--out-fig", required=True)
    q.add_argument("--out-csv", default=None)
    q.set_defaults(func=cmd_sensitivity)

    q = sub.add_parser("gauges", help="predicted vs measured gauge strain (static and dynamic)")
    add_params_argument(q, "analysis")
    q.add_argument("--fem-gauges", required=True, help="results/fem/gauges_{torque}Nm.csv")
    q.add_argument("--fem-summary", default=None)
    q.add_argument("--steady", required=True, help="steady-state run at the endurance speed")
    q.add_argument("--pair", default=None)
    q.add_argument("--measured-speed", default=None, help="user CSV at speed (time_s, gauges)")
    q.add_argument("--measured-reference", default=None, help="user CSV at 140 Hz reference")
    q.add_argument("--out-json", required=True)
    q.add_argument("--out-fig", required=True)
    q.set_defaults(func=cmd_gauges)

    q = sub.add_parser("summary", help="results/summary.md: predicted vs published/measured")
    q.add_argument("--published", required=True)
    q.add_argument("--modal", default=None)
    q.add_argument("--fem-summary", default=None)
    q.add_argument("--gauges", default=None)
    q.add_argument("--steady-kv", default=None)
    q.add_argument("--frf-modes", nargs="*", help="LABEL=frf_modes csv")
    q.add_argument("--kv", nargs="*", help="LABEL=kv csv (peak K_V per mesh model)")
    q.add_argument("--iso", default=None, help="iso6336.json of the kv subcommand")
    q.add_argument("--campbell", default=None, help="results/dynamics/campbell_crossings.csv")
    q.add_argument("--poincare", nargs="*", default=[], help="Poincare map JSON files")
    q.add_argument("--sensitivity", nargs="*", default=[], help="PARAM=sensitivity csv")
    q.add_argument("--pair", default=None, help="results/geometry/pair.json (tooth count)")
    q.add_argument(
        "--periodic", default=None, help="results/dynamics/kv_periodic_linear.csv (steady state)"
    )
    q.add_argument(
        "--stiffness-reference", default=None, help="results/fem/stiffness_reference.json"
    )
    q.add_argument(
        "--fe-ltca", nargs="*", default=[], help="FE ltca_{T}Nm.csv at the reference's torque"
    )
    q.add_argument(
        "--case-comparison",
        default=None,
        help="results/dynamics/case_comparison.json (published model vs this model)",
    )
    q.add_argument("--out", required=True)
    q.set_defaults(func=cmd_summary)

    q = sub.add_parser("synthetic", help="write a fake upstream results/ tree (for dry runs)")
    q.add_argument("--out", required=True)
    q.add_argument("--duration", type=float, default=1.0, help="survey duration, s")
    q.set_defaults(func=cmd_synthetic)
    return parser


def main(argv: list[str] | None = None) -> int:
    from formats.table import ContractError
    from pipeline.config import ConfigError
    from report.gauges import MeasuredFileError

    logging.basicConfig(level=logging.INFO, format="%(levelname)s %(name)s: %(message)s")
    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except (ConfigError, ContractError, MeasuredFileError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
