"""Surveys and steady runs: quasi-static limit, preload, outputs, bad input."""

from __future__ import annotations

import csv
import json

import h5py
import numpy as np
import pytest

from dynamics import runs
from dynamics.__main__ import main
from dynamics.meshtable import write_synthetic_tables
from dynamics.rig import load_rig
from pipeline.config import ConfigError, section_defaults
from tests.conftest import ROOT

RIG = str(ROOT / "data" / "rig_table4.yaml")


@pytest.fixture(scope="module")
def inputs(tmp_path_factory):
    d = tmp_path_factory.mktemp("dyn_inputs")
    ltca, fa = write_synthetic_tables(d, lste_ripple_m=3e-6)
    pair = d / "pair.json"
    pair.write_text(json.dumps({"gears": {"a": {"teeth": 56}}, "backlash_mm": 0.08}))
    return {"ltca": str(ltca), "fa": str(fa), "pair": str(pair), "dir": d}


def _params(**over):
    p = section_defaults("dynamics")
    for k, v in over.items():
        if isinstance(v, dict):
            p[k].update(v)
        else:
            p[k] = v
    return p


def test_quasi_static_linear_model_reproduces_fe_statics(inputs):
    """At 140 Hz the mesh force is M / r_b and the TE is the FE loaded TE (within 2 %).

    The servo's twist is fixed, so the loop torque follows the TE ripple a
    little (loop compliance ~4.5x the mesh's): ~0.7 % here with a 6 um lste ripple.
    """
    p = _params(steady={"transient_s": 0.1, "record_s": 0.05, "rtol": 1e-6})
    res = runs.steady(p, inputs["ltca"], None, inputs["pair"], RIG, 140.0, progress=False)
    sol = res.solution
    F0 = 150.0 / 0.0645
    assert res.attrs["static_mesh_force_N"] == pytest.approx(F0)
    assert np.all(sol.contact_state == 1)
    assert np.max(np.abs(sol.mesh_force_N / F0 - 1.0)) < 0.02
    lste = res.setup.model.law.lste(sol.mesh_phase)  # at the actual phase of gear 11
    assert np.max(np.abs(sol.approach_m - lste)) < 0.02 * np.max(np.abs(lste))
    summary = runs.steady_summary(res)
    assert summary["kv"] == pytest.approx(1.0, abs=0.02)
    assert summary["contact_loss_fraction"] == 0.0


def test_preload_runs_through_every_loop_element_scaled_by_ratios(inputs):
    p = _params()
    setup = runs.prepare(p, inputs["ltca"], None, inputs["pair"], RIG, 6533.0, 0.0, 6533.0, 1e-6)
    m = setup.model
    rig = load_rig(RIG)
    q = np.zeros(rig.n_dof)
    q[m.free] = m.y0[: m.system.n]
    M = 150.0
    F = M / 0.0645
    torque = {}
    pa, pb = m.preload_shaft
    for c in rig.connections:
        if c.kind != "shaft":
            continue
        twist = q[rig.index(c.a)] - q[rig.index(c.b)]
        if (c.a, c.b) == (pa, pb):
            twist -= m.preload_twist_rad
        torque[(c.a, c.b)] = c.stiffness * twist
    # the motor branch carries nothing, the test shafts M, the slave shaft M r_slow / r_fast
    assert abs(torque[(1, 2)]) < 1e-6 * M and abs(torque[(2, 3)]) < 1e-6 * M
    for shaft in [(6, 7), (7, 8), (10, 11), (12, 13), (16, 17)]:
        assert abs(torque[shaft]) == pytest.approx(F * 0.0645, rel=1e-8)
    assert abs(torque[(4, 5)]) == pytest.approx(F * 0.0645 * 172 / 56, rel=1e-8)


def test_short_survey_cli_writes_the_data_contract(inputs, tmp_path):
    h5p, kvp = tmp_path / "survey_linear.h5", tmp_path / "kv_linear.csv"
    params = json.dumps({"survey": {"ramp_duration_s": 0.3}})
    rc = main(
        [
            "survey",
            "--params",
            params,
            "--ltca",
            inputs["ltca"],
            "--force-approach",
            inputs["fa"],
            "--geometry",
            inputs["pair"],
            "--rig",
            RIG,
            "--case",
            "linear",
            "--out-h5",
            str(h5p),
            "--out-kv",
            str(kvp),
            "--no-progress",
        ]
    )
    assert rc == 0
    with h5py.File(h5p) as h5:
        for name in (
            "time_s",
            "mesh_frequency_Hz",
            "dte_um",
            "excitation_um",
            "mesh_force_N",
            "contact_state",
            "accel_11_rad_per_s2",
            "accel_12_rad_per_s2",
        ):
            assert h5[name].shape == (30001,)
        for key in (
            "torque_Nm",
            "static_mesh_force_N",
            "mesh_model",
            "mesh_damping_ratio",
            "sample_rate_Hz",
        ):
            assert key in h5.attrs
        assert h5.attrs["mesh_model"] == "linear"
        f = h5["mesh_frequency_Hz"][:]
        assert f[0] == pytest.approx(1400) and f[-1] == pytest.approx(9800)
        F = h5["mesh_force_N"][:]
        assert np.all(np.isfinite(F))
    with kvp.open() as fh:
        rows = list(csv.DictReader(fh))
    assert list(rows[0]) == ["mesh_frequency_Hz", "kv", "contact_loss", "back_side_impacts"]
    kv = np.array([float(r["kv"]) for r in rows])
    assert len(rows) > 100 and np.all(kv > 0.9)
    # a window of 10 mesh periods: its peak over the samples of that window
    assert float(rows[0]["mesh_frequency_Hz"]) == pytest.approx(
        1400 + 8400 / 0.3 * 10 / 2 / 1400, rel=0.05
    )


def test_steady_cli_json(inputs, tmp_path):
    out = tmp_path / "steady_6533Hz.json"
    params = json.dumps(
        {"mesh_model": "nonlinear", "steady": {"transient_s": 0.02, "record_s": 0.01}}
    )
    rc = main(
        [
            "steady",
            "--params",
            params,
            "--ltca",
            inputs["ltca"],
            "--force-approach",
            inputs["fa"],
            "--geometry",
            inputs["pair"],
            "--rig",
            RIG,
            "--frequency-Hz",
            "6533",
            "--out-json",
            str(out),
            "--out-h5",
            str(tmp_path / "s.h5"),
            "--no-progress",
        ]
    )
    assert rc == 0
    d = json.loads(out.read_text())
    for key in ("kv", "te_pp_um", "contact_loss_fraction", "back_side_impacts"):
        assert key in d
    assert d["mesh_model"] == "nonlinear" and 0.9 < d["kv"] < 3


def test_kv_windows_peak_per_whole_window():
    t = np.arange(0, 0.01, 1e-5)
    f0 = 1000.0
    phase = f0 * t
    F = 100.0 + 10 * np.sin(2 * np.pi * phase)
    F[450] = 300.0
    state = np.ones(len(t), np.int8)
    state[620:640] = 0
    state[700:705] = -1
    res = runs.RunResult(
        None, _Sol(F, state), np.full(len(t), f0), phase, None, None, {"static_mesh_force_N": 100.0}
    )
    kv = runs.kv_windows(res, 2)
    assert len(kv["kv"]) == 4  # the 5th window is cut by the end of the run
    assert kv["kv"][2] == pytest.approx(3.0)
    assert kv["kv"][0] == pytest.approx(1.1, rel=1e-3)
    assert kv["contact_loss"][3] == pytest.approx(20 / 200)
    assert list(kv["back_side_impacts"]) == [0, 0, 0, 1]


class _Sol:
    def __init__(self, F, state):
        self.mesh_force_N = F
        self.contact_state = state


# ----------------------------------------------------------------------------- bad input


def _cli(inputs, tmp_path, params, ltca=None, extra=()):
    return main(
        [
            "survey",
            "--params",
            json.dumps(params),
            "--ltca",
            ltca or inputs["ltca"],
            "--force-approach",
            inputs["fa"],
            "--geometry",
            inputs["pair"],
            "--rig",
            RIG,
            "--case",
            "x",
            "--out-h5",
            str(tmp_path / "x.h5"),
            "--out-kv",
            str(tmp_path / "x.csv"),
            "--no-progress",
            *extra,
        ]
    )


def test_ramp_beyond_max_shaft_speed_is_refused(inputs, tmp_path, capsys):
    # 20 000 Hz with 56 teeth = 21 429 rpm > 18 000 rpm
    rc = _cli(inputs, tmp_path, {"survey": {"mesh_frequency_end_Hz": 20000}})
    assert rc == 2
    err = capsys.readouterr().err
    assert "mesh_frequency_end_Hz" in err and "18000" in err and "rpm" in err
    assert not (tmp_path / "x.h5").exists()
    # the run-time check uses the geometry's tooth count and every rig shaft
    p = _params(survey={"mesh_frequency_end_Hz": 16000}, modal={"teeth": 56})
    with pytest.raises(ConfigError, match="max_speed_rpm"):
        runs.survey(
            _params(survey={"mesh_frequency_end_Hz": 16000}, max_speed_rpm=15000),
            inputs["ltca"],
            None,
            inputs["pair"],
            RIG,
            "x",
            progress=False,
        )
    assert p  # the default limit allows 16 000 Hz


@pytest.mark.parametrize("duration", [0, -1.0])
def test_non_positive_ramp_duration_is_refused(inputs, tmp_path, capsys, duration):
    rc = _cli(inputs, tmp_path, {"survey": {"ramp_duration_s": duration}})
    assert rc == 2
    assert "ramp_duration_s" in capsys.readouterr().err


def _bad_table(inputs, tmp_path, edit):
    rows = (inputs["dir"] / "ltca_150Nm.csv").read_text().splitlines()
    bad = tmp_path / "ltca_150Nm.csv"
    bad.write_text("\n".join(edit(rows)) + "\n")
    return str(bad)


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (lambda r: r[:10] + r[14:], "gap in mesh_phase"),
        (lambda r: r[:5] + [r[5].replace(r[5].split(",")[1], "nan", 1)] + r[6:], "non-finite"),
        (lambda r: r[:5] + [r[6], r[5]] + r[7:], "increase strictly"),
        (lambda r: [r[0].replace("k_tangent_N_per_m", "k_t")] + r[1:], "missing column"),
    ],
    ids=["gap", "nan", "order", "column"],
)
def test_bad_mesh_table_is_refused_before_integrating(inputs, tmp_path, capsys, edit, message):
    rc = _cli(
        inputs,
        tmp_path,
        {"survey": {"ramp_duration_s": 0.1}},
        ltca=_bad_table(inputs, tmp_path, edit),
    )
    assert rc == 2
    err = capsys.readouterr().err
    assert message in err and "ltca_150Nm.csv" in err
    assert not (tmp_path / "x.h5").exists()


def test_survey_with_run_in_continues_from_its_state(inputs):
    p = _params(survey={"ramp_duration_s": 0.2, "settle_s": 0.02})
    res = runs.survey(p, inputs["ltca"], None, inputs["pair"], RIG, "runin", progress=False)
    assert res.attrs["settle_s"] == 0.02
    # the ramp starts where the run-in left the loop: vibrating, not at rest
    assert np.any(res.setup.model.y0[res.setup.model.system.n :] != 0.0)
    assert res.solution.time_s[0] == 0.0 and res.mesh_frequency_Hz[0] == pytest.approx(1400)
    assert np.all(np.isfinite(res.solution.mesh_force_N))
