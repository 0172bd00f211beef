"""The documentation: the config reference matches the schema, the examples run and are right.

Each example in ``docs/examples`` prints ``name = value`` lines; the tests run
it as a user would (a fresh interpreter, from the repository root) and check
the printed numbers against independent references: the published natural
frequencies, the closed-form Hertz solution and NAFEMS' published values, and
the harmonic-balance periodic state.
"""

from __future__ import annotations

import os
import subprocess
import sys

import pytest
import yaml

from pipeline import docs
from tests.conftest import ROOT

EXAMPLES = ROOT / "docs" / "examples"


def run_example(name: str) -> tuple[dict[str, str], str]:
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    proc = subprocess.run(
        [sys.executable, str(EXAMPLES / name)],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    values = {}
    for line in proc.stdout.splitlines():
        if " = " in line:
            key, value = line.split(" = ", 1)
            values[key.strip()] = value.strip()
    return values, proc.stdout


def test_config_reference_is_generated_from_the_schema():
    assert docs.main(["--check"]) == 0, "docs/config.md is stale: run python -m pipeline.docs"
    text = (ROOT / "docs" / "config.md").read_text()
    assert "`dynamics.survey.rtol`" in text and "`geometry.module_mm`" in text


def test_every_example_is_tested():
    tested = {"rig_modes.py", "hertz_contact.py", "steady_run.py"}
    assert {p.name for p in EXAMPLES.glob("*.py")} == tested


def test_rig_modes_example_matches_the_published_frequencies():
    values, out = run_example("rig_modes.py")
    published = yaml.safe_load((ROOT / "data" / "published_results.yaml").read_text())
    block = published["natural_frequencies_computed_Hz"]
    rows = [ln.split() for ln in out.splitlines() if ln[:4].strip().isdigit()]
    computed = [float(r[1]) for r in rows]
    assert len(computed) == len(block["modes"]) == 17
    for f, ref in zip(computed[1:], block["modes"][1:], strict=True):
        assert f == pytest.approx(ref, rel=0.015)
    assert float(values["max_relative_deviation"]) < 0.015
    sensitive = {int(j) for j in values["mesh_sensitive_modes"].split()}
    assert set(block["mesh_sensitive_modes"]) <= sensitive


def test_hertz_example_matches_nafems_and_the_closed_form():
    values, _ = run_example("hertz_contact.py")
    a, p0 = float(values["half_width_mm"]), float(values["peak_pressure_MPa"])
    assert float(values["analytic_half_width_mm"]) == pytest.approx(6.21, abs=0.01)  # NAFEMS
    assert float(values["analytic_peak_pressure_MPa"]) == pytest.approx(3585, abs=2)
    assert a == pytest.approx(6.21, rel=0.015)
    assert p0 == pytest.approx(3585, rel=0.015)


def test_steady_run_example_agrees_with_harmonic_balance():
    values, _ = run_example("steady_run.py")
    kv_run, kv_hb = float(values["kv_time_integration"]), float(values["kv_harmonic_balance"])
    assert float(values["static_force_N"]) == pytest.approx(150.0 / 0.0645, rel=1e-3)
    assert kv_run > 1.0
    assert kv_run == pytest.approx(kv_hb, abs=2e-3)
