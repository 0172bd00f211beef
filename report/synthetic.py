"""Synthetic upstream results in exactly the contract formats (for tests and dry runs).

Nothing here is physics of the rig: a base-excited single-degree-of-freedom mesh
oscillator stands in for the 17-DOF model so that the report stage can be
developed and tested before (and independently of) the upstream stages.
``python -m report synthetic --out DIR`` writes a whole fake ``results/`` tree.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from scipy import signal

from dynamics.kv import mesh_phase, windowed_kv
from formats import fem_summary as fem_summary_file
from formats import gauges as gauges_file
from formats import kv as kv_file
from formats import steady as steady_file
from formats.history import Run, write_run
from formats.table import write as write_table
from pipeline.atomic import write_json

PUBLISHED_MODES_HZ = [
    0,
    51,
    395,
    661,
    857,
    1208,
    1294,
    1505,
    1587,
    1761,
    1886,
    2589,
    2647,
    3031,
    3610,
    4322,
    4326,
]
R_B = 0.0645
K_MESH = 30.8e6


def sdof_response(e: np.ndarray, fs: float, fn: float, zeta: float) -> np.ndarray:
    """Response x of x'' + 2 zeta wn x' + wn^2 x = wn^2 e (zero-order-hold discretised)."""
    wn = 2 * np.pi * fn
    b, a, _ = signal.cont2discrete(([wn**2], [1, 2 * zeta * wn, wn**2]), 1 / fs, method="zoh")
    return signal.lfilter(np.ravel(b), np.ravel(a), e)


def excitation(phase: np.ndarray, amp_um: float) -> np.ndarray:
    """A mesh-periodic TE excitation (um): fundamental plus a second harmonic."""
    return amp_um * (np.cos(2 * np.pi * phase) + 0.3 * np.cos(4 * np.pi * phase + 0.5))


def make_run(
    f_start_Hz: float,
    f_end_Hz: float,
    duration_s: float,
    fs_Hz: float = 50_000.0,
    fn_Hz: float = 5000.0,
    zeta: float = 0.05,
    te_amp_um: float = 2.0,
    torque_Nm: float = 150.0,
    mesh_model: str = "linear",
    noise_um: float = 0.0,
    seed: int = 0,
) -> Run:
    """A survey (f_start != f_end) or steady run of the stand-in oscillator."""
    t = np.arange(int(round(duration_s * fs_Hz))) / fs_Hz
    fm = f_start_Hz + (f_end_Hz - f_start_Hz) * t / duration_s
    phase = np.concatenate([[0.0], np.cumsum(0.5 * (fm[1:] + fm[:-1]) / fs_Hz)])
    e = excitation(phase, te_amp_um)
    if noise_um:
        # broadband roughness so that the FRF is defined between the mesh orders too
        e = e + noise_um * np.random.default_rng(seed).standard_normal(t.size)
    x = sdof_response(e, fs_Hz, fn_Hz, zeta)
    fs_static = torque_Nm / R_B
    force = fs_static + K_MESH * 1e-6 * (x - e)
    state = np.where(force > 0, 1, 0).astype(np.int8)
    force = np.maximum(force, 0.0)
    dte = e + force / K_MESH * 1e6
    acc = np.gradient(np.gradient(dte * 1e-6, t), t) / (2 * R_B)
    return Run(
        time_s=t,
        mesh_frequency_Hz=fm,
        dte_um=dte,
        excitation_um=e,
        mesh_force_N=force,
        contact_state=state,
        accel_11_rad_per_s2=acc,
        accel_12_rad_per_s2=acc,
        attrs={
            "torque_Nm": torque_Nm,
            "static_mesh_force_N": fs_static,
            "mesh_model": mesh_model,
            "mesh_damping_ratio": zeta,
            "sample_rate_Hz": fs_Hz,
        },
    )


def write_kv_csv(path: str | Path, run: Run, periods: int = 20) -> None:
    c = windowed_kv(
        mesh_phase(run.time_s, run.mesh_frequency_Hz),
        run.mesh_frequency_Hz,
        run.mesh_force_N,
        run.static_mesh_force_N,
        periods,
        run.contact_state,
    )
    kv_file.write(path, c.columns())


def gauge_shape(angle_deg: np.ndarray, pp_microstrain: float = 1022.0) -> np.ndarray:
    """A root-gauge reading over one turn: tensile peak in the mesh, small compressive dip."""
    a = (angle_deg + 180.0) % 360.0 - 180.0
    peak = np.exp(-0.5 * (a / 4.0) ** 2)
    dip = np.exp(-0.5 * ((a - 9.0) / 3.0) ** 2)
    g = peak - 0.15 * dip
    return -20.0 + pp_microstrain * (g - 0.0) / (g.max() - g.min())


def _pair_json() -> dict:
    """pair.json of the default geometry (the real one when the geometry package builds)."""
    try:
        from geometry.gear import pair_from_params, pair_summary
        from pipeline.config import section_defaults

        return pair_summary(pair_from_params(section_defaults("geometry")))
    except Exception:  # geometry package absent or incomplete: a minimal stand-in
        return {
            "params": {"teeth": 56, "module_mm": 2.54},
            "gears": {"a": {"teeth": 56, "base_radius_mm": 64.46}, "b": {"teeth": 56}},
            "backlash_mm": 0.075,
            "transverse_contact_ratio": 1.5,
        }


def write_tree(out: str | Path, survey_duration_s: float = 1.0, fs_Hz: float = 50_000.0) -> None:
    """Write a whole fake results/ tree (geometry, fem, dynamics) under ``out``."""
    out = Path(out)
    write_json(out / "geometry" / "pair.json", _pair_json())
    ang = np.arange(-180.0, 180.0, 0.25)
    gauges = np.column_stack([gauge_shape(ang + 360 / 56 * i) for i in range(3)])
    gauges_file.write(out / "fem" / gauges_file.name(150), ang, gauges)
    fem_summary_file.write(
        out / "fem" / fem_summary_file.NAME,
        {
            "torques": {
                "150": {
                    "k_midrange_MN_per_m": 31.0,
                    "k_min_MN_per_m": 27.0,
                    "k_max_MN_per_m": 35.0,
                    "k_mean_MN_per_m": 31.2,
                    "lste_pp_um": 2.0,
                    "lste_mean_um": 5.0,
                    "gauge_pp_microstrain": 1022.0,
                    "gauge_max_microstrain": 1002.0,
                    "gauge_min_microstrain": -20.0,
                    "max_contact_pressure_MPa": 900.0,
                }
            },
            "measured": {},
        },
    )
    xi = np.arange(64) / 64
    k_fe = 31e6 + 4e6 * np.cos(2 * np.pi * xi)
    write_table(
        out / "fem" / "ltca_150Nm.csv",
        {"mesh_phase": xi, "k_secant_N_per_m": k_fe, "lste_um": 150.0 / 0.0644566 / k_fe * 1e6},
    )
    write_json(
        out / "fem" / "stiffness_reference.json",
        {
            "torque_Nm": 150.0,
            "k_single_pitch_MN_per_m": 55.4,
            "k_mean_MN_per_m": 44.9,
            "k_min_MN_per_m": 36.5,
            "k_max_MN_per_m": 55.4,
            "k_midrange_MN_per_m": 46.0,
            "iso6336": {"c_prime_b_MN_per_m": 47.1, "c_gamma_alpha_b_MN_per_m": 66.5},
        },
    )
    dyn = out / "dynamics"
    for case, zeta in (("linear", 0.05), ("nonlinear", 0.04)):
        run = make_run(
            1400, 9800, survey_duration_s, fs_Hz, zeta=zeta, mesh_model=case, noise_um=0.05
        )
        write_run(dyn / f"survey_{case}.h5", run)
        write_kv_csv(dyn / kv_file.name(case), run)
        if case == "linear":  # the steady-state curve (dynamics periodic) of the same model
            kv = kv_file.read(dyn / kv_file.name("linear"))
            n = len(kv["kv"])
            kv_file.write_periodic(
                dyn / kv_file.periodic_name("linear"),
                {
                    "mesh_frequency_Hz": kv["mesh_frequency_Hz"],
                    "kv": kv["kv"],
                    "te_peak_to_peak_um": np.zeros(n),
                    "min_compression_um": np.ones(n),
                    "contact_kept": np.ones(n, dtype=int),
                },
            )
    steady = make_run(6533.3, 6533.3, 0.05, fs_Hz)
    write_run(dyn / steady_file.name(6533.3, suffix=".h5"), steady)
    # the steady run's figures of merit, as dynamics steady writes them (case comparison)
    f_max, f_mean = float(steady.mesh_force_N.max()), float(steady.mesh_force_N.mean())
    steady_file.write(
        dyn / steady_file.name(6533.3),
        {
            "mesh_frequency_Hz": 6533.3,
            "kv": f_max / float(steady.attrs["static_mesh_force_N"]),
            "te_pp_um": float(np.ptp(steady.dte_um)),
            "mesh_force_min_N": float(steady.mesh_force_N.min()),
            "mesh_force_max_N": f_max,
            "mesh_force_mean_N": f_mean,
            "contact_loss_fraction": float(np.mean(steady.contact_state == 0)),
        },
    )
    rows = {
        "case": [],
        "k_mesh_N_per_m": [],
        "mode": [],
        "frequency_hz": [],
        "mesh_energy_fraction": [],
        "mesh_sensitive": [],
    }
    for j, f in enumerate(PUBLISHED_MODES_HZ):
        rows["case"].append("fe_150Nm_midrange")
        rows["k_mesh_N_per_m"].append(K_MESH)
        rows["mode"].append(j + 1)
        rows["frequency_hz"].append(float(f) * 1.01)
        rows["mesh_energy_fraction"].append(0.3 if j + 1 in (6, 8, 9, 10, 11, 13) else 0.01)
        rows["mesh_sensitive"].append("true" if j + 1 in (6, 8, 9, 10, 11, 13) else "false")
    write_table(dyn / "modal.csv", rows)
    from dynamics.campbell import CROSSING_COLUMNS

    cross = {k: [] for k in CROSSING_COLUMNS}
    for j, f in enumerate(rows["frequency_hz"]):
        for n in (1, 2, 3):
            if f > 0 and 1400 <= f / n <= 9800:
                for k, v in zip(
                    cross,
                    (
                        "fe_150Nm_midrange",
                        j + 1,
                        f,
                        n,
                        f / n,
                        60 * f / n / 56,
                        rows["mesh_sensitive"][j],
                    ),
                    strict=True,
                ):
                    cross[k].append(v)
    write_table(dyn / "campbell_crossings.csv", cross)


def write_measured_csv(
    path: str | Path,
    mesh_frequency_Hz: float,
    amplitude_scale: float,
    n_turns: float = 2.0,
    fs_Hz: float = 100_000.0,
    n_teeth: int = 56,
    n_gauges: int = 3,
    noise_microstrain: float = 0.0,
    seed: int = 0,
) -> None:
    """A measured-like gauge CSV: ``time_s`` plus ``gauge_{i}_microstrain`` columns."""
    turn = n_teeth / mesh_frequency_Hz
    t = np.arange(int(n_turns * turn * fs_Hz)) / fs_Hz
    angle = 360.0 * t / turn
    rng = np.random.default_rng(seed)
    cols: dict = {"time_s": t}
    for i in range(n_gauges):
        g = -20.0 + amplitude_scale * (gauge_shape(angle + 360.0 / n_teeth * i, 1017.0) + 20.0)
        cols[f"gauge_{i + 1}_microstrain"] = g + noise_microstrain * rng.standard_normal(t.size)
    write_table(path, cols)
