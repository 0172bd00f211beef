"""Run the project's Snakemake workflow in a scratch copy of the repository."""

from __future__ import annotations

import contextlib
import copy
import fcntl
import json
import os
import re
import shutil
import subprocess
import sys
from collections.abc import Callable, Iterator
from pathlib import Path

import yaml

from tests.conftest import ROOT

SNAKEMAKE = [sys.executable, "-m", "snakemake"]


def merge(base: dict, over: dict) -> dict:
    """``base`` with the nested mapping ``over`` laid over it (a new dict)."""
    out = copy.deepcopy(base)
    for k, v in over.items():
        out[k] = merge(out.get(k, {}), v) if isinstance(v, dict) else v
    return out


#: The one Poincare map (run and map, a group job) the shared tiny workflow makes beside its
#: default target: the SLURM test reruns it on the cluster, the rerun matrix's studies reuse it.
TINY_POINCARE_MAP = "results/analysis/poincare/poincare_6533Hz_zeta0.05_x0um.png"


def tiny_config() -> dict:
    """config.yaml with tests/data/tiny_overrides.yaml over it: the whole workflow in minutes."""
    base = yaml.safe_load((ROOT / "config.yaml").read_text())
    over = yaml.safe_load((ROOT / "tests" / "data" / "tiny_overrides.yaml").read_text())
    return merge(base, over)


def project_files() -> list[str]:
    """Files git would commit (tracked plus untracked, not ignored)."""
    out = subprocess.run(
        ["git", "ls-files", "--cached", "--others", "--exclude-standard"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=True,
    ).stdout.split()
    return [f for f in out if (ROOT / f).is_file() and not f.startswith(("tests/", "results/"))]


def copy_project(dest: Path, config: dict | None = None) -> Path:
    """Copy the workflow into ``dest``; optionally replace config.yaml with ``config``."""
    for rel in project_files():
        target = dest / rel
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(ROOT / rel, target)
    if config is not None:
        (dest / "config.yaml").write_text(yaml.safe_dump(config, sort_keys=False))
    copy_numba_cache(dest)
    copy_bytecode(dest)
    return dest


def copy_numba_cache(dest: Path) -> None:
    """Copy the integrator kernels' numba cache (``make setup`` writes it) into ``dest``.

    copy_project keeps the sources' modification times, so numba accepts the copied index,
    and the source hash beside it keeps dynamics/integrator.py from discarding it; without
    it every scratch workflow compiles the kernels again (~50 s of CPU). A missing or
    stale cache only makes the jobs compile, with the same numbers.
    """
    cache = ROOT / "dynamics" / "__pycache__"
    if not cache.is_dir():
        return
    target = dest / "dynamics" / "__pycache__"
    target.mkdir(parents=True, exist_ok=True)
    for f in cache.iterdir():
        if f.suffix in (".nbi", ".nbc") or f.name == "numba_kernels.sha1":
            shutil.copy2(f, target / f.name)


def copy_bytecode(dest: Path) -> None:
    """Copy the project's module bytecode (``pipeline/bytecode.py``) into ``dest``.

    Python accepts a copied ``.pyc`` because copy_project keeps the sources' sizes and
    modification times, which is what it checks; otherwise the scratch workflow's
    Snakefile compiles them once (0.3 s).
    """
    from pipeline.params import PACKAGES

    for name in PACKAGES:
        for cache in (ROOT / name).glob("**/__pycache__"):
            if not (dest / cache.parent.relative_to(ROOT)).is_dir():
                continue  # a folder the copy does not hold
            target = dest / cache.relative_to(ROOT)
            target.mkdir(exist_ok=True)
            for f in cache.glob("*.pyc"):
                shutil.copy2(f, target / f.name)


def copy_workflow(src: Path, dest: Path) -> Path:
    """A private copy of a scratch project: results, Snakemake's metadata, numba cache.

    ``cp -a`` keeps the modification times, so the copy is as finished as ``src`` (nothing
    to rerun) and a test may change it without touching ``src``.
    """
    dest.parent.mkdir(parents=True, exist_ok=True)
    subprocess.run(["cp", "-a", str(src), str(dest)], check=True)
    return dest


@contextlib.contextmanager
def _file_lock(path: Path) -> Iterator[None]:
    with open(path, "a") as fh:
        fcntl.flock(fh, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(fh, fcntl.LOCK_UN)


def _tree_state(work: Path) -> dict[str, list[int]]:
    """Size and modification time of config.yaml and of every file under results/."""
    files = [work / "config.yaml", *sorted((work / "results").rglob("*"))]
    return {
        str(f.relative_to(work)): [f.stat().st_size, f.stat().st_mtime_ns]
        for f in files
        if f.is_file()
    }


def shared_workflow(root: Path, name: str, build: Callable[[Path], None]) -> Path:
    """``root/name``, built once by ``build(root/name)`` for all the workers of a session.

    ``root`` is a folder every pytest-xdist worker of the session sees (the session's
    base temporary folder): the first worker that asks builds the project under a file
    lock, the others wait for it and then use the same folder. A build that failed is
    not tried again by the next worker: it fails at once with the first one's error.
    The project is read only for its users (copy it with :func:`copy_workflow` to change
    it): :func:`check_unchanged` checks that none of them wrote into it.
    """
    work, state, failed = root / name, root / f"{name}.state.json", root / f"{name}.failed"
    with _file_lock(root / f"{name}.lock"):
        if failed.exists():
            raise AssertionError(
                f"the shared {name} workflow failed to build:\n{failed.read_text()}"
            )
        if not state.exists():
            shutil.rmtree(work, ignore_errors=True)
            try:
                build(work)
            except BaseException as exc:
                failed.write_text(f"{type(exc).__name__}: {exc}"[-6000:])
                raise
            state.write_text(json.dumps(_tree_state(work)))
    return work


def check_unchanged(work: Path) -> None:
    """Fail if a user of the shared project ``work`` changed its config or its results."""
    before = json.loads((work.parent / f"{work.name}.state.json").read_text())
    now = _tree_state(work)
    changed = sorted(k for k in before.keys() | now.keys() if before.get(k) != now.get(k))
    assert not changed, f"a test wrote into the shared workflow {work}: {changed[:10]}"


def snakemake(workdir: Path, *args: str, timeout: float = 1200, check: bool = True):
    """Run Snakemake in ``workdir``; return the completed process (stdout+stderr merged)."""
    env = dict(os.environ, PYTHONPATH=str(workdir))
    proc = subprocess.run(
        [*SNAKEMAKE, *args],
        cwd=workdir,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        timeout=timeout,
    )
    if check and proc.returncode != 0:
        raise AssertionError(f"snakemake {' '.join(args)} failed:\n{proc.stdout[-6000:]}")
    return proc


def planned_jobs(workdir: Path, *targets: str) -> dict[str, int]:
    """Rules (and job counts) that a dry run of ``targets`` would execute."""
    return job_stats(snakemake(workdir, "-n", "--cores", "2", *targets).stdout)


def job_stats(out: str) -> dict[str, int]:
    """Rules and job counts of the first "Job stats" table in Snakemake's output ``out``."""
    jobs: dict[str, int] = {}
    if "Job stats:" not in out:
        return jobs
    table = out.split("Job stats:", 1)[1].splitlines()
    for line in table[3:]:
        parts = line.split()
        if not parts or parts[0] == "total":
            break
        jobs[parts[0]] = int(parts[1])
    return jobs


def dag_outputs(workdir: Path, *targets: str) -> set[str]:
    """Output files of every job in the DAG of ``targets`` (``snakemake --summary``)."""
    out = snakemake(workdir, "--summary", "--cores", "1", *targets).stdout
    lines = out.split("output_file\t", 1)[1].splitlines()[1:]
    return {line.split("\t", 1)[0] for line in lines if "\t" in line}


def prune_to_dag(workdir: Path, *targets: str) -> int:
    """Delete the files under results/ that no job in the DAG of ``targets`` writes.

    A copy of a finished workflow given another config keeps the other config's results
    (a mesh law no longer in ``dynamics.cases``); pruned, it is what a fresh run of the new
    config leaves, so adding that law back plans its jobs again. Logs are kept. Returns the
    number of files deleted.
    """
    keep = {Path(f) for f in dag_outputs(workdir, *targets)}
    n = 0
    for f in sorted((workdir / "results").rglob("*")):
        rel = f.relative_to(workdir)
        if f.is_file() and rel.parts[1] != "logs" and not ({rel, *rel.parents} & keep):
            f.unlink()
            n += 1
    return n


def rule_groups(root: Path = ROOT) -> dict[str, str]:
    """``{rule: group}`` of the rules with a ``group:`` directive in ``rules/*.smk``."""
    found: dict[str, str] = {}
    for smk in sorted((root / "rules").glob("*.smk")):
        rule = None
        lines = smk.read_text().splitlines()
        for i, line in enumerate(lines):
            if line.startswith("rule "):
                rule = line.split()[1].rstrip(":")
            elif line.strip() == "group:" and rule is not None:
                found[rule] = lines[i + 1].strip().strip("\"'")
    return found


#: The Snakefile's target rules (run locally, never submitted).
TARGET_RULES = ("all", "sensitivity", "poincare", "studies")


def cluster_submissions(workdir: Path, *targets: str) -> int:
    """Batch jobs a cluster run of the whole workflow submits, from ``snakemake --dag``.

    Each job outside a group is one submission; jobs of one group that are connected
    through jobs of that group are one group job (Snakemake's default of one connected
    component per group job). The target rules (``all``, the studies') are not submitted.
    """
    dot = snakemake(workdir, "--dag", "dot", *targets).stdout
    rule_of = {
        int(m.group(1)): m.group(2)
        for m in re.finditer(r'^\s*(\d+)\[label = "([a-z_0-9]+)', dot, re.M)
    }
    groups = rule_groups(workdir)
    parent = {j: j for j in rule_of}

    def find(j: int) -> int:
        while parent[j] != j:
            parent[j] = parent[parent[j]]
            j = parent[j]
        return j

    for a, b in re.findall(r"^\s*(\d+) -> (\d+)", dot, re.M):
        ra, rb = rule_of[int(a)], rule_of[int(b)]
        if ra in groups and groups.get(rb) == groups[ra]:
            parent[find(int(a))] = find(int(b))
    return len({find(j) for j, rule in rule_of.items() if rule not in TARGET_RULES})


def write_fitted_rig(work: Path, geometry: dict, dest: str) -> str:
    """Write ``dest`` (relative to ``work``): the rig file with the test gears of ``geometry``.

    The rig file's test gears must be the geometry's pair (dynamics.rig.check_test_gears).
    Elements 11 and 12 get the pair's base radii, the slave pinion 17 the radius that
    closes the loop, ``(r3/r4)(r5/r6)(r11/r12)(r17/r3) = 1``, and each of the three the
    inertia of the same steel disk width (inertia ~ r^4). Returns ``dest``.
    """
    from geometry.gear import build_pair, strip_figure
    from pipeline import config as cfg

    geo = cfg.validate({"geometry": copy.deepcopy(geometry)}, run_stage_checks=False)
    pair = build_pair(strip_figure(geo["geometry"]))
    data = yaml.safe_load((work / "data" / "rig_table4.yaml").read_text())
    radius = {e["id"]: e.get("base_radius_mm") for e in data["elements"]}
    new = dict(radius)
    new[11], new[12] = pair.a.base_radius_m * 1e3, pair.b.base_radius_m * 1e3
    new[17] = radius[4] * radius[6] * new[12] / (radius[5] * new[11])
    for e in data["elements"]:
        if e["id"] in (11, 12, 17):
            e["inertia"] = e["inertia"] * (new[e["id"]] / radius[e["id"]]) ** 4
            e["base_radius_mm"] = new[e["id"]]
    (work / dest).write_text(yaml.safe_dump(data, sort_keys=False))
    return dest
