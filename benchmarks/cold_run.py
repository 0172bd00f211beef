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

4. ``--fresh-clone``: what a newcomer's ``make run`` costs. ``git clone`` of this branch into
   a scratch folder, ``make setup`` (venv and install, from the pip cache), then the default
   workflow from an empty ``results/`` (the numba kernels are compiled by its
   ``dynamics_warm`` job beside the FE jobs). Per job kind as in 2., and the critical path
   of the DAG: the longest chain of job wall times, with the jobs on it, against the wall
   time. ``--compile-baseline COMMIT``: the kernels' compile time (empty cache, CPU and
   wall, medians of 3, alternating) of this tree against that commit's, in this process.

Prints medians and ratios; exits 0 (targets are reported, not enforced). On a shared machine
compare CPU times (user + system) and the ratios, not wall times.

    .venv/bin/python benchmarks/cold_run.py [--cores 2] [--skip-workflow] [--keep DIR]
    .venv/bin/python benchmarks/cold_run.py --fresh-clone [--branch perf] [--keep DIR]
    .venv/bin/python benchmarks/cold_run.py --compile-baseline f4a893c
"""

from __future__ import annotations

import argparse
import json
import os
import re
import resource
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


def dag_jobs(work: Path) -> list[dict]:
    """The default target's jobs (forced: the whole DAG): rule, outputs, upstream job ids."""
    from snakemake.api import SnakemakeApi
    from snakemake.settings.types import DAGSettings, OutputSettings, Quietness, ResourceSettings

    cwd = os.getcwd()
    try:
        with SnakemakeApi(OutputSettings(quiet={Quietness.ALL})) as api:
            wf_api = api.workflow(
                resource_settings=ResourceSettings(cores=1),
                snakefile=work / "Snakefile",
                workdir=work,
            )
            wf_api.dag(DAGSettings())
            wf = wf_api._workflow
            wf._prepare_dag(forceall=True, ignore_incomplete=True, lock_warn_only=True, nolock=True)
            wf._build_dag()
            dag = wf.dag
            dag.update_priority()
            jobs = list(dag.jobs)
            ids = {j: i for i, j in enumerate(jobs)}
            return [
                {
                    "id": ids[j],
                    "rule": j.rule.name,
                    "output": [str(f) for f in j.output],
                    "log": [str(f) for f in j.log],
                    "after": sorted(ids[d] for d in dag.dependencies[j] if d in ids),
                    "priority": float(dag.priority(j)) if j in dag._priority else 0.0,
                }
                for j in jobs
            ]
    finally:
        os.chdir(cwd)


def job_spans(snakemake_log: Path) -> dict[str, float]:
    """``{job's log file: wall s}`` from Snakemake's own log (start and finish stamps, 1 s)."""
    stamp = re.compile(r"^\[(\w{3} \w{3} +\d+ [\d:]+ \d{4})\]$")
    started: dict[int, tuple[float, str]] = {}
    spans: dict[str, float] = {}
    now, jobid, log = 0.0, None, ""
    for line in snakemake_log.read_text().splitlines():
        m = stamp.match(line)
        if m:
            now = time.mktime(time.strptime(m.group(1), "%a %b %d %H:%M:%S %Y"))
            continue
        s = line.strip()
        if s.startswith("log: "):
            log = s[5:].split(",")[0].strip()
        elif s.startswith("jobid: "):
            jobid = int(s[7:])
            started[jobid] = (now, log)
            log = ""
        elif s.startswith("Finished jobid: "):
            jid = int(s.split()[2])
            if jid in started:
                t0, lg = started[jid]
                spans[lg or f"job {jid}"] = now - t0
    return spans


def run_log(work: Path) -> Path:
    """Snakemake's log of the latest run that finished jobs (a dry parse writes one too)."""
    logs = sorted((work / ".snakemake" / "log").glob("*.snakemake.log"), key=os.path.getmtime)
    return next(p for p in reversed(logs) if "Finished jobid" in p.read_text())


def critical_path(
    jobs: list[dict], spans: dict[str, float], skip: str | None = None
) -> tuple[float, list[tuple[str, float]]]:
    """Longest chain of job wall times through the DAG: (seconds, [(rule, s) along it]).

    ``skip``: a rule whose jobs count 0 s (the path the DAG would have without them).
    """
    wall = {
        j["id"]: 0.0
        if j["rule"] == skip
        else max((spans.get(lg, 0.0) for lg in j["log"]), default=0.0)
        for j in jobs
    }
    by_id = {j["id"]: j for j in jobs}
    best: dict[int, tuple[float, int | None]] = {}

    def finish(i: int) -> float:
        if i not in best:
            prev = max(((finish(a), a) for a in by_id[i]["after"]), default=(0.0, None))
            best[i] = (prev[0] + wall[i], prev[1])
        return best[i][0]

    end = max(by_id, key=finish)
    chain, i = [], end
    while i is not None:
        chain.append((by_id[i]["rule"], wall[i]))
        i = best[i][1]
    return best[end][0], chain[::-1]


def replay(jobs: list[dict], wall: dict[int, float], cores: int, prio, seed: int) -> float:
    """Makespan of a list schedule of the DAG on ``cores``: a free core takes the ready job
    of highest ``prio(job)`` (ties in a random order of ``seed``), as Snakemake does."""
    import heapq
    import random

    tie = {j["id"]: random.Random(seed * 100003 + j["id"]).random() for j in jobs}
    waits = {j["id"]: set(j["after"]) for j in jobs}
    children: dict[int, list[int]] = {j["id"]: [] for j in jobs}
    for j in jobs:
        for a in j["after"]:
            children[a].append(j["id"])
    by_id = {j["id"]: j for j in jobs}
    ready = [i for i, w in waits.items() if not w]
    running: list[tuple[float, int]] = []
    t, done = 0.0, 0
    while done < len(jobs):
        ready.sort(key=lambda i: (-prio(by_id[i]), tie[i]))
        while ready and len(running) < cores:
            i = ready.pop(0)
            heapq.heappush(running, (t + wall[i], i))
        t, i = heapq.heappop(running)
        done += 1
        for c in children[i]:
            waits[c].discard(i)
            if not waits[c]:
                ready.append(c)
    return t


def run_critical_path(
    project: Path, results: Path, python: str | Path, dag_from: Path | None = None
) -> float:
    """Print the critical path of the finished run in ``project`` and the compile's share.

    The share is what the numba compilation (the ``dynamics_warm`` job) adds to the
    critical path: the path's length minus the length it would have if the job took no
    time, i.e. how long the integrator jobs' chains wait for it. ``results``: the folder
    holding ``results/dynamics/numba_warm.json``; ``dag_from``: the project whose DAG and
    priorities are replayed with these job times (default ``project``). Returns the
    path's length (s).
    """
    src = dag_from or project
    env = {k: v for k, v in os.environ.items() if k not in ("VIRTUAL_ENV",)}
    dag = subprocess.run(
        [str(python), str(src / "benchmarks/cold_run.py"), "--dag-json", str(src)],
        cwd=src, env=dict(env, PYTHONPATH=str(src)), check=True,
        capture_output=True, text=True,
    ).stdout  # fmt: skip
    jobs, spans = json.loads(dag.splitlines()[-1]), job_spans(run_log(project))
    path_s, chain = critical_path(jobs, spans)
    without, _ = critical_path(jobs, spans, skip="dynamics_warm")
    print(
        f"critical path of the DAG (job wall times): {path_s:.1f} s = "
        + " + ".join(f"{r} {w:.1f}" for r, w in chain if w > 0)
    )
    warm_s = next(
        (max(spans.get(lg, 0.0) for lg in j["log"]) for j in jobs if j["rule"] == "dynamics_warm"),
        0.0,
    )
    stamp = results / "results/dynamics/numba_warm.json"
    compiled = json.loads(stamp.read_text())["wall_s"] if stamp.exists() else float("nan")
    wall = {j["id"]: max((spans.get(lg, 0.0) for lg in j["log"]), default=0.0) for j in jobs}
    with_p = [replay(jobs, wall, 2, lambda j: j.get("priority", 0.0), s) for s in range(10)]
    no_p = [replay(jobs, wall, 2, lambda j: 0.0, s) for s in range(10)]
    print(
        f"these job times replayed on 2 cores (10 orders of equal priorities): "
        f"{min(with_p):.0f}-{max(with_p):.0f} s with the rules' priorities, "
        f"{min(no_p):.0f}-{max(no_p):.0f} s without; floor {sum(wall.values()) / 2:.0f} s"
    )
    print(
        f"numba compilation (dynamics_warm): {compiled:.1f} s in the job ({warm_s:.0f} s as a "
        f"job), {path_s - without:.1f} s of it on the critical path (the path without it: "
        f"{without:.1f} s; goal <= 15 s)"
    )
    return path_s


def _children_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def fresh_clone(branch: str, cores: int, keep: str | None) -> None:
    """``git clone`` + ``make setup`` + the default workflow, as a newcomer's ``make run``."""
    dest = Path(keep or tempfile.mkdtemp(prefix="gear-rig-clone-")) / "gear-rig"
    if dest.exists():
        shutil.rmtree(dest)
    subprocess.run(["git", "clone", "-q", "--branch", branch, str(ROOT), str(dest)], check=True)
    env = {k: v for k, v in os.environ.items() if k not in ("VIRTUAL_ENV", "PYTHONPATH")}
    t, c = time.perf_counter(), _children_cpu()
    subprocess.run(["make", "setup"], cwd=dest, env=env, check=True, capture_output=True)
    setup_wall, setup_cpu = time.perf_counter() - t, _children_cpu() - c
    print(f"fresh clone of {branch}: make setup (venv + install) {setup_wall:.1f} s wall, "
          f"{setup_cpu:.1f} s CPU")  # fmt: skip
    times = dest / "job_times.tsv"
    env_run = dict(env, GEAR_RIG_MEASURE_TO=str(times))
    load = os.getloadavg()[0]
    t, c = time.perf_counter(), _children_cpu()
    subprocess.run([str(dest / ".venv/bin/snakemake"), "--cores", str(cores)], cwd=dest,
                   env=env_run, check=True, capture_output=True)  # fmt: skip
    run_wall, run_cpu = time.perf_counter() - t, _children_cpu() - c
    total = job_table(times, {}, cores)
    print(
        f"default workflow: {run_wall:.1f} s wall (load average before {load:.1f}), "
        f"{run_cpu:.1f} s CPU of Snakemake and its jobs, jobs' CPU sum {total:.1f} s"
    )
    path_s = run_critical_path(dest, dest, dest / ".venv/bin/python")
    print(f"wall / critical path = {run_wall / max(path_s, 1e-9):.2f}; wall / (CPU sum / "
          f"{cores}) = {run_wall / (total / cores):.2f}")  # fmt: skip
    print(
        f"make run from a fresh clone: {setup_wall + run_wall:.1f} s wall "
        f"(install {setup_wall:.1f} + workflow {run_wall:.1f}); targets 240 s and 120 s"
    )


def finished(folders: list[str], cores: int, dag_from: str | None = None) -> None:
    """Per job kind CPU of finished runs side by side, and each run's critical path."""
    tables = []
    for folder in folders:
        work = Path(folder).resolve()
        print(f"== {work}")
        tables.append(kind_cpu(work / "job_times.tsv"))
        total = job_table(work / "job_times.tsv", {}, cores)
        py = work / ".venv/bin/python"
        src = Path(dag_from).resolve() if dag_from else None
        run_critical_path(work, work, py if py.exists() else sys.executable, src)
        print(f"jobs' CPU sum {total:.1f} s: floor on {cores} cores {total / cores:.1f} s")
    if len(tables) > 1:
        first, last = tables[0], tables[-1]
        print(f"{'job kind':28s} {'before':>12s} {'after':>12s} {'ratio':>6s}")
        for kind in sorted(set(first) | set(last), key=lambda k: -first.get(k, (0, 0.0))[1]):
            (n0, c0), (n1, c1) = first.get(kind, (0, 0.0)), last.get(kind, (0, 0.0))
            ratio = f"{c1 / c0:6.2f}" if c0 else ""
            print(f"{kind:28s} {n0:3d} {c0:7.1f} s {n1:3d} {c1:7.1f} s {ratio}")
        t0, t1 = sum(c for _, c in first.values()), sum(c for _, c in last.values())
        print(f"{'all jobs':28s}     {t0:7.1f} s     {t1:7.1f} s {t1 / t0:6.2f}")


def kind_cpu(times: Path) -> dict[str, tuple[int, float]]:
    """``{job kind: (jobs, CPU s summed)}`` of a GNU time record of a run."""
    out: dict[str, tuple[int, float]] = {}
    for line in times.read_text().splitlines():
        parts = line.split("\t", 4)
        if len(parts) == 5 and not parts[0].startswith("Command"):
            n, c = out.get(_kind(parts[4]), (0, 0.0))
            out[_kind(parts[4])] = (n + 1, c + float(parts[1]) + float(parts[2]))
    return out


def compile_baseline(commit: str, repeats: int = 3) -> None:
    """Empty-cache compile (+ a 20 ms survey) of this tree's kernels and of ``commit``'s."""
    base = Path(tempfile.mkdtemp(prefix="gear-rig-base-"))
    archive = subprocess.run(["git", "archive", commit], cwd=ROOT, check=True,
                             capture_output=True).stdout  # fmt: skip
    subprocess.run(["tar", "-x", "-C", str(base)], input=archive, check=True)
    script = (
        "import os, sys, tempfile, time\n"
        "sys.path.insert(0, sys.argv[1])\n"
        "from pipeline.params import full_section\n"
        "from dynamics.meshtable import write_synthetic_tables\n"
        "from dynamics.runs import survey\n"
        "ltca, fa = write_synthetic_tables(tempfile.mkdtemp())\n"
        "p = full_section('dynamics')\n"
        "p['survey'].update(mesh_frequency_start_Hz=6000.0, mesh_frequency_end_Hz=6500.0,"
        " ramp_duration_s=0.02)\n"
        "c, w = time.process_time(), time.perf_counter()\n"
        "survey(p, str(ltca), str(fa), sys.argv[2], sys.argv[1] + '/data/rig_table4.yaml',"
        " 'w', progress=False)\n"
        "print(time.process_time() - c, time.perf_counter() - w)\n"
    )
    pair = base / "pair.json"
    subprocess.run([sys.executable, "-m", "geometry", "build", "--out-dir", str(base / "g")],
                   cwd=ROOT, check=True, capture_output=True)  # fmt: skip
    shutil.copy(base / "g" / "pair.json", pair)
    found: dict[str, list[tuple[float, float]]] = {"this tree": [], commit: []}
    try:
        for _ in range(repeats):
            for label, root in (("this tree", ROOT), (commit, base)):
                cache = tempfile.mkdtemp(prefix="numba-cache-")
                out = subprocess.run(
                    [sys.executable, "-c", script, str(root), str(pair)], check=True,
                    capture_output=True, text=True, env=dict(os.environ, NUMBA_CACHE_DIR=cache),
                ).stdout.split()  # fmt: skip
                shutil.rmtree(cache, ignore_errors=True)
                found[label].append((float(out[-2]), float(out[-1])))
    finally:
        shutil.rmtree(base, ignore_errors=True)
    med = {k: (statistics.median(c for c, _ in v), statistics.median(w for _, w in v))
           for k, v in found.items()}  # fmt: skip
    for k, (c, w) in med.items():
        print(
            f"kernel compile + 20 ms survey, {k}: CPU {c:.1f} s, wall {w:.1f} s (medians of "
            f"{repeats}: CPU {', '.join(f'{x:.1f}' for x, _ in found[k])})"
        )
    print(f"CPU ratio this tree / {commit}: {med['this tree'][0] / med[commit][0]:.2f}")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cores", type=int, default=2)
    ap.add_argument("--skip-workflow", action="store_true", help="only the per-job overheads")
    ap.add_argument("--only-workflow", action="store_true", help="skip the per-job overheads")
    ap.add_argument("--keep", help="work in this folder and keep it")
    ap.add_argument("--fresh-clone", action="store_true", help="git clone + make setup + run")
    ap.add_argument("--branch", default="perf", help="branch to clone (--fresh-clone)")
    ap.add_argument("--compile-baseline", metavar="COMMIT", help="compile time against COMMIT")
    ap.add_argument("--dag-json", metavar="DIR", help=argparse.SUPPRESS)
    ap.add_argument(
        "--finished",
        metavar="DIR",
        nargs="+",
        help="only print the job table, critical path and compile share of finished runs "
        "(project folders run with GEAR_RIG_MEASURE_TO=DIR/job_times.tsv), first = before",
    )
    ap.add_argument(
        "--dag-from",
        metavar="DIR",
        help="with --finished: replay the job times on this project's DAG and priorities",
    )
    args = ap.parse_args()
    if args.dag_json:
        print(json.dumps(dag_jobs(Path(args.dag_json).resolve())))
        return 0
    if args.finished:
        finished(args.finished, args.cores, args.dag_from)
        return 0
    if args.fresh_clone:
        fresh_clone(args.branch, args.cores, args.keep)
        return 0
    if args.compile_baseline:
        compile_baseline(args.compile_baseline)
        return 0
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
