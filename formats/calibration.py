"""``results/fem/calibration.csv`` and ``calibration.json``: the tip-relief calibration.

The CSV (:data:`COLUMNS`) holds one row per swept tip relief v_max (um): the FE secant
midrange, minimum, maximum and mean mesh stiffness (MN/m) and the loaded static TE
peak to peak (um) at the nominal torque. The JSON holds the interpolated v_max and
its check (:data:`RESULT_KEYS`). The FE stage writes both (:func:`write_curve`,
:func:`write_result`); its calibration figure reads them (:func:`read_curve`,
:func:`read_result`).
"""

from __future__ import annotations

import io
from pathlib import Path
from typing import Any

import numpy as np

from formats import objects, table
from formats.table import ContractError

CSV_NAME = "calibration.csv"
JSON_NAME = "calibration.json"
#: Columns of calibration.csv, in order.
COLUMNS = (
    "v_max_um",
    "k_midrange_MN_per_m",
    "k_min_MN_per_m",
    "k_max_MN_per_m",
    "k_mean_MN_per_m",
    "lste_pp_um",
)
#: Numbers calibration.json always holds.
RESULT_KEYS = (
    "v_max_um",
    "target_k_midrange_MN_per_m",
    "k_midrange_at_v_max_MN_per_m",
    "relative_difference",
    "torque_Nm",
)


def write_curve(path: str | Path, v_max_um: np.ndarray, rows: list[dict[str, float]]) -> None:
    """One row per swept v_max; ``rows`` hold the stiffness figures (the other columns)."""
    from pipeline.atomic import write_text

    buf = io.StringIO()
    buf.write(",".join(COLUMNS) + "\n")
    for v, r in zip(v_max_um, rows, strict=True):
        buf.write(f"{float(v):.6g}," + ",".join(f"{r[c]:.6f}" for c in COLUMNS[1:]) + "\n")
    write_text(path, buf.getvalue())


def read_curve(path: str | Path) -> dict[str, np.ndarray]:
    """The curve, every column present with a finite number in every row."""
    return table.read(path, required=COLUMNS, numeric=COLUMNS)


def write_result(path: str | Path, result: dict[str, Any]) -> None:
    """The interpolated v_max and its check (at least :data:`RESULT_KEYS`)."""
    from pipeline.atomic import write_json

    write_json(path, result)


def read_result(path: str | Path) -> dict[str, Any]:
    """calibration.json, checked for the :data:`RESULT_KEYS` as finite numbers."""
    data = objects.read(path, "calibration result")
    bad = objects.non_finite(data, RESULT_KEYS)
    if bad:
        raise ContractError(f"{path}: missing or non-finite {', '.join(bad)}")
    return data
