"""The loaded mesh table of a manufactured pair over its hunting period (docs/model.md, 3.7).

The deviations of the teeth (:mod:`geometry.deviations`) change only the unloaded gaps
``g0`` of the FE contact problem of :mod:`fem.gears`: at mesh period ``n`` the candidate
points of FE pair ``j`` lie on tooth ``(n + j) mod z_a`` of gear a and tooth
``(n + j) mod z_b`` of gear b (teeth numbered in the order they enter the mesh), and
each point's gap grows by

- the pitch position deviations of both teeth along the line of action
  (``P cos(alpha)``, a rotation ``P / r`` of the tooth about its axis),
- minus the profile deviations of both flanks at the point's place on their active
  profiles (plus material closes the gap),
- minus the eccentricities' components along the line of action (the same for every
  pair at an instant: a translation of the gear).

Everything else of the contact problem stays: the condensed compliance of the whole
gears (a micrometre rotation of a tooth leaves its compliance unchanged), friction and
the moment equilibrium. So the load shares among the pairs follow from the pairs' own
and mutual compliance (the rim shared by neighbouring teeth included) and the contact
of a pair may open or close with the deviations. With zero deviations every row is the
nominal sweep's solve (:func:`fem.sweep.run_positions`) at the same phase, to the digit.

The mesh periods of a phase and the deviation sets of a job differ only in ``g0``, so
they are solved as one batch (:func:`solve_phase`, :func:`fem.contact.solve_contact_batch`),
and the tangent stiffness comes from the converged active set wherever that set holds over
the difference quotient's step (docs/model.md, 3.7).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np
from tqdm import tqdm

from fem.contact import BatchSolution, ContactError, set_holds, solve_contact_batch
from fem.gears import (
    ContactWindowError,
    GearModel,
    PositionProblem,
    setup_position,
    solve_position,
)
from fem.sweep import phases, pitch_point_phase
from formats import turn_law
from geometry.deviations import GearDeviations


def _rel(rho: np.ndarray, lo: float, hi: float) -> np.ndarray:
    return (rho - lo) / (hi - lo)


def profile_places(model: GearModel, prob: PositionProblem) -> tuple[np.ndarray, np.ndarray]:
    """Relative place of every candidate point on the active profile of gear a and of
    gear b (0 = start of active profile, 1 = its end at the tip), from the roll
    distances along the line of action."""
    pair = model.pair
    fa = model.comp["a"].grids[0].surface
    fb = model.comp["b"].grids[0].surface
    rho_a = pair.a.base_radius_m * fa.u_of_s(prob.sa)
    rho_b = pair.b.base_radius_m * fb.u_of_s(prob.sb)
    loa = pair.line_of_action_length_m
    x_a = _rel(rho_a, pair.contact_start_m, pair.contact_end_m)
    x_b = _rel(rho_b, loa - pair.contact_end_m, loa - pair.contact_start_m)
    return x_a, x_b


def gap_shift_m(
    model: GearModel,
    prob: PositionProblem,
    devs: dict[str, GearDeviations],
    period: int | np.ndarray,
    places: tuple[np.ndarray, np.ndarray] | None = None,
) -> np.ndarray:
    """Change of the unloaded gap (m) of every candidate point of ``prob`` at mesh period
    ``period`` (an integer, or an array of them: one row each) from the deviations
    ``devs`` of both gears (module docstring). ``places``: :func:`profile_places` of
    ``prob`` (computed when not given)."""
    pair = model.pair
    ga, gb = pair.a, pair.b
    n = np.asarray(period)
    j = prob.pair_id
    ka = (n[..., None] + j) % ga.teeth
    kb = (n[..., None] + j) % gb.teeth
    da, db = devs["a"], devs["b"]
    x_a, x_b = places if places is not None else profile_places(model, prob)
    shift = da.position_m[ka] * math.cos(ga.pressure_angle_rad)
    shift = shift + db.position_m[kb] * math.cos(gb.pressure_angle_rad)
    shift = shift - da.profile_m(ka, x_a) - db.profile_m(kb, x_b)
    return shift + np.asarray(eccentric_shift_m(model, devs, n + prob.xi))[..., None]


def eccentric_shift_m(
    model: GearModel, devs: dict[str, GearDeviations], tau: float | np.ndarray
) -> float | np.ndarray:
    """Gap change (m) along the line of action from both eccentricities at ``tau`` mesh
    periods: the eccentricity vector's angle from the mesh is ``psi = 2 pi (tau - xi_p)
    / z + phase`` (tooth ``k`` at the pitch point at ``tau = k + xi_p``); its radial part
    toward the mate closes the gap by ``sin(alpha_w)``, its part along the pitch-line
    velocity by ``cos(alpha_w)``, closing it on the driving gear a, opening it on b."""
    pair = model.pair
    aw = pair.working_pressure_angle_rad
    xi_p = pitch_point_phase(pair)
    out = np.zeros(np.shape(tau))
    for g, sense in (("a", 1.0), ("b", -1.0)):
        d = devs[g]
        if not d.eccentricity_m:
            continue
        psi = 2 * math.pi * (np.asarray(tau) - xi_p) / pair.gear(g).teeth
        psi = psi + d.eccentricity_phase_rad
        out = out - d.eccentricity_m * (
            np.cos(psi) * math.sin(aw) + sense * np.sin(psi) * math.cos(aw)
        )
    return float(out) if out.ndim == 0 else out


def _fixed(value: float, fmt: str) -> float:
    # the digits of the nominal table (fem.sweep.ltca_table), so zero deviations tile it
    return float(format(value, fmt))


@dataclass
class TurnSolve:
    """The contact of every mesh period of one phase for several deviation sets."""

    q: np.ndarray  # (sets, periods) hub rotation, rad
    e0: np.ndarray  # (sets, periods) unloaded approach, m
    k_tangent: np.ndarray  # (sets, periods) tangent stiffness written to the table, N/m
    k_linear: np.ndarray  # (sets, periods) tangent on the converged active set, N/m
    set_holds: np.ndarray  # (sets, periods) the active set is the same over +-rel_step
    share: np.ndarray  # (sets, periods, pairs)
    pairs_in_contact: np.ndarray  # (sets, periods)
    iterations: np.ndarray  # (sets, periods)


def _check_window(model: GearModel, prob: PositionProblem, q: np.ndarray, torque: float):
    # the check of fem.gears.solve_position: the rigid approach stays inside the window
    window = model.settings.window_m
    reach = q * float(np.max(prob.a))
    if np.any(reach > 0.8 * window):
        worst = float(np.max(reach))
        raise ContactWindowError(
            f"approach {worst * 1e6:.0f} um at {torque:g} N m, xi = {prob.xi:.4f} exceeds 80 %"
            f" of the candidate window: raise fem.contact.window_um (now {window * 1e6:g})"
        )


#: Contact problems solved in one batch at most (their padded systems stay a few MB; a
#: pair with a long hunting period and many realizations is solved in several).
BATCH_ROWS = 2048


def _batch(model: GearModel, prob: PositionProblem, g0: np.ndarray, torque: float, start):
    start = np.broadcast_to(np.asarray(start, bool), g0.shape)
    parts = []
    try:
        for i in range(0, g0.shape[0], BATCH_ROWS):
            rows = slice(i, i + BATCH_ROWS)
            parts.append(
                solve_contact_batch(
                    g0[rows], prob.C, prob.a, prob.m, torque / model.thickness_m, start[rows]
                )
            )
    except ContactError as exc:
        raise ContactError(f"{exc} at {torque:g} N m, mesh phase xi = {prob.xi:.4f}") from None
    if len(parts) == 1:
        return parts[0]
    return BatchSolution(
        *(np.concatenate([getattr(p, f.name) for p in parts]) for f in fields(BatchSolution))
    )


def solve_phase(
    model: GearModel,
    prob: PositionProblem,
    devs_list: list[dict[str, GearDeviations]],
    torque_Nm: float,
    rel_step: float,
    n_periods: int,
) -> TurnSolve:
    """The contact at phase ``prob.xi`` of every mesh period and deviation set.

    One batch of contact problems (they share the phase's compliance), started from the
    nominal pair's active set. The tangent stiffness is the difference quotient over
    ``+-rel_step`` of the torque, as in the nominal sweep; where the converged active set
    still holds at both ends (:func:`fem.contact.set_holds`) that quotient is the linear
    solve on the set (the problem is linear there), so only the other rows are solved
    again at the two torques.
    """
    rb, b = model.rb, model.thickness_m
    places = profile_places(model, prob)
    periods = np.arange(n_periods)
    g0 = np.concatenate(
        [prob.g0[None, :] + gap_shift_m(model, prob, d, periods, places) for d in devs_list]
    )
    shape = (len(devs_list), n_periods)
    nominal = solve_position(model, prob, torque_Nm)
    load = torque_Nm / b
    sol = _batch(model, prob, g0, torque_Nm, nominal.sol.active)
    _check_window(model, prob, sol.q, torque_Nm)
    # dq per unit torque on the converged set
    with np.errstate(divide="ignore"):
        k_linear = 1.0 / (rb**2 * sol.dq / b)
    lo_load, hi_load = load * (1 - rel_step), load * (1 + rel_step)
    holds = set_holds(sol, prob.C, prob.m, load, lo_load) & set_holds(
        sol, prob.C, prob.m, load, hi_load
    )
    q_lo = sol.q + (lo_load - load) * sol.dq
    q_hi = sol.q + (hi_load - load) * sol.dq
    moved = np.nonzero(~holds)[0]
    if moved.size:
        for torque, qs in ((torque_Nm * (1 - rel_step), q_lo), (torque_Nm * (1 + rel_step), q_hi)):
            r = _batch(model, prob, g0[moved], torque, sol.active[moved])
            qs[moved] = r.q
    _check_window(model, prob, q_hi, torque_Nm * (1 + rel_step))
    dq = q_hi - q_lo
    with np.errstate(divide="ignore"):
        ktan = np.where(dq > 0, 2 * rel_step * torque_Nm / (rb**2 * dq), np.nan)
    forces = sol.p * prob.w[None, :] * b
    pair_f = np.stack([forces[:, prob.pair_id == j].sum(axis=1) for j in model.pairs], axis=1)
    total = pair_f.sum(axis=1)
    return TurnSolve(
        sol.q.reshape(shape),
        (np.min(g0 / prob.a[None, :], axis=1) * rb).reshape(shape),
        ktan.reshape(shape),
        k_linear.reshape(shape),
        holds.reshape(shape),
        (pair_f / total[:, None]).reshape(shape + (len(model.pairs),)),
        np.sum(pair_f > 1e-6 * total[:, None], axis=1).reshape(shape),
        sol.iterations.reshape(shape),
    )


def turn_tables(
    model: GearModel,
    devs_list: list[dict[str, GearDeviations]],
    torque_Nm: float,
    positions: int,
    rel_step: float = 0.01,
    progress: bool = True,
    diagnostics: dict | None = None,
) -> list[dict[str, np.ndarray]]:
    """Columns of the turn table (:mod:`formats.turn_law`) at ``torque_Nm`` of every
    deviation set of ``devs_list``.

    ``positions`` phases per mesh period (the nominal table's grid), over
    ``lcm(z_a, z_b)`` mesh periods; the tangent stiffness from ``+-rel_step`` of the
    torque, as the nominal sweep (:func:`solve_phase`). The set-up of a phase (the pairing
    of the flanks, the condensed compliance) is shared by its periods and by the sets.
    ``diagnostics``: a dict that receives, per set, the tangent on the converged active
    set (``k_linear``), where that set holds over ``+-rel_step`` (``set_holds``) and the
    active-set iterations.
    """
    pair = model.pair
    za, zb = pair.a.teeth, pair.b.teeth
    for devs in devs_list:
        for g, z in (("a", za), ("b", zb)):
            if devs[g].teeth != z:
                raise ValueError(f"deviations of gear {g} have {devs[g].teeth} teeth, the pair {z}")
    turn_law.check_size(za, zb, positions)
    n_per = turn_law.periods(za, zb)
    rb = model.rb
    xis = phases(positions)
    npair = len(model.pairs)
    shape = (len(devs_list), n_per, xis.size)
    q, e0, ktan, klin = (np.empty(shape) for _ in range(4))
    npairs, iters = np.empty(shape, int), np.empty(shape, int)
    holds = np.empty(shape, bool)
    share = np.empty(shape + (npair,))
    for i in tqdm(range(xis.size), desc=f"turn {torque_Nm:g} N m", disable=not progress):
        prob = setup_position(model, float(xis[i]))
        r = solve_phase(model, prob, devs_list, torque_Nm, rel_step, n_per)
        q[:, :, i], e0[:, :, i], ktan[:, :, i] = r.q, r.e0, r.k_tangent
        klin[:, :, i], holds[:, :, i] = r.k_linear, r.set_holds
        npairs[:, :, i], iters[:, :, i] = r.pairs_in_contact, r.iterations
        share[:, :, i] = r.share
    if diagnostics is not None:
        diagnostics.update(k_linear=klin, k_tangent=ktan, set_holds=holds, iterations=iters)
    period = np.repeat(np.arange(n_per), xis.size)
    xi_col = np.array([float(format(x, ".10g")) for x in xis])
    out = []
    for s in range(len(devs_list)):
        cols = {
            "mesh_phase": period + np.tile(xi_col, n_per),
            "tooth_a": (period + model.pairs[0]) % za,
            "tooth_b": (period + model.pairs[0]) % zb,
            "lste_um": _fixed_all(rb * q[s].ravel() * 1e6, ".6f"),
            "e0_um": _fixed_all(e0[s].ravel() * 1e6, ".6f"),
            "k_secant_N_per_m": _fixed_all(torque_Nm / (rb**2 * q[s].ravel()), ".6e"),
            "k_tangent_N_per_m": _fixed_all(ktan[s].ravel(), ".6e"),
            "pairs_in_contact": npairs[s].ravel(),
        }
        for c in range(npair):
            cols[turn_law.load_share_column(c + 1)] = _fixed_all(share[s, :, :, c].ravel(), ".6f")
        out.append({k: np.asarray(v) for k, v in cols.items()})
    return out


def _fixed_all(values: np.ndarray, fmt: str) -> np.ndarray:
    return np.array([_fixed(v, fmt) for v in values])


def turn_table(
    model: GearModel,
    devs: dict[str, GearDeviations],
    torque_Nm: float,
    positions: int,
    rel_step: float = 0.01,
    progress: bool = True,
) -> dict[str, np.ndarray]:
    """The turn table of one deviation set (:func:`turn_tables`)."""
    return turn_tables(model, [devs], torque_Nm, positions, rel_step, progress)[0]
