"""Benchmark: the CPU time of the K_V band of manufactured gears, this tree against a
baseline commit, each command run in a fresh interpreter as its workflow rules run it.

The band's jobs are the deviation draws (``python -m geometry deviations``), the turn
mesh tables (``python -m fem turn``) and the steady runs over the turn at the endurance
speed and at the quasi-static reference (``python -m dynamics steady-turn``). The
baseline runs one process per realization and stage (and speed), as its rules did; this
tree runs one process per stage for all ``--realizations`` (both speeds in one), as its
batch rules do, and
once more for a single realization, so that the fixed cost of a job (start-up, imports,
the model load and the phases' set-up, the kernels' cache load) and the cost of one more
realization are told apart. From them it prints the CPU time (user + system of the
finished commands) of each stage and of the default workflow's band (20 grade-5
realizations, 5 each of grades 4 and 6, two speeds) under both, and their ratio; then
the largest difference of the turn tables and of K_V between the two trees.

Both trees run alternately in ``--repeats`` rounds (medians). The baseline is exported
with ``git archive``; the numba cache of this tree is copied into it (the kernels are the
same files), so neither compiles. Inputs: ``--pair`` and ``--model`` of a finished
default run (``results/geometry/pair.json``, ``results/fem/compliance.npz``).

    .venv/bin/python benchmarks/band_cpu.py [--baseline 7b15490] [--realizations 5]
"""

from __future__ import annotations

import argparse
import filecmp
import json
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from formats import table  # noqa: E402
from tests.workflow_utils import copy_numba_cache  # noqa: E402

#: realizations of the default workflow's band: (set, realizations)
DEFAULT_SETS = (("grade5", 20), ("grade4", 5), ("grade6", 5))
#: jobs per stage of this tree's rules in the default workflow (two batches for grade 5)
DEFAULT_JOBS = 4
SPEEDS_HZ = (6533.0, 140.0)


def export(commit: str) -> Path:
    """``commit``'s tree in a scratch folder, with this tree's numba cache."""
    base = Path(tempfile.mkdtemp(prefix="gear-rig-band-base-"))
    archive = subprocess.run(
        ["git", "archive", commit], cwd=ROOT, check=True, capture_output=True
    ).stdout
    subprocess.run(["tar", "-x", "-C", str(base)], input=archive, check=True)
    for f in base.rglob("*.py"):
        mine = ROOT / f.relative_to(base)
        if mine.is_file() and filecmp.cmp(f, mine, shallow=False):
            st = mine.stat()
            os.utime(f, ns=(st.st_atime_ns, st.st_mtime_ns))  # numba keys its cache on it
    copy_numba_cache(base)
    return base


def section(root: Path, name: str) -> str:
    """The ``name`` section of ``root``'s config.yaml, completed from its own schema, as JSON."""
    code = (
        "import json, yaml; from pipeline.params import full_section; "
        f"c = yaml.safe_load(open('config.yaml'))[{name!r}]; "
        f"print(json.dumps(full_section({name!r}, c)))"
    )
    return subprocess.run(
        [sys.executable, "-c", code], cwd=root, check=True, capture_output=True, text=True
    ).stdout.strip()


def cpu_of(commands: list[list[str]], cwd: Path) -> float:
    """User + system seconds of ``commands`` run one after the other in ``cwd``."""
    env = dict(os.environ, OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1", PYTHONPATH=str(cwd))
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    for cmd in commands:
        r = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True)
        if r.returncode:
            raise SystemExit(f"{' '.join(cmd[:4])} ... failed in {cwd}:\n{r.stderr[-3000:]}")
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def stage_commands(root, out, ks, pair, model, batch):
    """``{stage: [command, ...]}`` for realizations ``ks`` of grade 5; ``batch``: one process
    per stage (this tree's rules), else one per realization (the baseline's)."""
    py = [sys.executable, "-m"]
    geo, fem, dyn = (section(root, s) for s in ("geometry", "fem", "dynamics"))
    dev = [str(out / f"grade5_r{k}.csv") for k in ks]
    tab = [str(out / f"ltca_150Nm_r{k}.csv") for k in ks]
    groups = [list(range(len(ks)))] if batch else [[i] for i in range(len(ks))]
    cmds: dict[str, list[list[str]]] = {"deviations": [], "turn tables": [], "steady runs": []}
    rig = str(root / "data" / "rig_table4.yaml")
    for g in groups:
        cmds["deviations"].append(
            [*py, "geometry", "deviations", "--params", geo, "--pair", pair, "--devset", "grade5"]
            + ["--realization", *[str(ks[i]) for i in g], "--out", *[dev[i] for i in g]]
        )
        cmds["turn tables"].append(
            [*py, "fem", "turn", "--params", fem, "--pair", pair, "--model", model]
            + ["--torque", "150", "--deviations", *[dev[i] for i in g], "--out"]
            + [tab[i] for i in g]
        )
        # this tree: both speeds in the batch's process; the baseline: a process per run
        for speeds in [SPEEDS_HZ] if batch else [(f,) for f in SPEEDS_HZ]:
            js = [str(out / f"steady_{f:g}Hz_r{ks[i]}.json") for f in speeds for i in g]
            cmds["steady runs"].append(
                [*py, "dynamics", "steady-turn", "--params", dyn, "--turn-table"]
                + [tab[i] for i in g]
                + ["--geometry", pair, "--rig", rig, "--no-progress", "--frequency-Hz"]
                + [f"{f:g}" for f in speeds]
                + ["--out-json", *js, "--out-h5", *[j[:-5] + ".h5" for j in js]]
            )
    return cmds


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline", default="7b15490", help="commit to compare with")
    ap.add_argument("--realizations", type=int, default=5)
    ap.add_argument("--repeats", type=int, default=1)
    ap.add_argument("--pair", default=str(ROOT / "results/geometry/pair.json"))
    ap.add_argument("--model", default=str(ROOT / "results/fem/compliance.npz"))
    a = ap.parse_args()
    base = export(a.baseline)
    work = Path(tempfile.mkdtemp(prefix="gear-rig-band-"))
    ks = list(range(1, a.realizations + 1))
    found: dict[str, dict[str, list[float]]] = {"baseline": {}, "batch": {}, "single": {}}
    try:
        for _ in range(a.repeats):
            for label, root, kk, batch in (
                ("baseline", base, ks, False),
                ("batch", ROOT, ks, True),
                ("single", ROOT, ks[:1], True),
            ):
                out = work / label
                shutil.rmtree(out, ignore_errors=True)
                out.mkdir(parents=True)
                for stage, cmds in stage_commands(root, out, kk, a.pair, a.model, batch).items():
                    found[label].setdefault(stage, []).append(cpu_of(cmds, root))
        med = {k: {s: statistics.median(v) for s, v in d.items()} for k, d in found.items()}
        n = a.realizations
        total_runs = sum(r for _, r in DEFAULT_SETS)
        print(f"CPU s (user + system), medians of {a.repeats}; {n} grade-5 realizations")
        print(
            f"{'stage':18s} {'baseline':>10s} {'this tree':>10s} {'ratio':>6s}"
            "   per job + per realization"
        )
        tot_old = tot_new = 0.0
        for stage in med["baseline"]:
            old, new, one = med["baseline"][stage], med["batch"][stage], med["single"][stage]
            per = (new - one) / max(n - 1, 1)  # one more realization in a batch
            fixed = one - per
            d_old = old / n * total_runs  # the baseline's jobs are one realization each
            d_new = DEFAULT_JOBS * fixed + total_runs * per
            tot_old += d_old
            tot_new += d_new
            print(
                f"{stage:18s} {old:10.2f} {new:10.2f} {new / old:6.2f}   "
                f"{fixed:.2f} s + {per:.3f} s; default band: {d_old:6.1f} -> {d_new:5.1f} s"
            )
        print(
            f"default workflow's band ({total_runs} realizations, two speeds; baseline one job"
            f" per realization and stage, this tree {DEFAULT_JOBS} per stage): "
            f"{tot_old:.1f} s -> {tot_new:.1f} s of CPU ({tot_new / tot_old:.2f}x)"
        )
        worst = 0.0
        for k in ks:
            t_old = table.read(work / "baseline" / f"ltca_150Nm_r{k}.csv")
            t_new = table.read(work / "batch" / f"ltca_150Nm_r{k}.csv")
            for c in t_old:
                d = np.abs(np.asarray(t_old[c], float) - np.asarray(t_new[c], float))
                worst = max(worst, float(np.max(d / np.maximum(np.abs(t_old[c]), 1e-300))))
        print(f"turn tables, largest relative difference of any value: {worst:.1e}")
        for f in SPEEDS_HZ:
            kv = [
                [json.loads((work / d / f"steady_{f:g}Hz_r{k}.json").read_text())["kv"] for k in ks]
                for d in ("baseline", "batch")
            ]
            dk = np.abs(np.subtract(*kv))
            print(
                f"K_V at {f:g} Hz: baseline {np.median(kv[0]):.4f}, this tree "
                f"{np.median(kv[1]):.4f} (median of {n}); largest change of a realization "
                f"{dk.max():.4f}"
            )
    finally:
        shutil.rmtree(base, ignore_errors=True)
        shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
