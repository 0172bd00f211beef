"""Campbell diagram: the rig's natural frequencies against the mesh-frequency orders.

The excitation of the test mesh is periodic in the mesh period, so its
harmonics sit at ``n * f_mesh``. A resonance is possible where an order line
crosses a natural frequency inside the survey range:
``f_mesh = f_j / n``. The shaft speed of gear 11 there is
``60 f_mesh / z`` rpm (z teeth on gear 11, from results/geometry/pair.json or the
``dynamics.modal.teeth`` default).

The natural frequencies are taken from results/dynamics/modal.csv (every case
in it); the figure draws the first case as lines and, when there are more
cases (the FE minimum, midrange and maximum of each torque), shades each mode's
frequency range over all of them.
"""

from __future__ import annotations

from collections.abc import Sequence

from formats.modal import ModalCase

#: Columns of results/dynamics/campbell_crossings.csv.
CROSSING_COLUMNS = (
    "case",
    "mode",
    "frequency_hz",
    "order",
    "mesh_frequency_Hz",
    "shaft_speed_rpm",
    "mesh_sensitive",
)


def crossings(
    frequencies_hz: Sequence[float],
    orders: Sequence[int],
    f_start_Hz: float,
    f_end_Hz: float,
) -> list[tuple[int, float, int, float]]:
    """``(mode, frequency_hz, order, mesh_frequency_Hz)`` of every crossing in range.

    Rigid-body modes (0 Hz) never cross. Sorted by mesh frequency.
    """
    out = []
    for j, f in enumerate(frequencies_hz):
        if f <= 0:
            continue
        for n in orders:
            fm = f / n
            if f_start_Hz <= fm <= f_end_Hz:
                out.append((j + 1, float(f), int(n), float(fm)))
    out.sort(key=lambda t: (t[3], t[2]))
    return out


def crossing_rows(
    cases: Sequence[ModalCase],
    orders: Sequence[int],
    f_start_Hz: float,
    f_end_Hz: float,
    teeth: int,
) -> list[dict]:
    """Rows of campbell_crossings.csv for every case."""
    rows = []
    for case in cases:
        for mode, f, n, fm in crossings(case.frequencies_hz, orders, f_start_Hz, f_end_Hz):
            rows.append(
                {
                    "case": case.name,
                    "mode": mode,
                    "frequency_hz": f,
                    "order": n,
                    "mesh_frequency_Hz": fm,
                    "shaft_speed_rpm": 60.0 * fm / teeth,
                    "mesh_sensitive": bool(case.mesh_sensitive[mode - 1]),
                }
            )
    return rows
