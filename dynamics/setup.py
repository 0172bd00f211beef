"""The set-up of a run: the inputs read and checked, the mesh law chosen, the model built.

:func:`prepare` reads the geometry (tooth count, backlash, :mod:`formats.pair`), the rig
file and the mesh tables, chooses the test-mesh law (:func:`build_law`), checks the
speed limit and builds the rig model (:func:`dynamics.assembly.rig_model`) with the
integrator's tolerances; :mod:`dynamics.runs` integrates it.

Choices (documented here and in the schema)
-------------------------------------------
- The inputs are checked against each other before the model is built
  (docs/input-checks.md): the rig file plausible and its test gears those of
  pair.json (:func:`mesh_pair`), every mesh table against the pair and ``M / r_b``
  (:func:`build_law`); the config check applies the same functions before any job.
- The mesh model is ``params.mesh_model``; ``--case`` is only the label
  (the Snakemake rule sets ``mesh_model`` from the case name).
- Tolerances: ``rtol`` from config, applied to the deviation from the static
  equilibrium (not to the static loop twist, which is ~100x the vibration);
  ``atol = rtol * 10 um / r_b`` on the angles and ``* 2 pi f_max`` on the rates.
- The linear model uses ``--ltca`` when its file name states the configured
  torque (``ltca_{torque}Nm.csv``); otherwise (preload sensitivity) ``lste``
  and ``k_tangent`` come from the force-approach law at that torque.
- ``b`` (half the free play along the line of action) is ``backlash_mm / 2``
  with ``backlash_mm`` from the geometry unless ``params.backlash_mm`` is set.
- K_V windows are ``kv_window_mesh_periods`` whole mesh periods of the rigid
  schedule; K_V = peak mesh force / (M / r_b) in the window.
- ``--turn-table`` (a mesh table over the hunting period of manufactured gears,
  :mod:`dynamics.turn`) replaces ``--ltca`` for the linear and paper laws; the
  phase is then measured in hunting periods and the K_V windows cover whole ones.
  The nonlinear law keeps the nominal force-approach table (no turn force-approach
  law exists), so it ignores the turn table.
- Initial state: at rest in the mean static state (preload at the approach
  whose phase-averaged force is M / r_b, plus the ramp's inertia load), see
  :func:`dynamics.assembly.rig_model`; ``survey.settle_s`` optionally runs in
  at the start frequency first. Lightly damped low modes (51 Hz, zeta 0.001)
  keep a memory of the start for seconds, which matters for short test ramps.
- Speed ramp with the torque servo (``preload: torque``): the branch 5-...-11
  that the servo frees is accelerated by the test mesh alone, so the mean
  static mesh force during the ramp is ``M / r_b`` minus that inertia load
  (``ramp_mesh_force_N`` in the attrs): -4.8 % for the default 15 s survey,
  -14 % for a 5 s ramp; a warning is printed below 80 %. K_V stays
  peak / (M / r_b). (The twist servo's stiff slave shaft carries it: -0.1 %.)
- ``steady.rtol``: the schema default is the paper's 1e-3; ``config.yaml`` sets
  1e-6 because at 1e-3 the sub-micrometre TE peak-to-peak at 6533 Hz is off by
  ~0.7 um (K_V by ~0.6 %); a 1.2 s run costs ~1 s at 1e-6.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from dynamics import checks
from dynamics.assembly import RigModel, rig_model
from dynamics.meshtable import (
    MeshLaw,
    MeshPair,
    MeshTableError,
    check_force_approach_physics,
    check_ltca_physics,
    linear_from_force_approach,
    linear_law,
    load_force_approach,
    nonlinear_law,
    paper_law,
    read_ltca_table,
)
from dynamics.rig import Rig, RigError, check_speed, check_test_gears, load_checked_rig
from dynamics.turn import hunting_periods, turn_law
from formats import ltca as ltca_file
from formats import pair as pair_file
from formats import turn_law as turn_file
from pipeline.config import ConfigError

#: The config keys every run's model reads (:func:`prepare`); the commands of
#: dynamics/cli.py include them (pipeline/params.py).
PARAMS = {
    "law": {
        "run": None,
        "keys": [
            "dynamics.torque_Nm",
            "dynamics.te_amplitude_scale",
            "dynamics.backlash_mm",
            "dynamics.max_speed_rpm",
            "dynamics.mesh_damping_ratio",
            "dynamics.preload",
            "dynamics.paper_preload",
        ],
    },
}

#: Absolute-tolerance scale of the vibratory angles (rad): 10 um along the line of
#: action of the test gears; rates scale with 2 pi f_max. The error is measured
#: from the static equilibrium, so rtol applies to the vibration itself. At rtol 1e-6
#: that is 10 pm per step: against 1 pm (the scale before) a survey takes 0.63x the
#: steps, its K_V windows stay within 7e-4 of a run at rtol 1e-8 (1e-3 before: the
#: error of a 15 s ramp is mostly accumulated phase, not the local tolerance) and a
#: steady K_V within 2e-5 (docs/performance.md, "The step loop's cost per step").
ATOL_ANGLE_RAD = 1e-5 / 0.0645
#: A ramp whose inertia load leaves the test mesh less than this fraction of its static
#: force at rest (mean static force during the ramp) is warned about.
RAMP_FORCE_WARN = 0.8


def read_geometry(path: str | Path) -> tuple[int, float]:
    """``(teeth of gear a, total backlash along the line of action in m)`` from pair.json."""
    data = pair_file.read(path)
    return pair_file.teeth_a(path, data), pair_file.backlash_m(path, data)


#: The keys of pair.json the pair checks read (the geometry stage writes them all).
_PAIR_KEYS = (("b", "teeth"), ("a", "base_radius_mm"), ("b", "base_radius_mm"))


def mesh_pair(geometry: str | Path, rig: Rig, rig_path: str, torque_Nm: float) -> MeshPair:
    """The test gears of ``geometry`` (pair.json), checked against the rig file's test mesh.

    A pair file without the base radii, gear b's teeth or the face width (a hand-made
    one) is not checked against the rig, and says so on stderr.

    Raises
    ------
    ConfigError
        When the rig file's test gears are not the geometry's pair
        (:func:`dynamics.rig.check_test_gears`).
    """
    data = pair_file.read(geometry)
    za = pair_file.teeth_a(geometry, data)
    r_b = rig.element(rig.test_mesh.a).base_radius_m
    where = f"dynamics.torque_Nm = {float(torque_Nm):g}, r_b of the rig file"
    gears = data.get("gears") if isinstance(data.get("gears"), dict) else {}
    given = all(k in (gears.get(g) or {}) for g, k in _PAIR_KEYS) and "face_width_mm" in data
    if not given:
        print(
            f"note: {geometry} has no base radii, gear b teeth or face width (not written by "
            "the geometry stage): the rig's test gears and the mesh tables are not checked "
            "against the pair",
            file=sys.stderr,
        )
        return MeshPair(float(torque_Nm), r_b, where=where)
    zb = int(pair_file.positive(geometry, data, "teeth", "b"))
    radii = tuple(pair_file.positive(geometry, data, "base_radius_mm", g) * 1e-3 for g in "ab")
    try:
        check_test_gears(rig, (za, zb), radii, rig_path, str(geometry))
    except RigError as err:
        raise ConfigError(f"config key dynamics.rig_file = {rig_path!r}: {err}") from None
    return MeshPair(
        float(torque_Nm),
        r_b,
        za,
        radii[0],
        pair_file.positive(geometry, data, "face_width_mm") * 1e-3,
        f"{where}, gear a of {geometry}",
    )


def build_law(
    params: dict[str, Any],
    ltca: str | None,
    force_approach: str | None,
    base_radius_m: float,
    pair: MeshPair | None = None,
    turn: tuple[str, int] | None = None,
) -> tuple[MeshLaw, str]:
    """The test-mesh law of ``params`` and a note saying which tables it came from.

    ``linear`` and ``paper`` take ``--ltca`` (the FE table or one from outside,
    :func:`dynamics.meshtable.read_ltca_table`) when its file name states the
    configured torque or none; otherwise ``lste`` and ``k_tangent`` at that torque
    come from the force-approach law (the paper law's secant is then ``F0 / lste``).
    With ``pair`` every table is checked against the pair and the load first
    (:func:`dynamics.meshtable.check_ltca_physics`, ``check_force_approach_physics``).
    ``turn``: ``(path, N)`` of a turn mesh table over ``N`` mesh periods for the linear
    and paper laws (:func:`dynamics.turn.turn_law`), at the configured torque.
    """
    torque = float(params["torque_Nm"])
    F0 = torque / base_radius_m
    scale = float(params["te_amplitude_scale"])
    model = params["mesh_model"]
    if model == "nonlinear":
        if not force_approach:
            raise MeshTableError(
                "mesh_model nonlinear needs --force-approach (with dynamics.mesh_tables.ltca "
                "set, also dynamics.mesh_tables.force_approach)"
            )
        fa = load_force_approach(force_approach)
        if pair is not None:
            check_force_approach_physics(fa, pair)
        return nonlinear_law(fa, F0, scale), f"force-approach law {force_approach}"
    make = paper_law if model == "paper" else linear_law
    if turn is not None:
        path, n_periods = turn
        named = turn_file.parse_name(path)
        if named is not None and named[0] != torque:
            raise MeshTableError(
                f"turn table {path} is at {named[0]:g} N m, not at dynamics.torque_Nm = {torque:g}"
            )
        note = f"turn table {path} ({n_periods} mesh periods)"
        return turn_law(path, n_periods, make, F0, scale), note
    if ltca and ltca_file.torque_of(ltca) in (None, torque):
        table = read_ltca_table(ltca)
        if pair is not None:
            check_ltca_physics(table, pair)
        note = f"LTCA table {ltca}"
        if model == "paper" and table.k_secant_N_per_m is None:
            note += " (k_secant = F0 / lste: no k_secant_N_per_m column)"
        if model == "linear" and table.k_tangent_N_per_m is None:
            note += " (k_tangent taken as k_secant: no k_tangent_N_per_m column)"
        return make(table, F0, scale), note
    if not force_approach:
        raise MeshTableError(
            f"torque_Nm = {torque:g} has no LTCA table (got {ltca}); pass --force-approach "
            "to derive k and lste at that load"
        )
    fa = load_force_approach(force_approach)
    if pair is not None:
        check_force_approach_physics(fa, pair)
    note = f"k_tangent and lste at {torque:g} N m from the force-approach law {force_approach}"
    return make(linear_from_force_approach(fa, F0), F0, scale), note


def case_preload(params: dict[str, Any]) -> str:
    """The run's preload: ``paper_preload`` for the paper law, else ``preload``."""
    if params["mesh_model"] == "paper":
        return str(params["paper_preload"])
    return str(params["preload"])


@dataclass
class Setup:
    """Everything one run needs, checked before integrating."""

    rig: Rig
    model: RigModel
    law_note: str
    teeth: int
    half_backlash_m: float
    damping_ratio: float
    rtol: float
    atol: np.ndarray
    h_max: float
    periods: int = 1  # mesh periods per unit of the model's phase (the hunting period)


def prepare(
    params: dict[str, Any],
    ltca: str | None,
    force_approach: str | None,
    geometry: str,
    rig_path: str,
    f0_Hz: float,
    alpha_Hz_per_s: float,
    f_max_Hz: float,
    rtol: float,
    initial: str = "mean",
    turn_table: str | None = None,
) -> Setup:
    """Load and check the inputs, build the model (no integration yet).

    ``initial``: ``"mean"`` (the runs' start, see the module docstring) or
    ``"static"`` (exact static equilibrium at phase 0, for quasi-static checks).
    ``turn_table``: a mesh table over the hunting period (linear and paper laws).
    """
    checks.check_config(params)
    rig = load_checked_rig(rig_path, float(params["torque_Nm"]))
    teeth, backlash = read_geometry(geometry)
    pair = mesh_pair(geometry, rig, str(rig_path), float(params["torque_Nm"]))
    if params["backlash_mm"] is not None:
        backlash = float(params["backlash_mm"]) * 1e-3
    from dynamics.rig import loop_ratios

    check_speed(rig, loop_ratios(rig), teeth, f_max_Hz, float(params["max_speed_rpm"]))
    test = rig.test_mesh
    zeta = params["mesh_damping_ratio"]
    zeta = test.damping_ratio if zeta is None else float(zeta)
    r_b = rig.element(test.a).base_radius_m
    turn = None
    if turn_table and params["mesh_model"] != "nonlinear":
        turn = (turn_table, hunting_periods(geometry))
    law, note = build_law(params, ltca, force_approach, r_b, pair=pair, turn=turn)
    periods = 1 if turn is None else turn[1]
    model = rig_model(
        rig,
        law,
        teeth,
        0.5 * backlash,
        zeta,
        f0_Hz,
        alpha_Hz_per_s,
        initial=initial,
        preload=case_preload(params),
        phase_periods=periods,
    )
    # the inertia load is what the ramp takes from the force at rest (under the pair
    # loading that is the pair's share of M / r_b, not all of it)
    at_rest = model.mean_static_force_N or model.static_force_N
    if model.ramp_mesh_force_N < RAMP_FORCE_WARN * at_rest:
        # Not refused (short test ramps are legitimate), but the results are then far
        # from a survey at M / r_b: say so where the run is logged.
        print(
            f"warning: the speed ramp ({alpha_Hz_per_s:g} Hz/s of mesh frequency) takes "
            f"{at_rest - model.ramp_mesh_force_N:.0f} N of the test mesh's "
            f"{at_rest:.0f} N static force at rest to accelerate the loop "
            f"(dynamics.preload = {model.preload}; mean static mesh force during the ramp "
            f"{model.ramp_mesh_force_N:.0f} N): lengthen dynamics.survey.ramp_duration_s "
            "for a survey at M / r_b",
            file=sys.stderr,
        )
    n = model.system.n
    atol = np.concatenate(
        [
            np.full(n, rtol * ATOL_ANGLE_RAD),
            np.full(n, rtol * ATOL_ANGLE_RAD * 2 * math.pi * f_max_Hz),
        ]
    )
    return Setup(rig, model, note, teeth, 0.5 * backlash, zeta, rtol, atol, 0.5 / f_max_Hz, periods)
