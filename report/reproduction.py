"""The reproduction of the publication: every simulated result of the paper as a table row.

``python -m report reproduction`` reads a finished results folder of the reproduction
config (``configs/paper.yaml``: the free-cut sector, the published mesh law and loading)
and, when it exists, the default workflow's folder (whole gear, consistent law, servo
loading), and writes ``reproduction.md`` / ``reproduction.csv`` with one row per
simulated result: the published value (from ``data/published_results.yaml`` only, "-"
where the file does not hold it), the published model's value and the default model's.

Two definitions of K_V are used, and every K_V row names its own:

- **paper**: the paper's for its simulations, peak mesh force at speed over the peak
  mesh force of the same model's own low-speed run (``dynamics.quasi_static_Hz``,
  140 Hz), :func:`dynamics.kv.kv_paper`;
- **M/r_b**: this project's, peak mesh force over ``M / r_b`` (``kv`` of every table).

The studies (damping, TE scale, preload) are surveys whose low-speed run was not made,
so their rows use M/r_b. The reading is pure functions of the files; the figures are
in :mod:`report.reproduction_figures`.
"""

from __future__ import annotations

import csv
import io
import json
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from dynamics.kv import kv_paper
from formats import kv as kv_file
from formats import steady as steady_file
from formats.labels import number

#: Least prominence (K_V) of a local survey peak that counts as a resonance: the windowed
#: K_V of a 15 s ramp wobbles by ~0.005 between windows away from the modes.
PEAK_PROMINENCE = 0.02
#: Contact loss (fraction of a window) below which the flanks count as staying in contact.
LOSS_TOL = 1e-9

#: The K_V definitions (the table's "K_V" column).
PAPER_DEF = "paper"
PROJECT_DEF = "M/r_b"
DEFINITIONS = {
    PAPER_DEF: "peak mesh force / peak mesh force of the same model's own low-speed run",
    PROJECT_DEF: "peak mesh force / (M / r_b)",
}


@dataclass
class Run:
    """A finished results folder and the mesh model whose files are read.

    ``mesh_model``: that folder's ``dynamics.mesh_model`` (its steady runs carry no case
    in their names); ``settings``: the sections of the folder's config that name files.
    """

    folder: Path
    case: str
    mesh_model: str
    settings: dict[str, Any] = field(default_factory=dict)

    def path(self, *parts: str) -> Path:
        return self.folder.joinpath(*parts)

    def steady(self, f_Hz: float) -> Path:
        case = None if self.case == self.mesh_model else self.case
        return self.path("dynamics", steady_file.name(float(f_Hz), case))

    def quasi_static(self, f_Hz: float) -> Path:
        return self.path("dynamics", steady_file.name(float(f_Hz), self.case))

    def sensitivity(self, param: str, value: float, baseline: float | None, own: bool) -> Path:
        folder = self.path("dynamics", "sensitivity", *([] if own else [self.case]))
        if baseline is not None and float(value) == float(baseline):
            return folder / "kv_baseline_0.csv"
        return folder / f"kv_{param}_{number(value)}.csv"

    def poincare(self, zeta: float, x0_um: float = 0.0, own: bool = True) -> Path:
        folder = self.path("analysis", "poincare", *([] if own else [self.case]))
        return folder / f"poincare_peakHz_zeta{number(zeta)}_x{number(x0_um)}um.json"


@dataclass
class Row:
    """One simulated result: what, which K_V definition, and its three values."""

    key: str
    quantity: str
    definition: str
    published: str
    paper_model: str
    default_model: str
    figure: str = ""


# --------------------------------------------------------------------------- small readers


def _json(path: Path) -> dict[str, Any] | None:
    return json.loads(path.read_text()) if path.is_file() else None


def _kv(path: Path) -> dict[str, np.ndarray] | None:
    return kv_file.read(path) if path.is_file() else None


def _csv_rows(path: Path) -> list[dict[str, str]] | None:
    if not path.is_file():
        return None
    with path.open(newline="") as fh:
        return list(csv.DictReader(fh))


def _get(data: Any, *keys: Any) -> Any:
    for k in keys:
        if data is None:
            return None
        try:
            data = data[k]
        except (KeyError, IndexError, TypeError):
            return None
    return data


def fmt(x: float | None, digits: int = 3) -> str:
    """``x`` with ``digits`` significant digits, or "-"."""
    if x is None or not math.isfinite(float(x)):
        return "-"
    return f"{float(x):.{digits}g}"


def _hz(x: float | None) -> str:
    return "-" if x is None or not math.isfinite(float(x)) else f"{float(x):.0f}"


# --------------------------------------------------------------------------- physics of the rows


def band(table: dict[str, np.ndarray], f_min: float, f_max: float) -> dict[str, np.ndarray]:
    """The windows of a K_V table whose mesh frequency lies in [f_min, f_max]."""
    f = table["mesh_frequency_Hz"]
    sel = (f >= f_min) & (f <= f_max)
    return {k: v[sel] for k, v in table.items()}


def strongest_peak(table: dict[str, np.ndarray]) -> tuple[float, float]:
    """``(K_V, mesh frequency Hz)`` of the largest window K_V of a survey table."""
    i = int(np.argmax(table["kv"]))
    return float(table["kv"][i]), float(table["mesh_frequency_Hz"][i])


def local_peaks(
    table: dict[str, np.ndarray], f_min: float, prominence: float = PEAK_PROMINENCE
) -> list[tuple[float, float]]:
    """Every local K_V peak above ``f_min`` standing out by ``prominence``: ``(f Hz, K_V)``."""
    from report.kv import prominent_peaks

    f, kv = table["mesh_frequency_Hz"], table["kv"]
    idx = prominent_peaks(kv, prominence)
    return [(float(f[i]), float(kv[i])) for i in idx if f[i] > f_min]


def max_contact_loss(table: dict[str, np.ndarray]) -> float:
    """Largest fraction of a window with the flanks apart."""
    return float(np.max(table["contact_loss"])) if len(table["contact_loss"]) else 0.0


def first_with_loss(values: list[float], tables: list[dict | None]) -> float | None:
    """The first value (in the given order) whose survey loses contact, or None."""
    for v, t in zip(values, tables, strict=True):
        if t is not None and max_contact_loss(t) > LOSS_TOL:
            return v
    return None


def back_side_peaks(
    values: list[float], tables: list[dict | None]
) -> list[tuple[float, float, float]]:
    """``(value, K_V, mesh frequency Hz)`` of each survey whose strongest window has
    back-side impacts: its peak is on the branch where both flanks strike."""
    out = []
    for v, t in zip(values, tables, strict=True):
        if t is None or not len(t["kv"]):
            continue
        i = int(np.argmax(t["kv"]))
        if t["back_side_impacts"][i] > 0:
            out.append((v, float(t["kv"][i]), float(t["mesh_frequency_Hz"][i])))
    return out


def gain_per_step(values: list[float], peaks: list[float | None]) -> list[float]:
    """The change of the peak K_V from each value to the next (both known)."""
    out = []
    for i in range(len(values) - 1):
        a, b = peaks[i], peaks[i + 1]
        if a is not None and b is not None:
            out.append(b - a)
    return out


# --------------------------------------------------------------------------- one column


@dataclass
class Study:
    """The surveys of one sensitivity parameter of a run: values, tables, peaks."""

    param: str
    values: list[float]
    tables: list[dict[str, np.ndarray] | None]
    peaks: list[float | None]

    def peak_text(self, fmt_value: Callable[[float], str]) -> str:
        items = [f"{fmt_value(v)}: {fmt(p)}" for v, p in zip(self.values, self.peaks, strict=True)]
        return "; ".join(items) if any(p is not None for p in self.peaks) else "-"


def study(run: Run, param: str, values: list[float], f_min: float, f_max: float) -> Study:
    """Read the sensitivity surveys of ``param`` (peaks within [f_min, f_max])."""
    s = run.settings
    own = s["sensitivity_mesh_model"] == run.case
    base = s["baseline"][param]
    tables, peaks = [], []
    for v in values:
        t = _kv(run.sensitivity(param, v, base, own))
        t = band(t, f_min, f_max) if t is not None else None
        tables.append(t)
        peaks.append(strongest_peak(t)[0] if t is not None and len(t["kv"]) else None)
    return Study(param, list(values), tables, peaks)


def column(run: Run | None, settings: dict[str, Any]) -> dict[str, str]:
    """Every row's value for one run (``{key: text}``); a missing file gives "-"."""
    if run is None or not run.folder.is_dir():
        return {}
    out: dict[str, str] = {}
    f0, f1 = settings["f_start_Hz"], settings["f_end_Hz"]
    f_end = settings["endurance_Hz"]
    qs = settings["quasi_static_Hz"]

    # FE tables at the nominal torque
    torque = number(settings["torque_Nm"])
    fem = _json(run.path("fem", "summary.json"))
    t = _get(fem, "torques", torque)
    if t is not None:
        out["k_mesh"] = (
            f"{fmt(t['k_midrange_MN_per_m'])} (min {fmt(t['k_min_MN_per_m'])}, "
            f"max {fmt(t['k_max_MN_per_m'])})"
        )
        out["lste"] = f"{fmt(t['lste_pp_um'])} (mean {fmt(t['lste_mean_um'])})"
    cal = _get(fem, "calibration")
    vmax = _get(fem, "model", "v_max_um")
    if vmax is not None:
        out["relief"] = f"{fmt(vmax)} / " + (fmt(cal["v_max_um"]) if cal else "not calibrated")

    # natural frequencies at the FE stiffness range
    modal = _csv_rows(run.path("dynamics", "modal.csv"))
    for which in ("midrange", "max", "min"):
        rows = [r for r in modal or [] if r["case"] == f"fe_{torque}Nm_{which}"]
        if rows:
            sens = settings["sensitive_modes"] or [
                int(r["mode"]) for r in rows if r["mesh_sensitive"] == "true"
            ]
            freq = {int(r["mode"]): float(r["frequency_hz"]) for r in rows}
            k = float(rows[0]["k_mesh_N_per_m"]) / 1e6
            out[f"modes_{which}"] = (
                ", ".join(_hz(freq.get(m)) for m in sens) + f" (at {fmt(k)} MN/m)"
            )

    # survey, low-speed run and endurance run: the two K_V definitions
    survey = _kv(run.path("dynamics", kv_file.name(run.case)))
    low = _json(run.quasi_static(qs))
    end = _json(run.steady(f_end))
    if low is not None:
        out["low_speed"] = (
            f"max {fmt(low['mesh_force_max_N'] / low['static_mesh_force_N'])}, "
            f"mean {fmt(low['mesh_force_mean_N'] / low['static_mesh_force_N'])}"
        )
    # a survey that does not cover the paper's band (another config's range) has no peak there
    if survey is not None and len(band(survey, f0, f1)["kv"]):
        kv, f = strongest_peak(band(survey, f0, f1))
        out["peak_project"] = f"{fmt(kv)} at {_hz(f)} Hz"
        if low is not None:
            out["peak_paper"] = f"{fmt(kv_paper(kv, low['kv']))} at {_hz(f)} Hz"
    if end is not None:
        out["endurance_project"] = fmt(end["kv"])
        if low is not None:
            out["endurance_paper"] = fmt(kv_paper(end["kv"], low["kv"]))

    # resonance search at low damping
    own = run.settings["sensitivity_mesh_model"] == run.case
    base = run.settings["baseline"]["mesh_damping_ratio"]
    res = _kv(run.sensitivity("mesh_damping_ratio", settings["resonance_zeta"], base, own))
    if res is not None:
        peaks = local_peaks(band(res, f0, f1), f0)
        out["resonances"] = ", ".join(f"{_hz(fp)} ({fmt(k)})" for fp, k in peaks) or "none"

    # FRF poles
    modes = _csv_rows(run.path("analysis", "frf", f"modes_{run.case}.csv"))
    if modes is not None:
        out["frf_poles"] = (
            ", ".join(
                f"{_hz(float(m['identified_frequency_Hz']))} "
                f"({fmt(float(m['identified_damping_ratio']), 2)})"
                for m in modes
            )
            or "none"
        )

    # Poincare maps at the strongest peak
    own = run.settings["poincare_mesh_model"] == run.case
    for z in settings["poincare_zetas"]:
        pm = _json(run.poincare(z, 0.0, own))
        if pm is not None:
            out[f"poincare_{number(z)}"] = _poincare_text(pm)
    pz = settings["poincare_zeta"]
    far_path = run.path("reproduction", poincare_multiple_name(pz, settings["multiple"], "json"))
    far, near = _json(far_path), _json(run.poincare(pz, 0.0, own))
    if far is not None:
        text = _poincare_text(far)
        if near is not None:
            shift = abs(_map_mean_um(far_path) - _map_mean_um(run.poincare(pz, 0.0, own)))
            text += f"; its points' mean TE is {fmt(shift, 2)} um from the 1 x map's"
        out["poincare_multiple"] = text

    _studies(run, settings, out)

    iso = _json(run.path("analysis", "kv", "iso6336.json"))
    if iso is not None and iso.get("available"):
        out["iso_kv"] = fmt(_get(iso, "kv_at_steady", number(f_end)))
        out["iso_resonance"] = f"{_hz(iso['resonance_mesh_frequency_Hz'])} Hz"
    return out


def _map_mean_um(json_path: Path) -> float:
    """Mean TE (um) of a Poincare map's points (its CSV beside the JSON)."""
    from formats import table

    pts = table.read(json_path.with_suffix(".csv"), ("dte_um",), numeric=("dte_um",))
    return float(np.mean(pts["dte_um"]))


def _poincare_text(pm: dict[str, Any]) -> str:
    kind = "period-1" if pm["n_distinct"] == 1 else f"{pm['n_distinct']} distinct points"
    return f"{kind}, TE spread {fmt(pm['te_spread_um'], 2)} um"


def _studies(run: Run, settings: dict[str, Any], out: dict[str, str]) -> None:
    """The damping, TE-scale and preload rows (K_V = M/r_b)."""
    f0, f1 = settings["f_start_Hz"], settings["f_end_Hz"]
    damp = study(run, "mesh_damping_ratio", settings["zetas"], f0, settings["damping_band_max_Hz"])
    if any(t is not None for t in damp.tables):
        out["damping_loss"] = "; ".join(
            f"{number(v)}: {fmt(100 * max_contact_loss(t), 2)} %"
            for v, t in zip(damp.values, damp.tables, strict=True)
            if t is not None
        )
        out["damping_peaks"] = damp.peak_text(number)
    a, b = settings["damping_change"]
    pk = dict(zip(damp.values, damp.peaks, strict=True))
    if pk.get(a) is not None and pk.get(b) is not None:
        out["damping_change"] = (
            f"{fmt(pk[a])} -> {fmt(pk[b])} ({100 * (pk[b] - pk[a]) / pk[a]:+.1f} %)"
        )
    te = study(run, "te_amplitude_scale", sorted(settings["te_scales"]), f0, f1)
    if any(p is not None for p in te.peaks):
        gains = gain_per_step(te.values, te.peaks)
        out["te_gain"] = (
            ", ".join(f"{g:+.3f}" for g in gains) + f" (peaks {te.peak_text(number)})"
            if gains
            else te.peak_text(number)
        )
        first = first_with_loss(te.values, te.tables)
        out["te_loss"] = "none up to x" + number(max(te.values)) if first is None else number(first)
    pre = study(run, "torque_Nm", sorted(settings["torques"], reverse=True), f0, f1)
    if any(p is not None for p in pre.peaks):
        first = first_with_loss(pre.values, pre.tables)
        out["preload"] = (
            f"none down to {number(min(pre.values))} N m"
            if first is None
            else f"{number(first)} N m"
        ) + f" (peaks {pre.peak_text(number)})"
        back = back_side_peaks(pre.values, pre.tables)
        out["preload_back"] = (
            "; ".join(f"{number(v)} N m: {fmt(k)} at {_hz(f)} Hz" for v, k, f in back)
            if back
            else "none"
        )


# --------------------------------------------------------------------------- the table


def poincare_multiple_name(zeta: float, multiple: float, ext: str) -> str:
    """File of the Poincare map started at ``multiple`` x the equilibrium displacement."""
    return f"poincare_peakHz_zeta{number(zeta)}_eq{number(multiple)}.{ext}"


def published_values(published: dict[str, Any], settings: dict[str, Any]) -> dict[str, str]:
    """The rows the published file holds a value for (anything else is "-")."""
    out = {}
    k = _get(published, "mesh_stiffness_computed", "midrange_MN_per_m")
    if k is not None:
        out["k_mesh"] = f"{fmt(k)} (midrange)"
    nat = _get(published, "natural_frequencies_computed_Hz")
    modes = _get(nat, "modes")
    if modes is not None:
        sens = settings["sensitive_modes"] or []
        k_pub = _get(nat, "mesh_stiffness_MN_per_m")
        out["modes_midrange"] = ", ".join(_hz(modes[m - 1]) for m in sens) + (
            f" (at {fmt(k_pub)} MN/m)" if k_pub is not None else ""
        )
    for m in _get(published, "dynamic_overload_factor_measured") or []:
        if abs(float(m["mesh_frequency_Hz"]) - settings["endurance_Hz"]) < 1.0:
            out["endurance_paper"] = f"{fmt(m['K_V'])} measured (gauges, p-p ratio)"
    return out


def row_specs(settings: dict[str, Any]) -> list[tuple[str, str, str, str]]:
    """``(key, quantity, K_V definition, figure)`` of every row, in the table's order."""
    f_end, qs = number(settings["endurance_Hz"]), number(settings["quasi_static_Hz"])
    t = number(settings["torque_Nm"])
    z0, z1 = (number(z) for z in settings["damping_change"])
    pz, mult = number(settings["poincare_zeta"]), number(settings["multiple"])
    band_hz = f"{_hz(settings['f_start_Hz'])}-{_hz(settings['damping_band_max_Hz'])} Hz"
    fem, modal = "fem/figures/fem_stiffness_te.png", "dynamics/modal_stiffness_sweep.png"
    sv, st = "reproduction/survey.png", "reproduction/studies.png"
    far = poincare_multiple_name(settings["poincare_zeta"], settings["multiple"], "png")
    sens = "natural frequencies of the mesh-sensitive modes"
    specs = [
        ("k_mesh", f"mesh stiffness (secant) over a mesh period at {t} N m, MN/m", "", fem),
        ("lste", f"static (loaded) TE over a mesh period at {t} N m, peak-to-peak, um", "", fem),
        ("relief", "tip relief v_max: configured / calibrated, um", "", "fem/calibration.png"),
        ("modes_midrange", f"{sens}, midrange stiffness, Hz", "", modal),
        ("modes_max", f"{sens}, max stiffness, Hz", "", modal),
        ("modes_min", f"{sens}, min stiffness, Hz", "", modal),
        ("low_speed", f"the {qs} Hz run: mesh force / (M / r_b)", PROJECT_DEF, sv),
        ("peak_paper", "survey: strongest peak, K_V at mesh frequency", PAPER_DEF, sv),
        ("peak_project", "survey: strongest peak, K_V at mesh frequency", PROJECT_DEF, sv),
        ("endurance_paper", f"K_V at {f_end} Hz (steady run)", PAPER_DEF, sv),
        ("endurance_project", f"K_V at {f_end} Hz (steady run)", PROJECT_DEF, sv),
        (
            "resonances",
            f"survey at damping {number(settings['resonance_zeta'])}: local peaks, Hz (K_V)",
            PROJECT_DEF,
            sv,
        ),
        (
            "frf_poles",
            "FRF of the total displacement along the line of action: stable poles, Hz (damping)",
            "",
            "analysis/frf/stabilization_{case}.png",
        ),
    ]
    for z in settings["poincare_zetas"]:
        zl = number(z)
        specs.append(
            (
                f"poincare_{zl}",
                f"Poincare map at the strongest peak, damping {zl}, start at equilibrium",
                "",
                f"analysis/poincare/poincare_peakHz_zeta{zl}_x0um.png",
            )
        )
    specs += [
        (
            "poincare_multiple",
            f"Poincare map at the strongest peak, damping {pz}, start at {mult} x equilibrium",
            "",
            f"reproduction/{far}",
        ),
        ("damping_loss", f"damping study, {band_hz}: largest contact loss per damping", "", st),
        ("damping_peaks", f"damping study, {band_hz}: peak K_V per damping", PROJECT_DEF, st),
        ("damping_change", f"damping study: peak K_V from damping {z0} to {z1}", PROJECT_DEF, st),
        ("te_gain", "TE scaling: peak K_V gained per step of the TE scale", PROJECT_DEF, st),
        ("te_loss", "TE scaling: first scale with contact loss", "", st),
        ("preload", "preload lowered: highest torque with contact loss", PROJECT_DEF, st),
        (
            "preload_back",
            "preload lowered: peaks with back-side impacts (both flanks strike)",
            PROJECT_DEF,
            st,
        ),
        ("iso_kv", f"ISO 6336-1 Method B K_V at {f_end} Hz", "ISO", sv),
        ("iso_resonance", "ISO 6336-1 single-DOF resonance (mesh frequency)", "", sv),
    ]
    return specs


def build_rows(
    published: dict[str, Any], paper: Run, default: Run | None, settings: dict[str, Any]
) -> list[Row]:
    """Every row of the reproduction table."""
    pub = published_values(published, settings)
    cp = column(paper, settings)
    cd = column(default, settings)
    rows = []
    for key, quantity, definition, figure in row_specs(settings):
        rows.append(
            Row(
                key,
                quantity,
                definition,
                pub.get(key, "-"),
                cp.get(key, "-"),
                cd.get(key, "-"),
                figure.replace("{case}", paper.case),
            )
        )
    return rows


def render_markdown(rows: list[Row], notes: list[str]) -> str:
    """reproduction.md: the table, the K_V definitions and the notes."""
    lines = [
        "# Reproduction of the publication",
        "",
        "Every simulated result of the paper: the published value (data/published_results.yaml; "
        '"-" where it holds none), the published model run here with its own inputs, and the '
        "default model of this project. Column K_V: the definition of the row's K_V.",
        "",
        "| quantity | K_V | published | published model | default model | figure |",
        "|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r.quantity} | {r.definition or '-'} | {r.published} | {r.paper_model} | "
            f"{r.default_model} | {r.figure or '-'} |"
        )
    lines += ["", "K_V definitions:", ""]
    lines += [f"- **{k}**: {v}" for k, v in DEFINITIONS.items()]
    lines += ["- **ISO**: ISO 6336-1 Method B (grade of analysis.iso6336)", ""]
    lines += [f"- {n}" for n in notes]
    return "\n".join(lines).rstrip() + "\n"


def render_csv(rows: list[Row]) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["key", "quantity", "kv_definition", "published", "published_model",
                "default_model", "figure"])  # fmt: skip
    for r in rows:
        w.writerow([r.key, r.quantity, r.definition, r.published, r.paper_model,
                    r.default_model, r.figure])  # fmt: skip
    return buf.getvalue()


# --------------------------------------------------------------------------- settings, command


def settings_from(
    report: dict[str, Any], dynamics: dict[str, Any], analysis: dict[str, Any], published: dict
) -> dict[str, Any]:
    """The values the rows and figures need, from the reproduction's config sections."""
    rep = report["reproduction"]
    sens, poin = analysis["sensitivity"], analysis["poincare"]
    return {
        "f_start_Hz": float(dynamics["survey"]["mesh_frequency_start_Hz"]),
        "f_end_Hz": float(dynamics["survey"]["mesh_frequency_end_Hz"]),
        "endurance_Hz": min(
            (float(f) for f in dynamics["steady"]["mesh_frequencies_Hz"]),
            key=lambda f: abs(f - 6533.3),
        ),
        "quasi_static_Hz": float(dynamics["quasi_static_Hz"]),
        "torque_Nm": float(dynamics["torque_Nm"]),
        "sensitive_modes": _get(
            published, "natural_frequencies_computed_Hz", "mesh_sensitive_modes"
        ),
        "resonance_zeta": float(rep["resonance_mesh_damping_ratio"]),
        "poincare_zetas": [float(z) for z in poin["mesh_damping_ratios"]],
        "poincare_zeta": float(rep["poincare_mesh_damping_ratio"]),
        "multiple": float(rep["poincare_initial_multiple"]),
        "zetas": sorted(float(z) for z in sens["mesh_damping_ratio"]),
        "te_scales": [float(v) for v in sens["te_amplitude_scale"]],
        "torques": [float(v) for v in sens["torque_Nm"]],
        "damping_band_max_Hz": float(rep["damping_band_max_Hz"]),
        "damping_change": [float(z) for z in rep["damping_change_from_to"]],
        "iso6336": analysis["iso6336"],
    }


def run_settings(mesh_model: str, sens_model: str, poincare_model: str, dyn: dict) -> dict:
    """The file-naming settings of one results folder (:class:`Run`)."""
    return {
        "sensitivity_mesh_model": sens_model,
        "poincare_mesh_model": poincare_model,
        "baseline": {p: dyn[p] for p in ("mesh_damping_ratio", "te_amplitude_scale", "torque_Nm")},
    }


def write(
    results: Path,
    default_results: Path | None,
    settings: dict[str, Any],
    published: dict[str, Any],
    dynamics: dict[str, Any],
    analysis: dict[str, Any],
    default_case: str,
    out_md: Path,
    out_csv: Path,
    fig_dir: Path,
    pair: str | None = None,
    rig: str | None = None,
) -> list[Row]:
    """Read both folders, write the table (Markdown, CSV) and the two figures.

    ``dynamics``, ``analysis``: this config's sections (file names of its runs). The
    default folder is taken as written by the defaults (``default_case`` its mesh model,
    of its sensitivity and Poincare studies too; the same baselines).
    """
    import matplotlib.pyplot as plt

    from pipeline.atomic import savefig, write_text
    from report import reproduction_figures as figs

    sens_model = analysis["sensitivity"]["mesh_model"]
    own = run_settings(
        dynamics["mesh_model"], sens_model, analysis["poincare"]["mesh_model"], dynamics
    )
    paper = Run(results, "paper", dynamics["mesh_model"], own)
    default = None
    if default_results is not None:
        d = run_settings(default_case, default_case, default_case, dynamics)
        default = Run(default_results, default_case, default_case, d)
    rows = build_rows(published, paper, default, settings)
    notes = [
        f"published model: {results} (this config); default model: "
        + (f"{default_results}, case {default_case}" if default is not None else "not given")
        + (
            ""
            if default is None or default_results.is_dir()
            else " (not found: run the default workflow first)"
        ),
        "the studies' K_V (damping, TE scale, preload) is M/r_b: their low-speed runs are not made",
        "peaks with back-side impacts: the survey's strongest window has the back flanks "
        "striking too (with the published law on the sector's tables, a parametric "
        "resonance on a branch the sweep's history picks: docs/published-model.md)",
    ]
    write_text(out_md, render_markdown(rows, notes))
    write_text(out_csv, render_csv(rows))
    runs = {"published model": paper}
    if default is not None and default.folder.is_dir():
        runs["default model"] = default
    measured = next(
        (
            float(m["K_V"])
            for m in _get(published, "dynamic_overload_factor_measured") or []
            if abs(float(m["mesh_frequency_Hz"]) - settings["endurance_Hz"]) < 1.0
        ),
        None,
    )
    iso = figs.iso_overlay(pair, rig, settings)
    for name, fig in (
        ("survey.png", figs.survey_figure(runs, settings, iso, measured)),
        ("studies.png", figs.studies_figure(runs, settings)),
    ):
        savefig(fig, fig_dir / name, dpi=120)
        plt.close(fig)
    return rows
