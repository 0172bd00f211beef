"""Undamped, free-free modal analysis of the rig with the test mesh at constant stiffness.

The generalized eigenproblem ``K phi = omega^2 M phi`` is solved with
:func:`scipy.linalg.eigh`, which returns mass-normalised mode shapes
(``phi^T M phi = I``). The rig is free-free (no element is tied to the ground;
the motor enters by its inertia only), so there is one rigid-body mode at 0 Hz,
the loop rotation of :func:`dynamics.rig.loop_ratios`. (The time integration
holds the motor at its scheduled speed instead; that grounds element 1 and moves
only the motor mode, 50 Hz free-free, to about 16 Hz; the other modes change by
less than 0.1 Hz.)

Test-mesh strain energy and sensitivity
---------------------------------------
With ``K = K_rest + k v v^T`` (``v`` the test mesh's coupling vector) and
mass-normalised modes, the first-order eigenvalue sensitivity is
``d(omega_j^2) / dk = (v . phi_j)^2``, so

    d ln(omega_j^2) / d ln k = k (v . phi_j)^2 / omega_j^2 = e_j,

the fraction of mode ``j``'s strain energy ``phi^T K phi / 2 = omega^2 / 2``
stored in the test mesh. Hence ``d ln f_j / d ln k = e_j / 2``: the energy
fraction *is* the stiffness sensitivity, and a mode is flagged
``mesh_sensitive`` when ``e_j / 2`` exceeds ``dynamics.modal.sensitivity_threshold``.
(The tests check this against a finite difference.)
"""

from __future__ import annotations

import argparse
import csv
import io
import math
import sys
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import scipy.linalg

from dynamics.rig import Rig, RigError, assemble, load_rig
from formats.labels import number
from pipeline.config import ConfigError

#: Config keys each subcommand reads; the rules pass exactly these (pipeline/params.py).
PARAMS = {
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
}

#: Columns of results/dynamics/modal.csv.
MODAL_COLUMNS = (
    "case",
    "k_mesh_N_per_m",
    "mode",
    "frequency_hz",
    "mesh_energy_fraction",
    "mesh_sensitive",
)


class TableError(ValueError):
    """An input table (FE LTCA table, modal.csv) is missing or lacks what is needed."""


@dataclass(frozen=True)
class ModalResult:
    """Modes of the rig at one test-mesh stiffness (modes in ascending frequency).

    Attributes
    ----------
    k_mesh_N_per_m
        Test-mesh stiffness used (N/m).
    omega2
        Eigenvalues ``omega^2`` (rad^2/s^2); the rigid-body one clipped to 0.
    frequencies_hz
        Natural frequencies (Hz).
    shapes
        Mass-normalised mode shapes, one column per mode (rad per sqrt(kg m^2));
        sign fixed so that the largest component is positive.
    mesh_energy_fraction
        Fraction of each mode's strain energy in the test mesh (-), 0 for the
        rigid-body mode.
    ids
        Element ids of the rows of ``shapes``.
    """

    k_mesh_N_per_m: float
    omega2: np.ndarray
    frequencies_hz: np.ndarray
    shapes: np.ndarray
    mesh_energy_fraction: np.ndarray
    ids: tuple[int, ...]

    @property
    def sensitivity(self) -> np.ndarray:
        """``d ln f / d ln k_mesh`` of every mode (-), equal to half the energy fraction."""
        return 0.5 * self.mesh_energy_fraction

    def sensitive(self, threshold: float) -> np.ndarray:
        """Boolean mask of modes with ``d ln f / d ln k_mesh > threshold``."""
        return self.sensitivity > threshold


def modal_analysis(rig: Rig, k_mesh_N_per_m: float | None = None) -> ModalResult:
    """Undamped free-free modes of ``rig`` with the test mesh at ``k_mesh_N_per_m``.

    Parameters
    ----------
    rig
        The rig model.
    k_mesh_N_per_m
        Test-mesh stiffness (N/m); default: the rig file's value.
    """
    mats = assemble(rig, k_mesh_N_per_m)
    omega2, shapes = scipy.linalg.eigh(mats.K, mats.M)
    # Round-off leaves the rigid-body eigenvalue at about +-1e-9 of the largest one.
    tiny = 1e-10 * float(np.max(np.abs(omega2)))
    omega2 = np.where(omega2 < tiny, 0.0, omega2)
    # Deterministic signs: largest-magnitude component positive.
    big = np.argmax(np.abs(shapes), axis=0)
    shapes = shapes * np.sign(shapes[big, np.arange(shapes.shape[1])])
    with np.errstate(divide="ignore", invalid="ignore"):
        energy = np.where(omega2 > 0, mats.k_test * (mats.v_test @ shapes) ** 2 / omega2, 0.0)
    return ModalResult(
        k_mesh_N_per_m=mats.k_test,
        omega2=omega2,
        frequencies_hz=np.sqrt(omega2) / (2.0 * math.pi),
        shapes=shapes,
        mesh_energy_fraction=np.clip(energy, 0.0, 1.0),
        ids=mats.ids,
    )


# --------------------------------------------------------------------------- stiffness cases


@dataclass(frozen=True)
class StiffnessCase:
    """A named test-mesh stiffness (N/m) for which the modes are computed."""

    name: str
    k_mesh_N_per_m: float


def configured_cases(k_values_N_per_m: Iterable[float]) -> list[StiffnessCase]:
    """Cases named ``k_{value}MN_per_m`` from the configured stiffness list."""
    cases = []
    for k in k_values_N_per_m:
        k = float(k)
        if not (k > 0 and math.isfinite(k)):
            raise ConfigError(
                f"dynamics.modal.k_mesh_cases_N_per_m: {k!r} is not allowed: must be > 0 N/m"
            )
        cases.append(StiffnessCase(f"k_{number(k / 1e6)}MN_per_m", k))
    return cases


def fe_cases(ltca_paths: Sequence[str | Path]) -> list[StiffnessCase]:
    """Minimum, midrange and maximum secant mesh stiffness of each FE table.

    ``ltca_{torque}Nm.csv`` (column ``k_secant_N_per_m``) gives the cases
    ``fe_{torque}Nm_min``, ``fe_{torque}Nm_midrange`` and ``fe_{torque}Nm_max``;
    midrange = (max + min) / 2 as in the paper.
    """
    from dynamics import meshtable

    cases = []
    for path in ltca_paths:
        path = Path(path)
        torque = path.stem.removeprefix("ltca_")
        try:
            # the runs' reader of the same table, so that modal accepts exactly what
            # the runs accept (columns, numbers, one complete period, a whole last line)
            table = meshtable.read_ltca_table(path)
        except meshtable.MeshTableError as err:
            raise TableError(f"FE mesh table: {err}") from None
        # the paper's modal stiffness is the secant one; a table from outside may
        # carry only the tangent stiffness
        k = table.k_secant_N_per_m
        if k is None:
            k = table.k_tangent_N_per_m
        kmin, kmax = float(k.min()), float(k.max())
        cases += [
            StiffnessCase(f"fe_{torque}_min", kmin),
            StiffnessCase(f"fe_{torque}_midrange", 0.5 * (kmin + kmax)),
            StiffnessCase(f"fe_{torque}_max", kmax),
        ]
    return cases


def modal_rows(rig: Rig, cases: Sequence[StiffnessCase], threshold: float) -> list[dict]:
    """One row per (case, mode) with the columns of :data:`MODAL_COLUMNS`."""
    rows = []
    for case in cases:
        res = modal_analysis(rig, case.k_mesh_N_per_m)
        flags = res.sensitive(threshold)
        for j in range(rig.n_dof):
            rows.append(
                {
                    "case": case.name,
                    "k_mesh_N_per_m": res.k_mesh_N_per_m,
                    "mode": j + 1,
                    "frequency_hz": float(res.frequencies_hz[j]),
                    "mesh_energy_fraction": float(res.mesh_energy_fraction[j]),
                    "mesh_sensitive": bool(flags[j]),
                }
            )
    return rows


def rows_to_csv(rows: Sequence[dict], columns: Sequence[str]) -> str:
    """CSV text (header + rows); floats with enough digits to round-trip."""
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(columns)
    for row in rows:
        writer.writerow([_fmt(row[c]) for c in columns])
    return buf.getvalue()


def _fmt(x) -> str:
    if isinstance(x, bool):
        return "true" if x else "false"
    if isinstance(x, float):
        return repr(x)
    return str(x)


def modal_damping_ratios(rig: Rig, res: ModalResult) -> np.ndarray:
    """Damping ratio of each undamped mode, ``phi^T C phi / (2 omega)`` (-).

    First-order (light, non-proportional damping) estimate from the rig's
    connection dampers with the test mesh at ``res.k_mesh_N_per_m``; exact for a
    single connection. The rigid-body mode gets 0.
    """
    C = assemble(rig, res.k_mesh_N_per_m).C
    cjj = np.einsum("ij,ik,kj->j", res.shapes, C, res.shapes)
    omega = np.sqrt(res.omega2)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(omega > 0, cjj / (2.0 * omega), 0.0)


def modal_summary(
    rig: Rig,
    case: StiffnessCase,
    threshold: float,
    published: dict | None = None,
) -> dict:
    """JSON-ready summary of one case, compared with the published modes when given.

    ``published`` is the ``natural_frequencies_computed_Hz`` block of
    data/published_results.yaml; the comparison is made only when its
    ``mesh_stiffness_MN_per_m`` equals the case's stiffness.
    """
    res = modal_analysis(rig, case.k_mesh_N_per_m)
    zeta = modal_damping_ratios(rig, res)
    flags = res.sensitive(threshold)
    ref = None
    if published and math.isclose(
        float(published["mesh_stiffness_MN_per_m"]) * 1e6, case.k_mesh_N_per_m, rel_tol=1e-9
    ):
        ref = np.asarray(published["modes"], dtype=float)
        if ref.shape != res.frequencies_hz.shape:
            raise TableError(
                f"published list has {ref.size} modes, the rig {res.frequencies_hz.size}"
            )
    modes = []
    for j in range(rig.n_dof):
        entry = {
            "mode": j + 1,
            "frequency_hz": float(res.frequencies_hz[j]),
            "mesh_energy_fraction": float(res.mesh_energy_fraction[j]),
            "d_ln_f_d_ln_k_mesh": float(res.sensitivity[j]),
            "mesh_sensitive": bool(flags[j]),
            "damping_ratio": float(zeta[j]),
        }
        if ref is not None:
            entry["published_hz"] = float(ref[j])
            entry["relative_error"] = (
                float((res.frequencies_hz[j] - ref[j]) / ref[j]) if ref[j] > 0 else None
            )
        modes.append(entry)
    out = {
        "case": case.name,
        "k_mesh_N_per_m": res.k_mesh_N_per_m,
        "sensitivity_threshold": threshold,
        "mesh_sensitive_modes": [j + 1 for j in np.flatnonzero(flags)],
        "modes": modes,
    }
    if ref is not None:
        errors = [abs(m["relative_error"]) for m in modes if m["relative_error"] is not None]
        out["max_abs_relative_error"] = max(errors)
        out["published_mesh_sensitive_modes"] = list(published.get("mesh_sensitive_modes", []))
    return out


def mode_shape_rows(case: str, res: ModalResult) -> list[dict]:
    """Long table of mass-normalised mode shapes: one row per (mode, element)."""
    rows = []
    for j in range(res.shapes.shape[1]):
        for i, eid in enumerate(res.ids):
            rows.append(
                {
                    "case": case,
                    "mode": j + 1,
                    "frequency_hz": float(res.frequencies_hz[j]),
                    "element": eid,
                    "amplitude_rad": float(res.shapes[i, j]),
                }
            )
    return rows


MODE_SHAPE_COLUMNS = ("case", "mode", "frequency_hz", "element", "amplitude_rad")


# --------------------------------------------------------------------------- figure


def plot_mode_shapes(res: ModalResult, threshold: float, title: str = ""):
    """Figure: per mode, the amplitude of each element (normalised to max |.| = 1).

    The test gears 11 and 12 are drawn in red; a mesh-sensitive mode's panel
    title is bold.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = res.shapes.shape[1]
    ncol = 3
    nrow = math.ceil(n / ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(11, 1.6 * nrow + 0.8), sharex=True, sharey=True)
    axes = np.atleast_1d(axes).ravel()
    x = np.arange(len(res.ids))
    colors = ["tab:red" if eid in (11, 12) else "tab:blue" for eid in res.ids]
    flags = res.sensitive(threshold)
    for j in range(n):
        ax = axes[j]
        phi = res.shapes[:, j]
        ax.bar(x, phi / np.max(np.abs(phi)), color=colors, width=0.7)
        ax.axhline(0.0, color="k", lw=0.5)
        ax.set_title(
            f"mode {j + 1}: {res.frequencies_hz[j]:.0f} Hz, "
            f"mesh energy {100 * res.mesh_energy_fraction[j]:.1f} %",
            fontsize=8,
            fontweight="bold" if flags[j] else "normal",
        )
        ax.set_ylim(-1.15, 1.15)
        ax.tick_params(labelsize=7)
    for ax in axes[n:]:
        ax.set_visible(False)
    for ax in axes[-ncol:]:
        ax.set_xticks(x, [str(i) for i in res.ids], fontsize=6)
        ax.set_xlabel("element", fontsize=8)
    fig.suptitle(
        title
        or f"Mode shapes, test mesh {res.k_mesh_N_per_m / 1e6:.1f} MN/m "
        "(red: test gears 11, 12; bold: mesh-sensitive)",
        fontsize=10,
    )
    fig.tight_layout()
    return fig


# --------------------------------------------------------------------------- linear FRF

#: Columns of results/dynamics/modal_frf.csv.
FRF_COLUMNS = (
    "frequency_Hz",
    "dte_per_te_abs",
    "dte_per_te_phase_deg",
    "force_per_k_te_abs",
)


def te_frf(
    rig: Rig, k_mesh_N_per_m: float | None, frequencies_hz: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Linear response of the rig to a harmonic transmission-error excitation.

    With the test-mesh force ``F = k (a - e) + c a'`` (``a = v . theta`` the
    approach, i.e. the dynamic transmission error; damper on the approach rate,
    as in the time integration) and ``e = E exp(i w t)``:
    ``(K + i w C - w^2 M) theta = v k E``. Returns the complex ratios
    ``H = a / e`` (DTE per unit TE; -> 0 far above the modes, where the test gears
    stand still and the teeth absorb the whole TE) and ``F / (k e)`` (dynamic
    mesh force per static force of the same TE), at ``frequencies_hz`` (> 0).

    The linear-time-invariant counterpart of a survey's H1 estimate of DTE
    against the excitation (the constant stiffness ``k`` stands for ``k(xi)``).
    """
    f = np.asarray(frequencies_hz, dtype=float)
    if np.any(f <= 0):
        raise ValueError("FRF frequencies must be > 0 Hz (the rig is free-free)")
    mats = assemble(rig, k_mesh_N_per_m)
    w = 2.0 * math.pi * f
    Z = mats.K[None] + 1j * w[:, None, None] * mats.C[None] - (w**2)[:, None, None] * mats.M[None]
    rhs = np.broadcast_to(mats.k_test * mats.v_test, (f.size, rig.n_dof))[..., None]
    theta = np.linalg.solve(Z, rhs.astype(complex))[..., 0]
    h = theta @ mats.v_test
    force = h * (1.0 + 1j * w * mats.c_test / mats.k_test) - 1.0
    return h, force


def frf_rows(frequencies_hz: np.ndarray, h: np.ndarray, force: np.ndarray) -> list[dict]:
    """Rows of :data:`FRF_COLUMNS`."""
    return [
        {
            "frequency_Hz": float(fi),
            "dte_per_te_abs": float(abs(hi)),
            "dte_per_te_phase_deg": float(np.degrees(np.angle(hi))),
            "force_per_k_te_abs": float(abs(gi)),
        }
        for fi, hi, gi in zip(frequencies_hz, h, force, strict=True)
    ]


def plot_frf(
    res: ModalResult,
    frequencies_hz: np.ndarray,
    h: np.ndarray,
    force: np.ndarray,
    threshold: float,
    survey_Hz: tuple[float, float] | None = None,
):
    """Figure: |DTE/TE| and |F/(k TE)| against frequency, natural frequencies marked."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(9, 5))
    if survey_Hz is not None:
        ax.axvspan(*survey_Hz, color="0.92", lw=0, label="survey range (1x)")
    ax.semilogy(frequencies_hz, np.abs(h), color="tab:blue", label="|DTE / TE|")
    ax.semilogy(frequencies_hz, np.abs(force), color="tab:green", lw=1.0,
                label="|F_dyn / (k TE)|")  # fmt: skip
    flags = res.sensitive(threshold)
    for j, f in enumerate(res.frequencies_hz):
        if 0 < f <= frequencies_hz[-1]:
            ax.axvline(f, color="tab:red" if flags[j] else "0.7", lw=0.6, ls="--")
    ax.set_xlim(frequencies_hz[0], frequencies_hz[-1])
    ax.set_xlabel("excitation frequency (Hz)")
    ax.set_ylabel("ratio (-)")
    ax.set_title(
        f"Linear response to a harmonic transmission error, test mesh "
        f"{res.k_mesh_N_per_m / 1e6:.1f} MN/m (dashed: natural frequencies, red: mesh-sensitive)",
        fontsize=9,
    )
    ax.legend(fontsize=8, loc="upper right")
    fig.tight_layout()
    return fig


def plot_stiffness_sweep(
    rig: Rig,
    k_nominal_N_per_m: float,
    threshold: float,
    k_marks: Sequence[StiffnessCase] = (),
    decades: float = 1.0,
    n: int = 81,
):
    """Figure: natural frequencies against the test-mesh stiffness (log axis).

    Spans ``decades`` either side of ``k_nominal_N_per_m``; modes flagged
    mesh-sensitive at the nominal stiffness are red. Vertical lines mark the
    stiffness cases ``k_marks``.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ks = k_nominal_N_per_m * np.logspace(-decades, decades, n)
    f = np.array([modal_analysis(rig, k).frequencies_hz for k in ks])
    flags = modal_analysis(rig, k_nominal_N_per_m).sensitive(threshold)
    fig, ax = plt.subplots(figsize=(8, 6))
    for j in range(1, rig.n_dof):
        ax.plot(
            ks / 1e6, f[:, j], color="tab:red" if flags[j] else "0.55", lw=1.3 if flags[j] else 0.9
        )
        ax.text(
            ks[-1] / 1e6,
            f[-1, j],
            f" {j + 1}",
            fontsize=7,
            va="center",
            color="tab:red" if flags[j] else "0.4",
        )
    for case in k_marks:
        ax.axvline(case.k_mesh_N_per_m / 1e6, color="tab:blue", lw=0.8, ls=":")
    ax.set_xscale("log")
    ax.set_xlabel("test-mesh stiffness (MN/m)")
    ax.set_ylabel("natural frequency (Hz)")
    ax.set_title(
        "Rig natural frequencies vs test-mesh stiffness (red: mesh-sensitive at "
        f"{k_nominal_N_per_m / 1e6:.1f} MN/m; dotted: analysed cases)",
        fontsize=9,
    )
    ax.set_ylim(0, 1.05 * f[:, -1].max())
    fig.tight_layout()
    return fig


# --------------------------------------------------------------------------- CLI


def _load(rig_arg: str | None, params: dict) -> Rig:
    return load_rig(rig_arg or params["rig_file"])


def _cmd_modal(args: argparse.Namespace) -> int:
    from pipeline.cli import check_arg
    from pipeline.params import parse

    params = parse(args.params, f"dynamics.modal:{args.command}", "dynamics")
    if args.k_mesh is not None:
        check_arg(args.k_mesh, "dynamics.modal.k_mesh_cases_N_per_m", "--k-mesh")
    rig = _load(args.rig, params)
    res = modal_analysis(rig, args.k_mesh)
    rows = [
        {
            "mode": j + 1,
            "frequency_hz": float(res.frequencies_hz[j]),
            "mesh_energy_fraction": float(res.mesh_energy_fraction[j]),
        }
        for j in range(rig.n_dof)
    ]
    sys.stdout.write(rows_to_csv(rows, ("mode", "frequency_hz", "mesh_energy_fraction")))
    return 0


def _cmd_modal_table(args: argparse.Namespace) -> int:
    from pipeline.atomic import savefig, write_json, write_text
    from pipeline.params import parse

    params = parse(args.params, f"dynamics.modal:{args.command}", "dynamics")
    modal = params["modal"]
    rig = _load(args.rig, params)
    cases = configured_cases(modal["k_mesh_cases_N_per_m"])
    if args.ltca:
        cases += fe_cases(args.ltca)
    threshold = modal["sensitivity_threshold"]
    rows = modal_rows(rig, cases, threshold)
    write_text(args.out, rows_to_csv(rows, MODAL_COLUMNS))
    first = modal_analysis(rig, cases[0].k_mesh_N_per_m)
    if args.shapes_out:
        write_text(
            args.shapes_out, rows_to_csv(mode_shape_rows(cases[0].name, first), MODE_SHAPE_COLUMNS)
        )
    if args.summary_out:
        published = None
        if args.published:
            import yaml

            data = yaml.safe_load(Path(args.published).read_text())
            published = data["natural_frequencies_computed_Hz"]
        write_json(args.summary_out, modal_summary(rig, cases[0], threshold, published))
    if args.figure:
        import matplotlib.pyplot as plt

        fig = plot_mode_shapes(first, threshold)
        savefig(fig, args.figure, dpi=120)
        plt.close(fig)
    if args.sweep_figure:
        import matplotlib.pyplot as plt

        fig = plot_stiffness_sweep(rig, cases[0].k_mesh_N_per_m, threshold, cases)
        savefig(fig, args.sweep_figure, dpi=120)
        plt.close(fig)
    return 0


def _cmd_modal_frf(args: argparse.Namespace) -> int:
    from pipeline.atomic import savefig, write_text
    from pipeline.cli import check_arg
    from pipeline.params import parse

    params = parse(args.params, f"dynamics.modal:{args.command}", "dynamics")
    modal = params["modal"]
    if args.k_mesh is not None:
        check_arg(args.k_mesh, "dynamics.modal.k_mesh_cases_N_per_m", "--k-mesh")
    rig = _load(args.rig, params)
    k = float(modal["k_mesh_cases_N_per_m"][0]) if args.k_mesh is None else args.k_mesh
    if not args.f_max > args.f_min > 0:
        raise ConfigError(
            f"FRF range must satisfy 0 < f_min < f_max, got {args.f_min} Hz .. {args.f_max} Hz"
        )
    f = np.linspace(args.f_min, args.f_max, args.points)
    h, force = te_frf(rig, k, f)
    write_text(args.out, rows_to_csv(frf_rows(f, h, force), FRF_COLUMNS))
    if args.figure:
        import matplotlib.pyplot as plt

        survey = (args.survey_start, args.survey_end) if args.survey_start else None
        fig = plot_frf(modal_analysis(rig, k), f, h, force, modal["sensitivity_threshold"], survey)
        savefig(fig, args.figure, dpi=120)
        plt.close(fig)
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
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


__all__ = [
    "MODAL_COLUMNS",
    "ModalResult",
    "RigError",
    "StiffnessCase",
    "TableError",
    "configured_cases",
    "fe_cases",
    "modal_analysis",
    "modal_damping_ratios",
    "modal_summary",
    "modal_rows",
    "plot_frf",
    "plot_mode_shapes",
    "te_frf",
    "plot_stiffness_sweep",
    "register",
]
