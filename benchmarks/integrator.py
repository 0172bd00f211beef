"""Benchmark: the compiled DOP853 integrator against scipy's solve_ivp(DOP853).

Same equations (the rig with the test-mesh law), same tolerances (error
controlled on the deviation from the static state in both), same window and
the same 100 kHz output grid, measured in this process after a warm-up call
(numba compilation or cache load is reported separately; ``--fresh-compile``
times a compilation into an empty cache). Two NumPy right-hand sides for
solve_ivp:

- ``PPoly RHS``: what one writes first: ``scipy.interpolate.PPoly`` objects of
  the same piecewise polynomials, dense ``K @ q`` and ``C @ w``;
- ``tuned RHS``: :class:`dynamics.equations.NumpyRHS`, splines evaluated on
  Python floats and one ``[K | C] @ y`` (about 2x faster).

Neither uses events (contact state decided at each call). Medians of repeats,
wall-clock and process (CPU) time. Then the full default survey (1400 -> 9800
Hz in 15 s, rtol 1e-6) of both mesh models, with the steps per mesh period.

Usage::

    .venv/bin/python benchmarks/integrator.py [--repeats 3] [--ltca F --force-approach F]
        [--geometry results/geometry/pair.json] [--fresh-compile] [--no-survey]

Without ``--ltca`` the synthetic FE-like tables of :mod:`dynamics.meshtable` are used.

``--baseline COMMIT`` (with ``--ltca``, ``--force-approach``, ``--geometry``): the default
survey of each case and the default steady run at 6533 Hz (rtol 1e-6, 0.2 s transient,
0.2 s record), integration time (CPU of the step loop, user + system, and wall), of this
tree against the tree of ``COMMIT`` (``git archive``, its numba cache warmed first, not
timed), each run in a fresh interpreter, alternating this tree and the baseline, medians
of ``--repeats`` (the linear survey and the steady run; one run of the other two cases);
with the ratios and how far the K_V windows and the steady K_V moved (``--reference-rtol
1e-8``: and how far each tree's are from this tree's at that tolerance)::

    .venv/bin/python benchmarks/integrator.py --baseline 186842e --ltca results/fem/ltca_150Nm.csv \
        --force-approach results/fem/force_approach.csv --geometry results/geometry/pair.json
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
# Single-threaded BLAS: both integrators are serial, and idle BLAS threads spinning
# after the model set-up would otherwise inflate the measured process (CPU) times.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")


#: One run in a fresh interpreter on the tree ``argv[1]``: a survey (case ``argv[2]``) or a
#: steady run (``argv[2] = "steady"``), as JSON (integration time, steps, K_V).
_RUN = """
import json, sys, time
sys.path.insert(0, sys.argv[1])
from pipeline.config import section_defaults
from dynamics import integrator, runs
# the integration's CPU time: the step loop's calls (every chunk), not the set-up
_cpu = [0.0]
_advance = integrator._advance
def _timed(*args):
    c = time.process_time()
    try:
        return _advance(*args)
    finally:
        _cpu[0] += time.process_time() - c
integrator._advance = _timed
ltca, fa, geometry, rig, rtol = sys.argv[3:8]
p = section_defaults("dynamics")
p["survey"]["rtol"] = float(rtol)
if sys.argv[2] != "steady":
    p["mesh_model"] = sys.argv[2]
# load the kernels from the numba cache first (a job pays that once, before any step;
# it is reported apart): a 1 ms steady run of the same law
short = {**p, "steady": {**p["steady"], "transient_s": 0.0, "record_s": 1e-3}}
runs.steady(short, ltca, fa, geometry, rig, 6533.0, progress=False)
load = _cpu[0]
_cpu[0] = 0.0
if sys.argv[2] == "steady":
    # the default workflow's steady run (config.yaml: rtol 1e-6, 0.2 s transient + 0.2 s)
    p["steady"].update(rtol=float(rtol), transient_s=0.2, record_s=0.2)
    res = runs.steady(p, ltca, fa, geometry, rig, 6533.0, progress=False)
    kv = [runs.steady_summary(res)["kv"]]
else:
    from dynamics.kv import windowed_kv
    res = runs.survey(p, ltca, fa, geometry, rig, sys.argv[2], progress=False)
    w = windowed_kv(res.rigid_phase, res.mesh_frequency_Hz, res.solution.mesh_force_N,
                    res.attrs["static_mesh_force_N"], p["survey"]["kv_window_mesh_periods"],
                    res.solution.contact_state)
    kv = w.kv.tolist()
a = res.attrs
print(json.dumps({"wall": a["wall_s"], "cpu": _cpu[0], "load": load, "steps": a["n_steps"],
                  "rejected": a["n_rejected"], "per_period": a["steps_per_mesh_period"],
                  "kv": kv}))
"""


def _times(found: list[dict], key: str) -> str:
    return ", ".join(f"{r[key]:.2f}" for r in found)


def _one(root: Path, case: str, tables: tuple[str, ...], rtol: float) -> dict:
    out = subprocess.run(
        [sys.executable, "-c", _RUN, str(root), case, *tables, repr(rtol)], check=True,
        capture_output=True, text=True, cwd=root,
    ).stdout  # fmt: skip
    return json.loads(out.splitlines()[-1])


def baseline(
    commit: str,
    tables: tuple[str, str, str, str],
    repeats: int,
    reference_rtol: float | None,
    cases: tuple[str, ...] = ("linear", "nonlinear", "paper", "steady"),
) -> None:
    """This tree's survey and steady integration against ``commit``'s (see the docstring)."""
    import shutil

    import numpy as np

    base = Path(tempfile.mkdtemp(prefix="gear-rig-base-"))
    archive = subprocess.run(["git", "archive", commit], cwd=ROOT, check=True,
                             capture_output=True).stdout  # fmt: skip
    subprocess.run(["tar", "-x", "-C", str(base)], input=archive, check=True)
    rig = tables[3]
    try:
        for root in (ROOT, base):  # compile (or load) both trees' kernels before timing
            subprocess.run([sys.executable, "-m", "dynamics", "warm", "--rig", rig], cwd=root,
                           check=True, capture_output=True)  # fmt: skip
        for case in cases:
            found: dict[str, list[dict]] = {"this tree": [], commit: []}
            for _ in range(repeats if case in ("linear", "steady") else 1):
                for label, root in (("this tree", ROOT), (commit, base)):
                    found[label].append(_one(root, case, tables, 1e-6))
            cpu = {k: statistics.median(r["cpu"] for r in v) for k, v in found.items()}
            wall = {k: statistics.median(r["wall"] for r in v) for k, v in found.items()}
            a, b = found["this tree"][0], found[commit][0]
            dkv = float(np.max(np.abs(np.subtract(a["kv"], b["kv"]))))
            name = "steady 6533 Hz, 0.4 s" if case == "steady" else f"survey {case}, 15 s"
            print(
                f"{name}: integration CPU {cpu['this tree']:.2f} s against {cpu[commit]:.2f} s "
                f"({commit}), ratio {cpu['this tree'] / cpu[commit]:.2f} (medians of "
                f"{len(found[commit])}: {_times(found['this tree'], 'cpu')} / "
                f"{_times(found[commit], 'cpu')}); wall {wall['this tree']:.2f} s against "
                f"{wall[commit]:.2f} s; steps {a['steps']} ({a['per_period']:.1f} per mesh "
                f"period, {a['rejected']} rejected) against {b['steps']} ({b['per_period']:.1f}, "
                f"{b['rejected']}); max |K_V change| {dkv:.1e}; kernel load (first call, "
                f"not in the figures) {a['load']:.2f} s / {b['load']:.2f} s CPU",
                flush=True,
            )
            if reference_rtol is not None and case in ("linear", "steady"):
                ref = _one(ROOT, case, tables, reference_rtol)["kv"]
                print(
                    f"  against this tree at rtol {reference_rtol:g}: max |K_V error| "
                    f"{np.max(np.abs(np.subtract(a['kv'], ref))):.1e} (this tree), "
                    f"{np.max(np.abs(np.subtract(b['kv'], ref))):.1e} ({commit})",
                    flush=True,
                )
    finally:
        shutil.rmtree(base, ignore_errors=True)


def _scipy(ref, m, s, window, repeats, sol):
    """Median wall time of solve_ivp(DOP853) on ``ref`` and its force deviation from ``sol``."""
    import numpy as np
    from scipy.integrate import solve_ivp

    y0 = m.y0
    t_eval = np.arange(0.0, window + 1e-12, 1e-5)

    def fun(t, u):
        # the deviation from the static state, so rtol means the same as in dynamics
        return ref(t, u + y0)

    walls, cpus = [], []
    for _ in range(repeats):
        t = time.perf_counter()
        c = time.process_time()
        r = solve_ivp(
            fun,
            (0.0, window),
            np.zeros_like(y0),
            method="DOP853",
            rtol=s.rtol,
            atol=s.atol,
            t_eval=t_eval,
            max_step=s.h_max,
        )
        walls.append(time.perf_counter() - t)
        cpus.append(time.process_time() - c)
    out = [ref.force(tt, yy + y0) for tt, yy in zip(r.t, r.y.T, strict=True)]
    F_ref = np.array([o[0] for o in out])
    both = (np.array([o[1] for o in out]) == 1) & (sol.contact_state == 1)
    dF = float(np.max(np.abs(sol.mesh_force_N - F_ref)[both]) / m.static_force_N)
    return (statistics.median(walls), statistics.median(cpus)), r, dF


class PPolyRHS:
    """A plain NumPy/SciPy right-hand side, as one would write it first.

    The same piecewise polynomials as the compiled code (as ``scipy.interpolate.PPoly``
    objects), dense ``K @ q`` and ``C @ w``; the linear mesh law only.
    """

    def __init__(self, system, law, M, K, C):
        import numpy as np
        from scipy.interpolate import PPoly

        if law.model != "linear":
            raise ValueError("PPolyRHS implements the linear mesh law only")
        self.P, self.minv, self.K, self.C = system, 1.0 / M, K, C
        self.v = np.zeros(system.n)
        self.v[system.mi] = system.mr
        self.ppolys = []
        for sp in (law.excitation, law.stiffness):
            n, m = sp.coef.shape
            c = (sp.coef * float(n) ** np.arange(m)).T[::-1]  # descending powers of (x - x_i)
            self.ppolys.append(PPoly(c, sp.x0 + np.arange(n + 1) / n))

    def force(self, t, y):
        P = self.P
        n = P.n
        q, w = y[:n], y[n:]
        xi = P.xi0 + t * (P.f0 + 0.5 * P.alpha * t) + P.pgain * q[P.pidx]
        x = P.x0 + (xi - P.x0) % 1.0
        e, k = (float(pp(x)) for pp in self.ppolys)
        s = self.v @ q - e
        b = P.half_backlash
        if s >= 0.0:
            return k * s + P.c_mesh * (self.v @ w), 1
        if s <= -2.0 * b:
            return k * (s + 2.0 * b) + P.c_mesh * (self.v @ w), -1
        return 0.0, 0

    def __call__(self, t, y):
        import numpy as np

        n = self.P.n
        F = self.force(t, y)[0]
        acc = self.minv * (self.P.load - self.K @ y[:n] - self.C @ y[n:] - self.v * F)
        return np.concatenate([y[n:], acc])


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--ltca", default=None)
    ap.add_argument("--force-approach", default=None)
    ap.add_argument("--geometry", default=None)
    ap.add_argument(
        "--fresh-compile",
        action="store_true",
        help="compile into an empty numba cache to time the compilation",
    )
    ap.add_argument("--no-survey", action="store_true")
    ap.add_argument("--baseline", metavar="COMMIT", help="survey and steady run against COMMIT")
    ap.add_argument(
        "--reference-rtol",
        type=float,
        default=None,
        help="with --baseline: also the linear survey and steady run of this tree at this "
        "tighter rtol, and both trees' K_V errors against it",
    )
    ap.add_argument(
        "--cases",
        default="linear,nonlinear,paper,steady",
        help="with --baseline: comma-separated runs (survey cases and/or steady)",
    )
    args = ap.parse_args(argv)
    if args.baseline:
        if not (args.ltca and args.force_approach and args.geometry):
            ap.error("--baseline needs --ltca, --force-approach and --geometry")
        rig = str(ROOT / "data" / "rig_table4.yaml")
        tables = tuple(str(Path(x).resolve()) for x in (args.ltca, args.force_approach,
                                                          args.geometry)) + (rig,)  # fmt: skip
        cases = tuple(c for c in args.cases.split(",") if c)
        baseline(args.baseline, tables, args.repeats, args.reference_rtol, cases)
        return 0
    if args.fresh_compile:
        os.environ["NUMBA_CACHE_DIR"] = tempfile.mkdtemp(prefix="numba_cache_")

    import numpy as np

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
    print(
        f"numba first call (compile or cache load): {time.perf_counter() - t0:.2f} s"
        f"{' [fresh compile]' if args.fresh_compile else ''}"
    )

    window = 0.05
    rows = []
    for name, torque, scale, f in [
        ("in contact: 150 N m, 6533 Hz", 150.0, 1.0, 6533.0),
        ("contact loss: 30 N m, TE x3, 1250 Hz", 30.0, 3.0, 1250.0),
    ]:
        s = case(torque, scale, f, 1e-6)
        m = s.model
        P = m.system
        mine, mine_cpu = [], []
        for _ in range(max(args.repeats, 5)):
            c = time.process_time()
            sol = integrate(
                P, m.y0, m.mode0, 0.0, window, s.rtol, s.atol, 0.0, 1e-5, h_max=s.h_max, y_ref=m.y0
            )
            mine_cpu.append(time.process_time() - c)
            mine.append(sol.wall_s)
        a, a_cpu = statistics.median(mine), statistics.median(mine_cpu)
        for label, ref in (
            ("PPoly RHS", PPolyRHS(P, m.law, m.M, m.K, m.C)),
            ("tuned RHS", NumpyRHS(P, m.law, m.M, m.K, m.C)),
        ):
            (b, b_cpu), r, dF = _scipy(ref, m, s, window, args.repeats, sol)
            rows.append(
                (
                    name,
                    label,
                    b,
                    a,
                    b / a,
                    b_cpu / a_cpu,
                    sol.n_steps,
                    r.nfev,
                    sol.n_events,
                    dF,
                    float(np.mean(sol.contact_state != 1)),
                )
            )

    print(f"\nwindow {window} s, rtol 1e-6, output 100 kHz on both, medians of repeats")
    print(
        f"{'case':38s} {'baseline':10s} {'solve_ivp s':>11s} {'dynamics s':>11s} {'ratio':>6s} "
        f"{'cpu ratio':>9s} {'steps':>6s} {'sp nfev':>8s} {'events':>6s} {'max|dF|/F0':>10s} "
        f"{'sep.':>5s}"
    )
    for name, label, b, a, ratio, cratio, steps, nfev, ev, dF, sep in rows:
        print(
            f"{name:38s} {label:10s} {b:11.3f} {a:11.4f} {ratio:6.0f} {cratio:9.0f} {steps:6d} "
            f"{nfev:8d} {ev:6d} {dF:10.2e} {sep:5.2f}"
        )
    print(
        "(wall-clock ratio as asked; cpu ratio = process time, less sensitive to a shared machine)"
    )

    if not args.no_survey:
        p = section_defaults("dynamics")
        walls = []
        for model_name in ("linear", "nonlinear"):
            p["mesh_model"] = model_name
            t = time.perf_counter()
            c = time.process_time()
            res = runs.survey(p, ltca, fa, geometry, rig, model_name, progress=False)
            total = time.perf_counter() - t
            cpu = time.process_time() - c
            a = res.attrs
            walls.append(a["wall_s"])
            print(
                f"\nfull default survey ({model_name}): 1400 -> 9800 Hz in 15 s, rtol 1e-6: "
                f"integration {a['wall_s']:.2f} s wall "
                f"(with setup {total:.2f} s wall, {cpu:.2f} s cpu), "
                f"{a['n_steps']} steps = {a['steps_per_mesh_period']:.1f} per mesh period, "
                f"{a['n_rejected']} rejected, {a['n_events']} contact events, "
                f"{len(res.solution.time_s)} samples"
            )
    return 0


if __name__ == "__main__":
    sys.exit(main())
