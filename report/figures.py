"""Figures of the report stage (matplotlib, Agg backend). Each function returns a Figure."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from report.frf import Frf, IdentifiedMode, PoleTable  # noqa: E402
from report.poincare import PoincareMap  # noqa: E402
from report.waterfall import Waterfall  # noqa: E402

#: Legend names of the mesh-model cases (the paper case is the published formulation).
CASE_LABELS = {"paper": "paper mesh (published law and loading)"}


def kv_figure(
    curves: dict[str, dict],
    bands: dict[str, list[tuple[float, float, float, int]]],
    steady: list[tuple[float, float, str]],
    iso: tuple[np.ndarray, np.ndarray, float | None] | None = None,
    measured: list[tuple[float, float, str]] = (),
    title: str = "",
):
    """K_V against mesh frequency for each mesh model, contact loss marked, steady points."""
    fig, (ax, ax2) = plt.subplots(
        2, 1, figsize=(9, 6.5), sharex=True, gridspec_kw={"height_ratios": [3, 1]}
    )
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, (label, t) in enumerate(curves.items()):
        c = colors[i % len(colors)]
        name = CASE_LABELS.get(label, f"{label} mesh")
        ax.plot(t["mesh_frequency_Hz"], t["kv"], color=c, lw=1.0, label=f"survey, {name}")
        ax2.plot(t["mesh_frequency_Hz"], 100 * t["contact_loss"], color=c, lw=1.0, label=label)
        imp = np.asarray(t["back_side_impacts"]) > 0
        if imp.any():
            ax2.plot(
                t["mesh_frequency_Hz"][imp],
                100 * t["contact_loss"][imp],
                "x",
                color=c,
                label=f"{label}: back-side impact",
            )
        for lo, hi, _dur, _n in bands.get(label, []):
            ax.axvspan(lo, max(hi, lo + 5), color=c, alpha=0.15, lw=0)
    if any(bands.values()):
        ax.axvspan(np.nan, np.nan, color="grey", alpha=0.2, label="contact loss (shaded)")
    for f, kv, label in steady:
        ax.plot(f, kv, "kD", ms=6)
        ax.annotate(f"{label}: {kv:.2f}", (f, kv), textcoords="offset points", xytext=(5, 5))
    if steady:
        ax.plot(np.nan, np.nan, "kD", label="steady state")
    for f, kv, label in measured:
        ax.plot(f, kv, "r*", ms=12, label=label)
    if iso is not None:
        f_iso, kv_iso, f_res = iso
        ax.plot(f_iso, kv_iso, "k--", lw=1.2, label="ISO 6336-1 Method B")
        if f_res is not None:
            ax.axvline(f_res, color="k", ls=":", lw=1, label=f"ISO SDOF resonance {f_res:.0f} Hz")
    ax.axhline(1.0, color="grey", lw=0.5)
    ax.set_ylabel("K_V = peak / static mesh force")
    ax.legend(fontsize=8, loc="upper right")
    ax.set_title(title or "Dynamic overload factor")
    ax.grid(alpha=0.3)
    ax2.set_ylabel("separated, % of window")
    ax2.set_xlabel("mesh frequency, Hz")
    ax2.grid(alpha=0.3)
    ax2.legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    return fig


def frf_figure(frf: Frf, f_min: float, f_max: float, modal_Hz: np.ndarray, title: str = ""):
    """|H1|, phase and coherence of DTE / TE excitation, with the rig's natural frequencies."""
    sel = (frf.frequency_Hz >= f_min) & (frf.frequency_Hz <= f_max)
    f = frf.frequency_Hz[sel]
    fig, axes = plt.subplots(3, 1, figsize=(9, 7), sharex=True)
    axes[0].semilogy(f, np.abs(frf.h1[sel]), lw=0.8)
    axes[0].set_ylabel("|H1| (um/um)")
    axes[1].plot(f, np.degrees(np.angle(frf.h1[sel])), lw=0.8)
    axes[1].set_ylabel("phase, deg")
    axes[2].plot(f, frf.coherence[sel], lw=0.8)
    axes[2].set_ylabel("coherence")
    axes[2].set_ylim(0, 1.05)
    axes[2].set_xlabel("frequency (= mesh frequency for the 1x order), Hz")
    for ax in axes:
        for fm in modal_Hz:
            if f_min <= fm <= f_max:
                ax.axvline(fm, color="r", lw=0.5, alpha=0.6)
        ax.grid(alpha=0.3)
    axes[0].plot(np.nan, np.nan, "r-", lw=0.5, label="natural frequencies (modal.csv)")
    axes[0].legend(fontsize=8)
    axes[0].set_title(title or "FRF of the dynamic TE against the TE excitation (H1, Welch)")
    fig.tight_layout()
    return fig


def stabilization_figure(
    frf: Frf,
    poles: PoleTable,
    modes: list[IdentifiedMode],
    f_min: float,
    f_max: float,
    modal_Hz: np.ndarray,
    title: str = "",
):
    """Stabilization diagram: poles per model order over |H1|; stable ones filled."""
    fig, ax = plt.subplots(figsize=(9, 6))
    new = ~poles.stable_frequency
    fonly = poles.stable_frequency & ~poles.stable
    ax.plot(
        poles.frequency_Hz[new],
        poles.order[new],
        "o",
        mfc="none",
        mec="grey",
        ms=3,
        label="new pole",
    )
    ax.plot(
        poles.frequency_Hz[fonly],
        poles.order[fonly],
        "d",
        mfc="none",
        mec="tab:blue",
        ms=4,
        label="frequency stable",
    )
    ax.plot(
        poles.frequency_Hz[poles.stable],
        poles.order[poles.stable],
        "s",
        color="tab:green",
        ms=4,
        label="stable (frequency and damping)",
    )
    for fm in modal_Hz:
        if f_min <= fm <= f_max:
            ax.axvline(fm, color="r", lw=0.6, alpha=0.6)
    ax.plot(np.nan, np.nan, "r-", lw=0.6, label="modal analysis")
    for m in modes:
        ax.axvline(m.frequency_Hz, color="tab:green", lw=1.2, ls="--", alpha=0.7)
    ax.set_xlabel("frequency, Hz")
    ax.set_ylabel("model order")
    ax.set_xlim(f_min, f_max)
    ax2 = ax.twinx()
    sel = (frf.frequency_Hz >= f_min) & (frf.frequency_Hz <= f_max)
    ax2.semilogy(frf.frequency_Hz[sel], np.abs(frf.h1[sel]), color="k", lw=0.6, alpha=0.5)
    ax2.set_ylabel("|H1|")
    ax.legend(fontsize=8, loc="upper left")
    ax.set_title(title or "Stabilization diagram (LSCF)")
    fig.tight_layout()
    return fig


def poincare_figure(pmap: PoincareMap, title: str):
    """(TE, TE rate) once per mesh period."""
    fig, ax = plt.subplots(figsize=(6, 5))
    ax.plot(pmap.te_um, pmap.te_rate_um_per_s * 1e-3, ".", ms=3)
    ax.set_xlabel("dynamic TE, um")
    ax.set_ylabel("dynamic TE rate, mm/s")
    ax.set_title(title, fontsize=9)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return fig


def waterfall_figure(wf: Waterfall, orders: list[int], modal_Hz: np.ndarray, title: str = ""):
    """Spectrogram of the angular acceleration against mesh frequency, orders and modes."""
    fig, ax = plt.subplots(figsize=(9, 6))
    amp = wf.amplitude
    db = 20 * np.log10(np.maximum(amp, amp.max() * 1e-5))
    mesh = ax.pcolormesh(
        wf.mesh_frequency_Hz,
        wf.frequency_Hz,
        db,
        shading="nearest",
        cmap="viridis",
        vmin=db.max() - 80,
    )
    fig.colorbar(mesh, ax=ax, label="|STFT| of angular acceleration, dB (re max)")
    fm = np.array([wf.mesh_frequency_Hz.min(), wf.mesh_frequency_Hz.max()])
    for n in orders:
        ax.plot(fm, n * fm, "w--", lw=1)
        ax.annotate(
            f"{n}x",
            (fm[1], min(n * fm[1], wf.frequency_Hz.max())),
            color="w",
            xytext=(-20, -12),
            textcoords="offset points",
        )
    for f in modal_Hz:
        if 0 < f <= wf.frequency_Hz.max():
            ax.axhline(f, color="r", lw=0.6, alpha=0.8)
    ax.plot(np.nan, np.nan, "r-", lw=0.6, label="natural frequencies (Campbell)")
    ax.plot(np.nan, np.nan, "w--", label="mesh orders")
    ax.legend(fontsize=8, loc="upper left", facecolor="0.7")
    ax.set_ylim(0, wf.frequency_Hz.max())
    ax.set_xlabel("mesh frequency, Hz")
    ax.set_ylabel("frequency, Hz")
    ax.set_title(title or "Waterfall of the test gears' angular acceleration")
    fig.tight_layout()
    return fig


def sensitivity_figure(param: str, unit: str, curves: list[tuple[float, dict]], title: str = ""):
    """K_V curves of a survey for each value of one parameter; contact loss below."""
    fig, (ax, ax2) = plt.subplots(
        2, 1, figsize=(9, 6), sharex=True, gridspec_kw={"height_ratios": [3, 1]}
    )
    cmap = plt.get_cmap("viridis")
    n = max(len(curves) - 1, 1)
    for i, (value, t) in enumerate(sorted(curves, key=lambda c: c[0])):
        c = cmap(i / n)
        label = f"{param} = {value:g}{unit}"
        ax.plot(t["mesh_frequency_Hz"], t["kv"], color=c, lw=1.0, label=label)
        ax2.plot(t["mesh_frequency_Hz"], 100 * np.asarray(t["contact_loss"]), color=c, lw=1.0)
    ax.axhline(1.0, color="grey", lw=0.5)
    ax.set_ylabel("K_V")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    ax.set_title(title or f"Sensitivity of K_V to {param}")
    ax2.set_ylabel("separated, %")
    ax2.set_xlabel("mesh frequency, Hz")
    ax2.grid(alpha=0.3)
    fig.tight_layout()
    return fig


def gauge_figure(
    angle_deg: np.ndarray,
    static: np.ndarray,
    dynamic: np.ndarray | None,
    measured: list[tuple[np.ndarray, np.ndarray, str]] = (),
    title: str = "",
):
    """FE gauge signal (static), predicted dynamic signal, measured overlays (vs gear angle).

    Left: the whole turn; right: zoom on the gauge tooth's passage through the mesh.
    """
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.8), gridspec_kw={"width_ratios": [1, 1.3]})
    active = np.flatnonzero(np.abs(static - np.median(static)) > 0.02 * np.ptp(static))
    if active.size:
        lo, hi = angle_deg[active[0]], angle_deg[active[-1]]
        pad = max(0.3 * (hi - lo), 2.0)
        zoom = (lo - pad, hi + pad)
    else:
        zoom = (angle_deg.min(), angle_deg.max())
    for ax in axes:
        ax.plot(angle_deg, static, lw=1.2, label="FE, static load")
        if dynamic is not None:
            ax.plot(angle_deg, dynamic, lw=1.0, ls="--", label="predicted, dynamic load")
        for a, g, label in measured:
            ax.plot(a, g, lw=0.8, alpha=0.8, label=label)
        ax.set_xlabel("gear angle, deg")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("hoop strain at the root gauge, microstrain")
    axes[0].set_title("one gear turn", fontsize=9)
    axes[1].set_xlim(*zoom)
    axes[1].set_title("the gauge tooth's passage through the mesh", fontsize=9)
    axes[1].legend(fontsize=8)
    fig.suptitle(title or "Root strain gauge", fontsize=10)
    fig.tight_layout()
    return fig
