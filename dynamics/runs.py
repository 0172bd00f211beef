"""Vibration surveys and steady-state runs of the rig: setup, K_V, output files.

A run is built from the ``dynamics`` config section, the FE mesh tables, the
geometry (tooth count, backlash) and the rig file, integrated by
:mod:`dynamics.integrator` and written as HDF5/CSV/JSON (docs/model.md,
section 6). Command line::

    python -m dynamics survey --params JSON --ltca results/fem/ltca_150Nm.csv \\
        --force-approach results/fem/force_approach.csv \\
        --geometry results/geometry/pair.json --rig data/rig_table4.yaml \\
        --case linear --out-h5 results/dynamics/survey_linear.h5 \\
        --out-kv results/dynamics/kv_linear.csv
    python -m dynamics steady ... --frequency-Hz 6533 --out-json ... --out-h5 ...
    python -m dynamics kv-figure --kv results/dynamics/kv_*.csv --out ....png

Choices (documented here and in the schema)
-------------------------------------------
- The mesh model is ``params.mesh_model``; ``--case`` is only the label
  (the Snakemake rule sets ``mesh_model`` from the case name).
- Tolerances: ``rtol`` from config, applied to the deviation from the static
  equilibrium (not to the static loop twist, which is ~100x the vibration);
  ``atol = rtol * 1 um / r_b`` on the angles and ``* 2 pi f_max`` on the rates.
- The linear model uses ``--ltca`` when its file name states the configured
  torque (``ltca_{torque}Nm.csv``); otherwise (preload sensitivity) ``lste``
  and ``k_tangent`` come from the force-approach law at that torque.
- ``b`` (half the free play along the line of action) is ``backlash_mm / 2``
  with ``backlash_mm`` from the geometry unless ``params.backlash_mm`` is set.
- K_V windows are ``kv_window_mesh_periods`` whole mesh periods of the rigid
  schedule; K_V = peak mesh force / (M / r_b) in the window.
- Initial state: at rest in the mean static state (preload at the approach
  whose phase-averaged force is M / r_b, plus the ramp's inertia load), see
  :func:`dynamics.equations.rig_model`; ``survey.settle_s`` optionally runs in
  at the start frequency first. Lightly damped low modes (51 Hz, zeta 0.001)
  keep a memory of the start for seconds, which matters for short test ramps.
- Speed ramp with the torque servo (``preload: torque``): the branch 5-...-11
  that the servo frees is accelerated by the test mesh alone, so the mean
  static mesh force during the ramp is ``M / r_b`` minus that inertia load
  (``ramp_mesh_force_N`` in the attrs): -4.8 % for the default 15 s survey,
  -14 % for a 5 s ramp; a warning is printed below 80 %. K_V stays
  peak / (M / r_b). (The twist servo's stiff slave shaft carries it: +0.1 %.)
- ``steady.rtol``: the schema default is the paper's 1e-3; ``config.yaml`` sets
  1e-6 because at 1e-3 the sub-micrometre TE peak-to-peak at 6533 Hz is off by
  ~0.7 um (K_V by ~0.6 %); a 1.2 s run costs ~1 s at 1e-6.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from dynamics import checks
from dynamics.equations import RigModel, rig_model
from dynamics.integrator import IntegrationError, Solution, integrate
from dynamics.meshtable import (
    LINEAR_KERNEL,
    MeshLaw,
    MeshTableError,
    linear_from_force_approach,
    linear_law,
    load_force_approach,
    nonlinear_law,
    paper_law,
    read_ltca_table,
)
from dynamics.rig import Rig, RigError, load_rig
from formats import kv as kv_file
from formats import ltca as ltca_file
from formats import pair as pair_file
from formats.pair import PairFileError
from pipeline.config import ConfigError

#: Config keys each subcommand reads; the rules pass exactly these (pipeline/params.py).
PARAMS = {
    "survey": {
        "run": "_cmd_survey",
        "keys": ["@dynamics.runs:law", "dynamics.mesh_model", "dynamics.survey"],
    },
    "steady": {
        "run": "_cmd_steady",
        "keys": [
            "@dynamics.runs:law",
            "dynamics.mesh_model",
            "dynamics.steady.rtol",
            "dynamics.steady.transient_s",
            "dynamics.steady.record_s",
            "dynamics.steady.sample_rate_Hz",
        ],
    },
    "periodic": {
        "run": "_cmd_periodic",
        "keys": [
            "@dynamics.runs:law",
            "dynamics.survey.mesh_frequency_start_Hz",
            "dynamics.survey.mesh_frequency_end_Hz",
            "dynamics.periodic",
        ],
    },
    "kv-figure": {"run": "_cmd_kv_figure", "keys": []},
    # not a subcommand: what every run's model reads (prepare)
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

#: Absolute-tolerance scale of the vibratory angles (rad): 1 um along the line of
#: action of the test gears; rates scale with 2 pi f_max. The error is measured
#: from the static equilibrium, so rtol applies to the vibration itself.
ATOL_ANGLE_RAD = 1e-6 / 0.0645
#: A ramp whose inertia load leaves the test mesh less than this fraction of M / r_b
#: (mean static force during the ramp) is warned about.
RAMP_FORCE_WARN = 0.8
#: Progress-bar updates (integration chunks) of a full-length survey.
SURVEY_CHUNKS = 150


# --------------------------------------------------------------------------- inputs


def read_geometry(path: str | Path) -> tuple[int, float]:
    """``(teeth of gear a, total backlash along the line of action in m)`` from pair.json."""
    data = pair_file.read(path)
    return pair_file.teeth_a(path, data), pair_file.backlash_m(path, data)


def build_law(
    params: dict[str, Any], ltca: str | None, force_approach: str | None, base_radius_m: float
) -> tuple[MeshLaw, str]:
    """The test-mesh law of ``params`` and a note saying which tables it came from.

    ``linear`` and ``paper`` take ``--ltca`` (the FE table or one from outside,
    :func:`dynamics.meshtable.read_ltca_table`) when its file name states the
    configured torque or none; otherwise ``lste`` and ``k_tangent`` at that torque
    come from the force-approach law (the paper law's secant is then ``F0 / lste``).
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
        return nonlinear_law(fa, F0, scale), f"force-approach law {force_approach}"
    make = paper_law if model == "paper" else linear_law
    if ltca and ltca_file.torque_of(ltca) in (None, torque):
        table = read_ltca_table(ltca)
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
    note = f"k_tangent and lste at {torque:g} N m from the force-approach law {force_approach}"
    return make(linear_from_force_approach(fa, F0), F0, scale), note


def case_preload(params: dict[str, Any]) -> str:
    """The run's preload: ``paper_preload`` for the paper law, else ``preload``."""
    if params["mesh_model"] == "paper":
        return str(params["paper_preload"])
    return str(params["preload"])


def check_speed(rig: Rig, ratios: np.ndarray, teeth: int, f_max_Hz: float, max_rpm: float):
    """Refuse a schedule that spins any rig shaft beyond ``max_rpm``."""
    test = rig.test_mesh
    rho11 = abs(ratios[rig.index(test.a)])
    motor_rpm = 60.0 * f_max_Hz / (teeth * rho11)
    fastest = float(np.max(np.abs(ratios))) * motor_rpm
    if fastest > max_rpm * (1 + 1e-12):
        f_allowed = max_rpm / 60.0 * teeth * rho11 / float(np.max(np.abs(ratios)))
        raise ConfigError(
            f"mesh frequency {f_max_Hz:g} Hz turns the fastest rig shaft at {fastest:.0f} rpm, "
            f"above dynamics.max_speed_rpm = {max_rpm:g} rpm (with {teeth} teeth the limit is "
            f"{f_allowed:.0f} Hz)"
        )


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
) -> Setup:
    """Load and check the inputs, build the model (no integration yet).

    ``initial``: ``"mean"`` (the runs' start, see the module docstring) or
    ``"static"`` (exact static equilibrium at phase 0, for quasi-static checks).
    """
    checks.check_config(params)
    rig = load_rig(rig_path)
    teeth, backlash = read_geometry(geometry)
    if params["backlash_mm"] is not None:
        backlash = float(params["backlash_mm"]) * 1e-3
    from dynamics.rig import loop_ratios

    check_speed(rig, loop_ratios(rig), teeth, f_max_Hz, float(params["max_speed_rpm"]))
    test = rig.test_mesh
    zeta = params["mesh_damping_ratio"]
    zeta = test.damping_ratio if zeta is None else float(zeta)
    r_b = rig.element(test.a).base_radius_m
    law, note = build_law(params, ltca, force_approach, r_b)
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
    )
    if model.ramp_mesh_force_N < RAMP_FORCE_WARN * model.static_force_N:
        # Not refused (short test ramps are legitimate), but the results are then far
        # from a survey at M / r_b: say so where the run is logged.
        print(
            f"warning: the speed ramp ({alpha_Hz_per_s:g} Hz/s of mesh frequency) takes "
            f"{model.static_force_N - model.ramp_mesh_force_N:.0f} N of the test mesh's "
            f"{model.static_force_N:.0f} N static force to accelerate the loop "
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
    return Setup(rig, model, note, teeth, 0.5 * backlash, zeta, rtol, atol, 0.5 / f_max_Hz)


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


def _run(
    setup: Setup,
    t1: float,
    sample_start: float,
    fs: float,
    label: str,
    chunks: int,
    progress: bool,
    initial_offset_m: float = 0.0,
) -> RunResult:
    m = setup.model
    P = m.system
    y0 = m.y0.copy()
    mode0 = m.mode0
    if initial_offset_m:
        # Shift gear 12 so the initial approach changes by the offset (Poincare studies).
        d12 = int(P.mi[1])
        y0[d12] += initial_offset_m / P.mr[1]
        s0 = float(P.mr @ y0[P.mi] - m.law.excitation(P.pgain * y0[P.pidx]))
        mode0 = 1 if s0 >= 0 else (-1 if s0 <= -2 * P.half_backlash else 0)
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
    )
    t = sol.time_s
    f = P.f0 + P.alpha * t
    phase = t * (P.f0 + 0.5 * P.alpha * t)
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
        "mesh_periods": float(P.f0 * t1 + 0.5 * P.alpha * t1 * t1),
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
) -> RunResult:
    """The speed-ramp vibration survey of ``params['survey']``."""
    sv = params["survey"]
    f0, f1, T = sv["mesh_frequency_start_Hz"], sv["mesh_frequency_end_Hz"], sv["ramp_duration_s"]
    setup = prepare(
        params, ltca, force_approach, geometry, rig_path, f0, (f1 - f0) / T, max(f0, f1), sv["rtol"]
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
    res = _run(setup, T, 0.0, sv["sample_rate_Hz"], f"survey {case}", chunks, progress)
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
) -> RunResult:
    """A constant-speed run at ``frequency_Hz``; records after ``steady.transient_s``.

    ``initial`` as in :func:`prepare`.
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
    )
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

    One periodic solution (:func:`dynamics.harmonic.periodic_response`) per
    ``periodic.resolution_Hz`` step from ``survey.mesh_frequency_start_Hz`` to
    ``..._end_Hz``: the endurance-run answer at every speed, without transients.
    Valid in permanent contact only: ``contact_kept`` is 0 (and ``kv`` then only
    indicative) where the periodic solution would separate the flanks
    (``min_compression_um < 0``); the time-integrated survey and steady runs
    handle contact loss. The mesh phase follows the rigid rotation (the small
    feedback of gear 11's vibration on the phase is left out).
    """
    from dynamics.harmonic import periodic_response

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
    for i, f in enumerate(freqs):
        pr = periodic_response(m, float(f), int(pc["n_harmonics"]))
        t, a, F = pr.one_period(max(1024, 4 * len(pr.harmonics)))
        s = a - m.law.excitation(pr.xi0 + f * t)
        out["mesh_frequency_Hz"][i] = f
        out["kv"][i] = float(np.max(F)) / F0
        out["te_peak_to_peak_um"][i] = float(np.ptp(a)) * 1e6
        out["min_compression_um"][i] = float(np.min(s)) * 1e6
        out["contact_kept"][i] = float(np.min(s) >= 0.0)
        if bar is not None:
            bar.update()
    if bar is not None:
        bar.close()
    return out


def kv_windows(res: RunResult, periods: int) -> dict[str, np.ndarray]:
    """K_V, contact loss and back-side impacts per window of ``periods`` mesh periods."""
    F = res.solution.mesh_force_N
    state = res.solution.contact_state
    idx = np.floor(res.rigid_phase / periods).astype(np.int64)
    starts = np.flatnonzero(np.diff(idx, prepend=idx[0] - 1))
    # keep whole windows only (the last one is usually cut by the end of the run)
    complete = idx[starts] < idx[-1] if idx[-1] > idx[0] else np.ones(len(starts), bool)
    F0 = res.attrs["static_mesh_force_N"]
    peak = np.maximum.reduceat(F, starts)
    fmean = np.add.reduceat(res.mesh_frequency_Hz, starts) / np.diff(np.append(starts, len(F)))
    separated = np.add.reduceat((state == 0).astype(float), starts)
    loss = separated / np.diff(np.append(starts, len(F)))
    entries = np.zeros(len(F))
    entries[1:] = (state[1:] == -1) & (state[:-1] != -1)
    impacts = np.add.reduceat(entries, starts).astype(np.int64)
    return {
        "mesh_frequency_Hz": fmean[complete],
        "kv": peak[complete] / F0,
        "contact_loss": loss[complete],
        "back_side_impacts": impacts[complete],
    }


def steady_summary(res: RunResult) -> dict[str, Any]:
    """The steady-state figures of merit written to steady_{f}Hz.json."""
    sol = res.solution
    F0 = res.attrs["static_mesh_force_N"]
    state = sol.contact_state
    t_rec = res.attrs["transient_s"]
    ev = sol.event_time_s >= t_rec
    if sol.n_events <= len(sol.event_time_s):
        impacts = int(np.sum(sol.event_mode[ev] == -1))
    else:  # event log overflow: count from the samples
        impacts = int(np.sum((state[1:] == -1) & (state[:-1] != -1)))
    dte_um = sol.approach_m * 1e6
    out = {
        "mesh_frequency_Hz": res.attrs["mesh_frequency_Hz"],
        "kv": float(sol.mesh_force_N.max() / F0),
        "te_pp_um": float(dte_um.max() - dte_um.min()),
        "contact_loss_fraction": float(np.mean(state == 0)),
        "back_side_impacts": impacts,
        "back_side_contact_fraction": float(np.mean(state == -1)),
        "mesh_force_min_N": float(sol.mesh_force_N.min()),
        "mesh_force_max_N": float(sol.mesh_force_N.max()),
        "mesh_force_mean_N": float(sol.mesh_force_N.mean()),
        "dte_mean_um": float(dte_um.mean()),
    }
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


# --------------------------------------------------------------------------- writers


def write_h5(path: str | Path, res: RunResult) -> None:
    """The run's time history (datasets and attributes of the data contract)."""
    import h5py

    from pipeline.atomic import atomic_path

    sol = res.solution
    data = {
        "time_s": sol.time_s,
        "mesh_frequency_Hz": res.mesh_frequency_Hz,
        "dte_um": (sol.approach_m * 1e6).astype(np.float32),
        "excitation_um": (sol.excitation_m * 1e6).astype(np.float32),
        "mesh_force_N": sol.mesh_force_N.astype(np.float32),
        "contact_state": sol.contact_state.astype(np.int8),
        "mesh_phase": sol.mesh_phase.astype(np.float32),
        "accel_11_rad_per_s2": res.accel_11.astype(np.float32),
        "accel_12_rad_per_s2": res.accel_12.astype(np.float32),
        "event_time_s": sol.event_time_s,
        "event_contact_state": sol.event_mode.astype(np.int8),
    }
    with atomic_path(path) as tmp, h5py.File(tmp, "w") as h5:
        for name, arr in data.items():
            h5.create_dataset(
                name,
                data=arr,
                compression="gzip",
                compression_opts=1,
                shuffle=True,
                chunks=True if len(arr) else None,
            )
        h5["dte_um"].attrs["description"] = (
            "approach r11 q11 + r12 q12 relative to the rigid rotation (um); "
            "static value = loaded static transmission error"
        )
        h5["excitation_um"].attrs["description"] = (
            "the mesh law's excitation e(xi) (um): linear lste - F0/k_tangent, nonlinear e0"
        )
        for key, value in res.attrs.items():
            h5.attrs[key] = value


def kv_figure(
    kv_paths: list[str],
    out: str,
    steady_json: list[str] | None = None,
    published: str | None = None,
    periodic: str | None = None,
) -> None:
    """K_V against mesh frequency: survey cases, steady runs, periodic curve, measurement."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from pipeline.atomic import savefig

    fig, ax = plt.subplots(figsize=(8, 4.5))
    for p in kv_paths:
        kv = kv_file.read(p)
        label = Path(p).stem.removeprefix("kv_")
        ax.plot(kv["mesh_frequency_Hz"], kv["kv"], lw=0.8, label=f"survey {label}")
    if periodic:
        pt = kv_file.read_periodic(periodic)
        kept = np.where(pt["contact_kept"] > 0, pt["kv"], np.nan)
        ax.plot(
            pt["mesh_frequency_Hz"],
            kept,
            color="k",
            lw=0.9,
            ls="--",
            label="steady state, linear (harmonic balance)",
        )
    for p in steady_json or []:
        d = json.loads(Path(p).read_text())
        ax.plot(
            d["mesh_frequency_Hz"],
            d["kv"],
            "ks",
            ms=6,
            label=f"steady {d['mesh_frequency_Hz']:g} Hz ({d.get('mesh_model', '')})",
        )
    if published:
        import yaml

        pub = yaml.safe_load(Path(published).read_text())
        for i, row in enumerate(pub.get("dynamic_overload_factor_measured", [])):
            ax.plot(
                row["mesh_frequency_Hz"],
                row["K_V"],
                "r*",
                ms=12,
                label="measured (gauges)" if i == 0 else None,
            )
    ax.axhline(1.0, color="0.6", lw=0.6)
    ax.set_xlabel("mesh frequency (Hz)")
    ax.set_ylabel("K_V = peak mesh force / (M / r_b)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    savefig(fig, out, dpi=150)
    plt.close(fig)


# --------------------------------------------------------------------------- CLI


def _add_inputs(p: argparse.ArgumentParser) -> None:
    from pipeline.cli import add_params_argument

    add_params_argument(p, "dynamics")
    p.add_argument(
        "--ltca", default=None, help="results/fem/ltca_{torque}Nm.csv (linear model at that torque)"
    )
    p.add_argument("--force-approach", default=None, help="results/fem/force_approach.csv")
    p.add_argument("--geometry", required=True, help="results/geometry/pair.json (teeth, backlash)")
    p.add_argument("--rig", required=True, help="rig YAML, e.g. data/rig_table4.yaml")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")


def _guard(fn):
    def run(args: argparse.Namespace) -> int:
        try:
            return fn(args)
        except (MeshTableError, PairFileError, ConfigError, RigError, FileNotFoundError) as err:
            print(f"error: {err}", file=sys.stderr)
            return 2
        except IntegrationError as err:
            print(f"error: {err}", file=sys.stderr)
            return 1

    return run


def _params(args: argparse.Namespace) -> dict[str, Any]:
    from pipeline.params import parse

    return parse(args.params, f"dynamics.runs:{args.command}", "dynamics")


def _cmd_survey(args: argparse.Namespace) -> int:
    params = _params(args)
    t = time.perf_counter()
    res = survey(
        params,
        args.ltca,
        args.force_approach,
        args.geometry,
        args.rig,
        args.case,
        progress=not args.no_progress,
    )
    kv = kv_windows(res, int(params["survey"]["kv_window_mesh_periods"]))
    write_h5(args.out_h5, res)
    kv_file.write(args.out_kv, kv)
    a = res.attrs
    print(
        f"survey {args.case}: {a['n_steps']} steps ({a['steps_per_mesh_period']:.1f} per mesh "
        f"period), {a['n_events']} contact events, integration {a['wall_s']:.2f} s, total "
        f"{time.perf_counter() - t:.2f} s; K_V max {kv['kv'].max():.3f} at "
        f"{kv['mesh_frequency_Hz'][np.argmax(kv['kv'])]:.0f} Hz; mesh law: {a['mesh_law']}",
        file=sys.stderr,
    )
    return 0


def _cmd_steady(args: argparse.Namespace) -> int:
    from pipeline.atomic import write_json
    from pipeline.cli import check_in_section

    params = _params(args)
    check_in_section(  # the rules of a configured steady frequency (speed limit, sampling)
        params, "dynamics", "steady.mesh_frequencies_Hz", args.frequency_Hz, "--frequency-Hz"
    )
    res = steady(
        params,
        args.ltca,
        args.force_approach,
        args.geometry,
        args.rig,
        args.frequency_Hz,
        progress=not args.no_progress,
        initial_offset_m=args.initial_offset_um * 1e-6,
    )
    res.attrs["case"] = args.case or params["mesh_model"]
    summary = steady_summary(res)
    if args.out_h5:
        write_h5(args.out_h5, res)
    write_json(args.out_json, summary)
    print(json.dumps(summary, indent=1), file=sys.stderr)
    return 0


def _cmd_kv_figure(args: argparse.Namespace) -> int:
    kv_figure(args.kv, args.out, args.steady, args.published, args.periodic)
    return 0


def _cmd_periodic(args: argparse.Namespace) -> int:
    if args.ltca is None:
        raise ConfigError("periodic needs --ltca (the linear law's FE table)")
    params = _params(args)
    t = time.perf_counter()
    table = periodic_kv(params, args.ltca, args.geometry, args.rig, not args.no_progress, args.case)
    kv_file.write_periodic(args.out_csv, table)
    i = int(np.argmax(np.where(table["contact_kept"] > 0, table["kv"], -np.inf)))
    print(
        f"periodic K_V: {len(table['kv'])} mesh frequencies in {time.perf_counter() - t:.1f} s; "
        f"max {table['kv'][i]:.3f} at {table['mesh_frequency_Hz'][i]:.0f} Hz (in contact); "
        f"{int(np.sum(table['contact_kept'] == 0))} with contact loss",
        file=sys.stderr,
    )
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``survey``, ``steady``, ``periodic`` and ``kv-figure`` subcommands."""
    p = subparsers.add_parser(
        "survey",
        help="speed-ramp vibration survey -> survey_{case}.h5 and kv_{case}.csv",
        description="Integrate the rig over the mesh-frequency ramp of dynamics.survey "
        "(model dynamics.mesh_model; --case only names the outputs).",
    )
    _add_inputs(p)
    p.add_argument("--case", required=True, help="case label stored in the file, e.g. linear")
    p.add_argument("--out-h5", required=True, help="output survey HDF5")
    p.add_argument("--out-kv", required=True, help="output K_V CSV (per window)")
    p.set_defaults(func=_guard(_cmd_survey))

    q = subparsers.add_parser(
        "steady",
        help="constant-speed run -> steady_{f}Hz.json (+ .h5)",
        description="Integrate at a constant mesh frequency, discard dynamics.steady.transient_s "
        "and record dynamics.steady.record_s.",
    )
    _add_inputs(q)
    q.add_argument("--frequency-Hz", type=float, required=True, help="mesh frequency (Hz)")
    q.add_argument("--case", default=None, help="label stored in the JSON (default: mesh model)")
    q.add_argument(
        "--initial-offset-um",
        type=float,
        default=0.0,
        help="added to the initial approach (um; Poincare studies)",
    )
    q.add_argument("--out-json", required=True, help="output summary JSON")
    q.add_argument("--out-h5", default=None, help="output time history HDF5")
    q.set_defaults(func=_guard(_cmd_steady))

    h = subparsers.add_parser(
        "periodic",
        help="steady-state K_V curve by harmonic balance -> kv_periodic_{case}.csv",
        description="Periodic steady state of the linear or paper model at every dynamics.periodic."
        "resolution_Hz over the survey range (permanent contact; no time integration).",
    )
    _add_inputs(h)
    h.add_argument("--out-csv", required=True, help="output CSV (mesh_frequency_Hz, kv, ...)")
    h.add_argument(
        "--case",
        default="linear",
        choices=LINEAR_KERNEL,
        help="mesh law (linear or paper; both linear in the compression)",
    )
    h.set_defaults(func=_guard(_cmd_periodic))

    r = subparsers.add_parser("kv-figure", help="figure of K_V against mesh frequency")
    r.add_argument("--kv", nargs="+", required=True, help="kv_{case}.csv files")
    r.add_argument("--steady", nargs="*", default=[], help="steady_{f}Hz.json files")
    r.add_argument("--published", default=None, help="data/published_results.yaml (measured)")
    r.add_argument("--periodic", default=None, help="kv_periodic_linear.csv (harmonic balance)")
    r.add_argument("--out", required=True, help="output figure (PNG/SVG/PDF)")
    r.set_defaults(func=_guard(_cmd_kv_figure))
