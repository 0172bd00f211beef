"""One torque's FE results read back through their table, ``ltca_{T}Nm.csv``.

The FE stage writes the table and its ``.npz`` twin from the same solve
(``fem gather``); the dynamics reads the table. The FE summary and figures take every
quantity the table holds from it too (:func:`with_table`), and from the twin only what
the table lacks (pressure distributions, gauge fields), so an edit of the table
reaches every consumer alike.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from formats import ltca as ltca_file


def with_table(res: dict, table: str | Path, rb: float) -> dict:
    """``res`` (one torque's FE results) with every quantity its CSV table holds from it.

    ``ltca_{T}Nm.csv`` is what the dynamics reads; the FE summary and figures take the
    same numbers from it, so a hand edit of the table reaches every consumer alike. The
    table's phases must be the results' (the table was written from them).

    Raises
    ------
    ContractError
        Naming the table when its rows are not the results' phases.
    """
    from formats.table import ContractError
    from formats.table import read as read_table

    share = [ltca_file.load_share_column(int(j)) for j in res["pairs"]]
    t = read_table(table, (*ltca_file.COLUMNS, *share), (*ltca_file.COLUMNS, *share))
    if len(t["mesh_phase"]) != len(res["xi"]) or not np.allclose(
        t["mesh_phase"], res["xi"], rtol=0.0, atol=1e-9
    ):
        raise ContractError(
            f"{table}: its mesh_phase rows are not the phases of the FE results it was written "
            "from (rerun the rule fem_gather, which writes both)"
        )
    out = dict(res)
    out["q"] = t["lste_um"] * 1e-6 / rb  # the dynamics reads lste_um
    out["ksec"] = t["k_secant_N_per_m"]
    out["e0"] = t["e0_um"] * 1e-6
    out["ktan"] = t["k_tangent_N_per_m"]
    out["pmax"] = t["max_contact_pressure_MPa"] * 1e6
    out["npairs"] = t["pairs_in_contact"]
    out["roll_deg"] = t["roll_angle_deg"]
    out["share"] = np.column_stack([t[c] for c in share])
    return out


def secant_stiffness(res: dict, rb: float) -> np.ndarray:
    """``k_secant`` (N/m) of the results: the table's when read with it, else ``M / (rb^2 q)``."""
    if "ksec" in res:
        return np.asarray(res["ksec"], float)
    return float(res["torque_Nm"]) / (rb**2 * res["q"])


def stiffness_stats(res: dict, rb: float) -> dict:
    """Stiffness (MN/m) and loaded transmission error (um) figures of a sweep's results.

    Here, beside the table reader, rather than in :mod:`fem.sweep`: the summary job reads
    finished results and needs none of the FE solver's imports.
    """
    k = secant_stiffness(res, rb) / 1e6
    lste = rb * res["q"] * 1e6
    return {
        "k_midrange_MN_per_m": float((k.max() + k.min()) / 2),
        "k_min_MN_per_m": float(k.min()),
        "k_max_MN_per_m": float(k.max()),
        "k_mean_MN_per_m": float(k.mean()),
        "lste_pp_um": float(lste.max() - lste.min()),
        "lste_mean_um": float(lste.mean()),
    }
