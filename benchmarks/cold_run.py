"""Benchmark: where a cold run's time goes, and how long the usual edits take to rerun.

1. Per job kind, in fresh interpreters: interpreter start (``python -c pass``), imports
   (the command's import closure, pipeline/params.py ``code``), and for the integrator a
   short survey with an empty numba cache (compile) and again with the cache written
   (cache load); the difference of the two is the compile time a warm cache saves.
2. The default workflow in a scratch copy (``make setup`` warm-up first, as a fresh clone
   gets it): cold wall time, each job's wall time (GNU time), and the targets
   wall <= 60 s and wall <= 1.2 x (sum of job times / 2 cores).
3. Reruns after adding one steady speed (target <= 15 s) and after a figure-only change
   (target <= 5 s); the 15 s survey's integration time from its log (target <= 5 s).

Prints medians and ratios; exits 0 (targets are reported, not enforced).

    .venv/bin/python benchmarks/cold_run.py [--cores 2] [--skip-workflow] [--keep DIR]
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from pipeline import params  # noqa: E402
from tests.workflow_utils import copy_project  # noqa: E402

#: one command per job kind of the default workflow
KINDS = [
    "geometry.__main__:build",
    "geometry.__main__:figure",
    "fem.cli:condense",
    "fem.cli:sweep",
    "fem.cli:figures",
    "dynamics.cli:survey",
    "dynamics.cli:modal-table",
    "dynamics.cli:campbell",
    "report.cli:kv",
    "report.cli:summary",
]


def _timed(cmd: list[str], cwd: Path, env: dict | None = None, repeat: int = 3) -> float:
    """Median wall time of ``cmd`` (s)."""
    out = []
    for _ in range(repeat):
        t = time.perf_counter()
        subprocess.run(cmd, cwd=cwd, env=env, check=True, capture_output=True)
        out.append(time.perf_counter() - t)
    return statistics.median(out)


def overheads(work: Path) -> None:
    """Interpreter start and import time per job kind (fresh interpreters, medians)."""
    env = dict(os.environ, PYTHONPATH=str(work))
    py = sys.executable
    start = _timed([py, "-c", "pass"], work, env)
    print(f"interpreter start: {start:.3f} s (median of 3)")
    print(f"{'job kind':30s} {'modules':>7s} {'imports s':>9s} {'ratio to start':>14s}")
    for cid in KINDS:
        mods = [
            f.removesuffix(".py").removesuffix("/__init__").replace("/", ".")
            for f in params.code(cid)
            if not f.endswith("__main__.py")
        ]
        t = _timed([py, "-c", "import " + ", ".join(mods)], work, env) - start
        print(f"{cid:30s} {len(mods):7d} {t:9.3f} {t / start:14.2f}")


def numba_cache(work: Path) -> None:
    """The warm-up jobs (two 0.02 s surveys, one short steady run) with an empty numba
    cache, then with the cache they wrote: the difference is what every integrator job
    of a fresh clone would pay without ``make setup``'s warm-up."""
    env = dict(os.environ, PYTHONPATH=str(work))
    for cache in (work / "dynamics").glob("__pycache__/*.nb*"):
        cache.unlink()
    walls = {}
    for label in ("empty numba cache (compile)", "warm numba cache (load)"):
        t = time.perf_counter()
        proc = subprocess.run(
            [sys.executable, "-m", "pipeline.warm"], cwd=work, env=env, capture_output=True,
            text=True, check=True,
        )  # fmt: skip
        walls[label] = time.perf_counter() - t
        print(f"warm-up jobs, {label}: {walls[label]:.1f} s")
        print("   " + proc.stdout.strip().replace("\n", "\n   "))
    a, b = walls.values()
    print(f"numba compile saved per fresh clone: {a - b:.1f} s ({a / b:.1f}x)")


def _snake(work: Path, *args: str, env: dict | None = None) -> float:
    t = time.perf_counter()
    subprocess.run(
        [sys.executable, "-m", "snakemake", *args], cwd=work, env=env, check=True,
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
    )  # fmt: skip
    return time.perf_counter() - t


def workflow(work: Path, cores: int) -> None:
    """Cold default run, then one added steady speed and a figure-only change."""
    times = work / "job_times.tsv"
    env = dict(os.environ, PYTHONPATH=str(work), GEAR_RIG_MEASURE_TO=str(times))
    t = time.perf_counter()
    subprocess.run([sys.executable, "-m", "pipeline.warm"], cwd=work, env=env, check=True,
                   capture_output=True)  # fmt: skip
    print(f"warm-up of make setup (numba caches): {time.perf_counter() - t:.1f} s")
    cold = _snake(work, "--cores", str(cores), env=env)
    jobs = [line.split("\t", 2) for line in times.read_text().splitlines()]
    total = sum(float(j[0]) for j in jobs if len(j) == 3)
    print(f"cold default workflow: {cold:.1f} s wall (target <= 60 s), {len(jobs)} jobs, "
          f"sum of job times {total:.1f} s; wall / (sum / {cores}) = "
          f"{cold / (total / cores):.2f} (target <= 1.2)")  # fmt: skip
    log = work / "results/logs/dynamics/survey_linear.log"
    m = re.search(r"integration ([0-9.]+) s", log.read_text()) if log.exists() else None
    print(f"15 s survey (linear): integration {m.group(1) if m else '?'} s (target <= 5 s)")
    config = yaml.safe_load((work / "config.yaml").read_text())
    config["dynamics"]["steady"]["mesh_frequencies_Hz"].append(5000)
    (work / "config.yaml").write_text(yaml.safe_dump(config, sort_keys=False))
    print(f"add one steady speed: {_snake(work, '--cores', str(cores)):.1f} s (target <= 15 s)")
    config["fem"]["figures"]["dpi"] = 120
    (work / "config.yaml").write_text(yaml.safe_dump(config, sort_keys=False))
    print(f"figure-only change (fem.figures.dpi): {_snake(work, '--cores', str(cores)):.1f} s "
          "(target <= 5 s)")  # fmt: skip


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cores", type=int, default=2)
    ap.add_argument("--skip-workflow", action="store_true", help="only the per-job overheads")
    ap.add_argument("--keep", help="work in this folder and keep it")
    args = ap.parse_args()
    work = Path(args.keep or tempfile.mkdtemp(prefix="gear-rig-cold-"))
    try:
        copy_project(work)
        overheads(work)
        numba_cache(work)
        if not args.skip_workflow:
            workflow(work, args.cores)
    finally:
        if not args.keep:
            shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
