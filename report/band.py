"""K_V of manufactured gears as a band over deviation realizations.

Every realization of a deviation set (an ISO 1328 accuracy grade, or a measured table)
has its own steady runs on its turn mesh table (:mod:`dynamics.turn`). Per steady speed
the band is the median and the ``lower``-``upper`` percentiles over the realizations of
K_V from the mesh force (peak over whole turns / ``M / r_b``) and of K_V from the gauges
(:mod:`report.tooth_gauges`, per gauge tooth, all gauges of all realizations pooled);
the survey's K_V curve gets the same band window by window. Nothing is fitted: the
measured K_V is only placed in the band (:func:`summary_lines`).
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from formats import kv as kv_file
from formats import steady as steady_file
from formats import table
from formats import turn_law as turn_file

#: The per-realization table written beside kv_band_steady.csv.
REALIZATIONS_NAME = "kv_realizations.csv"
_STEADY = re.compile(r"steady_([0-9.]+)Hz_r([0-9]+)\.json$")

#: Columns of kv_band_steady.csv.
STEADY_COLUMNS = (
    "mesh_frequency_Hz",
    "realizations",
    "kv_nominal",
    "kv_median",
    "kv_lower",
    "kv_upper",
    "kv_min",
    "kv_max",
    "kv_gauge_median",
    "kv_gauge_lower",
    "kv_gauge_upper",
    "lower_percentile",
    "upper_percentile",
)
#: Columns of kv_band_survey.csv.
SURVEY_COLUMNS = (
    "mesh_frequency_Hz",
    "realizations",
    "kv_nominal",
    "kv_median",
    "kv_lower",
    "kv_upper",
    "lower_percentile",
    "upper_percentile",
)


def parse_steady(path: str | Path) -> tuple[float, int]:
    """``(mesh frequency, realization)`` of a ``steady_{f}Hz_r{k}.json`` name."""
    m = _STEADY.search(Path(path).name)
    if not m:
        raise ValueError(f"{path}: not a steady_{{f}}Hz_r{{k}}.json file name")
    return float(m.group(1)), int(m.group(2))


def realization_rows(
    steady: Sequence[str],
    tables: Sequence[str],
    ltca: str,
    fem_gauges: str,
    z_a: int,
    gauge_teeth: Sequence[int],
    quasi_static_Hz: float,
) -> dict[str, np.ndarray]:
    """One row per realization, steady speed and gauge tooth: K_V of the force and gauge.

    ``steady``: the ``steady_{f}Hz_r{k}.json`` files (their ``.h5`` beside them),
    ``tables``: the turn tables, realization ``k`` the ``k``-th.
    """
    from formats import gauges as gauges_file
    from report.tooth_gauges import nominal_pair_shares, passage_peak_to_peak

    fem = gauges_file.read(fem_gauges)
    col = sorted(gauges_file.gauge_columns(fem))[0]
    order = np.argsort(fem[gauges_file.ANGLE])
    angle, g = fem[gauges_file.ANGLE][order], fem[col][order]
    nominal = nominal_pair_shares(ltca)
    runs = {parse_steady(p): p for p in steady}
    qs = float(quasi_static_Hz)
    rows: dict[str, list] = {
        c: [] for c in ("realization", "mesh_frequency_Hz", "gauge_tooth", "kv", "kv_gauge")
    }
    for k, tpath in enumerate(tables, start=1):
        turn = turn_file.read(tpath)
        ref = runs.get((qs, k))
        ref_pp = {}
        for tooth in gauge_teeth:
            if ref is not None:
                h5 = str(Path(ref).with_suffix(".h5"))
                ref_pp[tooth] = passage_peak_to_peak(h5, angle, g, turn, nominal, tooth, z_a)
        for (f, kk), path in sorted(runs.items()):
            if kk != k or f == qs:
                continue
            kv = float(steady_file.read(path)["kv"])
            h5 = str(Path(path).with_suffix(".h5"))
            for tooth in gauge_teeth:
                pp = passage_peak_to_peak(h5, angle, g, turn, nominal, tooth, z_a)
                rows["realization"].append(k)
                rows["mesh_frequency_Hz"].append(f)
                rows["gauge_tooth"].append(tooth)
                rows["kv"].append(kv)
                rows["kv_gauge"].append(pp / ref_pp[tooth] if tooth in ref_pp else np.nan)
    return {c: np.asarray(v, float) for c, v in rows.items()}


def steady_band(
    rows: Mapping[str, np.ndarray],
    nominal: Mapping[float, float],
    lower: float = 5.0,
    upper: float = 95.0,
) -> dict[str, np.ndarray]:
    """The band per steady speed (:data:`STEADY_COLUMNS`); ``nominal``: {f: K_V}."""
    out: dict[str, list] = {c: [] for c in STEADY_COLUMNS}
    for f in np.unique(rows["mesh_frequency_Hz"]):
        sel = rows["mesh_frequency_Hz"] == f
        # the force K_V once per realization (every gauge row repeats it)
        _, first = np.unique(rows["realization"][sel], return_index=True)
        kv = rows["kv"][sel][first]
        kg = rows["kv_gauge"][sel]
        kg = kg[np.isfinite(kg)]
        out["mesh_frequency_Hz"].append(f)
        out["realizations"].append(len(kv))
        out["kv_nominal"].append(nominal.get(float(f), np.nan))
        out["kv_median"].append(np.median(kv))
        out["kv_lower"].append(np.percentile(kv, lower))
        out["kv_upper"].append(np.percentile(kv, upper))
        out["kv_min"].append(kv.min())
        out["kv_max"].append(kv.max())
        for name, q in (("median", 50.0), ("lower", lower), ("upper", upper)):
            out[f"kv_gauge_{name}"].append(np.percentile(kg, q) if kg.size else np.nan)
        out["lower_percentile"].append(lower)
        out["upper_percentile"].append(upper)
    return {c: np.asarray(v, float) for c, v in out.items()}


def survey_band(
    surveys: Sequence[str], nominal: str | None, lower: float = 5.0, upper: float = 95.0
) -> dict[str, np.ndarray]:
    """The survey's K_V band window by window (the windows of the first survey)."""
    if not surveys:
        return {c: np.zeros(0) for c in SURVEY_COLUMNS}
    tabs = [kv_file.read(p) for p in surveys]
    f = np.asarray(tabs[0]["mesh_frequency_Hz"], float)
    kv = np.array([np.interp(f, t["mesh_frequency_Hz"], t["kv"]) for t in tabs])
    nom = np.full(f.size, np.nan)
    if nominal:
        n = kv_file.read(nominal)
        nom = np.interp(f, n["mesh_frequency_Hz"], n["kv"])
    return {
        "mesh_frequency_Hz": f,
        "realizations": np.full(f.size, float(len(tabs))),
        "kv_nominal": nom,
        "kv_median": np.median(kv, axis=0),
        "kv_lower": np.percentile(kv, lower, axis=0),
        "kv_upper": np.percentile(kv, upper, axis=0),
        "lower_percentile": np.full(f.size, float(lower)),
        "upper_percentile": np.full(f.size, float(upper)),
    }


def write(path: str | Path, data: Mapping[str, np.ndarray]) -> None:
    """A band table (CSV, atomic)."""
    table.write(path, dict(data))


# --------------------------------------------------------------------------- summary


def _place(value: float, lo: float, hi: float, kmin: float, kmax: float) -> str:
    if lo <= value <= hi:
        return "inside the band"
    if kmin <= value <= kmax:
        return "outside the band, within the realizations' range"
    return "above every realization" if value > kmax else "below every realization"


def summary_lines(bands: Mapping[str, str | Path], published: Mapping) -> list[str]:
    """Markdown lines: at the measured speed, per deviation set, the nominal K_V, the band
    and where the measured K_V falls in it (``bands``: {devset: kv_band_steady.csv}, with
    its ``kv_realizations.csv`` beside it for the measured value's rank;
    ``published``: data/published_results.yaml as read)."""
    meas = published["dynamic_overload_factor_measured"][0]
    measured_kv, measured_Hz = float(meas["K_V"]), float(meas["mesh_frequency_Hz"])
    first = table.read(next(iter(bands.values())), STEADY_COLUMNS)
    lower = float(first["lower_percentile"][0]) if len(first["lower_percentile"]) else 5.0
    upper = float(first["upper_percentile"][0]) if len(first["upper_percentile"]) else 95.0
    lines = [
        "## K_V of manufactured gears (tooth deviations, run-out)",
        "",
        f"Steady runs at the steady speed nearest {measured_Hz:g} Hz on the turn mesh tables "
        f"of each deviation realization; band = {lower:g}-{upper:g} % of the realizations "
        f"(gauges: all gauge teeth pooled). Measured K_V {measured_kv:g} (gauges); nothing is "
        "fitted to it.",
        "",
        "| deviations | mesh frequency, Hz | realizations | K_V nominal | K_V median "
        f"(band) | gauge K_V median (band) | measured {measured_kv:g} in the force band |",
        "|---|---|---|---|---|---|---|",
    ]
    for devset, path in bands.items():
        b = table.read(path, STEADY_COLUMNS)
        if not len(b["mesh_frequency_Hz"]):
            lines.append(f"| {devset} | - | 0 | - | - | - | - |")
            continue
        i = int(np.argmin(np.abs(b["mesh_frequency_Hz"] - measured_Hz)))
        v = {c: float(b[c][i]) for c in STEADY_COLUMNS}
        pct = _place(measured_kv, v["kv_lower"], v["kv_upper"], v["kv_min"], v["kv_max"])
        real = Path(path).with_name(REALIZATIONS_NAME)
        if real.exists():
            r = table.read(real, ("mesh_frequency_Hz", "realization", "kv"))
            sel = r["mesh_frequency_Hz"] == v["mesh_frequency_Hz"]
            _, first = np.unique(r["realization"][sel], return_index=True)
            kv = r["kv"][sel][first]
            pct += f"; {np.mean(kv < measured_kv) * 100:.0f} % of the realizations below it"
        lines.append(
            f"| {devset} | {v['mesh_frequency_Hz']:g} | {int(v['realizations'])} | "
            f"{v['kv_nominal']:.3f} | {v['kv_median']:.3f} ({v['kv_lower']:.3f}-"
            f"{v['kv_upper']:.3f}) | {v['kv_gauge_median']:.3f} ({v['kv_gauge_lower']:.3f}-"
            f"{v['kv_gauge_upper']:.3f}) | {pct} |"
        )
    return lines + [""]


# --------------------------------------------------------------------------- figure


def band_figure(
    bands: Mapping[str, str | Path],
    survey: str | Path,
    nominal_kv: str | Path,
    measured: tuple[float, float],
    out: str | Path,
) -> None:
    """K_V against mesh frequency: nominal survey, survey band, steady bands, measured."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from pipeline.atomic import savefig

    fig, ax = plt.subplots(figsize=(8, 4.5))
    nom = kv_file.read(nominal_kv)
    ax.plot(nom["mesh_frequency_Hz"], nom["kv"], color="0.3", lw=0.8, label="nominal geometry")
    sv = table.read(survey, SURVEY_COLUMNS)
    if len(sv["mesh_frequency_Hz"]):
        n = int(sv["realizations"][0])
        ax.fill_between(
            sv["mesh_frequency_Hz"],
            sv["kv_lower"],
            sv["kv_upper"],
            color="tab:blue",
            alpha=0.3,
            lw=0,
            label=f"survey band ({n} realizations)",
        )
        ax.plot(sv["mesh_frequency_Hz"], sv["kv_median"], color="tab:blue", lw=0.8)
    for i, (devset, path) in enumerate(bands.items()):
        b = table.read(path, STEADY_COLUMNS)
        f = b["mesh_frequency_Hz"] + 40.0 * i  # side by side
        yerr = [b["kv_median"] - b["kv_lower"], b["kv_upper"] - b["kv_median"]]
        ax.errorbar(
            f, b["kv_median"], yerr=yerr, fmt="o", ms=4, capsize=3, label=f"steady, {devset}"
        )
    ax.plot(*measured, "r*", ms=12, label=f"measured ({measured[1]:g} at {measured[0]:g} Hz)")
    ax.set_xlabel("mesh frequency (Hz)")
    ax.set_ylabel("K_V = peak mesh force / (M / r_b) (-)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    savefig(fig, out, dpi=120)
    plt.close(fig)
