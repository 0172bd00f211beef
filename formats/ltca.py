"""``results/fem/ltca_{T}Nm.csv``: the FE stage's loaded mesh table at torque ``T``.

One row per mesh phase (``mesh_phase`` in [0, 1)), the :data:`COLUMNS` below and one
``load_share_pair_{j}`` column per tooth pair. The FE stage writes it
(:func:`fem.sweep.ltca_table`); the dynamics stage reads and checks it
(:func:`dynamics.meshtable.read_ltca_table`, which also accepts a table from outside
with fewer columns, docs/mesh-tables.md). The torque is part of the file name
(:func:`name`, :func:`torque_of`): a table whose name states another torque than the
configured one is not used as that torque's table.
"""

from __future__ import annotations

import re
from pathlib import Path

from formats.labels import number

#: Columns the FE stage writes, in order (then ``load_share_pair_{j}``).
COLUMNS = (
    "mesh_phase",
    "roll_angle_deg",
    "hub_rotation_rad",
    "lste_um",
    "e0_um",
    "k_secant_N_per_m",
    "k_tangent_N_per_m",
    "pairs_in_contact",
    "max_contact_pressure_MPa",
)
#: Columns a mesh table of a model other than the FE writes (the analytic mesh cycle,
#: the synthetic law of the tests): the FE columns without roll angle, hub rotation
#: and contact pressure.
MODEL_COLUMNS = (
    "mesh_phase",
    "lste_um",
    "e0_um",
    "k_secant_N_per_m",
    "k_tangent_N_per_m",
    "pairs_in_contact",
)
#: Columns the dynamics stage reads from the FE stage's own tables.
DYNAMICS_COLUMNS = ("mesh_phase", "lste_um", "e0_um", "k_tangent_N_per_m")
#: The least a table from outside the FE stage must have (docs/mesh-tables.md): the
#: phase, the loaded static TE and one of the two :data:`STIFFNESS` columns.
MINIMAL = ("mesh_phase", "lste_um")
#: Stiffness columns, at least one of them required.
STIFFNESS = ("k_secant_N_per_m", "k_tangent_N_per_m")
#: Optional columns read when present.
OPTIONAL = ("e0_um",)
_TORQUE = re.compile(r"ltca_([0-9.]+(?:e-?[0-9]+)?)Nm")


def name(torque_Nm: float, suffix: str = ".csv") -> str:
    """File name of the table at ``torque_Nm``: 150 -> 'ltca_150Nm.csv'."""
    return f"ltca_{number(torque_Nm)}Nm{suffix}"


def load_share_column(pair: int) -> str:
    """Column of tooth pair ``pair``'s share of the mesh force: 1 -> 'load_share_pair_1'."""
    return f"load_share_pair_{int(pair)}"


def torque_of(path: str | Path) -> float | None:
    """The torque (N m) a table's file name states, None when it states none."""
    m = _TORQUE.search(Path(path).name)
    return float(m.group(1)) if m else None
