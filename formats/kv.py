"""``results/dynamics/kv_{case}.csv`` and ``kv_periodic_{case}.csv``: K_V against mesh frequency.

``kv_{case}.csv`` (a survey's windowed dynamic factor, :data:`COLUMNS`): the mesh
frequency of each window (Hz), K_V = peak mesh force / static mesh force, the fraction
of the window with the flanks apart and the number of back-side impacts.
``kv_periodic_{case}.csv`` (harmonic balance, :data:`PERIODIC_COLUMNS`): K_V of the
periodic solution, its TE peak to peak, the least compression (um) and whether contact
is kept (1) or the solution separates the flanks (0; K_V only indicative there).

The dynamics stage writes both (:func:`write`, :func:`write_periodic`); the dynamics
comparison and the report read them (:func:`read`, :func:`read_periodic`), which check
that every column is there with a finite number in every row.
"""

from __future__ import annotations

import csv
import io
from pathlib import Path

import numpy as np

from formats import table

#: Columns of kv_{case}.csv, in order.
COLUMNS = ("mesh_frequency_Hz", "kv", "contact_loss", "back_side_impacts")
#: Columns of kv_periodic_{case}.csv, in order.
PERIODIC_COLUMNS = (
    "mesh_frequency_Hz",
    "kv",
    "te_peak_to_peak_um",
    "min_compression_um",
    "contact_kept",
)


def name(case: str) -> str:
    """File name of a case's survey table: 'linear' -> 'kv_linear.csv'."""
    return f"kv_{case}.csv"


def periodic_name(case: str) -> str:
    """File name of a case's harmonic-balance table: 'linear' -> 'kv_periodic_linear.csv'."""
    return f"kv_periodic_{case}.csv"


def _write(path: str | Path, columns: tuple[str, ...], data: dict) -> None:
    """Six significant digits; the last column (a count or a flag) as an integer."""
    from pipeline.atomic import write_text

    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(columns)
    for row in zip(*(data[c] for c in columns), strict=True):
        w.writerow([f"{float(v):.6g}" for v in row[:-1]] + [int(row[-1])])
    write_text(path, buf.getvalue())


def write(path: str | Path, kv: dict[str, np.ndarray]) -> None:
    """Write a kv_{case}.csv from ``{column: array}`` (the :data:`COLUMNS`)."""
    _write(path, COLUMNS, kv)


def read(path: str | Path) -> dict[str, np.ndarray]:
    """Read a kv_{case}.csv into ``{column: float array}`` (raises ContractError)."""
    return table.read(path, COLUMNS, numeric=COLUMNS)


def write_periodic(path: str | Path, data: dict[str, np.ndarray]) -> None:
    """Write a kv_periodic_{case}.csv from ``{column: array}`` (the :data:`PERIODIC_COLUMNS`)."""
    _write(path, PERIODIC_COLUMNS, data)


def read_periodic(path: str | Path) -> dict[str, np.ndarray]:
    """Read a kv_periodic_{case}.csv into ``{column: float array}`` (raises ContractError)."""
    return table.read(path, PERIODIC_COLUMNS, numeric=PERIODIC_COLUMNS)
