"""Readers of the upstream stages' result files (the file formats of docs/model.md, section 6).

Each reader checks the columns / datasets it needs and raises :class:`ContractError`
naming the file and what is missing, so that a change in an upstream format fails
loudly here instead of producing a wrong figure.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from formats.table import ContractError
from formats.table import read as read_table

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
