"""Jobs submitted as separate, detached processes (Snakemake's generic cluster executor)."""

from __future__ import annotations

import json

import pytest
import yaml

from tests.conftest import ROOT
from tests.workflow_utils import copy_project, snakemake


@pytest.mark.slow
def test_generic_cluster_executor_runs_jobs_as_separate_processes(tmp_path):
    config = yaml.safe_load((ROOT / "config.yaml").read_text())
    # Modal without the FE tables keeps this test to the cheap stages.
    config["dynamics"]["modal"]["use_fe_tables"] = False
    work = copy_project(tmp_path, config)
    targets = ["results/geometry/pair.json", "results/dynamics/modal.csv"]
    # A status check every second instead of every 10 s: the two jobs take seconds.
    checks = ("--seconds-between-status-checks", "1")
    proc = snakemake(work, "--profile", "profiles/cluster-generic", *checks, *targets, timeout=900)
    assert proc.stdout.count("with external jobid") >= 2, proc.stdout[-3000:]
    pair = json.loads((work / targets[0]).read_text())
    assert pair["base_radius_mm"] == pytest.approx(64.4566, abs=1e-3)
    assert (work / targets[1]).stat().st_size > 0
