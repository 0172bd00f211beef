"""The set-up of a Poincare steady run (dynamics/poincare.py): its dynamics section, its speed.

The run itself is the steady command's (tests/test_report_rules.py runs the rules on the
real integrator); here the two pieces the command adds, without integrating.
"""

from __future__ import annotations

import copy

import numpy as np
import pytest

from dynamics.poincare import mesh_frequency, run_params
from formats import kv as kv_file
from pipeline.config import section_defaults


def _poincare(**over):
    return {**section_defaults("analysis")["poincare"], **over}


def test_run_params_put_the_poincare_settings_in_place_of_the_steady_run():
    dyn = section_defaults("dynamics")
    before = copy.deepcopy(dyn)
    pc = _poincare(mesh_model="paper", samples_per_period=40, rtol=1e-7, transient_s=0.3)
    out = run_params(dyn, pc, 0.05, 6000.0)
    assert dyn == before  # the steady run's section is not changed
    assert out["mesh_model"] == "paper" and out["mesh_damping_ratio"] == 0.05
    # samples_per_period samples per mesh period: the once-per-period samples on the grid
    assert out["steady"]["sample_rate_Hz"] == pytest.approx(40 * 6000.0)
    assert out["steady"]["rtol"] == 1e-7
    assert out["steady"]["transient_s"] == 0.3
    # record_s null: the steady run's own
    assert out["steady"]["record_s"] == dyn["steady"]["record_s"]


def test_mesh_frequency_is_the_given_one_or_the_strongest_kv_peak(tmp_path):
    f = np.linspace(1000.0, 9000.0, 81)
    kv = 1.0 + np.exp(-(((f - 3000.0) / 300.0) ** 2)) + 2.0 * np.exp(-(((f - 7000.0) / 300.0) ** 2))
    path = tmp_path / "kv_linear.csv"
    zeros = np.zeros_like(f)
    kv_file.write(
        path, {"mesh_frequency_Hz": f, "kv": kv, "contact_loss": zeros, "back_side_impacts": zeros}
    )
    assert mesh_frequency("6533.3", None, _poincare()) == 6533.3
    assert mesh_frequency("peak", str(path), _poincare()) == pytest.approx(7000.0)
    # the search band excludes the stronger peak
    band = _poincare(peak_search_min_Hz=1000.0, peak_search_max_Hz=5000.0)
    assert mesh_frequency("peak", str(path), band) == pytest.approx(3000.0)
