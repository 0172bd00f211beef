"""Dynamics over the hunting period: the mesh law of manufactured gears.

With tooth deviations and run-out the mesh law repeats once per hunting period of the
pair, ``N = lcm(z_a, z_b)`` mesh periods (one turn for 56:56), not once per mesh period
(:mod:`formats.turn_law`). The compiled kernel evaluates its splines with period 1 in
its own phase unit, so the run measures that phase in hunting periods: the splines are
fitted over the whole table (``N x`` the rows of a mesh-period table, phase
``mesh_phase / N``) and the rigid phase rate, its ramp, the start phase and the
phase-feedback gain are divided by ``N`` (``phase_periods`` of
:func:`dynamics.assembly.rig_model`). Nothing else of
the model changes: the static states, the mean stiffness of the damper and the preload
are phase means, the same over a turn. Outputs convert back to mesh periods
(:func:`mesh_periods`).

A turn table that is the nominal table tiled ``N`` times gives the same splines segment
for segment, so the run reproduces the mesh-periodic one to the integrator's tolerance
(tests/test_turn_dynamics.py).
"""

from __future__ import annotations

import functools
import math
import os
from collections.abc import Callable
from pathlib import Path

import numpy as np

from dynamics.meshtable import LtcaTable, MeshLaw, MeshTableError
from formats import pair as pair_file
from formats import table
from formats import turn_law as turn_file

#: Rows beyond which a turn table is refused (the linear law's splines hold
#: 8 x 6 floats per row: 10 million rows would take ~4 GB).
MAX_TURN_ROWS = 2_000_000


def hunting_periods(pair_path: str | Path) -> int:
    """Mesh periods in one hunting period of the pair in ``pair.json``: ``lcm(z_a, z_b)``."""
    data = pair_file.read(pair_path)
    z_a = pair_file.teeth_a(pair_path, data)
    gear_b = (data.get("gears") or {}).get("b")
    z_b = gear_b.get("teeth") if isinstance(gear_b, dict) else None
    if isinstance(z_b, bool) or not isinstance(z_b, int) or not 3 <= z_b <= 10_000:
        raise pair_file.PairFileError(
            f"{pair_path}: gears.b.teeth must be a whole number 3 to 10000, got {z_b!r}"
        )
    return turn_file.periods(z_a, z_b)


def load_turn_ltca(path: str | Path, n_periods: int) -> LtcaTable:
    """Read a turn mesh table as an :class:`LtcaTable` whose phase is in hunting periods.

    ``phase = mesh_phase / n_periods`` lies in [0, 1): the mesh-law builders of
    :mod:`dynamics.meshtable` then fit periodic splines of period one hunting period.
    """
    try:
        data = turn_file.read(path, n_periods)
    except table.ContractError as exc:
        raise MeshTableError(str(exc)) from None
    if len(data["mesh_phase"]) > MAX_TURN_ROWS:
        raise MeshTableError(
            f"{path}: {len(data['mesh_phase'])} rows over {n_periods} mesh periods; more than"
            f" {MAX_TURN_ROWS} rows would not fit in memory as splines (fewer phases per mesh"
            " period, or a pair with a shorter hunting period)"
        )
    for c in ("k_secant_N_per_m", "k_tangent_N_per_m"):
        bad = np.flatnonzero(data[c] <= 0)
        if bad.size:
            raise MeshTableError(
                f"{path}: column {c!r} must be > 0, got {data[c][bad[0]]} at data row {bad[0] + 1}"
            )
    return LtcaTable(
        data["mesh_phase"] / n_periods,
        data["lste_um"] * 1e-6,
        data["e0_um"] * 1e-6,
        data["k_tangent_N_per_m"],
        str(path),
        data["k_secant_N_per_m"],
    )


def turn_law(
    path: str | Path,
    n_periods: int,
    make: Callable[[LtcaTable, float, float], MeshLaw],
    static_force_N: float,
    te_scale: float,
) -> MeshLaw:
    """``make(load_turn_ltca(path, n_periods), static_force_N, te_scale)``, built once per
    process for a file as it is now.

    A steady-turn job runs each realization's table at several speeds: reading the table
    and fitting its splines is then paid once, not once per speed (the law is immutable).
    """
    st = os.stat(path)
    return _turn_law(str(path), st.st_mtime_ns, st.st_size, n_periods, make,
                     float(static_force_N), float(te_scale))  # fmt: skip


@functools.lru_cache(maxsize=2)
def _turn_law(path, _mtime_ns, _size, n_periods, make, static_force_N, te_scale):
    return make(load_turn_ltca(path, n_periods), static_force_N, te_scale)


def mesh_periods(phase: np.ndarray, n_periods: int) -> np.ndarray:
    """A phase in hunting periods as mesh periods (``phase * n_periods``)."""
    return np.asarray(phase, float) * n_periods


def whole_periods(phase: np.ndarray, periods: int) -> np.ndarray:
    """Mask of the samples in the whole windows of ``periods`` mesh periods from the first.

    ``phase`` in mesh periods; a run shorter than one window keeps nothing (an error).
    """
    rel = np.asarray(phase, float) - float(phase[0])
    n = math.floor(rel[-1] / periods + 1e-9)
    if n < 1:
        raise ValueError(
            f"the record spans {rel[-1]:.1f} mesh periods, less than one hunting period of"
            f" {periods}: lengthen dynamics.steady.record_s"
        )
    return rel < n * periods - 1e-9


def window_periods(kv_window_mesh_periods: int, n_periods: int) -> int:
    """The K_V window in mesh periods: the configured one rounded up to whole turns."""
    return n_periods * math.ceil(int(kv_window_mesh_periods) / n_periods)


def tiled_table(
    ltca_path: str | Path,
    z_a: int,
    z_b: int,
    lste_add_um: np.ndarray | None = None,
) -> dict[str, np.ndarray]:
    """The columns of a turn table made of a nominal ``ltca_{T}Nm.csv`` tiled over the turn.

    The nominal table's pairs ``-1, 0, 1, ...`` (pair 0 the tooth of the mesh period)
    become pairs ``1, 2, ...`` with ``tooth_a`` the first of them; ``lste_add_um``
    (per row of the turn table) is added to ``lste_um`` and ``e0_um`` (a deviation of the
    unloaded gap that does not change the compliance: run-out, a pitch error spread over
    the pairs in contact). For tests and benchmarks of the dynamics over turns; the FE
    stage writes the real tables.
    """
    data = table.read(ltca_path, ("mesh_phase", "lste_um", "e0_um", "k_secant_N_per_m"))
    N = turn_file.periods(z_a, z_b)
    n = len(data["mesh_phase"])
    pairs = sorted((int(c.rsplit("_", 1)[1]), c) for c in data if c.startswith("load_share_pair_"))
    first = pairs[0][0]
    m = np.repeat(np.arange(N), n)
    out = {
        "mesh_phase": m + np.tile(data["mesh_phase"], N),
        "tooth_a": (m + first) % z_a,
        "tooth_b": (m + first) % z_b,
    }
    for c in ("lste_um", "e0_um", "k_secant_N_per_m", "k_tangent_N_per_m", "pairs_in_contact"):
        out[c] = np.tile(data[c], N)
    if lste_add_um is not None:
        out["lste_um"] = out["lste_um"] + lste_add_um
        out["e0_um"] = out["e0_um"] + lste_add_um
    for p, c in pairs:
        out[turn_file.load_share_column(p - first + 1)] = np.tile(data[c], N)
    return out


def gap_deviation_um(
    cols: dict[str, np.ndarray],
    z_a: int,
    position_um: np.ndarray,
    runout_um: float = 0.0,
    runout_phase_rad: float = 0.0,
) -> np.ndarray:
    """A deviation of the loaded TE per row: the teeth's positions weighted by load share.

    ``position_um[i]``: how far tooth ``i`` of gear a sits ahead of its nominal position
    along the line of action (the cumulative pitch deviation); ``runout_um``: the
    eccentricity's amplitude along the line of action, once per turn. Each pair in
    contact is taken to move the loaded approach by its tooth's deviation in proportion
    to its share: an approximation of the FE stage's load sharing (equal pair
    compliances), for synthetic turn tables of tests and benchmarks.
    """
    N = int(round(cols["mesh_phase"][-1] + cols["mesh_phase"][1] - cols["mesh_phase"][0]))
    dev = runout_um * np.sin(2.0 * np.pi * cols["mesh_phase"] / N + runout_phase_rad)
    first = np.asarray(cols["tooth_a"], np.int64)
    for c in turn_file.share_columns(cols):
        j = int(c.rsplit("_", 1)[1])
        dev = dev + np.asarray(cols[c]) * np.asarray(position_um)[(first + j - 1) % z_a]
    return dev


def random_positions_um(z: int, single_pitch_um: float, rng: np.random.Generator) -> np.ndarray:
    """Tooth positions from i.i.d. normal single pitch deviations (std ``single_pitch_um``)
    whose sum over the turn is zero (the teeth close the circle)."""
    fpt = rng.normal(0.0, single_pitch_um, z)
    return np.cumsum(fpt - fpt.mean())
