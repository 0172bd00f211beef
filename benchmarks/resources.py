"""Check every job's declared resources against what it uses, on the default workflow.

Runs the workflow in a scratch copy of the project with each job submitted, like
a batch scheduler would, as a separate process (Snakemake's generic cluster
executor) under a wrapper that measures the whole job: wall time, peak resident
memory of its process tree (the Snakemake job wrapper and the stage's Python
process together, which is what a scheduler's memory limit counts) and CPU time.
Each job's declared ``threads``, ``mem_mb`` and ``runtime`` come from its job
script, so they are the values the scheduler would receive.

Prints per rule the worst job beside its declared values and fails (exit 1),
naming the rules, where a declared value is below the measurement times a
margin: memory 2x; time 5x the job's CPU time per declared thread (cluster
nodes may be slower; wall time here also counts waiting for a busy machine, so
it is printed but not judged); CPU: mean cores in use at most ``threads`` + 0.25.

Usage: ``.venv/bin/python benchmarks/resources.py [--overrides YAML] [--keep DIR]``
(``--recheck DIR`` checks a kept measurement again without rerunning.)
"""

from __future__ import annotations

import argparse
import copy
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import psutil
import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from tests.workflow_utils import copy_project  # noqa: E402

MEM_MARGIN = 2.0
TIME_MARGIN = 5.0
CPU_SLACK = 0.25
SAMPLE_S = 0.05


def _tree_rss(proc: psutil.Process) -> int:
    """Resident bytes of ``proc`` and all its descendants."""
    total = 0
    for p in [proc, *proc.children(recursive=True)]:
        try:
            total += p.memory_info().rss
        except psutil.Error:  # ended between listing and reading
            pass
    return total


def wrap(out_dir: Path, jobscript: Path) -> int:
    """Run one job script; write its declared and measured resources as JSON."""
    props = {}
    for line in jobscript.read_text().splitlines():
        if line.startswith("# properties = "):
            props = json.loads(line.split("=", 1)[1])
            break
    t0 = time.perf_counter()
    child = subprocess.Popen(["bash", str(jobscript)])
    proc = psutil.Process(child.pid)
    peak = 0
    while child.poll() is None:
        try:
            peak = max(peak, _tree_rss(proc))
        except psutil.Error:
            pass
        time.sleep(SAMPLE_S)
    wall = time.perf_counter() - t0
    # Children's CPU time of everything the job script waited for.
    usage = psutil.Process().cpu_times()
    record = {
        "rule": props.get("rule", "?"),
        "jobid": props.get("jobid"),
        "threads": props.get("threads", 1),
        "mem_mb": props.get("resources", {}).get("mem_mb"),
        "runtime_min": props.get("resources", {}).get("runtime"),
        "wall_s": wall,
        "peak_rss_mb": peak / 1e6,
        "cpu_s": usage.children_user + usage.children_system,
        "returncode": child.returncode,
    }
    (out_dir / f"{jobscript.name}.json").write_text(json.dumps(record))
    return child.returncode


def _merge(base: dict, over: dict) -> dict:
    out = copy.deepcopy(base)
    for k, v in over.items():
        out[k] = _merge(out.get(k, {}), v) if isinstance(v, dict) else v
    return out


def _busy_s(r: dict) -> float:
    """Seconds the job needs on its own cores: CPU time per declared thread.

    Wall time on a shared workstation also counts waiting for other processes'
    CPU; on a cluster node the job has its cores to itself.
    """
    return r["cpu_s"] / max(r["threads"], 1)


def check(records: list[dict]) -> list[str]:
    """Print the per-rule table; return the rules whose declaration is too small."""
    by_rule: dict[str, list[dict]] = {}
    for r in records:
        by_rule.setdefault(r["rule"], []).append(r)
    head = (
        f"{'rule':30s} {'jobs':>4s} {'wall s':>7s} {'CPU s':>6s} {'decl min':>8s} {'x CPU':>5s}"
        f" {'RSS MB':>7s} {'decl MB':>7s} {'x':>5s} {'cores':>5s} {'thr':>3s}"
    )
    print(head)
    bad = []
    for rule in sorted(by_rule):
        jobs = by_rule[rule]
        # The worst job of the rule for each quantity (declarations may differ per job).
        t = min(jobs, key=lambda r: r["runtime_min"] * 60 / max(_busy_s(r), 1e-3))
        m = min(jobs, key=lambda r: r["mem_mb"] / max(r["peak_rss_mb"], 1e-3))
        c = max(jobs, key=lambda r: r["cpu_s"] / max(r["wall_s"], 1e-3) - r["threads"])
        t_ratio = t["runtime_min"] * 60 / max(_busy_s(t), 1e-3)
        m_ratio = m["mem_mb"] / max(m["peak_rss_mb"], 1e-3)
        cores = c["cpu_s"] / max(c["wall_s"], 1e-3)
        why = []
        if t_ratio < TIME_MARGIN:
            why.append(f"runtime {t['runtime_min']} min < {TIME_MARGIN:g} x {_busy_s(t):.1f} s")
        if m_ratio < MEM_MARGIN:
            why.append(f"mem_mb {m['mem_mb']} < {MEM_MARGIN:g} x {m['peak_rss_mb']:.0f} MB")
        if cores > c["threads"] + CPU_SLACK:
            why.append(f"threads {c['threads']} < {cores:.2f} cores in use")
        print(
            f"{rule:30s} {len(jobs):4d} {t['wall_s']:7.1f} {t['cpu_s']:6.1f}"
            f" {t['runtime_min']:8.0f} {t_ratio:5.0f}"
            f" {m['peak_rss_mb']:7.0f} {m['mem_mb']:7.0f} {m_ratio:5.1f} {cores:5.2f}"
            f" {c['threads']:3d}" + ("   TOO LOW: " + "; ".join(why) if why else "")
        )
        if why:
            bad.append(f"{rule}: " + "; ".join(why))
    return bad


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--overrides", help="YAML merged over config.yaml (e.g. a smaller config)")
    ap.add_argument("--keep", help="run in this folder and keep it")
    ap.add_argument("--jobs", type=int, default=1, help="jobs at once (1: no contention)")
    ap.add_argument("--recheck", help="only check the measurements of an earlier --keep DIR")
    args = ap.parse_args()
    if args.recheck:
        return report(Path(args.recheck))
    work = Path(args.keep or tempfile.mkdtemp(prefix="gear-rig-res-"))
    config = yaml.safe_load((ROOT / "config.yaml").read_text())
    if args.overrides:
        config = _merge(config, yaml.safe_load(Path(args.overrides).read_text()))
    copy_project(work, config)
    out = work / "job_resources"
    out.mkdir(exist_ok=True)
    submit = work / "measure_submit.sh"
    # The generic cluster executor appends the job script; print an id, return at once.
    submit.write_text(
        "#!/usr/bin/env bash\n"
        f'nohup {sys.executable} {Path(__file__).resolve()} --wrap {out} "$1"'
        ' >"$1.out" 2>&1 </dev/null &\necho $!\n'
    )
    submit.chmod(0o755)
    env = dict(os.environ, PYTHONPATH=str(work))
    subprocess.run(
        [
            sys.executable,
            "-m",
            "snakemake",
            "--executor",
            "cluster-generic",
            "--cluster-generic-submit-cmd",
            str(submit),
            "--jobs",
            str(args.jobs),
            "--latency-wait",
            "10",
            "--rerun-incomplete",
            "--quiet",
        ],
        cwd=work,
        env=env,
        check=True,
    )
    return report(work)


def report(work: Path) -> int:
    """Check the measurements kept in ``work``; 1 if any rule declares too little."""
    records = [json.loads(p.read_text()) for p in sorted((work / "job_resources").glob("*.json"))]
    failed = [r for r in records if r["returncode"] != 0]
    if failed:
        print(f"{len(failed)} jobs failed: {sorted({r['rule'] for r in failed})}")
        return 1
    print(f"{len(records)} jobs measured in {work}\n")
    bad = check(records)
    if bad:
        print("\nDeclared resources below measured x margin:\n  " + "\n  ".join(bad))
        return 1
    print(f"\nevery rule declares >= {MEM_MARGIN:g}x memory, >= {TIME_MARGIN:g}x time, its cores")
    return 0


if __name__ == "__main__":
    if len(sys.argv) == 4 and sys.argv[1] == "--wrap":
        raise SystemExit(wrap(Path(sys.argv[2]), Path(sys.argv[3])))
    raise SystemExit(main())
