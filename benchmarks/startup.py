"""Benchmark: the start-up of a workflow job, whole commands against a baseline commit.

Runs the commands of a finished default workflow (its ``.snakemake/metadata``: the
shell command of each job, as Snakemake ran it) in fresh interpreters, in this tree and
in a baseline tree (``git archive COMMIT``, its numba kernels compiled once first),
alternating, each on its own copy of ``results/``. For each job kind it prints the wall
and CPU (user + system) medians of ``--repeats`` runs and the CPU ratio this tree /
baseline, and for the steady run at 6533 Hz (the ``dynamics_steady`` job) where the time
goes: interpreter, imports, parsing ``--params`` (the schema), reading the inputs and
building the model, the numba kernels' cache load, the integration, writing the
outputs. The steady JSONs of both trees are compared (all but ``wall_s``).

On a shared machine compare the CPU times and the ratios, not the wall times.

    .venv/bin/python benchmarks/startup.py --baseline 186842e [--repeats 5]
        [--workflow DIR]   # a finished default workflow (results/ and .snakemake/metadata)
        [--only steady campbell]   # only the job kinds whose label contains one of these
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from pipeline.process import BLAS_THREAD_VARIABLES  # noqa: E402
from tests.workflow_utils import copy_project  # noqa: E402

#: job kinds measured: (label, rule, a text the job's command contains)
JOBS = [
    ("dynamics steady 6533 Hz (linear)", "dynamics_steady", "--frequency-Hz 6533"),
    ("dynamics steady 6533 Hz (nonlinear)", "dynamics_steady_case", "steady_nonlinear_6533Hz"),
    ("dynamics campbell", "dynamics_campbell", ""),
    ("dynamics compare", "dynamics_case_comparison", ""),
    ("dynamics kv-figure", "dynamics_kv_figure", ""),
    ("fem gather", "fem_gather", ""),
    ("fem gauges", "fem_gauges", ""),
    ("fem preview", "fem_stiffness_reference", ""),
    ("fem summary", "fem_summary", ""),
    ("geometry figure", "geometry_figure", ""),
    ("report kv", "analysis_kv", ""),
    ("report summary", "report_summary", ""),
]

#: run inside the job's interpreter (python -c): the command with its phases timed
_PHASES = r"""
import sys, time
try:  # as the tree's own entry point does, with the start-up calls it has
    import pipeline.process as _process
except ImportError:
    _process = None
for _name in ("one_blas_thread", "rare_collections"):
    getattr(_process, _name, lambda: None)()
t_start = time.process_time()
import numba.core.caching as caching
t_numba = time.process_time() - t_start
cache_s = [0.0]
load = caching.Cache.load_overload
def timed_load(self, *a, **k):
    t = time.process_time()
    try:
        return load(self, *a, **k)
    finally:
        cache_s[0] += time.process_time() - t
caching.Cache.load_overload = timed_load
t = time.process_time()
import dynamics.cli, dynamics.runs, formats.steady, pipeline.params, pipeline.cli
t_imports = time.process_time() - t
spans = {}
def wrap(mod, name, label):
    f = getattr(mod, name)
    def g(*a, **k):
        t, c = time.process_time(), cache_s[0]
        try:
            return f(*a, **k)
        finally:
            own = time.process_time() - t - (cache_s[0] - c)
            spans[label] = spans.get(label, 0.0) + own
    setattr(mod, name, g)
import dynamics.setup, dynamics.integrator, dynamics.runs as runs, formats.steady as sf
wrap(pipeline.params, "parse", "params")
wrap(runs, "prepare", "inputs and model")
wrap(runs, "integrate", "integration")
wrap(runs, "write_h5", "write")
wrap(sf, "write", "write")
from dynamics.__main__ import main
sys.argv = ["dynamics"] + sys.argv[1:]
main()
spans["cache load"] = cache_s[0]
spans["numba import"] = t_numba
spans["imports"] = t_imports
spans["total in process"] = time.process_time() - t_start
print("PHASES " + repr(spans), file=sys.stderr)
"""


def _commands(workflow: Path) -> dict[str, str]:
    """``{label: shell command}`` of the :data:`JOBS` from Snakemake's metadata."""
    found: dict[str, str] = {}
    for f in sorted((workflow / ".snakemake" / "metadata").iterdir()):
        try:
            meta = json.loads(f.read_text())
        except (OSError, ValueError):
            continue
        cmd = meta.get("shellcmd") or ""
        for label, rule, text in JOBS:
            if label not in found and meta.get("rule") == rule and text in cmd:
                found[label] = cmd
    return found


def _portable(cmd: str) -> str:
    """The recorded command's arguments after ``python`` (``-m pkg ...``), without the
    log redirection: run by this interpreter in either tree, its paths relative to it."""
    return "-m " + cmd.split(" > ", 1)[0].strip().partition(" -m ")[2]


def _env(tree: Path) -> dict[str, str]:
    """The caller's environment with ``tree`` first on the path and no BLAS thread counts.

    The tests' helpers this script imports set ``OMP_NUM_THREADS``; each tree's commands
    set their own (or not), as its workflow ran them.
    """
    env = {k: v for k, v in os.environ.items() if k not in BLAS_THREAD_VARIABLES}
    return dict(env, PYTHONPATH=str(tree))


def _children_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def _run(tree: Path, cmd: str) -> tuple[float, float]:
    """Wall and CPU seconds of ``python <cmd>`` run in ``tree`` (its modules first)."""
    env = _env(tree)
    t, c = time.perf_counter(), _children_cpu()
    proc = subprocess.run(
        f"{sys.executable} {cmd}", shell=True, cwd=tree, env=env, capture_output=True, text=True
    )
    wall, cpu = time.perf_counter() - t, _children_cpu() - c
    if proc.returncode:
        raise SystemExit(f"failed in {tree}: {cmd[:120]}...\n{proc.stderr[-2000:]}")
    return wall, cpu


def _phases(tree: Path, cmd: str) -> dict[str, float]:
    """The steady command's phases (CPU s) in one fresh interpreter of ``tree``."""
    import shlex

    argv = shlex.split(cmd)[2:]  # after "-m dynamics"
    env = _env(tree)
    proc = subprocess.run(
        [sys.executable, "-c", _PHASES, *argv], cwd=tree, env=env, capture_output=True, text=True
    )
    line = [x for x in proc.stderr.splitlines() if x.startswith("PHASES ")]
    if proc.returncode or not line:
        raise SystemExit(f"phase run failed in {tree}:\n{proc.stderr[-2000:]}")
    import ast

    return ast.literal_eval(line[-1][len("PHASES ") :])


def _tree(commit: str, workflow: Path, dest: Path) -> Path:
    """``commit``'s files in ``dest`` with a copy of the workflow's results and warm kernels."""
    archive = subprocess.run(
        ["git", "archive", commit], cwd=ROOT, check=True, capture_output=True
    ).stdout
    dest.mkdir(parents=True)
    subprocess.run(["tar", "-x", "-C", str(dest)], input=archive, check=True)
    shutil.copytree(workflow / "results", dest / "results", symlinks=True)
    t = time.perf_counter()
    subprocess.run(
        [sys.executable, "-m", "dynamics", "warm", "--rig", "data/rig_table4.yaml"],
        cwd=dest,
        env=dict(os.environ, PYTHONPATH=str(dest)),
        check=True,
        capture_output=True,
    )
    print(f"{commit}: kernels compiled in {time.perf_counter() - t:.1f} s")
    _write_bytecode(dest)
    return dest


def _write_bytecode(tree: Path) -> None:
    """The project's bytecode, where the tree writes it at a workflow's start (its Snakefile)."""
    if (tree / "pipeline" / "bytecode.py").is_file():
        subprocess.run(
            [sys.executable, "-m", "pipeline.bytecode"], cwd=tree, check=True, env=_env(tree)
        )


def _this_tree(workflow: Path, dest: Path) -> Path:
    """This tree's project files and warm kernels, as the tests copy them, with the results."""
    copy_project(dest)
    shutil.copytree(workflow / "results", dest / "results", symlinks=True)
    _write_bytecode(dest)
    return dest


def _steady_json(tree: Path, cmd: str) -> dict:
    out = cmd.split("--out-json ", 1)[1].split()[0].strip("'")
    data = json.loads((tree / out).read_text())
    data.pop("wall_s", None)
    return data


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline", required=True, help="commit to compare with, e.g. main")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--workflow", type=Path, default=ROOT, help="a finished default workflow")
    ap.add_argument(
        "--only", nargs="+", metavar="TEXT", help="only the job kinds whose label contains a TEXT"
    )
    args = ap.parse_args()
    commands = _commands(args.workflow)
    missing = [label for label, _, _ in JOBS if label not in commands]
    if missing:
        print(f"not in {args.workflow}/.snakemake/metadata (skipped): {', '.join(missing)}")
    if args.only:
        commands = {k: v for k, v in commands.items() if any(t in k for t in args.only)}
    scratch = Path(tempfile.mkdtemp(prefix="gear-rig-startup-"))
    try:
        trees = {
            "this tree": _this_tree(args.workflow, scratch / "this"),
            args.baseline: _tree(args.baseline, args.workflow, scratch / "base"),
        }
        start = {k: [] for k in trees}
        for _ in range(args.repeats):
            for k, tree in trees.items():
                start[k].append(_run(tree, "-c pass"))
        for k, runs in start.items():
            print(
                f"interpreter start ({k}): wall {statistics.median(w for w, _ in runs):.3f} s, "
                f"CPU {statistics.median(c for _, c in runs):.3f} s"
            )
        print(
            f"{'job kind':38s} {'wall s':>7s} {'CPU s':>6s} {'base wall':>9s} {'base CPU':>8s} "
            f"{'CPU ratio':>9s}"
        )
        whole: dict[str, dict[str, float]] = {}
        for label in (label for label, _, _ in JOBS if label in commands):
            cmd = _portable(commands[label])
            found: dict[str, list[tuple[float, float]]] = {k: [] for k in trees}
            for _ in range(args.repeats):
                for k, tree in trees.items():
                    found[k].append(_run(tree, cmd))
            (w, c), (bw, bc) = (
                (statistics.median(x for x, _ in v), statistics.median(y for _, y in v))
                for v in found.values()
            )
            print(f"{label:38s} {w:7.2f} {c:6.2f} {bw:9.2f} {bc:8.2f} {c / bc:9.2f}")
            whole[label] = {"this tree": c, args.baseline: bc}
        steady = commands.get(JOBS[0][0])
        if steady:
            cmd = _portable(steady)
            same = _steady_json(trees["this tree"], steady) == _steady_json(
                trees[args.baseline], steady
            )
            print(f"steady JSON (all but wall_s) identical to {args.baseline}'s: {same}")
            if not same:
                a = _steady_json(trees["this tree"], steady)
                b = _steady_json(trees[args.baseline], steady)
                for key in sorted(set(a) | set(b)):
                    if a.get(key) != b.get(key):
                        print(f"   {key}: {a.get(key)!r} (this tree) vs {b.get(key)!r}")
            print(f"steady run at 6533 Hz, CPU s by phase (medians of {args.repeats}):")
            phases = {k: [] for k in trees}
            for _ in range(args.repeats):
                for k, tree in trees.items():
                    phases[k].append(_phases(tree, cmd))
            names = list(phases["this tree"][0])
            print(f"   {'phase':26s} " + " ".join(f"{k[:12]:>12s}" for k in trees))
            for name in names:
                row = [statistics.median(p.get(name, 0.0) for p in phases[k]) for k in trees]
                print(f"   {name:26s} " + " ".join(f"{x:12.3f}" for x in row))
            # what the whole command costs beyond its work in process: the interpreter's
            # start (python -c pass) and its end (the teardown after main returns)
            row = [
                whole[JOBS[0][0]][k] - statistics.median(p["total in process"] for p in phases[k])
                for k in trees
            ]
            print(f"   {'start + teardown':26s} " + " ".join(f"{x:12.3f}" for x in row))
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
