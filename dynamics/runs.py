"""Vibration surveys, steady-state runs and the harmonic-balance K_V curve of the rig.

Each run is set up by :func:`dynamics.setup.prepare` (inputs, mesh law, model,
tolerances; the modelling choices are listed there), integrated by
:mod:`dynamics.integrator` and reduced here to the figures of merit (K_V windows,
steady summary); the files are those of :mod:`formats.kv` and :mod:`formats.history`.
The command line is :mod:`dynamics.cli`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from dynamics.integrator import Solution, integrate
from dynamics.meshtable import LINEAR_KERNEL
from dynamics.setup import Setup, prepare
from dynamics.statics import rest_contact_mode
from formats import history as history_file
from formats import kv as kv_file
from pipeline.config import ConfigError

#: Progress-bar updates (integration chunks) of a full-length survey.
SURVEY_CHUNKS = 150


# --------------------------------------------------------------------------- runs


@dataclass
class RunResult:
    """A finished run: resampled signals and bookkeeping (SI)."""

    setup: Setup
    solution: Solution
    mesh_frequency_Hz: np.ndarray
    rigid_phase: np.ndarray  # mesh periods of the rigid schedule at each sample
    accel_11: np.ndarray
    accel_12: np.ndarray
    attrs: dict[str, Any]


def equilibrium_displacement_m(system, y0: np.ndarray) -> float:
    """Displacement of the test gears along the line of action, ``r_11 th_11 + r_12 th_12``
    (m), of the state ``y0``: angles relative to the rigid rotation, zero where the drive
    flanks touch (free play taken up), so the static state's is the mesh spring's
    compression plus the excitation."""
    return float(
        sum(float(r) * float(y0[int(d)]) for d, r in zip(system.mi, system.mr, strict=True))
    )


def _run(
    setup: Setup,
    t1: float,
    sample_start: float,
    fs: float,
    label: str,
    chunks: int,
    progress: bool,
    initial_offset_m: float = 0.0,
    samples: str = "dense",
) -> RunResult:
    m = setup.model
    P = m.system
    y0 = m.y0.copy()
    mode0 = m.mode0
    if initial_offset_m:
        # Shift gear 12 so the initial approach changes by the offset (Poincare studies).
        d12 = int(P.mi[1])
        y0[d12] += initial_offset_m / P.mr[1]
        mode0 = rest_contact_mode(P, m.law, y0[: P.n])
    sol = integrate(
        P,
        y0,
        mode0,
        0.0,
        t1,
        setup.rtol,
        setup.atol,
        sample_start,
        1.0 / fs,
        h_max=setup.h_max,
        n_chunks=chunks,
        progress=progress,
        label=label,
        y_ref=m.y_ref,
        samples=samples,
    )
    t = sol.time_s
    N = setup.periods  # the model's phase unit in mesh periods (dynamics.turn)
    f = N * (P.f0 + P.alpha * t)
    phase = N * t * (P.f0 + 0.5 * P.alpha * t)
    a11 = m.mesh_rigid_accel[0] + sol.acc_mesh[:, 0]
    a12 = m.mesh_rigid_accel[1] + sol.acc_mesh[:, 1]
    attrs = {
        "torque_Nm": float(
            m.static_force_N * setup.rig.element(setup.rig.test_mesh.a).base_radius_m
        ),
        "static_mesh_force_N": float(m.static_force_N),
        "mesh_model": m.law.model,
        "mesh_damping_ratio": float(setup.damping_ratio),
        "sample_rate_Hz": float(fs),
        "rtol": float(setup.rtol),
        "teeth": int(setup.teeth),
        "half_backlash_um": setup.half_backlash_m * 1e6,
        "preload": m.preload,
        "preload_twist_rad": float(m.preload_twist_rad),
        "preload_torque_Nm": float(m.preload_torque_Nm),
        "ramp_mesh_force_N": float(m.ramp_mesh_force_N),
        "mean_static_mesh_force_N": float(m.mean_static_force_N),
        "preload_shaft": f"{m.preload_shaft[0]}-{m.preload_shaft[1]}",
        "mesh_law": setup.law_note,
        "n_steps": int(sol.n_steps),
        "n_rejected": int(sol.n_rejected),
        "n_rhs": int(sol.n_rhs),
        "n_events": int(sol.n_events),
        "wall_s": float(sol.wall_s),
        "mesh_periods": float(N * (P.f0 * t1 + 0.5 * P.alpha * t1 * t1)),
        "hunting_periods": int(N),
    }
    attrs["steps_per_mesh_period"] = attrs["n_steps"] / max(attrs["mesh_periods"], 1e-300)
    return RunResult(setup, sol, f, phase, a11, a12, attrs)


def survey(
    params: dict[str, Any],
    ltca: str | None,
    force_approach: str | None,
    geometry: str,
    rig_path: str,
    case: str,
    progress: bool = True,
    turn_table: str | None = None,
) -> RunResult:
    """The speed-ramp vibration survey of ``params['survey']``.

    ``turn_table``: the mesh table over the hunting period (:mod:`dynamics.turn`).
    """
    sv = params["survey"]
    f0, f1, T = sv["mesh_frequency_start_Hz"], sv["mesh_frequency_end_Hz"], sv["ramp_duration_s"]
    setup = prepare(
        params,
        ltca,
        force_approach,
        geometry,
        rig_path,
        f0,
        (f1 - f0) / T,
        max(f0, f1),
        sv["rtol"],
        turn_table=turn_table,
    )
    chunks = max(1, int(round(SURVEY_CHUNKS * min(1.0, T / 15.0))))
    settle = float(sv["settle_s"])
    if settle > 0:
        # Run in at the start frequency (not recorded), so the survey does not begin
        # with the start-up transient of the mesh modes; the ramp then starts from
        # that state, at the phase reached.
        m = setup.model
        P0 = m.system._replace(alpha=0.0, load=m.system.load - m.inertia_load)
        run_in = integrate(
            P0,
            m.y0,
            m.mode0,
            0.0,
            settle,
            setup.rtol,
            setup.atol,
            0.0,
            1.0,
            n_samples=0,
            h_max=setup.h_max,
            label=f"survey {case} run-in",
            y_ref=m.y_ref,
        )
        m.y0 = run_in.y_end
        m.mode0 = run_in.mode_end
        xi_end = P0.xi0 + P0.f0 * settle
        m.system = m.system._replace(xi0=xi_end - math.floor(xi_end))
    # the samples from the steps' ends: a quarter of the integration less, within the
    # survey's tolerance (dynamics.integrator, "Output")
    res = _run(
        setup, T, 0.0, sv["sample_rate_Hz"], f"survey {case}", chunks, progress, samples="hermite"
    )
    res.attrs["settle_s"] = settle
    res.attrs.update(
        case=case, mesh_frequency_start_Hz=f0, mesh_frequency_end_Hz=f1, ramp_duration_s=T
    )
    return res


def steady(
    params: dict[str, Any],
    ltca: str | None,
    force_approach: str | None,
    geometry: str,
    rig_path: str,
    frequency_Hz: float,
    progress: bool = True,
    initial_offset_m: float = 0.0,
    initial: str = "mean",
    initial_multiple: float | None = None,
    turn_table: str | None = None,
) -> RunResult:
    """A constant-speed run at ``frequency_Hz``; records after ``steady.transient_s``.

    ``initial`` and ``turn_table`` as in :func:`prepare`; ``initial_offset_m`` shifts the
    initial approach, ``initial_multiple`` (if given) starts at that multiple of the
    equilibrium displacement along the line of action (the offset is then added to it).
    """
    sd = params["steady"]
    if not frequency_Hz > 0:
        raise ConfigError(f"steady mesh frequency must be > 0 Hz, got {frequency_Hz}")
    setup = prepare(
        params,
        ltca,
        force_approach,
        geometry,
        rig_path,
        frequency_Hz,
        0.0,
        frequency_Hz,
        sd["rtol"],
        initial,
        turn_table,
    )
    if initial_multiple is not None:
        # the paper's Poincare start: N times the static state's displacement
        eq = equilibrium_displacement_m(setup.model.system, setup.model.y0)
        initial_offset_m += (initial_multiple - 1.0) * eq
    t_rec = float(sd["transient_s"])
    t1 = t_rec + float(sd["record_s"])
    res = _run(
        setup,
        t1,
        t_rec,
        sd["sample_rate_Hz"],
        f"steady {frequency_Hz:g} Hz",
        20,
        progress,
        initial_offset_m,
    )
    res.attrs.update(
        mesh_frequency_Hz=float(frequency_Hz),
        transient_s=t_rec,
        record_s=float(sd["record_s"]),
        initial_offset_um=initial_offset_m * 1e6,
    )
    return res


def periodic_kv(
    params: dict[str, Any],
    ltca: str,
    geometry: str,
    rig_path: str,
    progress: bool = True,
    case: str = "linear",
) -> dict[str, np.ndarray]:
    """Steady-state K_V of the linear or paper model over the survey range, by harmonic balance.

    One periodic solution (:func:`dynamics.harmonic.periodic_curve`) per
    ``periodic.resolution_Hz`` step from ``survey.mesh_frequency_start_Hz`` to
    ``..._end_Hz``: the endurance-run answer at every speed, without transients.
    Valid in permanent contact only: ``contact_kept`` is 0 (and ``kv`` then only
    indicative) where the periodic solution would separate the flanks
    (``min_compression_um < 0``); the time-integrated survey and steady runs
    handle contact loss. The mesh phase follows the rigid rotation (the small
    feedback of gear 11's vibration on the phase is left out).
    """
    from dynamics.harmonic import periodic_curve

    sv, pc = params["survey"], params["periodic"]
    f_lo, f_hi = float(sv["mesh_frequency_start_Hz"]), float(sv["mesh_frequency_end_Hz"])
    step = float(pc["resolution_Hz"])
    freqs = np.arange(f_lo, f_hi + 0.5 * step, step)
    if case not in LINEAR_KERNEL:
        raise ConfigError(
            f"harmonic balance needs a law linear in the compression {LINEAR_KERNEL}, got {case!r}"
        )
    p = {**params, "mesh_model": case}
    setup = prepare(p, ltca, None, geometry, rig_path, f_lo, 0.0, f_hi, 1e-6)
    m = setup.model
    F0 = m.static_force_N
    out = {c: np.zeros(len(freqs)) for c in kv_file.PERIODIC_COLUMNS}
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=len(freqs), desc="periodic K_V", unit="speed", leave=False)
    curve = periodic_curve(
        m, freqs, int(pc["n_harmonics"]), progress=None if bar is None else bar.update
    )
    s_min = curve.min_compression_m
    out["mesh_frequency_Hz"][:] = freqs
    out["kv"][:] = curve.max_force_N / F0
    out["te_peak_to_peak_um"][:] = curve.approach_ptp_m * 1e6
    out["min_compression_um"][:] = s_min * 1e6
    out["contact_kept"][:] = (s_min >= 0.0).astype(float)
    if bar is not None:
        bar.close()
    return out


def record_mask(res: RunResult) -> np.ndarray | slice:
    """The recorded samples a steady figure of merit uses: all of them for a mesh-periodic
    law, the whole hunting periods of the record for a law over one (:mod:`dynamics.turn`).
    """
    N = res.setup.periods
    if N == 1:
        return slice(None)
    from dynamics.turn import whole_periods

    return whole_periods(res.rigid_phase, N)


def steady_summary(res: RunResult) -> dict[str, Any]:
    """The steady-state figures of merit written to steady_{f}Hz.json."""
    sol = res.solution
    F0 = res.attrs["static_mesh_force_N"]
    keep = record_mask(res)
    state = sol.contact_state[keep]
    force = sol.mesh_force_N[keep]
    t_rec = res.attrs["transient_s"]
    t_end = sol.time_s[keep][-1]
    ev = (sol.event_time_s >= t_rec) & (sol.event_time_s <= t_end)
    if sol.n_events <= len(sol.event_time_s):
        impacts = int(np.sum(sol.event_mode[ev] == -1))
    else:  # event log overflow: count from the samples
        impacts = int(np.sum((state[1:] == -1) & (state[:-1] != -1)))
    dte_um = sol.approach_m[keep] * 1e6
    out = {
        "mesh_frequency_Hz": res.attrs["mesh_frequency_Hz"],
        "kv": float(force.max() / F0),
        "te_pp_um": float(dte_um.max() - dte_um.min()),
        "contact_loss_fraction": float(np.mean(state == 0)),
        "back_side_impacts": impacts,
        "back_side_contact_fraction": float(np.mean(state == -1)),
        "mesh_force_min_N": float(force.min()),
        "mesh_force_max_N": float(force.max()),
        "mesh_force_mean_N": float(force.mean()),
        "dte_mean_um": float(dte_um.mean()),
    }
    if res.setup.periods > 1:
        out["hunting_periods"] = int(res.setup.periods)
        span = res.rigid_phase[-1] - res.rigid_phase[0]
        out["kv_turns"] = int(span / res.setup.periods + 1e-9)  # hunting periods in K_V
    keys = (
        "case",
        "torque_Nm",
        "static_mesh_force_N",
        "mesh_model",
        "mesh_damping_ratio",
        "rtol",
        "transient_s",
        "record_s",
        "sample_rate_Hz",
        "half_backlash_um",
        "initial_offset_um",
        "n_steps",
        "n_events",
        "steps_per_mesh_period",
        "wall_s",
        "mesh_law",
        "teeth",
    )
    out.update({k: res.attrs[k] for k in keys if k in res.attrs})
    out["shaft_speed_rpm"] = 60.0 * out["mesh_frequency_Hz"] / res.setup.teeth
    return out


# --------------------------------------------------------------------------- output


def write_h5(path: str | Path, res: RunResult) -> None:
    """The run's time history (:mod:`formats.history`, with the dynamics stage's extras)."""
    sol = res.solution
    data = {
        "time_s": sol.time_s,
        "mesh_frequency_Hz": res.mesh_frequency_Hz,
        "dte_um": (sol.approach_m * 1e6).astype(np.float32),
        "excitation_um": (sol.excitation_m * 1e6).astype(np.float32),
        "mesh_force_N": sol.mesh_force_N.astype(np.float32),
        "contact_state": sol.contact_state.astype(np.int8),
        "mesh_phase": (sol.mesh_phase * res.setup.periods).astype(np.float32),
        "accel_11_rad_per_s2": res.accel_11.astype(np.float32),
        "accel_12_rad_per_s2": res.accel_12.astype(np.float32),
        "event_time_s": sol.event_time_s,
        "event_contact_state": sol.event_mode.astype(np.int8),
    }
    descriptions = {
        "dte_um": "approach r11 q11 + r12 q12 relative to the rigid rotation (um); "
        "static value = loaded static transmission error",
        "excitation_um": "the mesh law's excitation e(xi) (um): linear lste - F0/k_tangent, "
        "nonlinear e0",
    }
    history_file.write(path, data, res.attrs, descriptions, compress=True)
