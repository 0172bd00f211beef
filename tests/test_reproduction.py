"""The reproduction of the publication: its K_V definitions and the table's row logic.

The two K_V definitions are checked on a constant-stiffness mesh (no excitation), whose
response is the static state at every speed: the paper law under the published pair
loading puts ``(k h - 1) / (k h + 1)`` of M / r_b through the mesh (``h`` the loop's
compliance seen by the mesh, summed from the rig's springs and gear ratios), the
consistent law under the twist servo all of it; the paper's K_V (peak over the same
model's own low-speed peak) is 1 for both, at low speed and at speed.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from dynamics import runs
from dynamics.kv import kv_paper
from dynamics.rig import load_rig
from pipeline.config import section_defaults
from report import reproduction as repro
from tests.conftest import F0, RIG
from tests.test_paper_model import _series_compliance

K = 30.8e6


@pytest.fixture(scope="module")
def inputs(tmp_path_factory):
    """A constant-stiffness LTCA table at 150 N m and a pair.json."""
    d = tmp_path_factory.mktemp("repro")
    n = 32
    rows = ["mesh_phase,lste_um,k_secant_N_per_m,k_tangent_N_per_m"]
    rows += [f"{i / n!r},{F0 / K * 1e6!r},{K!r},{K!r}" for i in range(n)]
    ltca = d / "ltca_150Nm.csv"
    ltca.write_text("\n".join(rows) + "\n")
    pair = d / "pair.json"
    pair.write_text(json.dumps({"gears": {"a": {"teeth": 56}}, "backlash_mm": 0.075}))
    return str(ltca), str(pair)


def _peak_kv(inputs, model: str, preload: str, f_Hz: float) -> float:
    p = section_defaults("dynamics")
    p.update(mesh_model=model, preload=preload, paper_preload=preload)
    p["steady"].update(transient_s=0.01, record_s=0.01, rtol=1e-8)
    res = runs.steady(p, inputs[0], None, inputs[1], RIG, f_Hz, progress=False)
    return runs.steady_summary(res)["kv"]


@pytest.mark.parametrize(
    ("model", "preload", "share"),
    [("paper", "pair", "pair"), ("linear", "twist", "all")],
)
def test_both_kv_definitions_on_a_constant_stiffness_mesh(inputs, model, preload, share):
    kh = K * _series_compliance(load_rig(RIG))
    expected = (kh - 1.0) / (kh + 1.0) if share == "pair" else 1.0
    low = _peak_kv(inputs, model, preload, 140.0)
    fast = _peak_kv(inputs, model, preload, 6533.0)
    # this project's K_V = peak / (M / r_b): the static share of M through the mesh
    assert low == pytest.approx(expected, rel=1e-6)
    assert fast == pytest.approx(expected, rel=1e-6)
    # the paper's: referred to the same model's own low-speed peak
    assert kv_paper(low, low) == pytest.approx(1.0, rel=1e-12)
    assert kv_paper(fast, low) == pytest.approx(1.0, rel=1e-6)
    if share == "pair":
        assert expected < 0.9  # the definitions differ here by more than 10 %


def test_kv_paper_refuses_a_non_positive_reference():
    with pytest.raises(ValueError, match="low-speed run"):
        kv_paper(1.2, 0.0)


def test_resonances_are_the_local_peaks_above_the_start():
    f = np.linspace(1400.0, 9800.0, 2000)
    kv = 1.0 + 0.3 / (1 + ((f - 2650.0) / 30) ** 2) + 0.1 / (1 + ((f - 1500.0) / 20) ** 2)
    kv += 0.003 * np.sin(f / 3.0)  # window-to-window wobble below the prominence
    table = {"mesh_frequency_Hz": f, "kv": kv, "contact_loss": np.zeros_like(f)}
    peaks = repro.local_peaks(table, 1400.0)
    assert [round(p[0], -1) for p in peaks] == [1500.0, 2650.0]
    assert repro.strongest_peak(table)[1] == pytest.approx(2650.0, abs=5.0)
    assert repro.local_peaks(table, 2000.0)[0][0] == pytest.approx(2650.0, abs=5.0)


def test_first_contact_loss_and_gain_per_step():
    ok = {"contact_loss": np.zeros(3)}
    lost = {"contact_loss": np.array([0.0, 0.2, 0.0])}
    assert repro.first_with_loss([1.0, 1.5, 2.0], [ok, ok, lost]) == 2.0
    assert repro.first_with_loss([1.0, 1.5], [ok, None]) is None
    assert repro.gain_per_step([1.0, 1.5, 2.0], [1.1, 1.3, None]) == pytest.approx([0.2])


def test_back_side_peaks_are_the_surveys_whose_strongest_window_hits_the_back_flank():
    """Only the peak window counts: back-side impacts elsewhere in a survey do not."""
    f = np.array([1600.0, 1650.0, 1700.0])

    def survey(kv, impacts):
        return {"mesh_frequency_Hz": f, "kv": np.array(kv), "back_side_impacts": np.array(impacts)}

    tables = [
        survey([1.2, 1.4, 1.3], [0, 0, 3]),  # impacts, but not in the peak window
        survey([2.0, 24.6, 3.0], [5, 5, 0]),
        None,  # a survey that did not run
        survey([1.0, 74.2, 2.0], [0, 5, 0]),
    ]
    found = repro.back_side_peaks([150.0, 100.0, 90.0, 75.0], tables)
    assert found == [(100.0, 24.6, 1650.0), (75.0, 74.2, 1650.0)]


def test_start_at_a_multiple_of_the_equilibrium_displacement(inputs):
    """``initial_multiple`` N shifts the start by (N - 1) x the static displacement along
    the line of action, ``r_11 th_11 + r_12 th_12`` from where the drive flanks touch: the
    spring's compression ``F / k`` plus the excitation (the paper law's ``lste = F0 / k``),
    with ``F`` the pair's static share."""
    kh = K * _series_compliance(load_rig(RIG))
    F = F0 * (kh - 1.0) / (kh + 1.0)
    equilibrium = F / K + F0 / K
    p = section_defaults("dynamics")
    p.update(mesh_model="paper", preload="pair", paper_preload="pair")
    p["steady"].update(transient_s=0.0, record_s=0.002, rtol=1e-8)
    args = (p, inputs[0], None, inputs[1], RIG, 140.0)
    one = runs.steady(*args, progress=False, initial_multiple=1.0)
    assert one.attrs["initial_offset_um"] == 0.0
    three = runs.steady(*args, progress=False, initial_multiple=3.0)
    assert three.attrs["initial_offset_um"] * 1e-6 == pytest.approx(2 * equilibrium, rel=1e-6)
    # the first sample's approach is that far from the equilibrium start's
    shift = float(three.solution.approach_m[0] - one.solution.approach_m[0])
    assert shift == pytest.approx(2 * equilibrium, rel=1e-6)
