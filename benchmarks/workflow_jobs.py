"""Benchmark: CPU of the default workflow's heaviest own-compute jobs against a baseline commit.

Runs each job's command as its rule runs it (a fresh interpreter, the default config's
parameters) in this tree and in ``git archive BASELINE``, alternating, and prints the CPU
(user + system of the child) medians and their ratio: the harmonic-balance curve
(``dynamics periodic``, linear law), the geometry build and the steady runs of five
grade-4 turn tables at the endurance speed and the 140 Hz reference
(``dynamics steady-turn``). Each tree has its own numba cache, warmed by an untimed first
round. Inputs come from a finished default workflow (``--results``).

    .venv/bin/python benchmarks/workflow_jobs.py --baseline 186842e [--results results]
"""

from __future__ import annotations

import argparse
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

_PARAMS = """
import json, sys, yaml
from pipeline.params import command, full_section, select
cid, section = sys.argv[1], sys.argv[2]
config = yaml.safe_load(open("config.yaml"))
keys = command(cid).section_keys(section)
print(json.dumps(select(full_section(section, config.get(section) or {}), keys)))
"""


def _section(tree: Path, cid: str, section: str) -> str:
    """The ``--params`` JSON the rule passes in ``tree`` (its config.yaml and schema)."""
    return subprocess.run(
        [sys.executable, "-c", _PARAMS, cid, section], cwd=tree, check=True,
        capture_output=True, text=True, env=dict(os.environ, PYTHONPATH=str(tree)),
    ).stdout.strip()  # fmt: skip


def jobs(tree: Path, results: Path, out: Path) -> dict[str, list[str]]:
    """``{label: argv after the interpreter}`` of the measured jobs in ``tree``."""
    r = str(results)
    periodic = _section(tree, "dynamics.cli:periodic", "dynamics")
    geometry = _section(tree, "geometry.__main__:build", "geometry")
    turn = _section(tree, "dynamics.cli:steady-turn", "dynamics")
    tables = [f"{r}/fem/turn/grade4/ltca_150Nm_r{k}.csv" for k in range(1, 6)]
    runs = [f"{out}/steady_{f}Hz_r{k}" for f in (6533, 140) for k in range(1, 6)]
    return {
        "dynamics periodic (linear)": [
            "-m", "dynamics", "periodic", "--params", periodic, "--ltca",
            f"{r}/fem/ltca_150Nm.csv", "--case", "linear", "--geometry",
            f"{r}/geometry/pair.json", "--rig", "data/rig_table4.yaml", "--out-csv",
            f"{out}/kv_periodic_linear.csv", "--no-progress",
        ],
        "geometry build": [
            "-m", "geometry", "build", "--params", geometry, "--out-dir", f"{out}/geometry",
        ],
        "dynamics steady-turn (grade 4, 5 x 2 runs)": [
            "-m", "dynamics", "steady-turn", "--params", turn, "--turn-table", *tables,
            "--geometry", f"{r}/geometry/pair.json", "--rig", "data/rig_table4.yaml",
            "--frequency-Hz", "6533", "140", "--case", *[f"grade4_r{k}" for k in range(1, 6)],
            "--out-json", *[f"{o}.json" for o in runs], "--no-progress",
        ],
    }  # fmt: skip


def _cpu(argv: list[str], cwd: Path, env: dict) -> float:
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run([sys.executable, *argv], cwd=cwd, env=env, check=True, capture_output=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline", required=True, help="commit to compare with")
    ap.add_argument("--results", default=str(ROOT / "results"), help="a finished default run")
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    scratch = Path(tempfile.mkdtemp(prefix="gear-rig-jobs-"))
    base = scratch / "baseline"
    base.mkdir()
    archive = subprocess.run(["git", "archive", args.baseline], cwd=ROOT, check=True,
                             capture_output=True).stdout  # fmt: skip
    subprocess.run(["tar", "-x", "-C", str(base)], input=archive, check=True)
    trees = {"this tree": ROOT, args.baseline: base}
    cpu: dict[tuple[str, str], list[float]] = {}
    results = Path(args.results).resolve()
    try:
        argvs = {
            label: jobs(tree, results, scratch / label.replace(" ", "_"))
            for label, tree in trees.items()
        }
        for rnd in range(args.repeats + 1):  # round 0 warms each tree's numba cache
            for label, tree in trees.items():
                out = scratch / label.replace(" ", "_")
                out.mkdir(exist_ok=True)
                env = dict(os.environ, PYTHONPATH=str(tree), OPENBLAS_NUM_THREADS="1",
                           NUMBA_CACHE_DIR=str(scratch / f"numba_{out.name}"))  # fmt: skip
                for job, argv in argvs[label].items():
                    c = _cpu(argv, tree, env)
                    if rnd:
                        cpu.setdefault((job, label), []).append(c)
        for job in argvs["this tree"]:
            new = statistics.median(cpu[(job, "this tree")])
            old = statistics.median(cpu[(job, args.baseline)])
            print(f"{job}: CPU {new:.2f} s against {old:.2f} s at {args.baseline} "
                  f"(medians of {args.repeats}); ratio {new / old:.2f}")  # fmt: skip
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
