"""rules/report.smk builds its targets (and the HTML report) from a tiny config.

The upstream results are the synthetic contract files of report.synthetic, so this
checks the report stage's rules alone; the end-to-end tests (tests/test_e2e.py) run the whole
workflow. Poincare runs and sensitivity surveys (which call the integrator) are
switched off in the tiny config.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from report.synthetic import write_tree

ROOT = Path(__file__).resolve().parents[1]

SNAKEFILE = f"""
from pipeline import config as _cfg
configfile: "config.yaml"
_cfg.validate(config, run_stage_checks=False)
include: "{ROOT}/rules/common.smk"
include: "{ROOT}/rules/dynamics.smk"
include: "{ROOT}/rules/report.smk"
rule all:
    default_target: True
    input: REPORT_TARGETS
"""

TINY = {
    # ideal gears: the band of manufactured gears has rules of its own (rules/band.smk)
    "geometry": {"deviations": {"source": "none"}},
    # the cases of the synthetic surveys; the case comparison's steady runs are short real ones
    "dynamics": {
        "cases": ["linear", "nonlinear"],
        "steady": {"mesh_frequencies_Hz": [6533.3], "transient_s": 0.02, "record_s": 0.01},
    },
    "analysis": {
        "frf": {"max_model_order": 8, "resolution_Hz": 20.0},
        "poincare": {"include_peak": False, "mesh_frequencies_Hz": []},
        "sensitivity": {"enabled": False},
        "waterfall": {"window_s": 0.01},
    },
}


def _warm_stamp(results: Path) -> None:
    """The stamp of dynamics_warm, older than the synthetic results: the kernels' cache is
    the project's own (dynamics/ is linked), and the synthetic surveys stay up to date
    (a warm job to run would make them rerun, as inputs updated by another job)."""
    (results / "dynamics").mkdir(parents=True, exist_ok=True)
    (results / "dynamics" / "numba_warm.json").write_text("{}\n")


#: The project folders a scratch workflow of the report rules links to.
PACKAGES = ("report", "pipeline", "data", "dynamics", "geometry", "formats", "standards", "fem")


def _link_packages(tmp_path: Path) -> None:
    for name in PACKAGES:
        (tmp_path / name).symlink_to(ROOT / name)


@pytest.fixture(scope="module")
def built(tmp_path_factory) -> Path:
    """A scratch workflow of the report stage's rules, run once, and its HTML report."""
    tmp_path = tmp_path_factory.mktemp("report_rules")
    _link_packages(tmp_path)
    (tmp_path / "Snakefile").write_text(SNAKEFILE)
    cfg = dict(TINY)
    try:  # the dynamics schema may not have a `steady` section (yet): drop it then
        from pipeline.config import validate

        validate({"dynamics": dict(cfg["dynamics"])}, run_stage_checks=False)
    except Exception:
        cfg.pop("dynamics")
    (tmp_path / "config.yaml").write_text(yaml.safe_dump(cfg))
    # the FE tables first (the case comparison's steady runs read them), then the surveys
    from dynamics import meshtable

    _warm_stamp(tmp_path / "results")
    meshtable.write_synthetic_tables(tmp_path / "results" / "fem")
    write_tree(tmp_path / "results", survey_duration_s=0.5)
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    snake = [sys.executable, "-m", "snakemake", "--cores", "2", "--quiet"]
    r = subprocess.run(snake, cwd=tmp_path, env=env, capture_output=True, text=True)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    r = subprocess.run(
        snake + ["--report", "results/report.html"],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr[-3000:]
    return tmp_path


@pytest.mark.slow
def test_report_rules_build_from_a_tiny_config(built):
    res = built / "results"
    for f in (
        "analysis/kv/kv_survey.png",
        "analysis/frf/stabilization_linear.png",
        "analysis/waterfall/waterfall_nonlinear.png",
        "analysis/gauges/gauges.json",
        "summary.md",
        "report/summary_landing.html",
    ):
        assert (res / f).stat().st_size > 0, f
    summary = (res / "summary.md").read_text()
    assert "K_V at 6533 Hz" in summary and "| 17 |" in summary
    html = (res / "report.html").read_text(errors="replace")
    assert "Analysis" in html


@pytest.mark.slow
def test_landing_page_and_summary_render_the_same_sections(built):
    """One source: each table row of the landing page is a row of summary.md."""
    import re

    res = built / "results"
    summary = (res / "summary.md").read_text()
    landing = (res / "report" / "summary_landing.html").read_text()
    rows = re.findall(r"<tr(?: class=\"fit\")?><td>(.*?)</td></tr>", landing)
    assert len(rows) >= 8, "landing page has too few table rows"
    md_rows = {tuple(c.strip() for c in r.strip("|").split("|")) for r in summary.splitlines()
               if r.startswith("| ")}  # fmt: skip
    import html as _html

    for row in rows:
        cells = tuple(
            re.sub(r"<[^>]+>", "", _html.unescape(c)).strip() for c in row.split("</td><td>")
        )
        if cells[0].startswith(("geometry.", "dynamics.", "analysis.")):
            continue  # the key-inputs table has no summary counterpart
        plain = {tuple(c.replace("`", "") for c in r) for r in md_rows}
        assert cells in plain, cells
    # the K_V figure's caption in the report carries the same tables (reStructuredText)
    caption = (res / "report" / "summary_kv_caption.rst").read_text()
    assert "Dangerous speeds" in caption and "list-table" in caption
    assert "Second axis (top): shaft speed" in (res / "report.html").read_text(errors="replace")


@pytest.mark.slow
def test_poincare_and_sensitivity_jobs_call_the_integrator(tmp_path):
    """The rules that run new integrations, on the real integrator with tiny runs."""
    meshtable = pytest.importorskip("dynamics.meshtable")
    pytest.importorskip("dynamics.runs")
    _link_packages(tmp_path)
    (tmp_path / "Snakefile").write_text(SNAKEFILE)
    # the FE tables first: the synthetic surveys written after them are up to date (the
    # integrator rules of rules/dynamics.smk, included for the sensitivity surveys and the
    # Poincare runs, do not redo them)
    _warm_stamp(tmp_path / "results")
    meshtable.write_synthetic_tables(tmp_path / "results" / "fem")
    write_tree(tmp_path / "results", survey_duration_s=0.5)
    cfg = {
        "geometry": {"deviations": {"source": "none"}},
        "dynamics": {
            "cases": ["linear", "nonlinear"],  # those of the synthetic surveys
            "survey": {"ramp_duration_s": 0.3},
            "steady": {"mesh_frequencies_Hz": [6533.3], "transient_s": 0.02, "record_s": 0.01},
        },
        "analysis": {
            # at the peak only (a given frequency: the tiny workflow's map, tests/test_slurm.py)
            "poincare": {"include_peak": True, "mesh_frequencies_Hz": [],
                         "mesh_damping_ratios": [0.05], "initial_dte_um": [0.0, 5.0]},
            "sensitivity": {"ramp_duration_s": 0.3, "cases": ["linear"],
                            "mesh_damping_ratio": [0.02],
                            "te_amplitude_scale": [2.0], "torque_Nm": [100.0]},
        },
    }  # fmt: skip
    (tmp_path / "config.yaml").write_text(yaml.safe_dump(cfg))
    targets = [
        "results/analysis/poincare/poincare_peakHz_zeta0.05_x0um.png",
        "results/analysis/poincare/poincare_peakHz_zeta0.05_x5um.png",
        "results/analysis/sensitivity/mesh_damping_ratio.png",
        "results/analysis/sensitivity/te_amplitude_scale.png",
        "results/analysis/sensitivity/torque_Nm.png",
        "results/summary_studies.md",  # the studies' summary (the `studies` target's)
    ]
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    snake = [sys.executable, "-m", "snakemake", "--cores", "2", "--quiet"]
    r = subprocess.run(snake + ["--"] + targets, cwd=tmp_path, env=env, capture_output=True,
                       text=True)  # fmt: skip
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    for t in targets:
        assert (tmp_path / t).stat().st_size > 0, t
    summary = (tmp_path / "results/summary_studies.md").read_text()
    assert "## Poincare maps" in summary and "| torque_Nm | 100 |" in summary
    # the Poincare run at the automatic peak ran at the peak of kv_linear.csv (~5000 Hz)
    import json

    info = json.loads(
        (tmp_path / "results/analysis/poincare/steady_peakHz_zeta0.05_x0um.json").read_text()
    )
    assert 4500 < info["mesh_frequency_Hz"] < 5500
    assert info["initial_offset_um"] == 0.0
    shifted = (tmp_path / "results/analysis/poincare/steady_peakHz_zeta0.05_x5um.json").read_text()
    assert json.loads(shifted)["initial_offset_um"] == 5.0
    # sample rate = samples_per_period x mesh frequency (grid-exact Poincare samples)
    assert info["sample_rate_Hz"] == pytest.approx(32 * info["mesh_frequency_Hz"])


@pytest.mark.slow
def test_report_opens_on_the_answer_in_chromium(built):
    """In a real browser at 1400 x 1000 the report's first view is the landing page:
    the predicted-vs-measured table and the K_V figure, without scrolling, and no errors."""
    from tests import browser

    why = browser.available()
    if why:
        pytest.skip(why)
    page = built / "results" / "report.html"
    shot = browser.screenshot(page, built / "results" / "report_first_view.png")
    browser.keep(shot, "report_first_view.png")
    got = browser.probe(page, ["table.pvm", "#gear-landing figure img", "#gear-landing h1"])
    assert got["errors"] == [], got["errors"]
    view_h = got["height"]
    (table,) = got["selectors"]["table.pvm"]
    assert "K_V at 6533 Hz" in table["text"] and "rel. difference" in table["text"]
    assert "(fit)" in table["text"]  # the fitted gauge position is marked
    assert 0 <= table["top"] < view_h and table["height"] > 100
    kv_img = got["selectors"]["#gear-landing figure img"][0]
    assert kv_img["bottom"] <= view_h and kv_img["width"] >= 400  # the whole K_V figure
    assert kv_img["left"] >= table["right"]  # beside the table, not over or below it
    (title,) = got["selectors"]["#gear-landing h1"]
    assert "K_V" in title["text"] and title["top"] < 200


@pytest.mark.slow
def test_kv_figure_gets_the_deviation_band_only_when_there_is_one(tmp_path):
    """The K_V figure (the landing page's) is drawn with the survey band of the configured
    deviation set (rules/common.smk KV_BAND -> analysis_kv --band); ideal gears: no band.
    Dry runs of the project's own Snakefile on the tiny config."""
    from tests.test_e2e import tiny_config
    from tests.workflow_utils import copy_project, snakemake

    def kv_command(config: dict) -> str:
        work = copy_project(tmp_path / config["geometry"]["deviations"]["source"], config)
        out = snakemake(work, "-n", "-p", "--cores", "1", "results/analysis/kv/kv_survey.png")
        (line,) = [s for s in out.stdout.splitlines() if " -m report kv " in s]
        return line

    cfg = tiny_config()
    grade = cfg["geometry"]["deviations"]["accuracy_grade"]
    assert cfg["geometry"]["deviations"]["source"] == "iso1328"
    band = f"--band grade{grade}=results/analysis/band/grade{grade}/kv_band_survey.csv"
    assert band in kv_command(cfg)
    cfg["geometry"]["deviations"]["source"] = "none"
    assert "--band" not in kv_command(cfg)
