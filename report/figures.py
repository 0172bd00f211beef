"""Figures of the report stage (matplotlib, Agg backend). Each function returns a Figure."""

from __future__ import annotations

from typing import TYPE_CHECKING

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

if TYPE_CHECKING:  # annotations only: report.frf imports scipy.signal (~1 s of start-up)
    from report.frf import Frf, IdentifiedMode, PoleTable
    from report.gauges import MeasuredGauge
    from report.poincare import PoincareMap
    from report.waterfall import Waterfall

#: Dangerous speeds (survey peaks of the first mesh model) marked on the K_V figure.
N_DANGEROUS = 4

#: Legend names of the mesh-model cases (the paper case is the published formulation).
CASE_LABELS = {"paper": "paper mesh (published law and loading)"}


def kv_figure(
    curves: dict[str, dict],
    bands: dict[str, list[tuple[float, float, float, int]]],
    steady: list[tuple[float, float, str]],
    iso: tuple[np.ndarray, np.ndarray, float | None] | None = None,
    measured: list[tuple[float, float, str]] = (),
    title: str = "",
    teeth: int | None = None,
    dangerous: list[tuple[float, float]] = (),
    band: dict[str, np.ndarray] | None = None,
):
    """K_V against mesh frequency for each mesh model, contact loss marked, steady points.

    ``teeth`` (of gear 11) adds the shaft speed, rpm, as a second axis on top;
    ``dangerous``: ``(mesh frequency, K_V)`` of the dangerous speeds, marked with dotted
    lines and their rpm; ``band``: a K_V band over mesh frequency (``mesh_frequency_Hz``,
    ``kv_low``, ``kv_high``; optionally ``kv_median``, drawn as a line, and the legend
    ``label``), shaded: the spread of the survey over manufacturing deviations.
    """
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
    if band is not None:
        label = band.get("label", "K_V band")
        ax.fill_between(band["mesh_frequency_Hz"], band["kv_low"], band["kv_high"],
                        color="tab:purple", alpha=0.25, lw=0, label=label)  # fmt: skip
        if "kv_median" in band:
            ax.plot(band["mesh_frequency_Hz"], band["kv_median"], color="tab:purple", lw=0.8)
    rpm = (lambda f: 60.0 * np.asarray(f) / teeth) if teeth else None
    for rank, (f, _kv) in enumerate(dangerous, start=1):
        ax.axvline(f, color="tab:red", ls=":", lw=1.0)
        ax2.axvline(f, color="tab:red", ls=":", lw=1.0)
        # numbered at the top, staggered: close resonances stay legible
        ax.annotate(str(rank), (f, 1.0 - 0.055 * (rank - 1)), xycoords=("data", "axes fraction"),
                    xytext=(2, -2), textcoords="offset points", va="top", fontsize=8,
                    color="tab:red", fontweight="bold")  # fmt: skip
    if dangerous:
        speeds = ", ".join(
            f"{i} {rpm(f):.0f}" if rpm else f"{i} {f:.0f}"
            for i, (f, _) in enumerate(dangerous, start=1)
        )
        speeds = f"({'rpm' if rpm else 'Hz'}): {speeds}"
        ax.plot(np.nan, np.nan, color="tab:red", ls=":", lw=1.0, label=f"dangerous speeds {speeds}")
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
    if band is None:
        # right of the resonances, below the measured point at the endurance speed
        ax.legend(fontsize=8, loc="center right", bbox_to_anchor=(1.0, 0.665))
    else:
        # the band spans the whole speed range: the legend goes above the curves
        lo, hi = ax.get_ylim()
        ax.set_ylim(lo, hi + 0.5 * (hi - lo))
        ax.legend(fontsize=7, loc="upper right", ncol=2)  # clear of the numbered speeds
    if teeth:
        top = ax.secondary_xaxis("top", functions=(rpm, lambda n: np.asarray(n) * teeth / 60.0))
        top.set_xlabel(f"shaft speed of gear 11 (z = {teeth}), rpm")
    ax.set_title(title or "Dynamic overload factor", fontsize=11, pad=32 if teeth else 6)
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


def _align(angle_deg: np.ndarray, y: np.ndarray, fe_angle: np.ndarray, fe: np.ndarray) -> float:
    """Angle (deg) to add to a measured average so that it best overlays the FE signal."""
    grid = np.asarray(angle_deg, float)
    ref = np.interp(grid, fe_angle, fe, period=360.0)
    yy = np.where(np.isnan(y), np.nanmean(y), y)
    xc = np.fft.irfft(
        np.fft.rfft(ref - ref.mean()) * np.conj(np.fft.rfft(yy - yy.mean())), n=grid.size
    )
    i = int(np.argmax(xc))
    a, b, c = xc[i - 1], xc[i], xc[(i + 1) % grid.size]
    den = a - 2 * b + c
    frac = 0.5 * (a - c) / den if den < 0 else 0.0
    return float((i + frac) * 360.0 / grid.size)


def overlay_figure(
    fe_angle_deg: np.ndarray,
    fe_static: np.ndarray,
    fe_dynamic: np.ndarray,
    rows: list[MeasuredGauge],
    f_speed_Hz: float,
    f_ref_Hz: float,
    title: str = "",
):
    """Averaged measured passages (with the band of the single passages) over the predicted ones.

    One row per gauge (at most four): left the reference record against the FE at the
    static load, right the record at speed against the FE x dynamic load; the measured
    averages are shifted in angle onto the prediction (cross-correlation).
    """
    rows = rows[:4]
    fig, axes = plt.subplots(len(rows), 2, figsize=(11, 3.2 * len(rows) + 0.6), squeeze=False)
    fe_angle_deg = np.asarray(fe_angle_deg, float)
    active = np.flatnonzero(np.abs(fe_static - np.median(fe_static)) > 0.02 * np.ptp(fe_static))
    lo, hi = (fe_angle_deg[active[0]], fe_angle_deg[active[-1]]) if active.size else (0, 360)
    pad = max(0.3 * (hi - lo), 2.0)
    for r, g in enumerate(rows):
        for col, (avg, fe, lab_fe, f) in enumerate(
            (
                (g.reference, fe_static, "FE, static load", f_ref_Hz),
                (g.speed, fe_dynamic, "FE x dynamic load", f_speed_Hz),
            )
        ):
            ax = axes[r, col]
            shift = _align(avg.angle_deg, avg.mean, fe_angle_deg, fe)
            a = (avg.angle_deg + shift - lo + pad) % 360.0 + lo - pad
            order = np.argsort(a)
            ax.fill_between(
                a[order],
                avg.band_lo[order],
                avg.band_hi[order],
                color="0.8",
                label=f"single passages (2.5-97.5 %, {avg.n_turns} turns)",
            )
            ax.plot(fe_angle_deg, fe, lw=1.2, label=lab_fe)
            ax.plot(
                a[order],
                avg.mean[order],
                lw=1.0,
                ls="--",
                label=f"measured average, pp {avg.pp:.1f} "
                f"[{avg.pp_ci[0]:.1f}, {avg.pp_ci[1]:.1f}] microstrain",
            )
            ax.set_xlim(lo - pad, hi + pad)
            ax.set_xlabel("gear angle, deg")
            ax.set_ylabel("root strain, microstrain")
            ax.set_title(
                f"{g.name}: {f:g} Hz mesh, {avg.samples_per_mesh_period:.1f} samples per mesh "
                f"period" + (f", K_V {g.kv:.3f}" if col else ""),
                fontsize=8,
            )
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
    fig.suptitle(
        title or "Measured (order-domain average) versus predicted gauge passage", fontsize=10
    )
    fig.tight_layout()
    return fig
