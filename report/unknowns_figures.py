"""Figures of the unknowns study (from the content of ``study.json``)."""

from __future__ import annotations

from pathlib import Path

import numpy as np


def _matrix(rows: list[dict], outputs: list[str], keys: list[str], field: str) -> np.ndarray:
    m = np.zeros((len(outputs), len(keys)))
    for r in rows:
        if r["unknown"] in keys:
            m[outputs.index(r["output"]), keys.index(r["unknown"])] = r[field]
    return m


def sensitivity_figure(study: dict, path: Path) -> None:
    """Morris mu* (normalised per output) and total Sobol indices, output by unknown."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from pipeline.atomic import savefig

    outputs = study["outputs"]
    keys = [u["key"] for u in study["unknowns"]]
    labels = [u["short"] for u in study["unknowns"]]
    mu = _matrix(study["morris"], outputs, keys, "mu_star")
    mu_n = mu / np.maximum(mu.max(axis=1, keepdims=True), 1e-300)
    st = _matrix(study["sobol"], outputs, keys, "ST")
    # no index where the surrogate failed its held-out check: those rows stay blank
    passed = study["surrogate"].get("passed", outputs)
    st[[o not in passed for o in outputs]] = np.nan
    fig, axes = plt.subplots(1, 2, figsize=(12, 0.45 * len(outputs) + 2.5), sharey=True)
    for ax, m, title, clabel in (
        (axes[0], mu_n, "Morris screening (model runs)", "mu* / largest mu* of the output (-)"),
        (axes[1], st, "total Sobol index (surrogate; - = failed its check)", "S_T (-)"),
    ):
        im = ax.imshow(m, vmin=0, vmax=1, cmap="viridis", aspect="auto")
        ax.set_xticks(range(len(keys)), labels, rotation=35, ha="right")
        ax.set_yticks(range(len(outputs)), outputs)
        ax.set_xlabel("unknown input")
        ax.set_title(title)
        for i in range(m.shape[0]):
            for j in range(m.shape[1]):
                text = f"{m[i, j]:.2f}" if np.isfinite(m[i, j]) else "-"
                ax.text(j, i, text, ha="center", va="center", fontsize=7,
                        color="w" if not m[i, j] >= 0.6 else "k")  # fmt: skip
        fig.colorbar(im, ax=ax, label=clabel, shrink=0.8)
    axes[0].set_ylabel("output")
    fig.tight_layout()
    savefig(fig, path, dpi=110)
    plt.close(fig)


def identification_figure(study: dict, path: Path) -> None:
    """Posterior of each unknown against its prior range, and the K_V bands along the survey."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from pipeline.atomic import savefig

    ident = study.get("identification")
    k = len(study["unknowns"])
    fig = plt.figure(figsize=(max(10, 2.2 * k), 7))
    grid = fig.add_gridspec(2, k)
    level = int(round(100 * study["interval_level"]))
    if ident:
        for j, (u, row) in enumerate(zip(study["unknowns"], ident["unknowns"], strict=True)):
            ax = fig.add_subplot(grid[0, j])
            a, b = u["bounds"]
            ax.axvspan(row["prior_low"], row["prior_high"], color="0.9", label="prior interval")
            ax.axvspan(row["low"], row["high"], color="C0", alpha=0.35,
                       label=f"posterior {level} %")  # fmt: skip
            ax.axvline(row["median"], color="C0")
            ax.axvline(u["nominal"], color="k", ls=":", label="default")
            ax.set_xlim(a, b)
            ax.set_yticks([])
            ax.set_xlabel(f"{u['short']} ({_unit(u['key'])})")
            ax.set_title(row["verdict"], fontsize=8)
        fig.axes[0].legend(fontsize=6, loc="upper left")
    ax = fig.add_subplot(grid[1, :])
    c = ident["curve"] if ident else None
    f = np.asarray(c["mesh_frequency_Hz"]) if c else None
    if c:
        ax.fill_between(f, c["prior_low"], c["prior_high"], color="0.85",
                        label=f"prior {level} % band")  # fmt: skip
        ax.fill_between(f, c["low"], c["high"], color="C0", alpha=0.4,
                        label=f"posterior {level} % band")  # fmt: skip
        ax.plot(f, c["median"], color="C0", lw=1, label="posterior median")
        for m in ident["measurements"]:
            if m["output"].startswith("kv_"):
                fm = float(m["output"].rsplit("_", 1)[1].removesuffix("Hz"))
                ax.errorbar([fm], [m["value"]], yerr=[m["sd"]], fmt="ks", ms=4,
                            label=f"measured {m['output']}")  # fmt: skip
    ax.set_xlabel("mesh frequency (Hz)")
    ax.set_ylabel("steady-state K_V, linear law (-)")
    ax.set_title("K_V along the survey range (harmonic balance, surrogate)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    savefig(fig, path, dpi=110)
    plt.close(fig)


def _unit(key: str) -> str:
    last = key.rsplit(".", 1)[-1]
    for suffix, unit in (("_um", "um"), ("_mm", "mm"), ("_deg", "deg"), ("_Nm", "N m")):
        if last.endswith(suffix):
            return unit
    return "-"
