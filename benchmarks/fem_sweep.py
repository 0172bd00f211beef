"""Benchmark: the default FE stage (mesh + factorise + condense, 3 torques x 64 positions,
full-turn gauge signals, force-approach law) and the sparse solver choice.

Prints the wall time of each part (the fastest of ``--repeats`` runs, and the
median total), the DOFs per body and the time per position; with
``--baseline-sector`` the same stage with the paper's 5-tooth sector body, and
the ratio. Then the multi-right-hand-side solve of one body with each available
sparse direct solver against SciPy's SuperLU baseline, measured in this process
(medians of ``--repeats``).

Usage::

    .venv/bin/python benchmarks/fem_sweep.py [--repeats 3] [--v-max-um 30] [--baseline-sector]
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")  # as python -m fem does (before numpy loads)

import numpy as np  # noqa: E402

from fem.gears import FemSettings, build_model  # noqa: E402
from fem.solver import Factorized, available_backends  # noqa: E402
from fem.sweep import (  # noqa: E402
    force_approach,
    gauge_signal,
    phases,
    run_positions,
    stiffness_stats,
)
from geometry.gear import pair_from_params  # noqa: E402
from pipeline.config import section_defaults  # noqa: E402


def stage(fem: dict, pair) -> tuple[dict, object]:
    """Run the default FE stage once in this process; return its timings and the model."""
    st = FemSettings.from_config(fem)
    t0 = time.perf_counter()
    model = build_model(pair, st)
    t_build = time.perf_counter() - t0
    n_pos = fem["positions_per_period"]
    t_sweep, per_torque = 0.0, {}
    for M in fem["torques_Nm"]:
        t = time.perf_counter()
        res = run_positions(model, M, phases(n_pos), fem["contact"]["tangent_rel_step"], False)
        gauge_signal(res, pair.a.teeth, fem["gauges"]["count"])
        dt = time.perf_counter() - t
        t_sweep += dt
        per_torque[M] = (dt, stiffness_stats(res, model.rb)["k_midrange_MN_per_m"])
    fa = fem["force_approach"]
    loads = np.linspace(0, fa["max_factor"] * fem["nominal_torque_Nm"], fa["n_loads"])
    t = time.perf_counter()
    force_approach(model, phases(n_pos), loads, progress=False)
    t_fa = time.perf_counter() - t
    out = {
        "build_s": t_build,
        "sweep_s": t_sweep,
        "force_approach_s": t_fa,
        "total_s": t_build + t_sweep + t_fa,
        "per_torque": per_torque,
    }
    return out, model


def report(fem: dict, r: dict, model) -> None:
    n_pos = fem["positions_per_period"]
    fa = fem["force_approach"]
    print(f"default FE stage, body = {model.settings.body} (one process, 1 core)")
    print(f"  solver backend          {model.timings['solver']}")
    print(f"  DOFs per body           a: {model.timings['dofs_a']}, b: {model.timings['dofs_b']}")
    print(f"  mesh                    {model.timings['mesh_s']:.2f} s")
    print(
        f"  assemble+factor+condense {model.timings['fe_s']:.2f} s "
        f"({model.comp['a'].timings['n_rhs']} + {model.comp['b'].timings['n_rhs']} RHS)"
    )
    for M, (dt, k) in r["per_torque"].items():
        print(
            f"  sweep {M:>6g} N m        {dt:.2f} s = {1e3 * dt / n_pos:.1f} ms/position "
            f"(3 contact solves each), k_midrange {k:.2f} MN/m"
        )
    print(
        f"  force-approach          {r['force_approach_s']:.2f} s "
        f"({n_pos} phases x {fa['n_loads']} loads)"
    )
    print(f"  TOTAL                   {r['total_s']:.2f} s")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--v-max-um", type=float, default=None, help="tip relief (default: geometry's)")
    ap.add_argument(
        "--baseline-sector",
        action="store_true",
        help="also run the stage with fem.body = sector and print the time ratio",
    )
    args = ap.parse_args()
    fem = section_defaults("fem")
    geo = {}
    if args.v_max_um is not None:
        geo = {g: {"relief": {"v_max_um": args.v_max_um}} for g in ("gear_a", "gear_b")}
    pair = pair_from_params(geo)
    runs = [stage(fem, pair) for _ in range(args.repeats)]
    r, model = min(runs, key=lambda x: x[0]["total_s"])
    report(fem, r, model)
    totals = [x[0]["total_s"] for x in runs]
    print(f"  median TOTAL of {args.repeats}: {statistics.median(totals):.2f} s")
    if args.baseline_sector:
        sec = dict(fem, body="sector")
        base = [stage(sec, pair)[0]["total_s"] for _ in range(args.repeats)]
        print(
            f"  sector baseline median  {statistics.median(base):.2f} s; whole / sector = "
            f"{statistics.median(totals) / statistics.median(base):.2f}x"
        )

    # sparse solver comparison on body a: factorisation + the condensation's RHS
    body = model.bodies["a"]

    K = body.K[body.free][:, body.free]
    n_rhs = model.comp["a"].timings["n_rhs"]
    B = np.random.default_rng(0).standard_normal((K.shape[0], n_rhs))
    print(
        f"\nsparse solvers: factorise + solve {n_rhs} RHS, n = {K.shape[0]} "
        f"(median of {args.repeats})"
    )
    base = None
    for backend in ["superlu"] + [b for b in available_backends() if b != "superlu"]:
        tf, ts = [], []
        for _ in range(args.repeats):
            t = time.perf_counter()
            f = Factorized(K, backend)
            tf.append(time.perf_counter() - t)
            t = time.perf_counter()
            f.solve(B)
            ts.append(time.perf_counter() - t)
        mf, ms = statistics.median(tf), statistics.median(ts)
        base = base or (mf + ms)
        print(
            f"  {backend:8s} factorise {mf:.3f} s, solve {ms:.3f} s, "
            f"total {mf + ms:.3f} s, ratio vs superlu {base / (mf + ms):.2f}x"
        )


if __name__ == "__main__":
    main()
