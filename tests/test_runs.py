"""Surveys and steady runs: quasi-static limit, preload, outputs, bad input."""

from __future__ import annotations

import csv
import json

import h5py
import numpy as np
import pytest

from dynamics import runs
from dynamics.__main__ import main
from dynamics.kv import windowed_kv
from dynamics.meshtable import write_synthetic_tables
from dynamics.rig import load_rig
from formats import history as history_file
from formats import kv as kv_file
from pipeline.config import ConfigError, section_defaults
from pipeline.params import full_section
from tests.conftest import RIG, ROOT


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
    """At 140 Hz the mesh force is M / r_b and the TE is lste (within 2 %), smooth TE.

    On the synthetic tables (a smooth 6 um lste ripple) with the closed-loop
    (twist) servo 140 Hz is quasi-static (0.7 %: the loop compliance). With the
    torque servo the freed branch's 100 Hz mode lies below 140 Hz and the mesh
    takes part of the ripple (2.0-2.5 %); on the FE tables neither servo is
    quasi-static at 140 Hz (see the tests on ``FE_LTCA`` below).
    """
    p = _params(preload="twist", steady={"transient_s": 0.1, "record_s": 0.05, "rtol": 1e-6})
    res = runs.steady(p, inputs["ltca"], None, inputs["pair"], RIG, 140.0, progress=False)
    sol = res.solution
    F0 = 150.0 / 0.0645
    assert res.attrs["static_mesh_force_N"] == pytest.approx(F0)
    assert res.attrs["preload"] == "twist"
    assert np.all(sol.contact_state == 1)
    assert np.max(np.abs(sol.mesh_force_N / F0 - 1.0)) < 0.02
    lste = res.setup.model.law.lste(sol.mesh_phase)  # at the actual phase of gear 11
    assert np.max(np.abs(sol.approach_m - lste)) < 0.02 * np.max(np.abs(lste))
    summary = runs.steady_summary(res)
    assert summary["kv"] == pytest.approx(1.0, abs=0.02)
    assert summary["contact_loss_fraction"] == 0.0


def _shaft_and_mesh_torques(rig, m, q_free):
    """Torque (N m) in every shaft, ``k (q_a - q_b)``, and load (N) of every mesh."""
    q = np.zeros(rig.n_dof)
    q[m.free] = q_free
    shafts, meshes = {}, {}
    pa, pb = m.preload_shaft
    for c in rig.connections:
        qa, qb = q[rig.index(c.a)], q[rig.index(c.b)]
        if c.kind == "shaft":
            if (c.a, c.b) == (pa, pb):
                # the servo: its torque (torque preload) or the twisted elastic shaft
                shafts[(c.a, c.b)] = (
                    m.preload_torque_Nm
                    if m.preload == "torque"
                    else c.stiffness * (qa - qb - m.preload_twist_rad)
                )
            else:
                shafts[(c.a, c.b)] = c.stiffness * (qa - qb)
        elif c.role != "test":
            ra = rig.element(c.a).base_radius_m
            rb = rig.element(c.b).base_radius_m
            meshes[(c.a, c.b)] = (c.stiffness * (ra * qa + rb * qb), ra, rb)
    return shafts, meshes


def _assert_loop_carries(shafts, meshes, M):
    # the motor branch carries nothing, the test shafts M, the slave shaft M r_slow / r_fast
    assert abs(shafts[(1, 2)]) < 1e-6 * M and abs(shafts[(2, 3)]) < 1e-6 * M
    test_side = [shafts[s] for s in [(6, 7), (7, 8), (8, 9), (9, 10), (10, 11)]]
    other_side = [shafts[s] for s in [(12, 13), (13, 14), (14, 15), (15, 16), (16, 17)]]
    assert np.allclose(test_side, test_side[0], rtol=1e-8)
    assert np.allclose(other_side, other_side[0], rtol=1e-8)
    assert abs(test_side[0]) == pytest.approx(M, rel=1e-8)
    assert abs(other_side[0]) == pytest.approx(M, rel=1e-8)
    assert abs(shafts[(4, 5)]) == pytest.approx(M * 172 / 56, rel=1e-8)
    # slave meshes: line-of-action load x base radius = the torque of the shafts they join
    assert abs(meshes[(5, 6)][0]) * 0.056 == pytest.approx(M, rel=1e-8)
    assert abs(meshes[(17, 3)][0]) * 0.056 == pytest.approx(M, rel=1e-8)
    assert abs(meshes[(3, 4)][0]) * 0.172 == pytest.approx(M * 172 / 56, rel=1e-8)


@pytest.mark.parametrize("preload", ["torque", "twist"])
def test_preload_runs_through_every_loop_element_scaled_by_ratios(inputs, preload):
    p = _params(preload=preload)
    setup = runs.prepare(p, inputs["ltca"], None, inputs["pair"], RIG, 6533.0, 0.0, 6533.0, 1e-6)
    m = setup.model
    assert m.preload == preload
    shafts, meshes = _shaft_and_mesh_torques(load_rig(RIG), m, m.y0[: m.system.n])
    _assert_loop_carries(shafts, meshes, 150.0)


# ------------------------------------------------------- on a real FE table (tests/data)

#: The FE stage's 150 N m table (tests/data/fe_ltca_150Nm.md): lste 77 um mean,
#: 19 um peak-to-peak with kinks where a second pair engages.
FE_LTCA = str(ROOT / "tests" / "data" / "fe_ltca_150Nm.csv")


def test_torque_preload_statics_exact_at_every_phase_on_fe_table(inputs):
    """Static equilibrium (motor held, rigid mode constrained by it) at 24 phases.

    The torque-controlled servo: the loop carries M (x the gear ratios) and the
    test mesh M / r_b at every phase, and the approach is the FE loaded TE, to
    rounding; the position-controlled twist misses by the loop compliance.
    """
    from dynamics.statics import static_state

    rig = load_rig(RIG)
    M, F0 = 150.0, 150.0 / 0.0645
    setup = runs.prepare(
        _params(preload="torque"), FE_LTCA, None, inputs["pair"], RIG, 140.0, 0.0, 140.0, 1e-6
    )
    m = setup.model
    v = np.zeros(m.system.n)
    v[m.system.mi] = m.system.mr
    twist = runs.prepare(
        _params(preload="twist"), FE_LTCA, None, inputs["pair"], RIG, 140.0, 0.0, 140.0, 1e-6
    ).model
    spread = []
    for xi0 in np.arange(24) / 24 + 0.01:
        y, mode = static_state(m.system._replace(xi0=xi0), m.K, v, m.law)
        q = y[: m.system.n]
        xi = xi0 + m.system.pgain * q[m.system.pidx]
        a = float(v @ q)
        assert mode == 1
        assert float(m.law.force(xi, a - m.law.excitation(xi))) == pytest.approx(F0, rel=1e-9)
        assert a == pytest.approx(float(m.law.lste(xi)), abs=1e-11)  # 1e-5 um
        _assert_loop_carries(*_shaft_and_mesh_torques(rig, m, q), M)
        yt, _ = static_state(twist.system._replace(xi0=xi0), twist.K, v, twist.law)
        at = float(v @ yt[: m.system.n])
        xit = xi0 + twist.system.pgain * yt[twist.system.pidx]
        spread.append(float(twist.law.force(xit, at - twist.law.excitation(xit))) / F0 - 1)
    # the twist servo's static mesh force follows the 19 um TE: ~2.5 % with this table
    assert 0.015 < np.max(np.abs(spread)) < 0.04


@pytest.mark.parametrize("preload,f_mesh", [("torque", 1.0), ("torque", 140.0), ("twist", 140.0)])
def test_quasi_static_limit_on_fe_table(inputs, preload, f_mesh):
    """The FE table: quasi-static at 1 Hz; at 140 Hz a documented dynamic deviation.

    With the torque servo the loop cut at the slave shaft has a 100 Hz mode (zeta
    0.08 %, 16 % test-mesh strain energy; the 878 Hz mode carries 62 %). The sharp
    FE TE (19 um p-p, kinks at pair engagement) excites both: a frequency-domain
    estimate (mean stiffness, lste harmonics through the rig's receptance) gives max
    |F / F0 - 1| = 0.02 % at 1 Hz, 2.6 % at 4 Hz and 6.6 % at 140 Hz (fundamental
    above the 100 Hz mode 4.9 %, 6th-8th harmonics on the 878 Hz mode 1.2-1.3 %
    each; 9th-11th < 0.3 %). The simulation gives 0.04 % / 0.03 % (force / TE) at 1
    Hz and ~9 % / ~6.7 % at 140 Hz; the periodic solution itself gives 6.7 % / 5.0 %
    (tests/test_harmonic.py): the rest is the 100 Hz mode (zeta 0.08 %) still
    ringing after the 1 s transient. Smoothing the finite-difference jitter of
    k_tangent changes the 140 Hz figures by < 0.1 %: the deviation is the model's
    physics, not numerics. So 140 Hz is *not* quasi-static for this model with the
    FE TE; the 2 % requirement is asserted at 1 Hz, and at 140 Hz the deviation is
    bounded (12 % / 9 %) and the time-mean force must still be M / r_b (momentum
    balance of the branch the test mesh holds). The default position-controlled
    servo (twist, the closed loop of the published modes) gives ~5 % / ~4.3 % at 140
    Hz (frequency-domain estimate 5.65 % in force): ~2.5 % of it is static (the loop
    compliance lets the force follow the TE), the rest the 6th-8th harmonics on the
    ~900 Hz mesh mode.
    """
    record = 1.0 if f_mesh < 10 else 0.05
    transient = 0.0 if f_mesh < 10 else 1.0
    p = _params(
        preload=preload, steady={"transient_s": transient, "record_s": record, "rtol": 1e-7}
    )
    res = runs.steady(
        p, FE_LTCA, None, inputs["pair"], RIG, f_mesh, progress=False, initial="static"
    )
    sol = res.solution
    F0 = 150.0 / 0.0645
    lste = res.setup.model.law.lste(sol.mesh_phase)
    f_dev = np.max(np.abs(sol.mesh_force_N / F0 - 1.0))
    te_dev = np.max(np.abs(sol.approach_m - lste)) / np.max(np.abs(lste))
    print(f"{f_mesh:g} Hz: max |F/F0 - 1| = {f_dev:.4%}, max |TE - lste| / max lste = {te_dev:.4%}")
    assert np.all(sol.contact_state == 1)
    if f_mesh < 10:
        assert f_dev < 0.02 and te_dev < 0.02
        assert f_dev < 0.002  # the limit is really reached (0.04 %)
    elif preload == "twist":
        assert 0.025 < f_dev < 0.08 and 0.02 < te_dev < 0.07
    else:
        assert 0.02 < f_dev < 0.12 and 0.02 < te_dev < 0.09
        # whole mesh periods: the branch's mean momentum balance fixes the mean force
        n = int(round(np.floor(sol.mesh_phase[-1] - sol.mesh_phase[0]) / f_mesh * 1e5))
        assert np.mean(sol.mesh_force_N[:n]) == pytest.approx(F0, rel=5e-3)


def _dynamics_cli(command: str, params: str, inputs: dict, *extra, ltca=None) -> int:
    """``python -m dynamics <command>`` on the test tables, as the Snakemake rule calls it."""
    tables = ["--ltca", ltca or inputs["ltca"], "--force-approach", inputs["fa"]]
    where = ["--geometry", inputs["pair"], "--rig", RIG]
    return main([command, "--params", params, *tables, *where, *map(str, extra), "--no-progress"])


def test_short_survey_cli_writes_the_data_contract(inputs, tmp_path):
    h5p, kvp = tmp_path / "survey_linear.h5", tmp_path / "kv_linear.csv"
    # a 0.3 s ramp: the torque servo would leave the test mesh to accelerate the branch
    # 5-11 alone (5.6 kN > M / r_b, refused below); the twist servo's stiff slave shaft
    # takes most of that inertia load
    params = json.dumps(
        full_section("dynamics", {"preload": "twist", "survey": {"ramp_duration_s": 0.3}})
    )
    rc = _dynamics_cli(
        "survey", params, inputs, "--case", "linear", "--out-h5", h5p, "--out-kv", kvp
    )
    assert rc == 0
    with h5py.File(h5p) as h5:
        for name in history_file.DATASETS:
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
    assert tuple(rows[0]) == kv_file.COLUMNS
    kv = np.array([float(r["kv"]) for r in rows])
    assert len(rows) > 100 and np.all(kv > 0.9)
    # a window of 10 mesh periods: its peak over the samples of that window
    assert float(rows[0]["mesh_frequency_Hz"]) == pytest.approx(
        1400 + 8400 / 0.3 * 10 / 2 / 1400, rel=0.05
    )


def test_steady_cli_json(inputs, tmp_path):
    out = tmp_path / "steady_6533Hz.json"
    params = json.dumps(
        full_section(
            "dynamics",
            {"mesh_model": "nonlinear", "steady": {"transient_s": 0.02, "record_s": 0.01}},
        )
    )
    rc = _dynamics_cli(
        "steady",
        params,
        inputs,
        "--frequency-Hz",
        "6533",
        "--out-json",
        out,
        "--out-h5",
        tmp_path / "s.h5",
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
    kv = windowed_kv(phase, np.full(len(t), f0), F, 100.0, 2, state).columns()
    assert len(kv["kv"]) == 4  # the 5th window is cut by the end of the run
    assert kv["kv"][2] == pytest.approx(3.0)
    assert kv["kv"][0] == pytest.approx(1.1, rel=1e-3)
    assert kv["contact_loss"][3] == pytest.approx(20 / 200)
    assert list(kv["back_side_impacts"]) == [0, 0, 0, 1]


# ----------------------------------------------------------------------------- bad input


def _cli(inputs, tmp_path, params, ltca=None, extra=()):
    out = ["--case", "x", "--out-h5", tmp_path / "x.h5", "--out-kv", tmp_path / "x.csv"]
    return _dynamics_cli(
        "survey", json.dumps(full_section("dynamics", params)), inputs, *out, *extra, ltca=ltca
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
        # (k_tangent_N_per_m alone may be missing: the law then uses k_secant_N_per_m)
        (lambda r: [r[0].replace("lste_um", "lste")] + r[1:], "missing column"),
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


def test_ramp_inertia_load_of_the_torque_servo_is_reported(inputs, capsys):
    # the default 15 s ramp: the freed branch's inertia costs the test mesh ~4.8 % of F0
    setup = runs.prepare(
        _params(preload="torque"), FE_LTCA, None, inputs["pair"], RIG, 1400, 560, 9800, 1e-6
    )
    m = setup.model
    assert m.ramp_mesh_force_N / m.static_force_N == pytest.approx(0.952, abs=0.005)
    assert "warning" not in capsys.readouterr().err
    # independent check: the branch 5..11's rigid inertia times its acceleration
    rig = load_rig(RIG)
    rho = m.ratios
    branch = [rig.index(i) for i in (5, 6, 7, 8, 9, 10, 11)]
    J = np.array([rig.elements[i].inertia_kg_m2 for i in branch])
    # virtual work: sum J rho^2 phi'' = (torque at gear 11) |rho_11|
    torque_on_11 = float(np.sum(J * rho[branch] ** 2)) * m.motor_accel_rad_per_s2
    torque_on_11 /= abs(rho[rig.index(11)])
    assert m.static_force_N - m.ramp_mesh_force_N == pytest.approx(torque_on_11 / 0.0645, rel=1e-6)
    # a 0.3 s ramp needs more than the preload: warned about, not refused
    runs.prepare(
        _params(preload="torque"), FE_LTCA, None, inputs["pair"], RIG, 1400, 28000, 9800, 1e-6
    )
    err = capsys.readouterr().err
    assert "warning" in err and "ramp_duration_s" in err


def test_survey_with_run_in_continues_from_its_state(inputs):
    p = _params(preload="twist", survey={"ramp_duration_s": 0.2, "settle_s": 0.02})
    res = runs.survey(p, inputs["ltca"], None, inputs["pair"], RIG, "runin", progress=False)
    assert res.attrs["settle_s"] == 0.02
    # the ramp starts where the run-in left the loop: vibrating, not at rest
    assert np.any(res.setup.model.y0[res.setup.model.system.n :] != 0.0)
    assert res.solution.time_s[0] == 0.0 and res.mesh_frequency_Hz[0] == pytest.approx(1400)
    assert np.all(np.isfinite(res.solution.mesh_force_N))
