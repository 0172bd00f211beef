"""Benchmark: how long ``make test`` takes, from a fresh clone, and where the time goes.

``--fresh-clone``: ``git clone`` of a branch into a scratch folder, then the three steps
of ``make test`` one after the other, each timed: ``make setup`` (venv and install, from
the pip cache), the kernel compile beside the browser install (``make -j2 browser
dynamics/__pycache__/.warm``) and ``make test`` itself, which then only runs pytest. The
figure of the goal is their sum (target 720 s on this 2-core machine). Without it the
suite runs in this checkout (``.venv/bin/python -m pytest`` with ``make test``'s options),
optionally on some files only (``--files tests/test_e2e.py ...``).

Per test file (a pytest plugin, ``benchmarks/suite_times.py``, records every test): the
worker, the start and end after pytest's start, wall and CPU seconds (user + system of
the worker and the processes it waited for; the jobs a SLURM cluster runs for the SLURM
test are slurmd's children and not in it), then each worker's busy time and end. Wall
times on a shared machine are noise: compare CPU times, and the load average printed.

    .venv/bin/python benchmarks/make_test.py --fresh-clone [--branch main] [--keep DIR]
    .venv/bin/python benchmarks/make_test.py [--files tests/test_slurm.py ...] [--top 25]
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PYTEST_ARGS = ["-q", "-n", "2", "--dist", "loadfile", "--no-loadscope-reorder"]


def _children_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def _timed(cmd: list[str], cwd: Path, env: dict[str, str]) -> tuple[float, float, int]:
    """Wall and CPU seconds of ``cmd`` (its output goes to this process's), exit status."""
    t, c = time.perf_counter(), _children_cpu()
    rc = subprocess.run(cmd, cwd=cwd, env=env).returncode
    return time.perf_counter() - t, _children_cpu() - c, rc


def per_file(times: Path, top: int) -> None:
    """Print the per-file table and the workers' ends from the plugin's records."""
    recs = [json.loads(line) for f in sorted(times.glob("*.jsonl")) for line in f.open()]
    if not recs:
        print("no test records")
        return
    t0 = min(r["t0"] for r in recs)
    files: dict[str, dict] = defaultdict(lambda: {"n": 0, "t0": 1e300, "t1": 0.0, "cpu": 0.0})
    for r in recs:
        f = files[r["id"].split("::")[0]]
        f["worker"], f["n"] = r["worker"], f["n"] + 1
        f["t0"], f["t1"] = min(f["t0"], r["t0"]), max(f["t1"], r["t1"])
        f["cpu"] += r["cpu"]
        f["wall"] = f.get("wall", 0.0) + r["t1"] - r["t0"]
    print(f"{'file':42s} {'worker':6s} {'tests':>5s} {'start':>6s} {'end':>6s} {'wall s':>7s} "
          f"{'CPU s':>7s}")  # fmt: skip
    for name, f in sorted(files.items(), key=lambda kv: -kv[1]["wall"])[:top]:
        print(f"{name:42s} {f['worker']:6s} {f['n']:5d} {f['t0'] - t0:6.0f} {f['t1'] - t0:6.0f} "
              f"{f['wall']:7.1f} {f['cpu']:7.1f}")  # fmt: skip
    for w in sorted({r["worker"] for r in recs}):
        mine = [r for r in recs if r["worker"] == w]
        busy = sum(r["t1"] - r["t0"] for r in mine)
        end = max(r["t1"] for r in mine) - t0
        cpu = sum(r["cpu"] for r in mine)
        print(f"worker {w}: busy {busy:.0f} s, last test ends at {end:.0f} s, CPU {cpu:.0f} s")
    print(f"all tests: CPU {sum(r['cpu'] for r in recs):.0f} s over {len(recs)} tests")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fresh-clone", action="store_true", help="git clone, then make test")
    ap.add_argument("--branch", default=None, help="branch to clone (default: the current)")
    ap.add_argument("--keep", help="clone into this folder and keep it")
    ap.add_argument("--files", nargs="*", default=[], help="only these test files (no clone)")
    ap.add_argument("--top", type=int, default=25, help="files listed (the longest)")
    args = ap.parse_args()

    env = {k: v for k, v in os.environ.items() if k not in ("VIRTUAL_ENV", "PYTHONPATH")}
    times = Path(tempfile.mkdtemp(prefix="suite-times-"))
    env.update(
        SUITE_TIMES_DIR=str(times),
        PYTHONPATH=str(ROOT / "benchmarks"),
        PYTEST_ADDOPTS=(env.get("PYTEST_ADDOPTS", "") + " -p suite_times").strip(),
    )
    print(f"load average at the start: {os.getloadavg()[0]:.1f} ({os.cpu_count()} cores)")
    if args.fresh_clone:
        branch = args.branch or subprocess.run(
            ["git", "rev-parse", "--abbrev-ref", "HEAD"], cwd=ROOT, capture_output=True,
            text=True, check=True,
        ).stdout.strip()  # fmt: skip
        dest = Path(args.keep or tempfile.mkdtemp(prefix="gear-rig-test-")) / "gear-rig"
        if dest.exists():
            shutil.rmtree(dest)
        subprocess.run(["git", "clone", "-q", "--branch", branch, str(ROOT), str(dest)],
                       check=True)  # fmt: skip
        steps = [
            ("make setup", ["make", "setup"]),
            ("kernel compile + browser", ["make", "-j2", "browser", "dynamics/__pycache__/.warm"]),
            ("pytest (make test)", ["make", "test"]),
        ]
        total, rc = 0.0, 0
        for name, cmd in steps:
            wall, cpu, rc = _timed(cmd, dest, env)
            total += wall
            print(f"{name}: {wall:.1f} s wall, {cpu:.1f} s CPU, exit status {rc}")
            if rc:
                break
        print(f"make test from a fresh clone of {branch}: {total:.1f} s wall (target 720 s); "
              f"load average at the end {os.getloadavg()[0]:.1f}")  # fmt: skip
    else:
        cmd = [str(ROOT / ".venv/bin/python"), "-m", "pytest", *PYTEST_ARGS, *args.files]
        wall, cpu, rc = _timed(cmd, ROOT, env)
        print(f"pytest: {wall:.1f} s wall, {cpu:.1f} s CPU, exit status {rc}; load average "
              f"at the end {os.getloadavg()[0]:.1f}")  # fmt: skip
    per_file(times, args.top)
    return rc


if __name__ == "__main__":
    sys.exit(main())
