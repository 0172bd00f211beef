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


def test_every_default_job_has_a_priority_along_its_chain(tmp_path):
    """Snakemake starts the ready job of highest priority (it knows no run times): every
    rule of the default target has one (rules/common.smk, PRIORITY), and along the longest
    chain each job outranks the ones it feeds, so the chain starts first."""
    import ast
    import re

    text = (ROOT / "rules" / "common.smk").read_text()
    literal = re.search(r"^PRIORITY = (\{.*?^\})", text, re.S | re.M).group(1)
    prio = {
        k: (v if isinstance(v, tuple) else (v, v)) for k, v in ast.literal_eval(literal).items()
    }
    jobs = planned_jobs(copy_project(tmp_path))
    assert set(jobs) - {"all"} <= set(prio), sorted(set(jobs) - {"all"} - set(prio))
    chain = ["geometry_build", "fem_condense", "fem_sweep_chunk", "fem_gather"]
    chain += ["dynamics_survey", "analysis_frf", "report_summary"]
    ranks = [prio[r][0] for r in chain]
    assert ranks == sorted(ranks, reverse=True) and len(set(ranks)) == len(ranks), ranks
    # the compile starts at once, beside the geometry and FE chain
    assert prio["dynamics_warm"][0] > prio["fem_condense"][0]
