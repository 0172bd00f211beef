"""The reduced reproduction through Snakemake on a finished tiny default workflow.

Called by tests/test_e2e_reproduction.py on a copy of the session's finished tiny
project: the reproduction config writes every row of its table into its own folder, and
the default workflow's files are byte-identical before and after. Only the reproduction
table's jobs run (its target, ``results/paper/reproduction.csv``, 25 jobs): the paper
config's other outputs (figures, its summary) come from the default target's rules,
which the tiny workflow runs.
"""

from __future__ import annotations

import csv
import hashlib
import subprocess
from pathlib import Path

import yaml

from report.reproduction import row_specs
from tests.workflow_utils import planned_jobs, snakemake

PAPER = "results/paper"
REDUCED = (Path(__file__).parent / "data" / "paper_tiny_overrides.yaml").resolve()


def _digests(results: Path) -> dict[str, str]:
    """SHA-256 of every file of the default results, the reproduction's folder left out."""
    out = {}
    for p in sorted(results.rglob("*")):
        rel = p.relative_to(results).as_posix()
        if p.is_file() and not (rel == "paper" or rel.startswith("paper/")):
            out[rel] = hashlib.sha256(p.read_bytes()).hexdigest()
    return out


def run_and_check(built: Path, dest: Path) -> None:
    """Copy ``built``, run the reduced reproduction there, check the table and the default."""
    subprocess.run(["cp", "-a", str(built), str(dest)], check=True)
    before = _digests(dest / "results")
    snakemake(
        dest,
        "--cores",
        "2",
        "--configfile",
        "configs/paper.yaml",
        str(REDUCED),
        "--",
        f"{PAPER}/reproduction.csv",
        timeout=1500,
    )
    rows = list(csv.DictReader((dest / PAPER / "reproduction.csv").open()))
    keys = [r["key"] for r in rows]
    # every row of the table, each with the published model's value
    assert len(keys) > 20 and len(set(keys)) == len(keys)
    assert all(r["published_model"] != "-" for r in rows), [
        r["key"] for r in rows if r["published_model"] == "-"
    ]
    by = {r["key"]: r for r in rows}
    # the published column only from data/published_results.yaml: filled where it holds one
    assert by["k_mesh"]["published"].startswith("30.8")
    assert by["endurance_paper"]["published"].startswith("1.36")
    assert by["peak_paper"]["published"] == "-"
    # the default model's column from the tiny default workflow's own files
    assert by["k_mesh"]["default_model"] != "-" and by["endurance_project"]["default_model"] != "-"
    # every K_V row says which definition it uses
    assert by["peak_paper"]["kv_definition"] == "paper"
    assert by["peak_project"]["kv_definition"] == "M/r_b"
    md = (dest / PAPER / "reproduction.md").read_text()
    assert md.count("\n| ") == len(rows) + 1
    for name in ("survey.png", "studies.png"):
        assert (dest / PAPER / "reproduction" / name).stat().st_size > 10_000
    assert len(keys) == len(row_specs({**_spec_settings()}))
    # the default results are untouched, and the default workflow has nothing to do
    assert _digests(dest / "results") == before
    assert planned_jobs(dest) == {}


def _spec_settings() -> dict:
    """The settings row_specs reads (its number of rows depends only on the Poincare
    maps' damping ratios, those of the reduced config)."""
    reduced = yaml.safe_load(REDUCED.read_text())
    return {
        "endurance_Hz": 6533.0,
        "quasi_static_Hz": 140.0,
        "torque_Nm": 150.0,
        "damping_change": [0.015, 0.03],
        "poincare_zeta": 0.005,
        "multiple": 1000.0,
        "f_start_Hz": 1400.0,
        "damping_band_max_Hz": 3733.0,
        "resonance_zeta": 0.015,
        "poincare_zetas": reduced["analysis"]["poincare"]["mesh_damping_ratios"],
    }
