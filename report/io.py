"""Readers of the upstream stages' result files (the contracts in CONVENTIONS.md).

Each reader checks the columns / datasets it needs and raises :class:`ContractError`
naming the file and what is missing, so that a change in an upstream format fails
loudly here instead of producing a wrong figure.
"""

from __future__ import annotations

import csv
import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

#: Datasets every survey / steady-state HDF5 file holds.
SURVEY_DATASETS = (
    "time_s",
    "mesh_frequency_Hz",
    "dte_um",
    "excitation_um",
    "mesh_force_N",
    "contact_state",
    "accel_11_rad_per_s2",
    "accel_12_rad_per_s2",
)
#: Attributes every survey / steady-state HDF5 file holds.
SURVEY_ATTRS = (
    "torque_Nm",
    "static_mesh_force_N",
    "mesh_model",
    "mesh_damping_ratio",
    "sample_rate_Hz",
)


class ContractError(ValueError):
    """An upstream result file does not hold what its contract promises."""


@dataclass
class Run:
    """One simulated time history (a survey or a steady-state run), SI units except TE in um."""

    time_s: np.ndarray
    mesh_frequency_Hz: np.ndarray
    dte_um: np.ndarray
    excitation_um: np.ndarray
    mesh_force_N: np.ndarray
    contact_state: np.ndarray
    accel_11_rad_per_s2: np.ndarray
    accel_12_rad_per_s2: np.ndarray
    attrs: dict = field(default_factory=dict)

    @property
    def static_mesh_force_N(self) -> float:
        return float(self.attrs["static_mesh_force_N"])

    @property
    def sample_rate_Hz(self) -> float:
        return float(self.attrs["sample_rate_Hz"])


def read_run(path: str | Path, datasets: tuple[str, ...] = SURVEY_DATASETS) -> Run:
    """Read a ``survey_{case}.h5`` or ``steady_{f}Hz.h5`` file.

    Datasets not in ``datasets`` are filled with empty arrays (saves memory when a
    figure needs only a few of them).
    """
    import h5py

    path = Path(path)
    if not path.is_file():
        raise ContractError(f"run file not found: {path}")
    try:
        with h5py.File(path, "r") as h5:
            missing = [d for d in datasets if d not in h5]
            if missing:
                raise ContractError(f"{path}: missing dataset(s) {', '.join(missing)}")
            attrs = {k: _plain(v) for k, v in h5.attrs.items()}
            miss_attrs = [a for a in SURVEY_ATTRS if a not in attrs]
            if miss_attrs:
                raise ContractError(f"{path}: missing attribute(s) {', '.join(miss_attrs)}")
            data = {
                d: (np.asarray(h5[d][()]) if d in datasets else np.empty(0))
                for d in SURVEY_DATASETS
            }
    except (OSError, KeyError, RuntimeError) as exc:  # truncated, corrupt or not HDF5
        raise ContractError(
            f"{path}: not a readable HDF5 run file ({exc}); delete it and rerun the rule "
            "that writes it (snakemake --cores 2 re-creates a missing output)"
        ) from None
    return Run(**data, attrs=attrs)


def _plain(value):
    if isinstance(value, bytes):
        return value.decode()
    if hasattr(value, "item") and np.ndim(value) == 0:
        return value.item()
    return value


def write_run(path: str | Path, run: Run) -> None:
    """Write a :class:`Run` in the survey contract format (used by tests and fixtures)."""
    import h5py

    from pipeline.atomic import atomic_path

    with atomic_path(path) as tmp, h5py.File(tmp, "w") as h5:
        for name in SURVEY_DATASETS:
            h5.create_dataset(name, data=getattr(run, name))
        for key, value in run.attrs.items():
            h5.attrs[key] = value


def read_table(
    path: str | Path, required: tuple[str, ...] = (), numeric: tuple[str, ...] = ()
) -> dict[str, np.ndarray]:
    """Read a CSV with a header row into ``{column: float array}``.

    Non-numeric columns are kept as string arrays, except the ``numeric`` ones,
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
        if name in numeric:
            bad = [i for i, v in enumerate(values) if not _is_number(v)]
            if bad:
                i = bad[0]
                raise ContractError(
                    f"{path}: column {name!r}, data row {i + 1}: "
                    f"{values[i]!r} is not a finite number"
                )
    return cols


def _is_number(text: str) -> bool:
    try:
        return np.isfinite(float(text))
    except ValueError:
        return False


def write_table(path: str | Path, columns: dict[str, np.ndarray | list]) -> None:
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


def read_kv(path: str | Path) -> dict[str, np.ndarray]:
    """Read ``kv_{case}.csv`` (mesh_frequency_Hz, kv, contact_loss, back_side_impacts)."""
    columns = ("mesh_frequency_Hz", "kv", "contact_loss", "back_side_impacts")
    return read_table(path, columns, numeric=columns)


def read_modal(path: str | Path, case: str | None = None) -> dict[str, np.ndarray]:
    """Read one stiffness case of ``modal.csv`` (case, k_mesh_N_per_m, mode, frequency_hz, ...).

    ``case`` None picks the FE midrange case (name ending ``_midrange``, the paper's
    30.8 MN/m analogue), else the first case in the file. The natural frequencies
    are also returned under ``frequency_Hz``.
    """
    table = read_table(path, ("mode",))
    col = modal_frequency_column(table, path)
    table["frequency_Hz"] = np.asarray(table[col], float)
    if "case" in table:
        names = list(dict.fromkeys(str(c) for c in table["case"]))
        if case is None:
            mid = [n for n in names if n.endswith("_midrange")]
            case = mid[0] if mid else names[0]
        if case not in names:
            raise ContractError(f"{path}: no case {case!r}; cases are {', '.join(names)}")
        sel = np.array([str(c) == case for c in table["case"]], dtype=bool)
        table = {k: v[sel] for k, v in table.items()}
        table["case_name"] = case
    return table


def modal_frequency_column(table: dict, path: str | Path = "modal.csv") -> str:
    """Name of the natural-frequency column of a modal table."""
    for name in ("frequency_hz", "frequency_Hz", "natural_frequency_Hz", "f_Hz"):
        if name in table:
            return name
    cands = [c for c in table if "freq" in c.lower()]
    if cands:
        return cands[0]
    raise ContractError(f"{path}: no natural-frequency column (e.g. frequency_hz) in {list(table)}")


def read_json(path: str | Path) -> dict:
    """Read a JSON object; :class:`ContractError` naming the file when it is not one."""
    path = Path(path)
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ContractError(f"{path}: not a readable JSON file: {exc}") from None
    if not isinstance(data, dict):
        raise ContractError(f"{path}: expected a JSON object, got {type(data).__name__}")
    return data


def teeth_from_pair(path: str | Path) -> int:
    """Tooth count of gear A (= rig element 11) from results/geometry/pair.json."""
    data = read_json(path)
    gears = data.get("gears")
    gear = gears.get("a") if isinstance(gears, dict) else None
    gear = gear if isinstance(gear, dict) else {}
    for key in ("teeth", "z", "n_teeth", "number_of_teeth"):
        if key in gear:
            return _tooth_count(gear[key], path, f"gears.a.{key}")
    params = data.get("params")
    params = params if isinstance(params, dict) else {}
    for key in ("teeth_a", "z_a", "z1", "teeth", "z"):
        if key in params:
            value = params[key]
            value = value[0] if isinstance(value, list) and value else value
            return _tooth_count(value, path, f"params.{key}")
    raise ContractError(f"{path}: no tooth count for gear a (gears.a.teeth or params.teeth)")


def _tooth_count(value, path, key: str) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or value != int(value):
        raise ContractError(f"{path}: {key} = {value!r} is not a whole number of teeth")
    if not 3 <= value <= 10_000:
        raise ContractError(f"{path}: {key} = {value!r} is outside 3 to 10000 teeth")
    return int(value)
