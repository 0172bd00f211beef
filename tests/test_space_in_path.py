"""The workflow runs from a folder whose path has a space (every shell path is quoted)."""

from __future__ import annotations

from tests.workflow_utils import copy_project, planned_jobs, snakemake


def test_jobs_run_in_a_folder_named_with_a_space(tmp_path):
    work = copy_project(tmp_path / "my rig")
    # the whole default DAG resolves there
    assert planned_jobs(work).get("all") == 1
    # and real jobs of three stages run: geometry, its figure, the rig's modal FRF
    targets = ["results/geometry/tooth_pair.png", "results/dynamics/modal_frf.png"]
    snakemake(work, "--cores", "2", *targets, timeout=1500)
    for target in targets:
        assert (work / target).stat().st_size > 0, target
