"""End to end: the whole workflow on a tiny config, what reruns after a change, the report.

These run Snakemake on a scratch copy of the project (slow; they run in CI). The finished
tiny workflow is the session's shared one (``tiny_workflow``, tests/conftest.py): the tests
that only read it use it as it is, those that change it a copy of it. The reduced
reproduction (tests/test_e2e_reproduction.py) and the kill-and-recover test
(tests/test_e2e_recovery.py) start from it too, in files of their own so that the two
pytest workers can share the end-to-end tests.
"""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from tests.workflow_utils import (
    copy_workflow,
    planned_jobs,
    snakemake,
    tiny_config,  # noqa: F401
)
from tests.workflow_utils import merge as _merge  # noqa: F401 (imported from here elsewhere)


def _with(work: Path, key: str, value) -> None:
    config = yaml.safe_load((work / "config.yaml").read_text())
    node = config
    *parents, leaf = key.split(".")
    for p in parents:
        node = node.setdefault(p, {})
    node[leaf] = value
    (work / "config.yaml").write_text(yaml.safe_dump(config, sort_keys=False))


@pytest.mark.slow
def test_tiny_workflow_writes_every_stage(tiny_workflow):
    for rel in (
        "results/geometry/pair.json",
        "results/fem/summary.json",
        "results/dynamics/modal.csv",
        "results/dynamics/kv_linear.csv",
        "results/summary.md",
    ):
        assert (tiny_workflow / rel).stat().st_size > 0, rel
    assert planned_jobs(tiny_workflow) == {}, "a second run must have nothing to do"


@pytest.mark.slow
def test_tiny_workflow_writes_the_kv_band_of_the_deviations(tiny_workflow):
    """The default deviations (ISO grade 5, the tiny workflow's 2 realizations): the band,
    the order spectrum and the band figure, and the summary's lines at 6533 Hz."""
    from formats.table import read
    from report.band import STEADY_COLUMNS

    band = read(tiny_workflow / "results/analysis/band/grade5/kv_band_steady.csv", STEADY_COLUMNS)
    assert list(band["realizations"]) == [2.0]
    assert band["kv_min"][0] <= band["kv_median"][0] <= band["kv_max"][0]
    assert 0.5 < band["kv_gauge_median"][0] < 2.0
    for rel in ("orders_6533Hz.png", "orders_6533Hz.csv", "../kv_band.png"):
        assert (tiny_workflow / "results/analysis/band/grade5" / rel).stat().st_size > 0, rel
    summary = (tiny_workflow / "results/summary.md").read_text()
    assert "K_V of manufactured gears" in summary and "| grade5 | 6533 | 2 |" in summary


@pytest.mark.slow
def test_geometry_change_reruns_geometry_and_everything_downstream(tiny_workflow, tmp_path):
    work = copy_workflow(tiny_workflow, tmp_path / "work")
    _with(work, "geometry.gear_a.relief.v_max_um", 25.0)
    jobs = planned_jobs(work)
    for rule in (
        "geometry_build",
        "fem_condense",
        "fem_gather",
        "dynamics_survey",
        "report_summary",
    ):
        assert rule in jobs, (rule, jobs)


@pytest.mark.slow
def test_figure_only_change_reruns_only_the_figure(tiny_workflow, tmp_path):
    work = copy_workflow(tiny_workflow, tmp_path / "work")
    _with(work, "geometry.figure.relief_magnification", 7.0)
    assert set(planned_jobs(work)) == {"geometry_figure", "all"}


@pytest.mark.slow
def test_mesh_damping_change_reruns_only_dynamics_and_report(tiny_workflow, tmp_path):
    work = copy_workflow(tiny_workflow, tmp_path / "work")
    _with(work, "dynamics.mesh_damping_ratio", 0.04)
    jobs = planned_jobs(work)
    assert jobs, "a damping change must rerun the dynamics"
    stages = {rule.split("_")[0] for rule in jobs} - {"all"}
    assert stages <= {"dynamics", "analysis", "report"}, jobs
    assert "dynamics_survey" in jobs


@pytest.mark.slow
def test_html_report(tiny_workflow, tmp_path):
    work = copy_workflow(tiny_workflow, tmp_path / "work")
    snakemake(work, "--cores", "1", "--report", "results/report.html", timeout=600)
    html = (work / "results" / "report.html").read_text(errors="replace")
    assert "FE contact" in html and "Rig dynamics" in html
