"""Benchmark: the compiled DOP853 integrator against scipy's solve_ivp(DOP853).

Same equations (the rig with the test-mesh law), same tolerances (error
controlled on the deviation from the static state in both), same window and
the same 100 kHz output grid; solve_ivp runs on the plain NumPy right-hand side
:class:`dynamics.equations.NumpyRHS` (contact state decided at every call, no
events). Medians of several repeats, measured in this process after a warm-up
call (numba compilation or cache load is reported separately). Then the full
default survey (1400 -> 9800 Hz in 15 s, rtol 1e-6) with the steps per mesh
period.

Usage::

    .venv/bin/python benchmarks/integrator.py [--repeats 3] [--ltca F --force-approach F]
        [--geometry results/geometry/pair.json] [--fresh-compile] [--no-survey]

Without ``--ltca`` the synthetic FE-like tables of :mod:`dynamics.meshtable` are used.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--ltca", default=None)
    ap.add_argument("--force-approach", default=None)
    ap.add_argument("--geometry", default=None)
    ap.add_argument("--fresh-compile", action="store_true",
                    help="compile into an empty numba cache to time the compilation")  # fmt: skip
    ap.add_argument("--no-survey", action="store_true")
    args = ap.parse_args(argv)
    if args.fresh_compile:
        os.environ["NUMBA_CACHE_DIR"] = tempfile.mkdtemp(prefix="numba_cache_")

    import numpy as np
    from scipy.integrate import solve_ivp

    from dynamics import runs
    from dynamics.equations import NumpyRHS
    from dynamics.integrator import integrate
    from dynamics.meshtable import write_synthetic_tables
    from pipeline.config import section_defaults

    tmp = Path(tempfile.mkdtemp(prefix="bench_dyn_"))
    if args.ltca is None:
        ltca, fa = write_synthetic_tables(tmp, lste_ripple_m=3e-6)
        ltca, fa = str(ltca), str(fa)
        tables = "synthetic FE-like tables (k_tangent 24..36 MN/m, lste ripple 6 um pp)"
    else:
        ltca, fa = args.ltca, args.force_approach
        tables = f"{ltca}, {fa}"
    geometry = args.geometry
    if geometry is None:
        geometry = str(tmp / "pair.json")
        Path(geometry).write_text(json.dumps({"gears": {"a": {"teeth": 56}}, "backlash_mm": 0.075}))
    rig = str(ROOT / "data" / "rig_table4.yaml")
    print(f"tables: {tables}")

    def case(torque, scale, f, rtol):
        p = section_defaults("dynamics")
        p.update(torque_Nm=torque, te_amplitude_scale=scale)
        return runs.prepare(p, ltca, fa, geometry, rig, f, 0.0, f, rtol)

    t0 = time.perf_counter()
    s = case(150.0, 1.0, 6533.0, 1e-6)
    m = s.model
    integrate(m.system, m.y0, m.mode0, 0.0, 1e-4, 1e-6, s.atol, 0.0, 1e-5, y_ref=m.y0)
    print(f"numba first call (compile or cache load): {time.perf_counter() - t0:.2f} s"
          f"{' [fresh compile]' if args.fresh_compile else ''}")  # fmt: skip

    window = 0.05
    rows = []
    for name, torque, scale, f in [
        ("in contact: 150 N m, 6533 Hz", 150.0, 1.0, 6533.0),
        ("contact loss: 30 N m, TE x3, 1250 Hz", 30.0, 3.0, 1250.0),
    ]:
        s = case(torque, scale, f, 1e-6)
        m = s.model
        P = m.system
        t_eval = np.arange(0.0, window + 1e-12, 1e-5)
        mine, theirs = [], []
        for _ in range(args.repeats):
            sol = integrate(P, m.y0, m.mode0, 0.0, window, s.rtol, s.atol, 0.0, 1e-5,
                            h_max=s.h_max, y_ref=m.y0)  # fmt: skip
            mine.append(sol.wall_s)
        ref = NumpyRHS(P, m.law, m.M, m.K, m.C)
        y0 = m.y0
        for _ in range(args.repeats):
            t = time.perf_counter()
            r = solve_ivp(lambda t, u: ref(t, u + y0), (0.0, window), np.zeros_like(y0),
                          method="DOP853", rtol=s.rtol, atol=s.atol, t_eval=t_eval,
                          max_step=s.h_max)  # fmt: skip
            theirs.append(time.perf_counter() - t)
        F_ref = np.array([ref.force(tt, yy + y0)[0] for tt, yy in zip(r.t, r.y.T, strict=True)])
        st_ref = np.array([ref.force(tt, yy + y0)[1] for tt, yy in zip(r.t, r.y.T, strict=True)])
        both = (st_ref == 1) & (sol.contact_state == 1)
        dF = float(np.max(np.abs(sol.mesh_force_N - F_ref)[both]) / m.static_force_N)
        a, b = statistics.median(mine), statistics.median(theirs)
        rows.append((name, b, a, b / a, sol.n_steps, r.nfev, sol.n_events, dF,
                     float(np.mean(sol.contact_state != 1))))  # fmt: skip

    print(f"\nwindow {window} s, rtol 1e-6, output 100 kHz, median of {args.repeats}")
    print(f"{'case':40s} {'solve_ivp s':>11s} {'dynamics s':>11s} {'ratio':>8s} "
          f"{'steps':>7s} {'scipy nfev':>10s} {'events':>7s} {'max|dF|/F0':>10s} {'sep.':>6s}")  # fmt: skip
    for name, b, a, ratio, steps, nfev, ev, dF, sep in rows:
        print(f"{name:40s} {b:11.3f} {a:11.4f} {ratio:8.0f} {steps:7d} {nfev:10d} {ev:7d} "
              f"{dF:10.2e} {sep:6.2f}")  # fmt: skip

    if not args.no_survey:
        p = section_defaults("dynamics")
        walls = []
        for model_name in ("linear", "nonlinear"):
            p["mesh_model"] = model_name
            t = time.perf_counter()
            res = runs.survey(p, ltca, fa, geometry, rig, model_name, progress=False)
            total = time.perf_counter() - t
            a = res.attrs
            walls.append(a["wall_s"])
            print(f"\nfull default survey ({model_name}): 1400 -> 9800 Hz in 15 s, rtol 1e-6: "
                  f"integration {a['wall_s']:.2f} s (with setup {total:.2f} s), "
                  f"{a['n_steps']} steps = {a['steps_per_mesh_period']:.1f} per mesh period, "
                  f"{a['n_rejected']} rejected, {a['n_events']} contact events, "
                  f"{len(res.solution.time_s)} samples")  # fmt: skip
    return 0


if __name__ == "__main__":
    sys.exit(main())
