"""``results/fem/summary.json``: the FE stage's figures of merit.

A JSON object with

- ``torques``: one object per FE torque, keyed by its label (:func:`formats.labels.number`,
  ``"150"``), with at least the :data:`TORQUE_FIGURES` (finite numbers: the mesh
  stiffness statistics over one mesh period in MN/m, the loaded static TE in um, the
  gauge peak-to-peak, maximum and minimum in microstrain, the largest contact pressure
  in MPa) and the bookkeeping of the sweep;
- ``measured``: the published values the FE is compared with (gauge peak-to-peak at the
  nominal torque, target stiffness) and their relative differences;
- ``model`` (the mesh and the settings), and, when computed, ``unloaded_te_check`` and
  ``calibration``.

The FE stage writes it (:func:`fem.summary.make_summary` through :func:`write`); the
report and the sweeps read it (:func:`read`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from formats import objects
from formats.table import ContractError

#: File name in the FE stage's folder.
NAME = "summary.json"
#: Figures every torque of ``torques`` holds (finite numbers).
TORQUE_FIGURES = (
    "k_midrange_MN_per_m",
    "k_min_MN_per_m",
    "k_max_MN_per_m",
    "k_mean_MN_per_m",
    "lste_pp_um",
    "lste_mean_um",
    "gauge_pp_microstrain",
    "gauge_max_microstrain",
    "gauge_min_microstrain",
    "max_contact_pressure_MPa",
)


def _check(path: str | Path, data: Any) -> dict[str, Any]:
    objects.require_object(path, data)
    torques, measured = data.get("torques"), data.get("measured")
    if not isinstance(torques, dict) or not torques:
        raise ContractError(f"{path}: no object 'torques' with one entry per FE torque")
    if not isinstance(measured, dict):
        raise ContractError(f"{path}: no object 'measured'")
    for label, figures in torques.items():
        if not isinstance(figures, dict):
            raise ContractError(f"{path}: torques.{label} is not an object")
        bad = objects.non_finite(figures, TORQUE_FIGURES)
        if bad:
            raise ContractError(f"{path}: torques.{label}: no finite number at {', '.join(bad)}")
    return data


def read(path: str | Path) -> dict[str, Any]:
    """The FE summary (raises ContractError naming the file and the keys at fault)."""
    return _check(path, objects.read(path, "FE summary"))


def write(path: str | Path, summary: dict[str, Any]) -> None:
    """Write the FE summary (checked like :func:`read` first)."""
    from pipeline.atomic import write_json

    write_json(path, _check(path, summary))
