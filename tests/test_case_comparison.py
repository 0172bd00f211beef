"""The case comparison (``python -m dynamics compare``) and its summary section.

Inputs are small hand-made tables whose answers are known by construction (a
K_V curve with one peak, TE-scale surveys with a linear K_V gain, a damping
survey with contact loss in one band).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from dynamics.__main__ import main
from dynamics.compare import compare
from formats import kv as kv_file
from formats import steady as steady_file
from report.summary import published_vs_model
from tests.conftest import ROOT

PUBLISHED = str(ROOT / "data" / "published_results.yaml")


def _kv(path: Path, f, kv, loss=None) -> str:
    loss = np.zeros(len(f)) if loss is None else loss
    zero = np.zeros(len(f))
    kv_file.write(path, dict(zip(kv_file.COLUMNS, (f, kv, loss, zero), strict=True)))
    return str(path)


def _steady(path: Path, f, kv, mean_share) -> str:
    F0 = 2325.58
    d = {
        "mesh_frequency_Hz": f,
        "kv": kv,
        "te_pp_um": 1.5,
        "contact_loss_fraction": 0.0,
        "static_mesh_force_N": F0,
        "mesh_force_max_N": kv * F0,
        "mesh_force_min_N": 0.9 * mean_share * F0,
        "mesh_force_mean_N": mean_share * F0,
    }
    steady_file.write(path, d)
    return str(path)


@pytest.fixture
def inputs(tmp_path):
    f = np.arange(1400.0, 9801.0, 10.0)
    bump = np.exp(-(((f - 2670.0) / 40.0) ** 2))
    kv = {
        "linear": _kv(tmp_path / "kv_linear.csv", f, 1.1 + 0.55 * bump),
        "paper": _kv(tmp_path / "kv_paper.csv", f, 0.8 + 0.5 * bump),
    }
    endurance = {
        "linear": _steady(tmp_path / "s_lin.json", 6533.0, 1.166, 1.0),
        "paper": _steady(tmp_path / "s_pap.json", 6533.0, 0.88, 0.64),
    }
    quasi = {
        "linear": _steady(tmp_path / "q_lin.json", 140.0, 1.04, 1.0),
        "paper": _steady(tmp_path / "q_pap.json", 140.0, 0.71, 0.64),
    }
    sens = {"paper": {"te_amplitude_scale": {}, "mesh_damping_ratio": {}}}
    for x in (1.0, 1.5, 2.0, 3.0):
        sens["paper"]["te_amplitude_scale"][x] = _kv(
            tmp_path / f"te_{x:g}.csv", f, 0.8 + 0.2 * x + 0.5 * bump
        )
    sens["paper"]["torque_Nm"] = {
        t: _kv(tmp_path / f"t_{t:g}.csv", f, 1 + t / 100 * bump) for t in (50.0, 150.0)
    }
    loss = np.where(np.abs(f - 2670.0) < 30.0, 0.25, 0.0)
    sens["paper"]["mesh_damping_ratio"][0.01] = _kv(tmp_path / "z1.csv", f, 1 + bump, loss)
    sens["paper"]["mesh_damping_ratio"][0.05] = _kv(tmp_path / "z5.csv", f, 1 + bump)
    modal = tmp_path / "modal.csv"
    freqs = [0, 51, 395, 661, 857, 1208, 1294, 1505, 1587, 1761, 1886, 2589, 2650, 3031]
    rows = ["case,k_mesh_N_per_m,mode,frequency_hz,mesh_energy_fraction,mesh_sensitive"]
    rows += [f"paper_k,30800000,{i + 1},{fr},0.1,false" for i, fr in enumerate(freqs)]
    modal.write_text("\n".join(rows) + "\n")
    return kv, endurance, quasi, sens, str(modal)


def test_comparison_numbers_by_construction(inputs):
    kv, endurance, quasi, sens, modal = inputs
    out = compare(kv, endurance, quasi, sens, modal, PUBLISHED, {"paper": "pair"})
    p, lin = out["cases"]["paper"], out["cases"]["linear"]
    assert p["peak_mesh_frequency_Hz"] == 2670.0 and p["peak_kv"] == pytest.approx(1.3)
    assert p["nearest_mode"] == 13 and p["nearest_mode_published_Hz"] == 2647.0
    assert p["endurance_kv_measured"] == 1.36 and p["endurance_kv"] == 0.88
    assert p["endurance_peak_over_mean"] == pytest.approx(0.88 / 0.64)
    assert p["quasi_static_mean_force_share"] == pytest.approx(0.64)
    # K_V = 0.8 + 0.2 x: +0.1 per 0.5 x TE scale, at the peak and at 6533 Hz
    assert p["kv_per_half_te_scale_peak"] == pytest.approx(0.1, rel=1e-4)
    assert p["kv_per_half_te_scale_endurance"] == pytest.approx(0.1, rel=1e-4)
    z = p["contact_loss_vs_damping"]
    assert z["0.01"]["max_contact_loss"] == 0.25 and z["0.05"]["windows_with_loss"] == 0
    assert z["0.01"]["loss_band_Hz"] == [2650.0, 2690.0]
    assert "contact_loss_vs_damping" not in lin  # not in the sensitivity cases
    assert p["torque_peak_kv"] == {"50": pytest.approx(1.5), "150": pytest.approx(2.5)}
    text = "\n".join(published_vs_model(out))
    assert "## Published model vs this model" in text
    assert "| K_V at 6533 Hz (steady run) | 1.166 | 0.880 | 1.36 (measured, gauges) |" in text
    assert "+0.100" in text and "| preload | n/a | pair |" in text


def test_compare_cli_writes_json(inputs, tmp_path):
    kv, endurance, quasi, sens, modal = inputs
    out = tmp_path / "cmp.json"
    args = ["compare", "--kv", *(f"{c}={p}" for c, p in kv.items())]
    args += ["--endurance", *(f"{c}={p}" for c, p in endurance.items())]
    args += ["--quasi-static", *(f"{c}={p}" for c, p in quasi.items())]
    te = sens["paper"]["te_amplitude_scale"]
    args += ["--sensitivity", "paper", "te_amplitude_scale", *(f"{k:g}={v}" for k, v in te.items())]
    args += ["--modal", modal, "--published", PUBLISHED, "--out", str(out)]
    assert main(args) == 0
    d = json.loads(out.read_text())
    assert d["cases"]["paper"]["te_scales"] == [1.0, 1.5, 2.0, 3.0]
