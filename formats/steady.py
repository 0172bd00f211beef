"""``results/dynamics/steady_[{case}_]{f}Hz.json`` (+ ``.h5``): one constant-speed run.

The JSON holds the figures of merit of a steady run at mesh frequency ``f``
(:func:`dynamics.runs.steady_summary`): at least the :data:`FIGURES` below (SI units,
TE in um) and the run's bookkeeping (case, torque, static mesh force, tolerances, ...);
the HDF5 its time history (:mod:`formats.history`). The run of the configured
``dynamics.mesh_model`` has no case in its name (the report's runs); the other cases'
runs have. The dynamics stage writes it (:func:`write`); the K_V figure, the case
comparison and the sweeps read it (:func:`read`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from formats import objects
from formats.labels import number
from formats.table import ContractError

#: Figures of merit every steady JSON holds (finite numbers).
FIGURES = (
    "mesh_frequency_Hz",
    "kv",
    "te_pp_um",
    "contact_loss_fraction",
    "mesh_force_min_N",
    "mesh_force_max_N",
    "mesh_force_mean_N",
)


def name(frequency_Hz: float | str, case: str | None = None, suffix: str = ".json") -> str:
    """File name of a steady run: (6533.3) -> 'steady_6533.3Hz.json', with a case
    ('paper') -> 'steady_paper_6533.3Hz.json'. A string frequency is taken as a label."""
    label = frequency_Hz if isinstance(frequency_Hz, str) else number(frequency_Hz)
    return f"steady_{label}Hz{suffix}" if case is None else f"steady_{case}_{label}Hz{suffix}"


def _check(path: str | Path, data: Any) -> dict[str, Any]:
    bad = objects.non_finite(objects.require_object(path, data), FIGURES)
    if bad:
        raise ContractError(f"{path}: no finite number at {', '.join(bad)}")
    return data


def read(path: str | Path) -> dict[str, Any]:
    """The summary of a steady run (raises ContractError naming the file and the keys)."""
    return _check(path, objects.read(path, "steady-run summary"))


def write(path: str | Path, summary: dict[str, Any]) -> None:
    """Write a steady run's summary (checked like :func:`read` first)."""
    from pipeline.atomic import write_json

    write_json(path, _check(path, summary))
