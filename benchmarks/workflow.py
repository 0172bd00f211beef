"""Benchmark: the whole default workflow, end to end, and after a one-value config change.

1. Copies the project (without results/, .snakemake/, .venv/, .git/) into a temporary
   folder, so the user's results are never touched.
2. Times ``snakemake --cores 2`` from a clean results/ (target: <= 15 min on the 2-core
   machine, aim 5 min).
3. Changes one value, the test-mesh damping ratio ``dynamics.mesh_damping_ratio``, checks
   with a dry run which rules Snakemake schedules (only rules of the dynamics and
   analysis/report stages may rerun: none of rules/geometry.smk or rules/fem.smk), and
   times that incremental run.

Prints the times, the ratio incremental / clean, and the rules rerun per stage. Exits
non-zero if a run fails, exceeds the budget, or the change reruns geometry or FE.

    .venv/bin/python benchmarks/workflow.py [--cores 2] [--budget-s 900] [--keep DIR]
"""

from __future__ import annotations

import argparse
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
IGNORE = shutil.ignore_patterns(
    "results",
    ".snakemake",
    ".venv",
    ".git",
    "__pycache__",
    ".pytest_cache",
    ".ruff_cache",
    ".hypothesis",
    "*.egg-info",
    "tmp_*",
)
UPSTREAM_FILES = ("geometry.smk", "fem.smk")


def rule_stages(workdir: Path) -> dict[str, str]:
    """Map rule name -> the rules/*.smk file (stage) that defines it."""
    stages = {}
    for smk in sorted((workdir / "rules").glob("*.smk")):
        for name in re.findall(r"^rule\s+(\w+)\s*:", smk.read_text(), flags=re.M):
            stages[name] = smk.name
    return stages


def rig_test_mesh_damping(rig_file: Path) -> float:
    """Damping ratio of the test mesh in the rig YAML (the value a null config key means)."""
    data = yaml.safe_load(rig_file.read_text())
    for c in data["connections"]:
        if c.get("role") == "test":
            return float(c["damping_ratio"])
    raise SystemExit(f"{rig_file}: no connection with role: test")


def snakemake(workdir: Path, cores: int, *extra: str) -> tuple[float, str]:
    cmd = [str(Path(sys.executable).parent / "snakemake"), "--cores", str(cores), *extra]
    t0 = time.perf_counter()
    r = subprocess.run(cmd, cwd=workdir, capture_output=True, text=True)
    dt = time.perf_counter() - t0
    if r.returncode != 0:
        sys.stderr.write(r.stdout[-5000:] + r.stderr[-5000:])
        raise SystemExit(f"snakemake {' '.join(extra)} failed (exit {r.returncode})")
    return dt, r.stdout + r.stderr


def scheduled_rules(text: str) -> dict[str, int]:
    """Job counts per rule from Snakemake's 'Job stats' table."""
    counts: dict[str, int] = {}
    m = re.search(r"Job stats:\s*\n(.*?)\n\s*\n", text + "\n\n", flags=re.S)
    if not m:
        return counts
    for line in m.group(1).splitlines():
        parts = line.split()
        if len(parts) == 2 and parts[1].isdigit() and parts[0] not in ("job", "total"):
            counts[parts[0]] = int(parts[1])
    return counts


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--cores", type=int, default=2)
    ap.add_argument("--budget-s", type=float, default=900.0, help="clean-run budget (s)")
    ap.add_argument(
        "--damping",
        type=float,
        default=None,
        help="new dynamics.mesh_damping_ratio (default: 0.8 x the current one)",
    )
    ap.add_argument("--keep", default=None, help="run in this folder and keep it")
    ap.add_argument(
        "--reuse",
        action="store_true",
        help="with --keep: reuse a finished clean run there (time only the change)",
    )
    args = ap.parse_args(argv)

    tmp = Path(args.keep) if args.keep else Path(tempfile.mkdtemp(prefix="bench_workflow_"))
    work = tmp / "project"
    reuse = args.reuse and (work / "results").exists()
    if not reuse:
        if work.exists():
            shutil.rmtree(work)
        shutil.copytree(ROOT, work, ignore=IGNORE)
    stages = rule_stages(work)
    try:
        if reuse:
            t_clean = float((tmp / "clean_s.txt").read_text())
            print(f"clean run (reused from {work}):    {t_clean:8.1f} s")
        else:
            t_clean, _ = snakemake(work, args.cores)
            (tmp / "clean_s.txt").write_text(f"{t_clean}\n")
            print(f"clean run (snakemake --cores {args.cores}): {t_clean:8.1f} s")

        cfg_path = work / "config.yaml"
        cfg = yaml.safe_load(cfg_path.read_text()) or {}
        dyn = cfg.setdefault("dynamics", {}) or {}
        cfg["dynamics"] = dyn
        from pipeline.config import section_defaults

        old = dyn.get("mesh_damping_ratio", section_defaults("dynamics").get("mesh_damping_ratio"))
        if old is None:  # null = the rig file's test-mesh damping ratio
            old = rig_test_mesh_damping(work / section_defaults("dynamics")["rig_file"])
        new = args.damping if args.damping is not None else round(0.8 * float(old), 6)
        dyn["mesh_damping_ratio"] = new
        cfg_path.write_text(yaml.safe_dump(cfg, sort_keys=False))

        _, dry = snakemake(work, args.cores, "--dry-run")
        rules = scheduled_rules(dry)
        by_stage: dict[str, list[str]] = {}
        for r in rules:
            by_stage.setdefault(stages.get(r, "Snakefile"), []).append(r)
        print(f"mesh damping {old} -> {new}: rules rerun per stage:")
        for stage, names in sorted(by_stage.items()):
            print(f"  {stage:16s} {', '.join(f'{n} x{rules[n]}' for n in sorted(names))}")
        bad = [r for r in rules if stages.get(r) in UPSTREAM_FILES]

        t_inc, _ = snakemake(work, args.cores)
        print(f"after the change:                  {t_inc:8.1f} s")
        print(f"ratio incremental / clean:         {t_inc / t_clean:8.3f}")
        status = 0
        if bad:
            print(f"FAIL: a mesh-damping change reran geometry/FE rules: {bad}")
            status = 1
        if t_clean > args.budget_s:
            print(f"FAIL: clean run {t_clean:.0f} s exceeds the budget of {args.budget_s:.0f} s")
            status = 1
        return status
    finally:
        if not args.keep:
            shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    sys.path.insert(0, str(ROOT))
    sys.exit(main())
