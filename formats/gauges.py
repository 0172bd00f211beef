"""``results/fem/gauges_{T}Nm.csv``: the FE root strain-gauge signals over one gear turn.

One row per gear angle: :data:`ANGLE` (gear a's angle over one turn, deg) and one
column per gauge, ``gauge_{i}_microstrain`` (:func:`column`, ``i`` from 0 on the gauge
teeth of the gear), the hoop strain at the gauge under the static torque ``T``
(microstrain). The torque is part of the file name (:func:`name`). The FE stage writes
it (:func:`write`); the FE summary and figures, the report's gauge comparison and the
benchmarks read it (:func:`read`, which checks the angle column, at least one gauge
column and a finite number in every cell).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from formats import table
from formats.labels import number
from formats.table import ContractError

#: The angle column.
ANGLE = "gear_angle_deg"
#: Prefix of the gauge columns.
GAUGE_PREFIX = "gauge_"


def name(torque_Nm: float) -> str:
    """File name of the gauge table at ``torque_Nm``: 150 -> 'gauges_150Nm.csv'."""
    return f"gauges_{number(torque_Nm)}Nm.csv"


def column(i: int) -> str:
    """Column of gauge ``i``: 0 -> 'gauge_0_microstrain'."""
    return f"{GAUGE_PREFIX}{i}_microstrain"


def gauge_columns(data: dict[str, np.ndarray]) -> list[str]:
    """The gauge columns of a table read by :func:`read`, in file order."""
    return [c for c in data if c.startswith(GAUGE_PREFIX)]


def to_csv(angle_deg: np.ndarray, microstrain: np.ndarray) -> str:
    """CSV text: the angle to 8 significant digits, the strains (``(n_angle, n_gauge)``,
    microstrain) to 1e-4 microstrain."""
    strain = np.asarray(microstrain, float)
    lines = [",".join([ANGLE] + [column(i) for i in range(strain.shape[1])])]
    for a, row in zip(angle_deg, strain, strict=True):
        lines.append(f"{a:.8g}," + ",".join(f"{v:.4f}" for v in row))
    return "\n".join(lines) + "\n"


def write(path: str | Path, angle_deg: np.ndarray, microstrain: np.ndarray) -> None:
    """Write a gauges_{T}Nm.csv atomically (see :func:`to_csv`)."""
    from pipeline.atomic import write_text

    write_text(path, to_csv(angle_deg, microstrain))


def read(path: str | Path) -> dict[str, np.ndarray]:
    """Read a gauges_{T}Nm.csv into ``{column: float array}``, in file order.

    Raises
    ------
    ContractError
        Naming the file when it is unreadable, has no angle or no gauge column, or an
        empty, non-numeric or non-finite cell.
    """
    data = table.read(path, (ANGLE,), lambda c: c == ANGLE or c.startswith(GAUGE_PREFIX))
    if not gauge_columns(data):
        raise ContractError(
            f"{path}: no gauge column ({column(0)}, ...) beside {ANGLE!r}; found {', '.join(data)}"
        )
    if not len(data[ANGLE]):
        raise ContractError(f"{path}: no data rows")
    return data
