"""Measure every job's wall time and peak memory on the default workflow.

Runs ``snakemake --cores 1`` on the default config in a scratch copy of the
project with each job's command wrapped in GNU ``time`` (the Snakefile does this
when ``GEAR_RIG_MEASURE_TO`` is set), then prints, per rule, the measured
maximum wall time and peak resident memory beside the ``runtime`` (min) and
``mem_mb`` the rule declares. The declared values are these measurements with
a margin (at least 2x memory and 5x time, for slower cluster nodes).

Usage: ``.venv/bin/python benchmarks/resources.py [--keep DIR]``
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import tempfile
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from tests.workflow_utils import copy_project  # noqa: E402


def declared(work: Path) -> dict[str, tuple[float, float]]:
    """``{rule: (mem_mb, runtime_min)}`` as the rule files declare them."""
    out = {}
    for smk in sorted((work / "rules").glob("*.smk")):
        for block in re.split(r"\n(?=rule )", smk.read_text()):
            name = re.match(r"rule (\w+):", block)
            mem = re.search(r"mem_mb=(\d+)", block)
            rt = re.search(r"runtime=(\d+)", block)
            if name and mem and rt:
                out[name.group(1)] = (float(mem.group(1)), float(rt.group(1)))
    return out


def stage_of(command: str) -> str:
    """The job kind from its command line (``-m fem sweep`` -> ``fem sweep``)."""
    m = re.search(r"-m (\w+) ([\w-]+)", command)
    return f"{m.group(1)} {m.group(2)}" if m else command.split()[0]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--keep", help="run in this folder and keep it")
    args = ap.parse_args()
    work = Path(args.keep or tempfile.mkdtemp(prefix="gear-rig-res-"))
    copy_project(work)
    times = work / "job_times.tsv"
    env = dict(os.environ, PYTHONPATH=str(work), GEAR_RIG_MEASURE_TO=str(times))
    subprocess.run(
        [sys.executable, "-m", "snakemake", "--cores", "1", "--quiet"],
        cwd=work,
        env=env,
        check=True,
    )
    wall: dict[str, float] = defaultdict(float)
    rss: dict[str, float] = defaultdict(float)
    count: dict[str, int] = defaultdict(int)
    for line in times.read_text().splitlines():
        parts = line.split("\t", 2)
        if len(parts) != 3:
            continue
        kind = stage_of(parts[2])
        wall[kind] = max(wall[kind], float(parts[0]))
        rss[kind] = max(rss[kind], float(parts[1]) / 1024)
        count[kind] += 1
    print(f"{'job kind':28s} {'jobs':>5s} {'max wall s':>11s} {'max RSS MB':>11s}")
    for kind in sorted(wall):
        print(f"{kind:28s} {count[kind]:5d} {wall[kind]:11.1f} {rss[kind]:11.0f}")
    print("\ndeclared per rule (mem_mb, runtime min):")
    for rule, (mem, rt) in sorted(declared(work).items()):
        print(f"  {rule:34s} {mem:6.0f} MB {rt:5.0f} min")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
