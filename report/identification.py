"""Modal identification of a survey: the H1 FRF of the DTE to the TE excitation, the
LSCF poles and the stable modes compared with the computed natural frequencies.

The estimators are :mod:`report.frf`; this module runs them with the ``analysis.frf``
settings and lays out the tables the report writes (frf.csv, identified_modes.csv).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from formats import history as history_file
from report.frf import Frf, IdentifiedMode, PoleTable, h1_estimate, identified_modes, identify_poles


@dataclass
class Identification:
    """The FRF of one survey, its pole table and the stable modes."""

    frf: Frf
    poles: PoleTable
    modes: list[IdentifiedMode]


def identify(survey: str, p: dict) -> Identification:
    """H1 estimate and LSCF identification of ``survey`` with the ``analysis.frf`` keys ``p``."""
    run = history_file.read(survey, ("time_s", "mesh_frequency_Hz", "dte_um", "excitation_um"))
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
    return Identification(frf, poles, modes)


def frf_table(frf: Frf, f_max_Hz: float) -> dict[str, np.ndarray]:
    """frf.csv: the H1 estimate and the coherence up to ``f_max_Hz``."""
    sel = frf.frequency_Hz <= f_max_Hz
    return {
        "frequency_Hz": frf.frequency_Hz[sel],
        "h1_real": frf.h1.real[sel],
        "h1_imag": frf.h1.imag[sel],
        "h1_abs": np.abs(frf.h1[sel]),
        "coherence": frf.coherence[sel],
    }


def modes_table(modes: list[IdentifiedMode], modal_Hz: np.ndarray) -> dict[str, list]:
    """identified_modes.csv: each stable mode beside the nearest computed natural frequency."""
    nearest = [
        float(modal_Hz[np.argmin(np.abs(modal_Hz - m.frequency_Hz))]) if modal_Hz.size else np.nan
        for m in modes
    ]
    return {
        "identified_frequency_Hz": [m.frequency_Hz for m in modes],
        "identified_damping_ratio": [m.damping_ratio for m in modes],
        "stable_orders": [m.n_stable for m in modes],
        "nearest_modal_frequency_Hz": nearest,
        "relative_difference": [
            (m.frequency_Hz - n) / n if n else np.nan for m, n in zip(modes, nearest, strict=True)
        ],
    }
