"""The Snakemake workflow: DAG on the default config, bad config stops it early."""

from __future__ import annotations

import time

import yaml

from tests.conftest import ROOT
from tests.workflow_utils import copy_project, planned_jobs, snakemake


def test_dry_run_default_config(tmp_path):
    work = copy_project(tmp_path)
    jobs = planned_jobs(work)
    assert jobs.get("all") == 1
    assert len(jobs) > 3, jobs


def test_bad_config_value_stops_before_any_job(tmp_path):
    config = yaml.safe_load((ROOT / "config.yaml").read_text())
    config["geometry"]["module_mm"] = -2.54
    work = copy_project(tmp_path, config)
    start = time.perf_counter()
    proc = snakemake(work, "--cores", "1", check=False)
    assert proc.returncode != 0
    assert "geometry.module_mm" in proc.stdout and "-2.54" in proc.stdout
    assert time.perf_counter() - start < 60
    assert not (work / "results").exists()


def test_typo_in_key_is_named(tmp_path):
    config = yaml.safe_load((ROOT / "config.yaml").read_text())
    config["geometry"]["modul_mm"] = 2.54
    work = copy_project(tmp_path, config)
    proc = snakemake(work, "--cores", "1", "-n", check=False)
    assert proc.returncode != 0
    assert "geometry.modul_mm" in proc.stdout
