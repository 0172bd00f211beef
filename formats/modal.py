"""``results/dynamics/modal.csv``: the rig's natural frequencies for each test-mesh stiffness.

One row per (stiffness case, mode), the :data:`COLUMNS` below: the case name
(``k_{value}MN_per_m`` for a configured stiffness, ``fe_{T}Nm_min|midrange|max`` from an
FE table), its test-mesh stiffness (N/m), the mode number (1-based), the natural
frequency (Hz), the fraction of the mode's strain energy in the test mesh and whether
the mode is mesh-sensitive (``true``/``false``). The modal analysis writes it
(:func:`write`); the Campbell diagram, the case comparison and the report read it
(:func:`read`, then :func:`pick` or :func:`at_stiffness` for one case).
"""

from __future__ import annotations

import csv
import io
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from formats.table import ContractError

#: File name in the dynamics stage's folder.
NAME = "modal.csv"
#: Columns, in order.
COLUMNS = (
    "case",
    "k_mesh_N_per_m",
    "mode",
    "frequency_hz",
    "mesh_energy_fraction",
    "mesh_sensitive",
)


@dataclass(frozen=True)
class ModalCase:
    """The modes of one stiffness case of modal.csv, in mode order."""

    name: str
    k_mesh_N_per_m: float
    modes: np.ndarray
    frequencies_hz: np.ndarray
    mesh_energy_fraction: np.ndarray
    mesh_sensitive: np.ndarray


def _cell(x) -> str:
    if isinstance(x, bool):
        return "true" if x else "false"
    if isinstance(x, float):
        return repr(x)  # round-trips
    return str(x)


def to_csv(rows: Sequence[dict], columns: Sequence[str] = COLUMNS) -> str:
    """CSV text of ``rows`` (dicts with the ``columns``): floats round-trip, booleans as
    ``true``/``false`` (the dynamics stage's tables share this layout)."""
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(columns)
    for row in rows:
        writer.writerow([_cell(row[c]) for c in columns])
    return buf.getvalue()


def write(path: str | Path, rows: Sequence[dict]) -> None:
    """Write modal.csv from one dict per (case, mode) with the :data:`COLUMNS`."""
    from pipeline.atomic import write_text

    write_text(path, to_csv(rows))


def read(path: str | Path) -> list[ModalCase]:
    """The cases of a modal.csv, in file order.

    Raises
    ------
    ContractError
        Naming the file when it is missing, lacks a column, has a bad number or no mode.
    """
    path = Path(path)
    if not path.is_file():
        raise ContractError(f"modal table not found: {path}")
    by_case: dict[str, list[dict]] = {}
    try:
        with path.open(newline="", encoding="utf-8") as fh:
            reader = csv.DictReader(fh)
            missing = [c for c in COLUMNS if c not in (reader.fieldnames or [])]
            if missing:
                raise ContractError(f"{path}: missing column(s) {', '.join(missing)}")
            for row in reader:
                by_case.setdefault(row["case"], []).append(row)
        cases = []
        for name, rows in by_case.items():
            rows.sort(key=lambda r: int(r["mode"]))
            cases.append(
                ModalCase(
                    name=name,
                    k_mesh_N_per_m=float(rows[0]["k_mesh_N_per_m"]),
                    modes=np.array([int(r["mode"]) for r in rows]),
                    frequencies_hz=np.array([float(r["frequency_hz"]) for r in rows]),
                    mesh_energy_fraction=np.array(
                        [float(r["mesh_energy_fraction"] or "nan") for r in rows]
                    ),
                    mesh_sensitive=np.array([r["mesh_sensitive"].lower() == "true" for r in rows]),
                )
            )
    except (OSError, UnicodeDecodeError, csv.Error, ValueError, AttributeError) as exc:
        if isinstance(exc, ContractError):
            raise
        raise ContractError(f"{path}: not a readable modal table ({exc})") from None
    if not cases:
        raise ContractError(f"{path}: no modes")
    return cases


def pick(cases: Sequence[ModalCase], name: str | None = None, path: str | Path = NAME) -> ModalCase:
    """The case ``name``; None: the FE midrange case (the paper's analogue), else the first."""
    names = [c.name for c in cases]
    if name is None:
        mid = [c for c in cases if c.name.endswith("_midrange")]
        return mid[0] if mid else cases[0]
    if name not in names:
        raise ContractError(f"{path}: no case {name!r}; cases are {', '.join(names)}")
    return cases[names.index(name)]


def at_stiffness(cases: Sequence[ModalCase], k_N_per_m: float) -> ModalCase | None:
    """The first case whose test-mesh stiffness is ``k_N_per_m`` within 0.1 %, or None."""
    for c in cases:
        if abs(c.k_mesh_N_per_m - k_N_per_m) <= 1e-3 * k_N_per_m:
            return c
    return None


def frequencies(path: str | Path) -> np.ndarray:
    """Natural frequencies (Hz) of the midrange (or first) case of a modal.csv."""
    return pick(read(path), path=path).frequencies_hz
