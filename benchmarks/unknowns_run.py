"""Cost of one run of the unknowns study, and the error of its two FE shortcuts.

Runs the study's own jobs (``sweeps.study.run_fe`` for a body, ``run_outputs`` for a
point) on a few points of the default ranges and prints

- the CPU time of a body (geometry + condensation, two stage processes) and of a point
  (one process: LTCA on the body, steady runs and gauges, harmonic balance, modal, the
  manufactured pairs), by part;
- ``--check``: each output of those points at the study's FE settings on a body shared
  with the nominal reliefs and backlash (the study's runs), against the same point on its
  own body (the reuse error), and against its own body at the workflow's FE settings
  (``analysis.uncertainty.base`` left out: the error of the coarse study FE).

    .venv/bin/python benchmarks/unknowns_run.py --check --out-dir /tmp/unk-bench
"""

from __future__ import annotations

import argparse
import copy
import json
import resource
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

#: Points of the check, as overrides of the study's base config (reliefs, backlash, bore).
POINTS = {
    "nominal": {},
    "reliefs 10/50, backlash 0.10": {
        "geometry.gear_a.relief.v_max_um": 10.0,
        "geometry.gear_b.relief.v_max_um": 50.0,
        "geometry.backlash_mm": 0.1,
    },
    "reliefs 50/20, bore 35": {
        "geometry.gear_a.relief.v_max_um": 50.0,
        "geometry.gear_b.relief.v_max_um": 20.0,
        "geometry.bore_radius_mm": 35.0,
    },
}


def _children_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def _config(path: Path, coarse: bool) -> dict:
    from pipeline import config as cfg
    from sweeps.unknowns import study_base

    c = cfg.load(str(path))
    if not coarse:
        c["analysis"]["uncertainty"]["base"] = {
            k: v
            for k, v in c["analysis"]["uncertainty"]["base"].items()
            if not k.startswith("fem.")
        }
    return study_base(c)


def _apply(base: dict, over: dict) -> dict:
    from sweeps.design import apply_override

    c = copy.deepcopy(base)
    for k, v in over.items():
        apply_override(c, k, v, "benchmark point")
    return c


def body(config: dict, out: Path) -> tuple[dict, float]:
    """The FE job of ``config`` into ``out``: its files and CPU seconds."""
    from sweeps.study import run_fe

    c0 = _children_cpu()
    files = run_fe(config, out, f"bench {out.name}")
    return files, _children_cpu() - c0


def point(config: dict, files: dict, out: Path) -> tuple[dict, float]:
    """The outputs of a point and its CPU seconds (this process)."""
    from threadpoolctl import threadpool_limits

    from sweeps.study import run_outputs

    t0 = time.process_time()
    with threadpool_limits(1):  # as the point job
        res = run_outputs(config, files, out, f"bench {out.name}")
    return res, time.process_time() - t0


def main() -> int:
    import os

    from sweeps.unknowns import changes_body

    for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(var, "1")  # as the FE job

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", default=str(ROOT / "config.yaml"))
    ap.add_argument("--out-dir", default="/tmp/unknowns-bench")
    ap.add_argument("--check", action="store_true", help="also the FE shortcuts' errors")
    ap.add_argument("--points", type=int, default=len(POINTS), help="how many of POINTS")
    a = ap.parse_args()
    out = Path(a.out_dir)
    base = _config(Path(a.config), coarse=True)
    nom_files, cpu = body(base, out / "body-nominal")
    print(f"body (study FE, nominal): {cpu:.1f} s CPU", flush=True)
    rows = {}
    for name, over in list(POINTS.items())[: a.points]:
        c = _apply(base, over)
        own = {k: v for k, v in over.items() if changes_body(k)}
        files = nom_files
        if own:
            files, cpu_b = body(_apply(base, own), out / f"body-{len(rows)}")
            print(f"body of {name!r}: {cpu_b:.1f} s CPU", flush=True)
        res, cpu_p = point(c, files, out / f"point-{len(rows)}")
        print(
            f"point {name!r}: {cpu_p:.1f} s CPU; parts {json.dumps(res['timings_s'])}", flush=True
        )
        rows[name] = {"study": res["outputs"]}
        if not a.check:
            continue
        if any(not changes_body(k) for k in over):
            files_own, _ = body(c, out / f"own-{len(rows)}")
            rows[name]["own body"] = point(c, files_own, out / f"own-point-{len(rows)}")[0][
                "outputs"
            ]
        fine = _apply(_config(Path(a.config), coarse=False), over)
        files_fine, cpu_f = body(fine, out / f"fine-{len(rows)}")
        res_f, cpu_fp = point(fine, files_fine, out / f"fine-point-{len(rows)}")
        print(f"  workflow FE: body {cpu_f:.1f} s, point {cpu_fp:.1f} s CPU", flush=True)
        rows[name]["workflow FE"] = res_f["outputs"]
    print(json.dumps(rows, indent=1))
    if a.check:
        for name, r in rows.items():
            print(f"\n{name}: output, study, own body (diff), workflow FE (diff)")
            for k, v in r["study"].items():
                own = r.get("own body", {}).get(k)
                fine = r["workflow FE"][k]
                own_s = f"{own:.5g} ({v - own:+.3g})" if own is not None else "-"
                print(f"  {k:24s} {v:.5g}  {own_s}  {fine:.5g} ({v - fine:+.3g})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
