"""Harmonic balance: the periodic steady state as an independent reference.

The time integration started on the harmonic-balance orbit must stay on it (no
transient to discard, so this checks the integrator on the real FE table at a
steady speed to ~1e-7 of the static force), and the 140 Hz deviation from
``M / r_b`` that the steady runs show is the periodic solution of the equations.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from dynamics import runs
from dynamics.harmonic import periodic_response
from pipeline.config import section_defaults
from pipeline.params import full_section
from tests.conftest import RIG, ROOT, run_from_orbit

FE_LTCA = str(ROOT / "tests" / "data" / "fe_ltca_150Nm.csv")


@pytest.fixture(scope="module")
def pair(tmp_path_factory):
    p = tmp_path_factory.mktemp("hb") / "pair.json"
    p.write_text(json.dumps({"gears": {"a": {"teeth": 56}}, "backlash_mm": 0.075}))
    return str(p)


def _model(pair, preload, f_mesh, rtol=1e-8):
    p = section_defaults("dynamics")
    p["preload"] = preload
    setup = runs.prepare(p, FE_LTCA, None, pair, RIG, f_mesh, 0.0, f_mesh, rtol)
    m = setup.model
    m.system = m.system._replace(pgain=0.0)  # the reference's rigid mesh phase
    return setup, m


@pytest.mark.parametrize(
    "preload,f_mesh", [("twist", 140.0), ("torque", 140.0), ("twist", 2674.0), ("twist", 6533.0)]
)
def test_integrator_stays_on_the_harmonic_balance_orbit(pair, preload, f_mesh):
    setup, m = _model(pair, preload, f_mesh)
    pr = periodic_response(m, f_mesh, n_harmonics=100)
    sol = run_from_orbit(setup, m, pr, f_mesh)
    F0 = m.static_force_N
    assert np.all(sol.contact_state == 1)
    dF = np.max(np.abs(sol.mesh_force_N - pr.mesh_force(sol.time_s))) / F0
    da = np.max(np.abs(sol.approach_m - pr.approach(sol.time_s)))
    assert dF < 1e-6
    assert da < 1e-11  # m: 1e-5 um of a 19 um p-p TE


def test_harmonic_balance_static_limit_and_truncation(pair):
    """Torque servo, 0.05 Hz: the periodic solution is the FE statics (F0, lste)."""
    _, m = _model(pair, "torque", 0.05)
    pr = periodic_response(m, 0.05, n_harmonics=100)
    t = np.linspace(0.0, 20.0, 2001)
    F0 = m.static_force_N
    assert np.max(np.abs(pr.mesh_force(t) / F0 - 1.0)) < 2e-4
    lste = m.law.lste(m.system.xi0 + 0.05 * t)
    assert np.max(np.abs(pr.approach(t) - lste)) < 2e-9  # 0.002 um of a 19 um p-p TE
    # truncation: 100 vs 160 harmonics at 140 Hz
    _, m = _model(pair, "twist", 140.0)
    t = np.linspace(0.0, 1 / 140.0, 1001)
    a = periodic_response(m, 140.0, n_harmonics=100).mesh_force(t)
    b = periodic_response(m, 140.0, n_harmonics=160, n_fft=8192).mesh_force(t)
    assert np.max(np.abs(a - b)) < 2e-4 * F0


@pytest.mark.parametrize("preload", ["twist", "torque"])
def test_140_hz_deviation_is_the_periodic_solution(pair, preload):
    """The paper's "140 Hz is quasi-static" against the FE table, decided by the reference.

    The periodic solution itself (no integrator) deviates from ``M / r_b`` by
    4.9 % (twist servo: 2.5 % static through the loop compliance plus the 6th-8th
    mesh harmonics on the ~900 Hz mesh mode) and 6.7 % (torque servo: the
    fundamental above the freed branch's 100 Hz mode), so the 2 % requirement
    cannot hold at 140 Hz for this TE (docs/published-model.md, "The quasi-static check"); the
    steady run, started from rest and after its 1 s transient, agrees with it.
    """
    setup, m = _model(pair, preload, 140.0, rtol=1e-7)
    F0 = m.static_force_N
    t = np.linspace(0.0, 1 / 140.0, 2001)
    dev = np.max(np.abs(periodic_response(m, 140.0).mesh_force(t) / F0 - 1.0))
    expected = {"twist": 0.0493, "torque": 0.0674}[preload]
    assert dev == pytest.approx(expected, abs=0.002)
    if preload == "twist":  # the torque servo's 100 Hz mode (zeta 0.08 %) rings for seconds
        p = section_defaults("dynamics")
        p.update(preload=preload)
        p["steady"].update(transient_s=1.0, record_s=0.05, rtol=1e-7)
        res = runs.steady(p, FE_LTCA, None, pair, RIG, 140.0, progress=False, initial="static")
        run_dev = np.max(np.abs(res.solution.mesh_force_N / F0 - 1.0))
        assert run_dev == pytest.approx(dev, abs=0.002)


def test_harmonic_balance_refuses_what_it_cannot_solve(pair):
    _, m = _model(pair, "twist", 140.0)
    with pytest.raises(ValueError, match="n_fft"):
        periodic_response(m, 140.0, n_harmonics=100, n_fft=256)
    with pytest.raises(ValueError, match="f_mesh_Hz"):
        periodic_response(m, 0.0)
    m.system = m.system._replace(alpha=10.0)
    with pytest.raises(ValueError, match="constant speed"):
        periodic_response(m, 140.0)


def test_one_period_by_fft_matches_direct_evaluation(pair):
    _, m = _model(pair, "twist", 6533.0)
    pr = periodic_response(m, 6533.0, n_harmonics=60)
    t, a, F = pr.one_period(512)
    assert np.allclose(a, pr.approach(t), rtol=0, atol=1e-13)
    assert np.allclose(F, pr.mesh_force(t), rtol=0, atol=1e-6 * m.static_force_N)


@pytest.mark.parametrize("preload", ["twist", "torque"])
def test_periodic_curve_is_the_periodic_response_at_every_speed(pair, preload):
    """The curve's batched solve (n >= 0 only, frequency-independent parts once) gives the
    peaks of :func:`periodic_response` at each speed, across a batch boundary."""
    from dynamics.harmonic import periodic_curve

    _, m = _model(pair, preload, 2000.0)
    freqs = np.array([1400.0, 2640.0, 2755.0, 6533.0, 9800.0])
    curve = periodic_curve(m, freqs, n_harmonics=60, chunk=3)
    for i, f in enumerate(freqs):
        pr = periodic_response(m, f, n_harmonics=60)
        t, a, F = pr.one_period(1024)
        s = a - pr.excitation(pr.xi0 + f * t)
        assert curve.max_force_N[i] == pytest.approx(F.max(), rel=1e-12)
        assert curve.approach_ptp_m[i] == pytest.approx(np.ptp(a), rel=1e-10)
        assert curve.min_compression_m[i] == pytest.approx(s.min(), rel=1e-10)
    with pytest.raises(ValueError, match="f_mesh_Hz"):
        periodic_curve(m, np.array([100.0, 0.0]))


def test_periodic_cli_writes_the_steady_state_kv_curve(pair, tmp_path):
    from dynamics.__main__ import main
    from formats.kv import PERIODIC_COLUMNS
    from formats.kv import read_periodic as read_periodic_csv

    out = tmp_path / "kv_periodic_linear.csv"
    params = json.dumps(
        full_section(
            "dynamics",
            {
                "survey": {"mesh_frequency_start_Hz": 2500, "mesh_frequency_end_Hz": 2800},
                "periodic": {"resolution_Hz": 10, "n_harmonics": 60},
            },
        )
    )
    where = ["--ltca", FE_LTCA, "--geometry", pair, "--rig", RIG, "--no-progress"]
    assert main(["periodic", "--params", params, *where, "--out-csv", str(out)]) == 0
    assert out.read_text().splitlines()[0] == ",".join(PERIODIC_COLUMNS)
    t = read_periodic_csv(out)
    assert t["mesh_frequency_Hz"][0] == 2500 and t["mesh_frequency_Hz"][-1] == 2800
    assert len(t["kv"]) == 31 and np.all(t["contact_kept"] == 1)
    # the resonance of mode 13 (published 2647 Hz) inside the band, well above 1
    i = int(np.argmax(t["kv"]))
    assert 2600 < t["mesh_frequency_Hz"][i] < 2750 and t["kv"][i] > 1.3
    # each point is the periodic solution at that speed
    _, m = _model(pair, "twist", 2500.0)
    m.system = m.system._replace(pgain=0.0)
    _, _, F = periodic_response(m, 2500.0, n_harmonics=60).one_period(1024)
    assert t["kv"][0] == pytest.approx(F.max() / m.static_force_N, rel=1e-5)
    # no --ltca: a clear error, exit status 2
    assert main(["periodic", "--params", params, *where[2:], "--out-csv", str(out)]) == 2


def test_periodic_cli_paper_case_is_the_paper_law_under_the_pair(pair, tmp_path):
    """``periodic --case paper``: the published law with its pair preload, point by point."""
    from dynamics.__main__ import main
    from formats.kv import read_periodic as read_periodic_csv

    out = tmp_path / "kv_periodic_paper.csv"
    params = json.dumps(
        full_section(
            "dynamics",
            {
                "survey": {"mesh_frequency_start_Hz": 6500, "mesh_frequency_end_Hz": 6540},
                "periodic": {"resolution_Hz": 20, "n_harmonics": 60},
            },
        )
    )
    where = ["--ltca", FE_LTCA, "--geometry", pair, "--rig", RIG, "--no-progress"]
    args = ["periodic", "--params", params, *where, "--out-csv", str(out), "--case", "paper"]
    assert main(args) == 0
    t = read_periodic_csv(out)
    p = section_defaults("dynamics")
    p["mesh_model"] = "paper"
    setup = runs.prepare(p, FE_LTCA, None, pair, RIG, 6520.0, 0.0, 6520.0, 1e-6)
    m = setup.model
    assert m.preload == "pair" and m.law.model == "paper"
    m.system = m.system._replace(pgain=0.0)
    _, _, F = periodic_response(m, 6520.0, n_harmonics=60).one_period(1024)
    assert t["kv"][1] == pytest.approx(F.max() / m.static_force_N, rel=1e-5)
    # the linear curve at the same speed differs (another law, another preload)
    lin = tmp_path / "kv_periodic_linear.csv"
    assert main(["periodic", "--params", params, *where, "--out-csv", str(lin)]) == 0
    assert abs(read_periodic_csv(lin)["kv"][1] - t["kv"][1]) > 1e-3


def _damped_setup(pair, zeta, f_mesh):
    p = section_defaults("dynamics")
    p["preload"] = "twist"
    p["mesh_damping_ratio"] = zeta
    return runs.prepare(p, FE_LTCA, None, pair, RIG, f_mesh, 0.0, f_mesh, 1e-8)


@pytest.mark.parametrize("zeta", [0.0, 0.02, None])
def test_configured_zero_mesh_damping_reaches_the_model(pair, zeta):
    """``mesh_damping_ratio`` 0 (allowed by the schema) is an undamped mesh, not the rig
    file's ratio: the damper is ``2 zeta sqrt(k_mean m_eq)`` by hand, with the rig's 0.05
    only for ``null``."""
    from dynamics.rig import equivalent_mass, load_rig

    setup = _damped_setup(pair, zeta, 2000.0)
    rig = load_rig(RIG)
    ratio = 0.05 if zeta is None else zeta
    m_eq = equivalent_mass(rig, rig.test_mesh)
    c = 2.0 * ratio * np.sqrt(setup.model.law.stiffness.mean() * m_eq)
    assert setup.damping_ratio == ratio
    assert setup.model.system.c_mesh == pytest.approx(c, rel=1e-12, abs=0.0)


@pytest.mark.parametrize("zeta", [0.0, None])
def test_configured_zero_mesh_damping_reaches_the_run(pair, zeta):
    """With ``mesh_damping_ratio: 0``, integrated on the harmonic-balance orbit at 2000 Hz,
    the mesh force is the elastic force ``k(xi) s`` of the law at every output sample (no
    viscous part); with ``null`` (the rig's 0.05) the damper's share shows (> 0.1 % of F0).
    """
    f_mesh = 2000.0
    setup = _damped_setup(pair, zeta, f_mesh)
    m = setup.model
    m.system = m.system._replace(pgain=0.0)
    sol = run_from_orbit(setup, m, periodic_response(m, f_mesh, n_harmonics=60), f_mesh)
    assert np.all(sol.contact_state == 1)
    elastic = m.law.force(sol.mesh_phase, sol.approach_m - sol.excitation_m)
    viscous = np.max(np.abs(sol.mesh_force_N - elastic)) / m.static_force_N
    if zeta == 0.0:
        assert viscous < 1e-9
    else:
        assert viscous > 1e-3
