"""``results/fem/force_approach.csv``: the FE stage's force-approach law ``a(xi, F)``.

Long format, one row per (mesh phase, load), the :data:`COLUMNS` below: the mesh phase
in [0, 1), the mesh force along the line of action (N, from 0 up to the largest load)
and the approach of the teeth at that force (um, the ``lste`` convention of
``ltca_{T}Nm.csv``). The FE stage writes it (:func:`fem.sweep.force_approach` through
:func:`write`); the dynamics stage reads and checks it
(:func:`dynamics.meshtable.load_force_approach`: every column present with a number in
every cell, at least three loads per phase starting at 0 N, the approach increasing with
the load). A table from outside the FE stage is accepted in the same layout
(``dynamics.mesh_tables.force_approach``, docs/mesh-tables.md).
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

#: File name in the FE stage's folder.
NAME = "force_approach.csv"
#: Columns, in order.
COLUMNS = ("mesh_phase", "mesh_force_N", "approach_um")


def to_csv(rows: Iterable[tuple[float, float, float]], exact: bool = False) -> str:
    """CSV text of ``(mesh_phase, mesh_force_N, approach_um)`` rows: the phase to 10
    significant digits, the force and the approach to 1e-6 N / um (``exact``: all 17
    significant digits, for the synthetic tables of the tests)."""
    form = "{:.17g},{:.17g},{:.17g}\n" if exact else "{:.10g},{:.6f},{:.6f}\n"
    return ",".join(COLUMNS) + "\n" + "".join(form.format(*map(float, r)) for r in rows)


def write(
    path: str | Path, rows: Iterable[tuple[float, float, float]], exact: bool = False
) -> None:
    """Write a force_approach.csv atomically from ``(mesh_phase, mesh_force_N, approach_um)``."""
    from pipeline.atomic import write_text

    write_text(path, to_csv(rows, exact))
