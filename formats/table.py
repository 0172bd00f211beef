"""CSV tables with a header row: the reader and writer the other formats build on.

:func:`read` returns ``{column: array}`` (numbers as floats, other columns as strings)
and checks the columns a consumer needs; :func:`write` writes ``{column: values}``
atomically, floats with all their digits (``repr``).
"""

from __future__ import annotations

import csv
from collections.abc import Callable
from pathlib import Path

import numpy as np


class ContractError(ValueError):
    """A result file does not hold what its format promises (names the file)."""


def read(
    path: str | Path,
    required: tuple[str, ...] = (),
    numeric: tuple[str, ...] | Callable[[str], bool] = (),
) -> dict[str, np.ndarray]:
    """Read a CSV with a header row into ``{column: float array}``.

    Non-numeric columns are kept as string arrays, except the ``numeric`` ones (the
    names, or a test of a name for tables whose columns are not known in advance),
    which must hold a finite number in every row.

    Raises
    ------
    ContractError
        Naming the file (and column, row) when it is unreadable, lacks a required
        column or has an empty, non-numeric or non-finite value in a numeric column.
    """
    path = Path(path)
    try:
        with path.open(newline="", encoding="utf-8") as fh:
            reader = csv.reader(fh)
            try:
                header = [h.strip() for h in next(reader)]
            except StopIteration:
                raise ContractError(f"{path}: empty file") from None
            rows = [r for r in reader if r]
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        raise ContractError(f"{path}: cannot read the table: {exc}") from None
    if "" in header or len(set(header)) != len(header):
        raise ContractError(f"{path}: empty or duplicate column name in header {header}")
    missing = [c for c in required if c not in header]
    if missing:
        raise ContractError(
            f"{path}: missing column(s) {', '.join(missing)}; found {', '.join(header)}"
        )
    cols: dict[str, np.ndarray] = {}
    for j, name in enumerate(header):
        values = [r[j].strip() if j < len(r) else "" for r in rows]
        try:
            cols[name] = np.array([float(v) if v != "" else np.nan for v in values])
        except ValueError:
            cols[name] = np.array(values)
        if numeric(name) if callable(numeric) else name in numeric:
            if cols[name].dtype.kind == "f":  # parsed: an empty cell is NaN, so not finite
                bad = np.flatnonzero(~np.isfinite(cols[name])).tolist()
            else:
                bad = [i for i, v in enumerate(values) if not is_number(v)]
            if bad:
                i = bad[0]
                raise ContractError(
                    f"{path}: column {name!r}, data row {i + 1}: "
                    f"{values[i]!r} is not a finite number"
                )
    return cols


def is_number(text: str) -> bool:
    """Whether ``text`` is a finite number."""
    try:
        return np.isfinite(float(text))
    except ValueError:
        return False


def write(path: str | Path, columns: dict[str, np.ndarray | list]) -> None:
    """Write ``{column: values}`` as CSV atomically."""
    from pipeline.atomic import atomic_path

    names = list(columns)
    n = len(next(iter(columns.values()))) if columns else 0
    with atomic_path(path) as tmp, tmp.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(names)
        for i in range(n):
            w.writerow([_fmt(columns[c][i]) for c in names])


def _fmt(v):
    if isinstance(v, float | np.floating):
        return repr(float(v))
    if isinstance(v, np.integer):
        return int(v)
    return v
