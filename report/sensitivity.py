"""The table of a sensitivity study: per swept value, the survey's peak K_V."""

from __future__ import annotations

import numpy as np


def sensitivity_rows(curves: list[tuple[float, dict]]) -> dict[str, list]:
    """Per swept value: the peak K_V, its mesh frequency and the largest contact loss."""
    rows: dict[str, list] = {
        "value": [],
        "kv_max": [],
        "mesh_frequency_at_max_Hz": [],
        "contact_loss_max": [],
    }
    for v, t in sorted(curves, key=lambda c: c[0]):
        i = int(np.nanargmax(t["kv"]))
        rows["value"].append(v)
        rows["kv_max"].append(float(t["kv"][i]))
        rows["mesh_frequency_at_max_Hz"].append(float(t["mesh_frequency_Hz"][i]))
        rows["contact_loss_max"].append(float(np.nanmax(t["contact_loss"])))
    return rows
