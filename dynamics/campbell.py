"""Campbell diagram: the rig's natural frequencies against the mesh-frequency orders.

The excitation of the test mesh is periodic in the mesh period, so its
harmonics sit at ``n * f_mesh``. A resonance is possible where an order line
crosses a natural frequency inside the survey range:
``f_mesh = f_j / n``. The shaft speed of gear 11 there is
``60 f_mesh / z`` rpm (z teeth on gear 11, from results/geometry/pair.json or the
``dynamics.modal.teeth`` default).

The natural frequencies are taken from results/dynamics/modal.csv (every case
in it); the figure draws the first case as lines and, when there are more
cases (the FE minimum, midrange and maximum of each torque), shades each mode's
frequency range over all of them.
"""

from __future__ import annotations

import argparse
import csv
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from dynamics.modal import TableError, rows_to_csv
from formats import pair as pair_file

#: Config keys each subcommand reads; the rules pass exactly these (pipeline/params.py).
PARAMS = {
    "campbell": {
        "run": "_cmd_campbell",
        "keys": [
            "dynamics.modal.campbell_orders",
            "dynamics.modal.teeth",
            "dynamics.survey.mesh_frequency_start_Hz",
            "dynamics.survey.mesh_frequency_end_Hz",
        ],
    }
}

#: Columns of results/dynamics/campbell_crossings.csv.
CROSSING_COLUMNS = (
    "case",
    "mode",
    "frequency_hz",
    "order",
    "mesh_frequency_Hz",
    "shaft_speed_rpm",
    "mesh_sensitive",
)


@dataclass(frozen=True)
class ModalCase:
    """Frequencies of one case of modal.csv (mode numbers are 1-based)."""

    name: str
    k_mesh_N_per_m: float
    modes: np.ndarray
    frequencies_hz: np.ndarray
    mesh_sensitive: np.ndarray


def read_modal_csv(path: str | Path) -> list[ModalCase]:
    """The cases of a modal.csv, in file order."""
    by_case: dict[str, list[dict]] = {}
    if not Path(path).is_file():
        raise TableError(f"modal table not found: {path}")
    with Path(path).open(newline="") as fh:
        for row in csv.DictReader(fh):
            by_case.setdefault(row["case"], []).append(row)
    cases = []
    for name, rows in by_case.items():
        rows.sort(key=lambda r: int(r["mode"]))
        cases.append(
            ModalCase(
                name=name,
                k_mesh_N_per_m=float(rows[0]["k_mesh_N_per_m"]),
                modes=np.array([int(r["mode"]) for r in rows]),
                frequencies_hz=np.array([float(r["frequency_hz"]) for r in rows]),
                mesh_sensitive=np.array([r["mesh_sensitive"].lower() == "true" for r in rows]),
            )
        )
    if not cases:
        raise TableError(f"{path}: no modes")
    return cases


def crossings(
    frequencies_hz: Sequence[float],
    orders: Sequence[int],
    f_start_Hz: float,
    f_end_Hz: float,
) -> list[tuple[int, float, int, float]]:
    """``(mode, frequency_hz, order, mesh_frequency_Hz)`` of every crossing in range.

    Rigid-body modes (0 Hz) never cross. Sorted by mesh frequency.
    """
    out = []
    for j, f in enumerate(frequencies_hz):
        if f <= 0:
            continue
        for n in orders:
            fm = f / n
            if f_start_Hz <= fm <= f_end_Hz:
                out.append((j + 1, float(f), int(n), float(fm)))
    out.sort(key=lambda t: (t[3], t[2]))
    return out


def crossing_rows(
    cases: Sequence[ModalCase],
    orders: Sequence[int],
    f_start_Hz: float,
    f_end_Hz: float,
    teeth: int,
) -> list[dict]:
    """Rows of campbell_crossings.csv for every case."""
    rows = []
    for case in cases:
        for mode, f, n, fm in crossings(case.frequencies_hz, orders, f_start_Hz, f_end_Hz):
            rows.append(
                {
                    "case": case.name,
                    "mode": mode,
                    "frequency_hz": f,
                    "order": n,
                    "mesh_frequency_Hz": fm,
                    "shaft_speed_rpm": 60.0 * fm / teeth,
                    "mesh_sensitive": bool(case.mesh_sensitive[mode - 1]),
                }
            )
    return rows


def _stiffness_band(cases: Sequence[ModalCase]) -> tuple[np.ndarray, np.ndarray, float, float]:
    """Per mode, the lowest and highest frequency over all cases, and the k range (N/m)."""
    f = np.array([c.frequencies_hz for c in cases])
    k = np.array([c.k_mesh_N_per_m for c in cases])
    return f.min(axis=0), f.max(axis=0), float(k.min()), float(k.max())


def _mode_labels(case: ModalCase, min_gap: float) -> list[tuple[float, str, bool]]:
    """Mode-number labels; modes closer than ``min_gap`` (Hz) share one label."""
    groups: list[list[int]] = []
    for j, f in enumerate(case.frequencies_hz):
        if f <= 0:
            continue
        if groups and f - case.frequencies_hz[groups[-1][-1]] < min_gap:
            groups[-1].append(j)
        else:
            groups.append([j])
    out = []
    for g in groups:
        f = float(np.mean(case.frequencies_hz[g]))
        label = ",".join(str(int(case.modes[j])) for j in g)
        out.append((f, label, bool(np.any(case.mesh_sensitive[g]))))
    return out


def plot_campbell(
    cases: Sequence[ModalCase],
    orders: Sequence[int],
    f_start_Hz: float,
    f_end_Hz: float,
    teeth: int,
):
    """Campbell diagram over the survey range (mesh frequency on x, rpm on top)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    main = cases[0]
    fig, ax = plt.subplots(figsize=(9, 6))
    fmax = float(np.max(main.frequencies_hz))
    y_top = 1.1 * fmax
    if len(cases) > 1:
        f_lo, f_hi, k_lo, k_hi = _stiffness_band(cases)
        for fl, fh in zip(f_lo, f_hi, strict=True):
            if fh > 0 and fh - fl > 1e-6 * fh:
                ax.axhspan(fl, fh, color="tab:orange", alpha=0.35, lw=0)
        ax.plot(
            [],
            [],
            color="tab:orange",
            alpha=0.5,
            lw=6,
            label=f"range over the {len(cases)} stiffness cases "
            f"({k_lo / 1e6:.1f}-{k_hi / 1e6:.1f} MN/m)",
        )
    for f, sens in zip(main.frequencies_hz, main.mesh_sensitive, strict=True):
        if f <= 0:
            continue
        ax.axhline(
            f,
            color="tab:red" if sens else "0.55",
            lw=1.2 if sens else 0.8,
            ls="-" if sens else "--",
        )
    for f, label, sens in _mode_labels(main, min_gap=0.012 * y_top):
        ax.text(
            f_end_Hz, f, f" {label}", va="center", fontsize=7, color="tab:red" if sens else "0.4"
        )
    x = np.array([f_start_Hz, f_end_Hz])
    for n in orders:
        ax.plot(x, n * x, color="k", lw=1.0)
        # Label each order line just inside the plot, near where it leaves it.
        y_label = min(0.96 * y_top, n * f_end_Hz)
        if y_label / n > f_start_Hz:
            ax.text(y_label / n, y_label, f" {n}x", fontsize=9, ha="left", va="top")
    cr = crossings(main.frequencies_hz, orders, f_start_Hz, f_end_Hz)
    if cr:
        ax.plot(
            [c[3] for c in cr],
            [c[1] for c in cr],
            "o",
            mfc="none",
            mec="tab:blue",
            ms=6,
            label="crossings",
        )
    ax.plot([], [], color="tab:red", label="mesh-sensitive mode")
    ax.plot([], [], color="0.55", ls="--", label="other mode")
    ax.set_xlim(f_start_Hz, f_end_Hz)
    ax.set_ylim(0, y_top)
    ax.set_xlabel("mesh frequency (Hz)")
    ax.set_ylabel("frequency (Hz)")
    ax.set_title(f"Campbell diagram, test mesh {main.k_mesh_N_per_m / 1e6:.1f} MN/m ({main.name})")
    top = ax.secondary_xaxis(
        "top", functions=(lambda fm: 60 * fm / teeth, lambda n: n * teeth / 60)
    )
    top.set_xlabel(f"gear 11 speed (rpm, z = {teeth})")
    ax.legend(loc="upper right", fontsize=8, framealpha=0.9)
    fig.tight_layout()
    return fig


# --------------------------------------------------------------------------- CLI


def _cmd_campbell(args: argparse.Namespace) -> int:
    from pipeline.atomic import savefig, write_text
    from pipeline.config import ConfigError
    from pipeline.params import parse

    params = parse(args.params, "dynamics.campbell:campbell", "dynamics")
    modal = params["modal"]
    if not args.f_end > args.f_start > 0:
        raise ConfigError(
            f"survey range must satisfy 0 < start < end, got start={args.f_start} Hz, "
            f"end={args.f_end} Hz"
        )
    teeth = pair_file.teeth_a(args.pair) if args.pair else int(modal["teeth"])
    cases = read_modal_csv(args.modal)
    orders = modal["campbell_orders"]
    rows = crossing_rows(cases, orders, args.f_start, args.f_end, teeth)
    write_text(args.out, rows_to_csv(rows, CROSSING_COLUMNS))
    if args.figure:
        import matplotlib.pyplot as plt

        fig = plot_campbell(cases, orders, args.f_start, args.f_end, teeth)
        savefig(fig, args.figure, dpi=120)
        plt.close(fig)
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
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
