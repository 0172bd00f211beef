"""The workflow through ``profiles/slurm`` on a real single-node SLURM cluster.

``scripts/slurm-single-node.sh`` (the README's recipe) installs Debian's
``slurm-wlm`` and ``munge`` when missing and starts munged, slurmctld and slurmd
as root in a temporary state directory, without accounting storage. A copy of the
session's finished tiny workflow (``tiny_workflow``) loses the outputs of a slice of
its jobs: two group jobs (the geometry figure, alone in its group; a Poincare run with
its map) and, outside any group, the Campbell crossings and the summary that reads
them, so that one submitted job waits for another.
Only that slice runs, every job submitted by ``sbatch``; each file it writes must be
byte-identical to the local run's. The daemons are stopped by their process ids in the
fixture's teardown whatever the outcome (and by the script's watchdog if this process
dies). Skips, saying why, where SLURM cannot be installed.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest

from tests.conftest import ROOT
from tests.workflow_utils import (
    SNAKEMAKE,
    TINY_POINCARE_MAP,
    copy_workflow,
    job_stats,
    planned_jobs,
)

SCRIPT = ROOT / "scripts" / "slurm-single-node.sh"
# Exit status of the script when SLURM is not installed and cannot be.
CANNOT_INSTALL = 3

_POINCARE_RUN = TINY_POINCARE_MAP.replace("/poincare_", "/steady_").removesuffix(".png")
#: The slice the cluster reruns: each rule, and the outputs of its job that are deleted.
SLICE = {
    "geometry_figure": ["results/geometry/tooth_pair.png"],
    "analysis_poincare_run": [f"{_POINCARE_RUN}.h5", f"{_POINCARE_RUN}.json"],
    "analysis_poincare_map": [
        TINY_POINCARE_MAP.removesuffix(".png") + ext for ext in (".png", ".csv", ".json")
    ],
    "dynamics_campbell": [
        "results/dynamics/campbell_crossings.csv",
        "results/dynamics/modal_campbell.png",
    ],
}
#: What then runs: the slice, and the summary, which reads the Campbell crossings.
PLANNED = {rule: 1 for rule in SLICE} | {"report_summary": 1, "all": 1}
#: Batch jobs: the geometry group, the Poincare group (run and map in one), the
#: crossings, then the summary (the target rule `all` runs locally).
SUBMITTED = 4
TARGETS = ("all", TINY_POINCARE_MAP)


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    # A zombie is dead for our purpose (its parent has not reaped it yet).
    stat = Path(f"/proc/{pid}/stat")
    return not (stat.exists() and stat.read_text().rsplit(")", 1)[1].split()[0] == "Z")


@pytest.fixture(scope="module")
def slurm_conf(tmp_path_factory) -> Path:
    """``slurm.conf`` of a running single-node cluster; stopped after the module."""
    if not sys.platform.startswith("linux"):
        pytest.skip("a single-node SLURM needs Linux")
    if os.geteuid() != 0:
        pytest.skip("a single-node SLURM needs root (slurmd starts jobs as any user)")
    state = tmp_path_factory.mktemp("slurm")
    env = dict(
        os.environ,
        # The script's watchdog stops the cluster if this process dies, and in any
        # case after 40 min.
        SLURM_SINGLE_NODE_OWNER_PID=str(os.getpid()),
        SLURM_SINGLE_NODE_MAX_S="2400",
    )
    pids: list[int] = []
    try:
        start = subprocess.run(
            [str(SCRIPT), "start", str(state)],
            env=env,
            capture_output=True,
            text=True,
            timeout=1800,  # apt-get update + install, then at most 60 s for the node
        )
        if start.returncode == CANNOT_INSTALL:
            pytest.skip(start.stderr.strip().splitlines()[-1])
        assert start.returncode == 0, start.stderr[-4000:]
        pids = [int(line.split()[1]) for line in (state / "pids").read_text().splitlines()]
        yield state / "slurm.conf"
    finally:
        subprocess.run([str(SCRIPT), "stop", str(state)], timeout=180, check=False)
        left = [pid for pid in pids if _alive(pid)]
        assert not left, f"daemons still running after stop: {left}"


def _results(work: Path) -> dict[str, int]:
    """Modification time of every result file (logs left out)."""
    out = {}
    for p in sorted((work / "results").rglob("*")):
        rel = p.relative_to(work).as_posix()
        if p.is_file() and not rel.startswith("results/logs/"):
            out[rel] = p.stat().st_mtime_ns
    return out


def _content(path: Path):
    """What a result holds: the bytes of a table, figure or text; a JSON's or an HDF5
    file's values without the run's wall time (``wall_s``, the only field that differs
    between two runs of the same job)."""
    if path.suffix == ".json":
        data = json.loads(path.read_text())
        data.pop("wall_s", None)
        return data
    if path.suffix == ".h5":
        with h5py.File(path) as h5:
            attrs = {k: np.asarray(v).tolist() for k, v in h5.attrs.items() if k != "wall_s"}
            return attrs, {k: h5[k][()].tobytes() for k in sorted(h5)}
    return path.read_bytes()


@pytest.mark.slow
def test_slice_of_the_tiny_workflow_on_slurm_gives_the_local_files(
    slurm_conf, tiny_workflow, tmp_path, monkeypatch
):
    monkeypatch.setenv("SLURM_CONF", str(slurm_conf))
    # A cluster without accounting, where the plugin's default status command
    # (sacct) fails: the profile's squeue must carry the run.
    sacct = subprocess.run(["sacct"], capture_output=True, text=True, timeout=30)
    assert "accounting storage is disabled" in sacct.stdout + sacct.stderr

    local = _results(tiny_workflow)
    remote = copy_workflow(tiny_workflow, tmp_path / "slurm")
    deleted = [f for files in SLICE.values() for f in files]
    assert set(deleted) <= set(local), sorted(set(deleted) - set(local))
    for rel in deleted:
        (remote / rel).unlink()

    log = tmp_path / "slurm.log"
    with log.open("w") as out:
        proc = subprocess.run(
            [
                *SNAKEMAKE,
                "--profile",
                "profiles/slurm",
                # The first status check after 1 s instead of the plugin's 40 s: the
                # jobs here take seconds. Everything else is the profile as users get it.
                "--slurm-init-seconds-before-status-checks",
                "1",
                *TARGETS,
            ],
            cwd=remote,
            env=dict(os.environ, PYTHONPATH=str(remote)),
            stdout=out,
            stderr=subprocess.STDOUT,
            timeout=900,
        )
    stdout = log.read_text()
    assert proc.returncode == 0, stdout[-6000:]
    assert job_stats(stdout) == PLANNED, stdout[-4000:]
    assert stdout.count("has been submitted with SLURM jobid") == SUBMITTED, stdout[-4000:]
    assert stdout.lower().count("group job") >= 2, stdout[-4000:]
    assert "Slurm accounting storage is disabled" not in stdout

    got = _results(remote)
    assert sorted(got) == sorted(local)
    rewritten = sorted(rel for rel in got if got[rel] != local[rel])
    # every deleted file written again by the cluster, and the summary it feeds
    assert set(deleted) | {"results/summary.md"} <= set(rewritten), rewritten
    differ = [r for r in rewritten if _content(remote / r) != _content(tiny_workflow / r)]
    assert not differ, f"files that differ between the SLURM and the local run: {differ}"
    assert planned_jobs(remote, *TARGETS) == {}, "after the SLURM run nothing is left to do"
