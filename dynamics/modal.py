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

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import scipy.linalg

from dynamics.rig import Rig, RigError, assemble
from formats import modal as modal_file
from formats.labels import number
from pipeline.config import ConfigError

#: Columns of results/dynamics/modal.csv (:mod:`formats.modal`).
MODAL_COLUMNS = modal_file.COLUMNS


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


def stiffness_sweep(
    rig: Rig, k_nominal_N_per_m: float, threshold: float, decades: float = 1.0, n: int = 81
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Natural frequencies over ``decades`` either side of ``k_nominal_N_per_m``.

    Returns the stiffnesses (N/m), the frequencies (Hz, one row per stiffness) and
    the mesh-sensitive flags of the modes at the nominal stiffness.
    """
    ks = k_nominal_N_per_m * np.logspace(-decades, decades, n)
    f = np.array([modal_analysis(rig, k).frequencies_hz for k in ks])
    return ks, f, modal_analysis(rig, k_nominal_N_per_m).sensitive(threshold)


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
    "stiffness_sweep",
    "te_frf",
]
