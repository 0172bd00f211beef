"""Command line of the report stage: ``python -m report <subcommand> --help``.

Every subcommand takes ``--params`` (the ``analysis`` config section, or
``report`` for ``summary``) and explicit input/output paths, so a figure can be
rebuilt by hand exactly as the Snakemake rule builds it.
"""

from __future__ import annotations

import argparse
import logging
import sys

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
            "-analysis.iso6336.grade_differs_from_deviations",  # read by the config check only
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
    # fits (a calibrated value is marked as such) and the landing page's key inputs
    "summary": {
        "run": "cmd_summary",
        "keys": [
            "fem.gauges.tangent_angle_deg",
            "fem.calibration.target_k_midrange_MN_per_m",
            "geometry.gear_a.relief.v_max_um",
            "geometry.gear_b.relief.v_max_um",
            "geometry.face_width_mm",
            "dynamics.mesh_damping_ratio",
            "dynamics.torque_Nm",
            "analysis.iso6336.accuracy_grade",
        ],
    },
    "band": {
        "run": "cmd_band",
        "keys": [
            "dynamics.band.lower_percentile",
            "dynamics.band.upper_percentile",
            "dynamics.band.gauge_teeth",
        ],
    },
    "orders": {"run": "cmd_orders", "keys": ["dynamics.band.max_orders"]},
    "band-figure": {"run": "cmd_band_figure", "keys": []},
    "reproduction": {
        "run": "cmd_reproduction",
        "keys": [
            "report.reproduction",
            "dynamics.survey.mesh_frequency_start_Hz",
            "dynamics.survey.mesh_frequency_end_Hz",
            "dynamics.steady.mesh_frequencies_Hz",
            "dynamics.quasi_static_Hz",
            "dynamics.torque_Nm",
            "dynamics.mesh_damping_ratio",
            "dynamics.te_amplitude_scale",
            "dynamics.mesh_model",
            "analysis.sensitivity.mesh_model",
            "analysis.sensitivity.mesh_damping_ratio",
            "analysis.sensitivity.te_amplitude_scale",
            "analysis.sensitivity.torque_Nm",
            "analysis.poincare.mesh_model",
            "analysis.poincare.mesh_damping_ratios",
            "analysis.iso6336",
            "-analysis.iso6336.grade_differs_from_deviations",
        ],
    },
    "synthetic": {"run": "cmd_synthetic", "keys": []},
}


#: Unit suffix of each swept parameter in the sensitivity figure's legend.
SENS_UNITS = {"mesh_damping_ratio": "", "te_amplitude_scale": "x", "torque_Nm": " N m"}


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


def cmd_kv(args) -> int:
    from formats.kv import read as read_kv
    from formats.table import write as write_table
    from pipeline.cli import check_arg  # the rule passes dynamics.torque_Nm: the same rule
    from report import figures, survey

    p = _params(args)
    check_arg(args.torque_Nm, "dynamics.torque_Nm", "--torque-Nm")
    if args.pair and not args.rig:
        raise SystemExit(
            "error: --pair (the ISO 6336 overlay) needs --rig (the test-gear inertias)"
        )
    curves = {k: read_kv(v) for k, v in _labelled(args.kv).items()}
    bands, band_rows = survey.contact_bands(_labelled(args.survey), p["contact_loss_merge_Hz"])
    steady, srows = survey.steady_table(
        args.steady or [], p["kv_window_periods"], p["steady_skip_fraction"]
    )
    fmin, fmax = survey.frequency_range(curves)
    iso_params = dict(p["iso6336"], torque_Nm=args.torque_Nm)
    if args.rig:
        iso_params["rig_file"] = args.rig
    iso = survey.iso_curve(args.pair, iso_params, np.linspace(fmin, fmax, 400))
    if args.out_iso:
        from pipeline.atomic import write_json

        write_json(args.out_iso, survey.iso_info(iso, iso_params, steady))
    from report.kv import kv_peaks

    teeth, dangerous = None, []
    if args.pair:
        from formats.pair import teeth_a

        teeth = teeth_a(args.pair)
    if curves:  # the first mesh model's survey peaks, as in the summary's answer
        first = next(iter(curves.values()))
        dangerous = [
            (float(first["mesh_frequency_Hz"][i]), float(first["kv"][i]))
            for i in kv_peaks(first)[: figures.N_DANGEROUS]
        ]
    band = None
    if args.band:
        devset, path = next(iter(_labelled([args.band]).items()))
        band = read_band(path, devset)
    fig = figures.kv_figure(
        curves,
        bands,
        steady,
        iso,
        measured=[(6533.0, p["gauges"]["published_kv"], "measured (rig)")],
        title=args.title or "",
        teeth=teeth,
        dangerous=dangerous,
        band=band,
    )
    _save(fig, args.out_fig)
    if args.out_steady:
        write_table(args.out_steady, srows)
    if args.out_contact:
        write_table(args.out_contact, band_rows)
    return 0


def read_band(path: str, devset: str = "") -> dict | None:
    """The survey band of a deviation set (``kv_band_survey.csv``, :mod:`report.band`) as
    :func:`report.figures.kv_figure` draws it: ``mesh_frequency_Hz``, ``kv_low``,
    ``kv_high``, ``kv_median`` sorted by frequency, and a legend ``label`` naming the set,
    the percentiles and the number of realizations; ``None`` when the set has no survey
    (``dynamics.band.survey_realizations: 0`` writes the header only)."""
    from formats.table import read as read_table
    from report.band import SURVEY_COLUMNS

    used = ("mesh_frequency_Hz", "kv_median", "kv_lower", "kv_upper", "realizations")
    t = read_table(path, required=SURVEY_COLUMNS, numeric=used)
    if not len(t["mesh_frequency_Hz"]):
        return None
    order = np.argsort(t["mesh_frequency_Hz"])
    cols = {"kv_lower": "kv_low", "kv_upper": "kv_high", "kv_median": "kv_median"}
    band = {"mesh_frequency_Hz": np.asarray(t["mesh_frequency_Hz"], float)[order]}
    band.update({new: np.asarray(t[old], float)[order] for old, new in cols.items()})
    lo, hi = float(t["lower_percentile"][0]), float(t["upper_percentile"][0])
    n = int(t["realizations"][0])
    name = f"{devset} deviations" if devset else "deviations"
    band["label"] = f"{name}: median and {lo:g}-{hi:g} % of {n} realizations"
    return band


def cmd_peak(args) -> int:
    from dynamics.kv import peak_frequency
    from formats.kv import read as read_kv

    p = _params(args)["poincare"]
    f = peak_frequency(read_kv(args.kv), p["peak_search_min_Hz"], p["peak_search_max_Hz"])
    print(f"{f:.6g}")
    return 0


# ----------------------------------------------------------------------------- FRF


def cmd_frf(args) -> int:
    from formats import modal as modal_file
    from formats.table import write as write_table
    from report import figures
    from report.identification import frf_table, identify, modes_table

    p = _params(args)["frf"]
    ident = identify(args.survey, p)
    modal = modal_file.frequencies(args.modal) if args.modal else np.empty(0)
    title = f"{args.case} mesh model" if args.case else ""
    lo, hi = p["f_min_Hz"], p["f_max_Hz"]
    fig = figures.frf_figure(
        ident.frf, lo, hi, modal, f"FRF DTE / TE excitation (H1), survey, {title}"
    )
    _save(fig, args.fig_frf)
    fig = figures.stabilization_figure(
        ident.frf, ident.poles, ident.modes, lo, hi, modal, f"Stabilization diagram (LSCF), {title}"
    )
    _save(fig, args.fig_stab)
    if args.out_frf:
        write_table(args.out_frf, frf_table(ident.frf, hi))
    if args.out_modes:
        write_table(args.out_modes, modes_table(ident.modes, modal))
    log.info(
        "identified %d modes: %s", len(ident.modes), [round(m.frequency_Hz) for m in ident.modes]
    )
    return 0


# ----------------------------------------------------------------------------- Poincare


def cmd_poincare(args) -> int:
    from formats.table import write as write_table
    from report import figures
    from report.poincare import run_section

    p = _params(args)["poincare"]
    sec = run_section(args.steady, p["distinct_tol"], p["skip_fraction"], args.label or "")
    _save(figures.poincare_figure(sec.pmap, sec.title), args.out_fig)
    pm = sec.pmap
    if args.out_csv:
        write_table(
            args.out_csv,
            {"time_s": pm.time_s, "dte_um": pm.te_um, "dte_rate_um_per_s": pm.te_rate_um_per_s},
        )
    if args.out_json:
        from pipeline.atomic import write_json

        write_json(args.out_json, sec.summary)
    return 0


# ----------------------------------------------------------------------------- waterfall


def cmd_waterfall(args) -> int:
    from formats import modal as modal_file
    from formats.history import read as read_run
    from report import figures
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
    modal = modal_file.frequencies(args.modal) if args.modal else np.empty(0)
    title = f"Waterfall of gear {args.element} angular acceleration, {args.case or ''} survey"
    _save(figures.waterfall_figure(wf, p["orders"], modal, title), args.out_fig)
    return 0


# ----------------------------------------------------------------------------- sensitivity


def cmd_sensitivity(args) -> int:
    from formats.kv import read as read_kv
    from formats.table import write as write_table
    from report import figures
    from report.sensitivity import sensitivity_rows

    curves = [(float(k), read_kv(v)) for k, v in _labelled(args.kv).items()]
    fig = figures.sensitivity_figure(
        args.param,
        SENS_UNITS[args.param],
        curves,
        f"Sensitivity of the survey K_V to {args.param}",
    )
    _save(fig, args.out_fig)
    if args.out_csv:
        write_table(args.out_csv, sensitivity_rows(curves))
    return 0


# ----------------------------------------------------------------------------- gauges


def cmd_gauges(args) -> int:
    from formats import fem_summary as fem_summary_file
    from formats.pair import teeth_a
    from pipeline.atomic import write_json
    from report import figures
    from report.gauges import compare_gauges

    p = _params(args)["gauges"]
    if bool(args.measured_speed) != bool(args.measured_reference):
        raise SystemExit(
            "error: give both --measured-speed and --measured-reference, or neither "
            f"(got {args.measured_speed!r} and {args.measured_reference!r})"
        )
    teeth = teeth_a(args.pair) if args.pair else 56
    c = compare_gauges(
        args.fem_gauges, args.steady, teeth, p, args.measured_speed, args.measured_reference
    )
    f_mesh, col, torque = c.mesh_frequency_Hz, c.column, p["torque_Nm"]
    if c.measured:
        speed = c.summary["measured"]["per_gauge"][c.measured[0].name]
        fig = figures.overlay_figure(
            c.angle_deg,
            c.static,
            c.dynamic,
            c.measured,
            speed["speed"]["mesh_frequency_Hz"],
            speed["reference"]["mesh_frequency_Hz"],
            f"Root gauges: measured (order-domain average) vs FE ({col}) at {torque:g} N m "
            f"and x dynamic load at {f_mesh:.0f} Hz",
        )
    else:
        fig = figures.gauge_figure(
            c.angle_deg,
            c.static,
            c.dynamic,
            [],
            f"Root gauge ({col}): FE static {torque:g} N m and dynamic load at {f_mesh:.0f} Hz",
        )
    _save(fig, args.out_fig)
    out = c.summary
    if args.fem_summary:
        out["fem_summary"] = fem_summary_file.read(args.fem_summary)["torques"]
    write_json(args.out_json, out)
    return 0


# ----------------------------------------------------------------------------- summary


def cmd_summary(args) -> int:
    from formats.pair import teeth_a
    from pipeline.atomic import write_text
    from pipeline.params import parse_values
    from report.summary import SummaryInputs, build_sections, render_markdown

    inp = SummaryInputs(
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
        values=parse_values(args.values, "report.cli:summary"),
        band=_labelled(args.band),
    )
    sections = build_sections(inp)
    if args.out_landing:
        from report.landing import landing_html

        write_text(
            args.out_landing,
            landing_html(inp, sections, args.kv_figure, args.gauges_figure),
        )
    if args.out_caption:
        from report.landing import caption_rst

        write_text(args.out_caption, caption_rst(sections))
    text = render_markdown(sections)
    if args.unknowns:
        # the unknowns study's own section (report/unknowns_summary.py), when it has run
        from pathlib import Path

        text += "\n" + Path(args.unknowns).read_text(encoding="utf-8")
    write_text(args.out, text)
    return 0


def cmd_band(args) -> int:
    from formats import steady as steady_file
    from formats.pair import teeth_a
    from report import band

    p = _params(args, "dynamics")["band"]
    lo, hi = float(p["lower_percentile"]), float(p["upper_percentile"])
    rows = band.realization_rows(
        args.steady,
        args.tables,
        args.ltca,
        args.fem_gauges,
        teeth_a(args.pair),
        [int(t) for t in p["gauge_teeth"]],
        args.quasi_static_Hz,
    )
    nominal = {}
    for path in args.nominal:
        s = steady_file.read(path)
        nominal[float(s["mesh_frequency_Hz"])] = float(s["kv"])
    steady = band.steady_band(rows, nominal, lo, hi)
    band.write(args.out_realizations, rows)
    band.write(args.out_steady, steady)
    band.write(args.out_survey, band.survey_band(args.surveys, args.survey_nominal, lo, hi))
    for i, f in enumerate(steady["mesh_frequency_Hz"]):
        log.warning(
            "%s at %g Hz: K_V nominal %.3f, median %.3f (%g-%g %%: %.3f-%.3f) over %d "
            "realizations; gauges median %.3f",
            args.devset,
            f,
            steady["kv_nominal"][i],
            steady["kv_median"][i],
            lo,
            hi,
            steady["kv_lower"][i],
            steady["kv_upper"][i],
            steady["realizations"][i],
            steady["kv_gauge_median"][i],
        )
    return 0


def cmd_orders(args) -> int:
    from formats.pair import teeth_a
    from report import orders

    p = _params(args, "dynamics")["band"]
    z_a = teeth_a(args.pair)
    data = orders.order_table(args.h5, args.modal, z_a, int(p["max_orders"]))
    orders.write(args.out_csv, data)
    orders.order_figure(data, z_a, float(data["frequency_Hz"][1]) * z_a, args.out_png)
    return 0


def cmd_band_figure(args) -> int:
    import yaml

    from report.band import band_figure

    pub = yaml.safe_load(open(args.published, encoding="utf-8"))
    meas = pub["dynamic_overload_factor_measured"][0]
    band_figure(
        _labelled(args.bands),
        args.survey,
        args.nominal,
        (float(meas["mesh_frequency_Hz"]), float(meas["K_V"])),
        args.out,
    )
    return 0


def cmd_synthetic(args) -> int:
    from report.synthetic import write_tree

    write_tree(args.out, args.duration)
    return 0


# ----------------------------------------------------------------------------- reproduction


def cmd_reproduction(args) -> int:
    from pathlib import Path

    import yaml

    from pipeline.params import parse
    from report import reproduction

    cid = "report.cli:reproduction"
    report = parse(args.params, cid, "report")
    dynamics = parse(args.dynamics_params, cid, "dynamics")
    analysis = parse(args.analysis_params, cid, "analysis")
    published = yaml.safe_load(Path(args.published).read_text())
    settings = reproduction.settings_from(report, dynamics, analysis, published)
    default = report["reproduction"]["default_results_dir"]
    rows = reproduction.write(
        Path(args.results),
        Path(default) if default else None,
        settings,
        published,
        dynamics,
        analysis,
        report["reproduction"]["default_case"],
        Path(args.out_md),
        Path(args.out_csv),
        Path(args.fig_dir),
        args.pair,
        args.rig,
    )
    log.info("reproduction: %d rows -> %s", len(rows), args.out_md)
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
    q.add_argument("--rig", default=None, help="rig YAML (test-gear inertias, with --pair)")
    q.add_argument(
        "--torque-Nm",
        type=float,
        required=True,
        help="torque of the ISO rating (dynamics.torque_Nm)",
    )
    q.add_argument("--out-iso", default=None, help="JSON of the ISO 6336 results")
    q.add_argument("--title", default=None)
    q.add_argument(
        "--band",
        default=None,
        help="DEVSET=kv_band_survey.csv: the survey band of manufactured gears (report band), "
        "drawn as its median and percentile band",
    )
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

    q = sub.add_parser("waterfall", help="waterfall of the angular acceleration over a survey")
    add_params_argument(q, "analysis")
    q.add_argument("--survey", required=True)
    q.add_argument("--modal", default=None)
    q.add_argument("--case", default="")
    q.add_argument("--element", type=int, choices=(11, 12), default=11)
    q.add_argument("--out-fig", required=True)
    q.set_defaults(func=cmd_waterfall)

    q = sub.add_parser("sensitivity", help="K_V curves for the values of one parameter")
    q.add_argument("--param", required=True, choices=sorted(SENS_UNITS), help="swept key")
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
    q.add_argument(
        "--values",
        default=None,
        help="JSON {dotted config key: value} of the keys the command declares (default: schema)",
    )
    q.add_argument("--kv-figure", default=None, help="results/analysis/kv/kv_survey.png")
    q.add_argument("--gauges-figure", default=None, help="results/analysis/gauges/gauges.png")
    q.add_argument("--out", required=True, help="results/summary.md")
    q.add_argument("--out-landing", default=None, help="the report's landing page (HTML)")
    q.add_argument(
        "--out-caption", default=None, help="reStructuredText of the K_V figure's tables"
    )
    q.add_argument(
        "--band", nargs="*", default=[], help="DEVSET=kv_band_steady.csv (manufactured gears)"
    )
    q.add_argument(
        "--unknowns", default=None, help="results/unknowns/summary.md (the study's section)"
    )
    q.set_defaults(func=cmd_summary)

    q = sub.add_parser("band", help="K_V band over deviation realizations (steady, survey)")
    add_params_argument(q, "dynamics")
    q.add_argument("--devset", required=True, help="deviation set label, e.g. grade5")
    q.add_argument("--steady", nargs="+", required=True, help="steady_{f}Hz_r{k}.json (+ .h5)")
    q.add_argument("--nominal", nargs="*", default=[], help="nominal steady JSONs")
    q.add_argument("--tables", nargs="+", required=True, help="turn tables, realization order")
    q.add_argument("--ltca", required=True, help="nominal ltca_{T}Nm.csv (nominal load shares)")
    q.add_argument("--fem-gauges", required=True, help="results/fem/gauges_{T}Nm.csv")
    q.add_argument("--pair", required=True, help="results/geometry/pair.json")
    q.add_argument("--quasi-static-Hz", type=float, default=140.0, help="gauge reference speed")
    q.add_argument("--surveys", nargs="*", default=[], help="kv_{case}_r{k}.csv of the surveys")
    q.add_argument("--survey-nominal", default=None, help="nominal kv_{case}.csv")
    q.add_argument("--out-steady", required=True)
    q.add_argument("--out-realizations", required=True)
    q.add_argument("--out-survey", required=True)
    q.set_defaults(func=cmd_band)

    q = sub.add_parser("orders", help="order spectrum of the mesh force at a steady speed")
    add_params_argument(q, "dynamics")
    q.add_argument("--h5", nargs="+", required=True, help="steady_{f}Hz_r{k}.h5, one speed")
    q.add_argument("--modal", required=True, help="results/dynamics/modal.csv")
    q.add_argument("--pair", required=True, help="results/geometry/pair.json")
    q.add_argument("--out-csv", required=True)
    q.add_argument("--out-png", required=True)
    q.set_defaults(func=cmd_orders)

    q = sub.add_parser("band-figure", help="K_V band figure with the nominal curve and measured")
    q.add_argument("--bands", nargs="+", required=True, help="DEVSET=kv_band_steady.csv")
    q.add_argument("--survey", required=True, help="kv_band_survey.csv")
    q.add_argument("--nominal", required=True, help="nominal kv_{case}.csv")
    q.add_argument("--published", required=True, help="data/published_results.yaml")
    q.add_argument("--out", required=True)
    q.set_defaults(func=cmd_band_figure)
    q = sub.add_parser(
        "reproduction", help="reproduction.md: every simulated result of the paper, two models"
    )
    add_params_argument(q, "report")
    q.add_argument("--dynamics-params", default=None, help="the dynamics section (JSON or @FILE)")
    q.add_argument("--analysis-params", default=None, help="the analysis section (JSON or @FILE)")
    q.add_argument("--results", required=True, help="the reproduction's results folder")
    q.add_argument("--published", required=True, help="data/published_results.yaml")
    q.add_argument("--pair", default=None, help="pair.json (ISO 6336 curve)")
    q.add_argument("--rig", default=None, help="rig YAML (ISO 6336 curve, with --pair)")
    q.add_argument("--out-md", required=True, help="reproduction.md")
    q.add_argument("--out-csv", required=True, help="reproduction.csv")
    q.add_argument("--fig-dir", required=True, help="folder of survey.png and studies.png")
    q.set_defaults(func=cmd_reproduction)

    q = sub.add_parser("synthetic", help="write a fake upstream results/ tree (for dry runs)")
    q.add_argument("--out", required=True)
    q.add_argument("--duration", type=float, default=1.0, help="survey duration, s")
    q.set_defaults(func=cmd_synthetic)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Parse ``argv`` and run the subcommand; bad input exits with status 2."""
    from formats.table import ContractError
    from pipeline.config import ConfigError

    logging.basicConfig(level=logging.INFO, format="%(levelname)s %(name)s: %(message)s")
    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except Exception as err:
        # the gauge records' errors when their reader ran (importing it here would make
        # report/gauges.py a code input of every report command)
        gauges = sys.modules.get("report.gauges")
        errors = (ConfigError, ContractError) + ((gauges.MeasuredFileError,) if gauges else ())
        if not isinstance(err, errors):
            raise
        print(f"error: {err}", file=sys.stderr)
        return 2
