"""The workflow through ``profiles/slurm`` on a real single-node SLURM cluster.

``scripts/slurm-single-node.sh`` (the README's recipe) installs Debian's
``slurm-wlm`` and ``munge`` when missing and starts munged, slurmctld and slurmd
as root in a temporary state directory, without accounting storage. The tiny
workflow then runs with every job submitted by ``sbatch``, and locally (from a copy of
the session's finished tiny workflow); every result table must be identical. The
daemons are stopped by their process ids in the fixture's teardown whatever the outcome
(and by the script's watchdog if this process dies). Skips, saying why, where SLURM
cannot be installed.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from tests.conftest import ROOT
from tests.workflow_utils import (
    SNAKEMAKE,
    cluster_submissions,
    copy_project,
    copy_workflow,
    dag_outputs,
    planned_jobs,
    rule_groups,
    snakemake,
    tiny_config,
)

SCRIPT = ROOT / "scripts" / "slurm-single-node.sh"
# Exit status of the script when SLURM is not installed and cannot be.
CANNOT_INSTALL = 3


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


def _tables(results: Path) -> dict[str, bytes]:
    return {str(p.relative_to(results)): p.read_bytes() for p in sorted(results.rglob("*.csv"))}


@pytest.mark.slow
def test_tiny_workflow_on_slurm_gives_the_local_tables(slurm_conf, tmp_path, monkeypatch, request):
    config = tiny_config()
    # One mesh law: the cluster path does not depend on it, and it halves the job count
    # (35 jobs instead of 58), which keeps this test a few minutes.
    config["dynamics"]["cases"] = ["linear"]
    config["analysis"]["sensitivity"]["cases"] = ["linear"]
    monkeypatch.setenv("SLURM_CONF", str(slurm_conf))
    # A cluster without accounting, where the plugin's default status command
    # (sacct) fails: the profile's squeue must carry the run.
    sacct = subprocess.run(["sacct"], capture_output=True, text=True, timeout=30)
    assert "accounting storage is disabled" in sacct.stdout + sacct.stderr

    remote = copy_project(tmp_path / "slurm", config)
    # the default target and the Poincare study (whose runs and maps travel in groups)
    targets = ("all", "poincare")
    jobs = planned_jobs(remote, *targets)
    # Tiny jobs travel in one batch job with the job they follow (the rules' `group:`):
    # geometry figure with the geometry, gather and gauges with their torque's sweep,
    # each Poincare map with its run.
    submitted = cluster_submissions(remote, *targets)
    grouped = sum(n for rule, n in jobs.items() if rule in rule_groups(remote))
    assert grouped >= 6 and submitted < sum(n for r, n in jobs.items() if r not in targets), jobs
    # The local reference is made while the SLURM run waits between status checks.
    log = tmp_path / "slurm.log"
    with log.open("w") as out:
        slurm_run = subprocess.Popen(
            [
                *SNAKEMAKE,
                "--profile",
                "profiles/slurm",
                # A status check every few seconds instead of the plugin's 40 s: the
                # jobs here take seconds. Everything else is the profile as users get it.
                "--slurm-init-seconds-before-status-checks",
                "3",
                *targets,
            ],
            cwd=remote,
            env=dict(os.environ, PYTHONPATH=str(remote)),
            stdout=out,
            stderr=subprocess.STDOUT,
        )
    try:
        # The local run: a copy of the session's finished tiny workflow (every mesh law)
        # with this config, so only the jobs that read the cases and the Poincare study run.
        local = copy_workflow(request.getfixturevalue("tiny_workflow"), tmp_path / "local")
        (local / "config.yaml").write_text(yaml.safe_dump(config, sort_keys=False))
        snakemake(local, "--cores", "2", *targets, timeout=1500)
        assert slurm_run.wait(timeout=1500) == 0, log.read_text()[-6000:]
    finally:
        if slurm_run.poll() is None:
            slurm_run.kill()
            slurm_run.wait()
    stdout = log.read_text()
    n_sbatch = stdout.count("has been submitted with SLURM jobid")
    assert n_sbatch == submitted, stdout[-4000:]
    assert "group job" in stdout.lower(), stdout[-4000:]
    assert "Slurm accounting storage is disabled" not in stdout

    # the local tables of this config's DAG (the copy also holds the other laws' tables)
    outputs = dag_outputs(local, *targets)
    want = {k: v for k, v in _tables(local / "results").items() if f"results/{k}" in outputs}
    got = _tables(remote / "results")
    assert len(want) >= 20, sorted(want)
    assert sorted(got) == sorted(want)
    differ = [name for name in want if got[name] != want[name]]
    assert not differ, f"tables that differ between the SLURM and the local run: {differ}"
    assert planned_jobs(remote, *targets) == {}, "after the SLURM run nothing is left to do"
