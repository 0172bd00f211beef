"""Benchmark: where a cold run's time goes, and how long the usual edits take to rerun.

1. Per job kind, in fresh interpreters: interpreter start (``python -c pass``), imports
   (the command's import closure, pipeline/params.py ``code``), and for the integrator a
   short survey with an empty numba cache (compile) and again with the cache written
   (cache load); the difference of the two is the compile time a warm cache saves.
2. The default workflow in a scratch copy (``make setup`` warm-up first, as a fresh clone
   gets it): cold wall time, each job's wall time (GNU time), and the targets
   wall <= 60 s and wall <= 1.2 x (sum of job times / 2 cores).
   Per job kind: jobs, wall and CPU time (user + system: what the job computes, which
   hardly grows when the machine is busy), and what its imports cost.
3. The linear 15 s survey alone, three times (integration time from its log, target
   <= 5 s); reruns after adding one steady speed (target <= 15 s) and after a
   figure-only change (target <= 5 s).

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


def overheads(work: Path) -> dict[str, float]:
    """Interpreter start and import time per job kind (fresh interpreters, medians).

    Returns ``{"package command": import s}`` for the job table of the cold run.
    """
    env = dict(os.environ, PYTHONPATH=str(work))
    py = sys.executable
    start = _timed([py, "-c", "pass"], work, env)
    print(f"interpreter start: {start:.3f} s (median of 3)")
    print(f"{'job kind':30s} {'modules':>7s} {'imports s':>9s} {'ratio to start':>14s}")
    found = {}
    for cid in KINDS:
        mods = [
            f.removesuffix(".py").removesuffix("/__init__").replace("/", ".")
            for f in params.code(cid)
            if not f.endswith("__main__.py")
        ]
        t = _timed([py, "-c", "import " + ", ".join(mods)], work, env) - start
        print(f"{cid:30s} {len(mods):7d} {t:9.3f} {t / start:14.2f}")
        pkg, cmd = cid.split(":")
        found[f"{pkg.split('.')[0]} {cmd}"] = t + start
    return found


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


def _kind(cmd: str) -> str:
    """``package command`` of a recorded shell command (``python -m pkg cmd ...``)."""
    m = re.search(r"-m (\w+) ([\w-]+)", cmd)
    return f"{m.group(1)} {m.group(2)}" if m else cmd.split()[0]


def job_table(times: Path, imports: dict[str, float], cores: int) -> float:
    """Per job kind: jobs, wall and CPU time, the imports' share; returns the CPU sum.

    CPU time (user + system, GNU time) is what a job computes; unlike its wall time it
    hardly grows when the other core is busy, so it is the figure to compare runs by.
    """
    rows: dict[str, list[tuple[float, float]]] = {}
    for line in times.read_text().splitlines():
        parts = line.split("\t", 4)
        if len(parts) == 5 and not parts[0].startswith("Command"):
            wall, user, sys_ = (float(x) for x in parts[:3])
            rows.setdefault(_kind(parts[4]), []).append((wall, user + sys_))
    print(f"{'job kind':28s} {'jobs':>4s} {'wall s':>7s} {'CPU s':>7s} {'median CPU':>10s} "
          f"{'imports s':>9s}")  # fmt: skip
    total_cpu = 0.0
    for kind, jobs in sorted(rows.items(), key=lambda kv: -sum(c for _, c in kv[1])):
        wall, cpu = sum(w for w, _ in jobs), sum(c for _, c in jobs)
        total_cpu += cpu
        imp = imports.get(kind)
        print(f"{kind:28s} {len(jobs):4d} {wall:7.1f} {cpu:7.1f} "
              f"{statistics.median(c for _, c in jobs):10.2f} "
              f"{'' if imp is None else f'{imp * len(jobs):9.1f}'}")  # fmt: skip
    n = sum(map(len, rows.values()))
    print(f"{'all jobs':28s} {n:4d} {'':7s} {total_cpu:7.1f}   (floor with {cores} cores: "
          f"{total_cpu / cores:.1f} s)")  # fmt: skip
    return total_cpu


def survey_integration(work: Path, repeats: int = 3) -> list[float]:
    """The linear 15 s survey alone (its rule's command), ``repeats`` times: integration s."""
    cmd = subprocess.run(
        [sys.executable, "-m", "snakemake", "-n", "-p", "-f", "results/dynamics/kv_linear.csv",
         "--cores", "1"],
        cwd=work, capture_output=True, text=True, check=True,
    ).stdout  # fmt: skip
    line = next(x for x in cmd.splitlines() if " -m dynamics survey " in x)
    line = (
        line.split("Shell command: ", 1)[-1]
        .split(" > ", 1)[0]
        .replace("results/dynamics/", f"{work}/bench_survey_")
    )
    out = []
    for _ in range(repeats):
        log = subprocess.run(
            ["bash", "-c", line], cwd=work, capture_output=True, text=True, check=True,
            env=dict(os.environ, PYTHONPATH=str(work)),
        )  # fmt: skip
        out.append(float(re.findall(r"integration ([0-9.]+) s", log.stdout + log.stderr)[-1]))
    return out


def workflow(work: Path, cores: int, imports: dict[str, float]) -> None:
    """Cold default run, then one added steady speed and a figure-only change."""
    times = work / "job_times.tsv"
    env = dict(os.environ, PYTHONPATH=str(work), GEAR_RIG_MEASURE_TO=str(times))
    t = time.perf_counter()
    subprocess.run([sys.executable, "-m", "pipeline.warm"], cwd=work, env=env, check=True,
                   capture_output=True)  # fmt: skip
    print(f"warm-up of make setup (numba caches): {time.perf_counter() - t:.1f} s")
    load = os.getloadavg()[0]
    cold = _snake(work, "--cores", str(cores), env=env)
    total = job_table(times, imports, cores)
    print(f"cold default workflow: {cold:.1f} s wall (target <= 60 s; load average before "
          f"{load:.1f}); wall / (CPU sum / {cores}) = {cold / (total / cores):.2f} "
          "(target <= 1.2)")  # fmt: skip
    runs = survey_integration(work)
    print(f"15 s survey (linear) alone: integration {statistics.median(runs):.2f} s, median of "
          f"{len(runs)} ({', '.join(f'{r:.2f}' for r in runs)}) (target <= 5 s)")  # fmt: skip
    config = yaml.safe_load((work / "config.yaml").read_text())
    config["dynamics"]["steady"]["mesh_frequencies_Hz"].append(5000)
    (work / "config.yaml").write_text(yaml.safe_dump(config, sort_keys=False))
    print(f"add one steady speed: {_snake(work, '--cores', str(cores)):.1f} s (target <= 15 s)")
    config.setdefault("fem", {}).setdefault("figures", {})["dpi"] = 120
    (work / "config.yaml").write_text(yaml.safe_dump(config, sort_keys=False))
    print(f"figure-only change (fem.figures.dpi): {_snake(work, '--cores', str(cores)):.1f} s "
          "(target <= 5 s)")  # fmt: skip


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cores", type=int, default=2)
    ap.add_argument("--skip-workflow", action="store_true", help="only the per-job overheads")
    ap.add_argument("--only-workflow", action="store_true", help="skip the per-job overheads")
    ap.add_argument("--keep", help="work in this folder and keep it")
    args = ap.parse_args()
    work = Path(args.keep or tempfile.mkdtemp(prefix="gear-rig-cold-"))
    try:
        copy_project(work)
        imports = {}
        if not args.only_workflow:
            imports = overheads(work)
            numba_cache(work)
        if not args.skip_workflow:
            workflow(work, args.cores, imports)
    finally:
        if not args.keep:
            shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
