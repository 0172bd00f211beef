"""The unknowns study end to end, at reduced size: `snakemake unknowns` on a coarse FE.

Three unknowns (relief of gear a, mesh damping, accuracy grade), two Morris trajectories
and two held-out runs on one FE body; every job is the real one (gmsh, scikit-fem, the
integrator, harmonic balance, the turn tables of the manufactured pair).
"""

from __future__ import annotations

import json

import numpy as np
import pytest
import yaml

from tests.conftest import ROOT

pytestmark = pytest.mark.slow


def _small_config() -> dict:
    c = yaml.safe_load((ROOT / "config.yaml").read_text())
    keep = ("geometry.gear_a.relief.v_max_um", "dynamics.mesh_damping_ratio",
            "geometry.deviations.accuracy_grade")  # fmt: skip
    c["analysis"]["unknowns"] = [u for u in c["analysis"]["unknowns"] if u["key"] in keep]
    c["analysis"]["uncertainty"].update(
        morris_trajectories=2,
        train_points=0,
        holdout_points=2,
        deviation_realizations=1,
        sobol_samples=64,
        walkers=16,
        steps=200,
        base={
            "fem.positions_per_period": 8,
            "fem.mesh.h_contact_mm": 0.35,
            "fem.mesh.h_coarse_mm": 3.0,
            "dynamics.periodic.resolution_Hz": 200.0,
            "dynamics.periodic.n_harmonics": 30,
            "dynamics.steady.transient_s": 0.2,
        },
    )
    return c


def test_reduced_study_runs_and_separates_the_unknowns_effects(tmp_path):
    from tests.workflow_utils import copy_project, snakemake

    work = copy_project(tmp_path / "proj", _small_config())
    snakemake(work, "--cores", "2", "unknowns", timeout=600)
    out = work / "results" / "unknowns"
    study = json.loads((out / "study.json").read_text())
    assert study["runs"] == {"morris": 8, "train": 0, "holdout": 2}
    # reliefs and grade change only gaps: one FE body serves every point
    assert [p.name for p in (out / "fe").iterdir()] == ["fe-nominal"]
    mu = {(r["output"], r["unknown"]): r["mu_star"] for r in study["morris"]}
    relief, damping, grade = (u["key"] for u in study["unknowns"])
    # static outputs do not see the damping; the ideal pair's outputs do not see the grade
    for name in ("gauge_pp_microstrain", "mode_13_Hz"):
        assert mu[(name, damping)] == 0.0 and mu[(name, relief)] > 0.0
    for name in ("kv_mesh_6533Hz", "gauge_pp_microstrain", "peak_kv"):
        assert mu[(name, grade)] == 0.0
    assert mu[("kv_mesh_dev_6533Hz", grade)] > 0.0
    # the manufactured pair is loaded harder than the ideal one at 6533 Hz
    pts = [json.loads(p.read_text()) for p in out.glob("morris/*/point.json")]
    dev = np.array([p["outputs"]["kv_mesh_dev_6533Hz"] for p in pts])
    ideal = np.array([p["outputs"]["kv_mesh_6533Hz"] for p in pts])
    assert np.median(dev - ideal) > 0.0
    text = (out / "summary.md").read_text()
    assert "## Unknown inputs" in text and "held-out check" in text
