"""Mesh tables from outside the FE stage: the validating reader and a workflow run on one.

The reader (``dynamics.meshtable.read_ltca_table``) must accept the minimal
columns and refuse a broken table with an error naming the file, the column and
the row; the workflow must run the dynamics on the shipped example table
without running the FE stage.
"""

from __future__ import annotations

import csv
import json
from pathlib import Path

import h5py
import numpy as np
import pytest

from dynamics.meshtable import MeshTableError, paper_law, read_ltca_table
from tests.conftest import F0, ROOT
from tests.workflow_utils import copy_project, planned_jobs, snakemake, tiny_config
from tests.workflow_utils import merge as _merge

EXAMPLE = ROOT / "data" / "example_ltca_150Nm_digitized.csv"


def _rows(n: int = 16) -> list[list[str]]:
    rows = [["mesh_phase", "lste_um", "k_tangent_N_per_m"]]
    for i in range(n):
        rows.append([f"{i / n:.6g}", f"{70 + 5 * np.sin(2 * np.pi * i / n):.6g}", "3.2e7"])
    return rows


def _write(path: Path, rows: list[list[str]]) -> Path:
    with path.open("w", newline="") as fh:
        csv.writer(fh, lineterminator="\n").writerows(rows)
    return path


def test_example_table_reads_with_minimal_columns():
    t = read_ltca_table(EXAMPLE)
    assert len(t.phase) == 32 and t.k_tangent_N_per_m is None and t.e0_m is None
    # a secant stiffness from a digitized curve: k_sec lste = M / r_b within the FE's 0.1 %
    assert np.allclose(t.k_secant_N_per_m * t.lste_m, F0, rtol=2e-3)
    law = paper_law(t, F0)
    assert law.excitation(t.phase) == pytest.approx(t.lste_m, rel=1e-9)


def test_closing_row_at_phase_one_is_dropped(tmp_path):
    rows = _rows()
    rows.append(["1", *rows[1][1:]])
    t = read_ltca_table(_write(tmp_path / "closed.csv", rows))
    assert len(t.phase) == 16 and t.phase[-1] < 1


def _edit(kind: str, rows: list[list[str]]) -> list[list[str]]:
    if kind == "gap":
        rows[5][1] = ""
    elif kind == "nan":
        rows[5][1] = "nan"
    elif kind == "text":
        rows[5][2] = "3.2e7 N/m"
    elif kind == "duplicate":
        rows[6][0] = rows[5][0]
    elif kind == "unsorted":
        rows[5][0], rows[6][0] = rows[6][0], rows[5][0]
    elif kind == "zero_k":
        rows[5][2] = "0"
    elif kind == "negative_k":
        rows[5][2] = "-3e7"
    elif kind == "half_period":
        for i, r in enumerate(rows[1:]):
            r[0] = f"{i / 32:.6g}"
    elif kind == "degrees":
        for i, r in enumerate(rows[1:]):
            r[0] = f"{360 * i / 16:.6g}"
    elif kind == "missing_rows":
        del rows[6:9]
    elif kind == "no_stiffness":
        rows = [r[:2] for r in rows]
    elif kind == "open_close":
        rows.append(["1", "99", "3.2e7"])
    return rows


@pytest.mark.parametrize(
    ("kind", "message"),
    [
        ("gap", r"column 'lste_um', data row 5 .*empty cell"),
        ("nan", r"column 'lste_um' has a non-finite value .* data row 5"),
        ("text", r"column 'k_tangent_N_per_m', data row 5: not a number"),
        ("duplicate", r"'mesh_phase': duplicate phase .* data rows 5 and 6"),
        ("unsorted", r"'mesh_phase' not sorted.*row 6"),
        ("zero_k", r"column 'k_tangent_N_per_m' must be > 0, got 0.0 at row 5"),
        ("negative_k", r"column 'k_tangent_N_per_m' must be > 0, got -3.*row 5"),
        ("half_period", r"not one full mesh period"),
        ("degrees", r"mesh_phase must lie in \[0, 1\)"),
        ("missing_rows", r"gap in mesh_phase between .*'mesh_phase', data row 5"),
        ("no_stiffness", r"needs a stiffness column"),
        ("open_close", r"data row 17: phase 1 is phase 0 of the next period"),
    ],
)
def test_broken_table_error_names_file_column_row(tmp_path, kind, message):
    path = _write(tmp_path / f"{kind}.csv", _edit(kind, _rows()))
    with pytest.raises(MeshTableError, match=message) as err:
        read_ltca_table(path)
    assert str(path) in str(err.value)


def test_bad_outside_table_stops_the_config_check(tmp_path):
    from dynamics.checks import check_config
    from pipeline.config import ConfigError

    path = _write(tmp_path / "bad.csv", _edit("zero_k", _rows()))
    with pytest.raises(ConfigError, match=r"dynamics.mesh_tables.ltca = .*bad.csv.*must be > 0"):
        check_config({"mesh_tables": {"ltca": str(path), "force_approach": None}})
    with pytest.raises(ConfigError, match=r"nonlinear mesh model .* needs a force-approach"):
        check_config(
            {
                "mesh_tables": {"ltca": str(EXAMPLE), "force_approach": None},
                "cases": ["linear", "nonlinear"],
                "mesh_model": "linear",
            }
        )


@pytest.mark.slow
def test_workflow_runs_the_dynamics_on_an_outside_table(tmp_path):
    """linear and paper cases on the shipped example: no FE job, the table named in the runs.

    ~1-2 min on 2 cores (geometry, two short surveys, steady runs, two harmonic-balance
    curves on the tiny config).
    """
    rel = "data/example_ltca_150Nm_digitized.csv"
    config = _merge(
        tiny_config(),
        {
            "dynamics": {
                "cases": ["linear", "paper"],
                "mesh_tables": {"ltca": rel, "force_approach": None},
            },
        },
    )
    work = copy_project(tmp_path / "outside", config)
    targets = [
        "results/dynamics/kv_linear.csv",
        "results/dynamics/kv_paper.csv",
        "results/dynamics/steady_6533Hz.json",
        "results/dynamics/steady_paper_6533Hz.json",
        "results/dynamics/steady_paper_140Hz.json",
        "results/dynamics/kv_periodic_paper.csv",
    ]
    jobs = planned_jobs(work, *targets)
    assert not [r for r in jobs if r.startswith("fem_")], jobs
    snakemake(work, "--cores", "2", *targets, timeout=1500)
    with h5py.File(work / "results/dynamics/survey_paper.h5") as h5:
        assert rel in h5.attrs["mesh_law"] and h5.attrs["mesh_model"] == "paper"
        assert h5.attrs["preload"] == "pair"
        # the published pair: part of M through the mesh (k h ~ 4.6: ~0.6 of F0)
        share = h5.attrs["mean_static_mesh_force_N"] / h5.attrs["static_mesh_force_N"]
        assert 0.4 < share < 0.8
    steady = json.loads((work / "results/dynamics/steady_6533Hz.json").read_text())
    assert rel in steady["mesh_law"] and "k_tangent taken as k_secant" in steady["mesh_law"]
    assert np.isfinite(steady["kv"]) and steady["kv"] > 0.5
