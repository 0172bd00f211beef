"""Sweeps over roll positions and torques; tables of the ltca, force-approach and gauges."""

from __future__ import annotations

import io
import math
from typing import TYPE_CHECKING

import numpy as np
from tqdm import tqdm

from fem.table import stiffness_stats  # noqa: F401 (re-exported: callers import it from here)
from formats import ltca as ltca_file
from geometry.kinematics import gear_angles

if TYPE_CHECKING:
    from fem.gears import GearModel

# The solver (fem.gears: scikit-fem, the contact model) is imported by the functions that
# solve: the table, gauge and merge jobs import this module for its post-processing only.


def phases(n: int) -> np.ndarray:
    return np.arange(n) / n


def chunk_phases(n: int, chunks: int, index: int) -> np.ndarray:
    """Mesh phases of position chunk ``index`` (0-based) of ``chunks`` (contiguous blocks)."""
    if not 0 <= index < chunks:
        raise ValueError(f"chunk index {index} outside 0..{chunks - 1}")
    return np.array_split(phases(n), chunks)[index]


def run_positions(
    model: GearModel,
    torque_Nm: float,
    xis: np.ndarray,
    rel_step: float = 0.01,
    progress: bool = True,
) -> dict:
    """Solve every phase at ``torque_Nm`` (plus +-rel_step for the tangent stiffness).

    Returns arrays per phase and, for the full-turn gauge superposition, the
    strain of the gauge on tooth 0 if the pressure of pair ``j`` were applied
    on tooth ``k`` (``gauge_jk[position, j, k]``).
    """
    from fem.gears import setup_position, solve_position

    rb = model.rb
    pairs = model.pairs
    npair = len(pairs)
    # teeth of gear a carrying contact grids (pairs first, then gauge-only teeth)
    gauge_teeth = [int(gr.surface.k) for gr in model.comp["a"].grids]
    out = {
        k: []
        for k in (
            "xi",
            "roll_deg",
            "q",
            "e0",
            "ktan",
            "npairs",
            "pmax",
            "share",
            "gauge_jk",
            "p_s",
            "p_val",
            "p_pair",
            "p_count",
        )
    }
    comp = model.comp["a"]
    for xi in tqdm(xis, desc=f"fem {torque_Nm:g} N m", disable=not progress):
        prob = setup_position(model, float(xi))
        res = solve_position(model, prob, torque_Nm)
        lo = solve_position(model, prob, torque_Nm * (1 - rel_step), res.sol.active)
        hi = solve_position(model, prob, torque_Nm * (1 + rel_step), res.sol.active)
        dq = hi.q - lo.q
        ktan = 2 * rel_step * torque_Nm / (rb**2 * dq) if dq > 0 else np.nan
        total = sum(res.pair_force_N.values())
        share = [res.pair_force_N[j] / total for j in pairs]
        gjk = np.zeros((npair, len(gauge_teeth)))
        for ji, j in enumerate(pairs):
            sel = prob.pair_id == j
            if not sel.any():
                continue
            for ki in range(len(gauge_teeth)):
                En, Et = comp.gauge_interp(np.full(sel.sum(), ki), prob.sa[sel])
                gjk[ji, ki] = float(((En + Et * prob.ca[sel][None, :]) @ res.p[sel])[0])
        ta, _ = gear_angles(model.pair, float(xi))
        out["xi"].append(float(xi))
        out["roll_deg"].append(math.degrees(float(ta)))
        out["q"].append(res.q)
        out["e0"].append(prob.e0_m)
        out["ktan"].append(ktan)
        out["npairs"].append(int(sum(f > 1e-6 * total for f in res.pair_force_N.values())))
        out["pmax"].append(res.max_pressure_Pa)
        out["share"].append(share)
        out["gauge_jk"].append(gjk)
        on = res.p > 0
        out["p_s"].append(_roll_dist(model, prob)[on])
        out["p_val"].append(res.p[on])
        out["p_pair"].append(prob.pair_id[on])
        out["p_count"].append(int(on.sum()))
    res = {k: np.asarray(v) for k, v in out.items() if not k.startswith("p_")}
    for k in ("p_s", "p_val", "p_pair"):
        res[k] = np.concatenate(out[k]) if out[k] else np.zeros(0)
    res["p_count"] = np.asarray(out["p_count"], int)
    res["torque_Nm"] = np.array(torque_Nm)
    res["pairs"] = np.asarray(pairs)
    res["gauge_teeth"] = np.asarray(gauge_teeth)
    return res


def _roll_dist(model: GearModel, prob) -> np.ndarray:
    """Roll distance rb*u (m) of the candidate points on gear a's flank."""
    rb = model.pair.a.base_radius_m
    return rb * np.sqrt(2 * prob.sa / rb)


def merge(chunks: list[dict]) -> dict:
    """Concatenate position chunks of one torque (in phase order)."""
    chunks = sorted(chunks, key=lambda c: float(c["xi"][0]))
    out = {}
    for k in chunks[0]:
        if k == "wall_s":
            out[k] = np.array(sum(float(c[k]) for c in chunks))
        elif k in ("torque_Nm", "pairs", "gauge_teeth") or np.ndim(chunks[0][k]) == 0:
            out[k] = chunks[0][k]
        else:
            out[k] = np.concatenate([c[k] for c in chunks])
    return out


def ltca_table(res: dict, rb: float) -> str:
    """CSV text of ltca_{torque}Nm.csv."""
    M = float(res["torque_Nm"])
    q = res["q"]
    ksec = M / (rb**2 * q)
    pairs = [int(j) for j in res["pairs"]]
    cols = list(ltca_file.COLUMNS)
    cols += [ltca_file.load_share_column(j) for j in pairs]
    buf = io.StringIO()
    buf.write(",".join(cols) + "\n")
    for i in range(q.size):
        row = [
            f"{res['xi'][i]:.10g}",
            f"{res['roll_deg'][i]:.10g}",
            f"{q[i]:.10e}",
            f"{rb * q[i] * 1e6:.6f}",
            f"{res['e0'][i] * 1e6:.6f}",
            f"{ksec[i]:.6e}",
            f"{res['ktan'][i]:.6e}",
            str(int(res["npairs"][i])),
            f"{res['pmax'][i] / 1e6:.3f}",
        ]
        row += [f"{s:.6f}" for s in res["share"][i]]
        buf.write(",".join(row) + "\n")
    return buf.getvalue()


def gauge_signal(res: dict, teeth: int, count: int) -> tuple[np.ndarray, np.ndarray]:
    """Gauge readings over one full turn of gear a by superposition.

    At mesh cycle ``n`` and phase ``xi`` tooth ``j + n`` of the real gear carries
    the load of sector pair ``j``; the gauge on real tooth ``G`` therefore sees
    the pressure of pair ``j`` on the tooth ``k = j + n - G`` relative to it.
    Teeth outside the sector contribute nothing (the far field).
    Returns (gear_angle_deg (n,), strain (n, count)).
    """
    pairs = [int(j) for j in res["pairs"]]
    xi = res["xi"]
    gjk = res["gauge_jk"]  # (npos, npair, n_gauge_teeth)
    gteeth = [int(k) for k in res["gauge_teeth"]] if "gauge_teeth" in res else pairs
    angles, sig = [], []
    for n in range(-(teeth // 2), teeth - teeth // 2):
        for i in range(xi.size):
            angles.append(360.0 * (n + xi[i]) / teeth + 180.0)
            row = []
            for G in range(count):
                v = 0.0
                for ji, j in enumerate(pairs):
                    k = j + n - G
                    if k in gteeth:
                        v += gjk[i, ji, gteeth.index(k)]
                row.append(v)
            sig.append(row)
    return np.asarray(angles), np.asarray(sig)


def force_approach(
    model: GearModel, xis: np.ndarray, torques: np.ndarray, progress: bool = True
) -> list[tuple[float, float, float]]:
    """Rows ``(mesh_phase, mesh_force_N, approach_um)`` of force_approach.csv
    (:mod:`formats.force_approach`) at phases ``xis`` and torques ``torques`` (N m; 0
    gives the unloaded approach e0)."""
    from fem.gears import setup_position, solve_position

    rb = model.rb
    rows = []
    for xi in tqdm(xis, desc="force-approach", disable=not progress):
        prob = setup_position(model, float(xi))
        active = None
        for M in torques:
            if M <= 0:
                q = prob.e0_m / rb
            else:
                r = solve_position(model, prob, float(M), active)
                active = r.sol.active
                q = r.q
            rows.append((xi, M / rb, rb * q * 1e6))
    return rows


def pitch_point_phase(pair) -> float:
    """Mesh phase (0..1) at which pair 0 touches at the pitch point.

    The pitch point lies ``rb_a tan(alpha_w)`` along the line of action from
    gear a's tangent point; the phase runs over one base pitch from the start
    of contact.
    """
    s_pitch = pair.a.base_radius_m * math.tan(pair.working_pressure_angle_rad)
    return float(((s_pitch - pair.contact_start_m) / pair.base_pitch_m) % 1.0)


def single_pair_stiffness(model: GearModel, torque_Nm: float) -> tuple[float, int]:
    """Secant mesh stiffness (N/m) at the pitch-point phase and the number of loaded pairs.

    With no tip relief and friction 0 this is the single-pair stiffness of the
    bodies, ``k = M / (rb^2 q)`` as in the ltca tables (the rigid gap at the
    contact point is zero up to the contact grid, < 0.1 um).
    """
    from fem.gears import setup_position, solve_position

    prob = setup_position(model, pitch_point_phase(model.pair))
    res = solve_position(model, prob, torque_Nm)
    total = sum(res.pair_force_N.values())
    loaded = sum(f > 1e-6 * total for f in res.pair_force_N.values())
    return torque_Nm / (model.rb**2 * res.q), int(loaded)
