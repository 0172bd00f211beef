"""The published mesh law (``paper``) and the published preload (``pair``).

References are independent of the code under test: closed forms written from the
equations (static state of the paper law, the pair's statics with the loop's
series compliance from the gear ratios), the harmonic balance against the time
integration, and the three laws against each other on tables where they must
agree (constant stiffness and TE).
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from dynamics import runs
from dynamics.assembly import loop_compliance, rig_model
from dynamics.harmonic import periodic_response
from dynamics.integrator import integrate
from dynamics.meshtable import (
    ForceApproachTable,
    LtcaTable,
    linear_law,
    load_ltca,
    nonlinear_law,
    paper_law,
)
from dynamics.rig import assemble, load_rig, loop_ratios
from dynamics.statics import static_state
from pipeline.config import section_defaults
from tests.conftest import F0, R_B, RIG, ROOT, run_from_orbit

FE_LTCA = str(ROOT / "tests" / "data" / "fe_ltca_150Nm.csv")


@pytest.fixture(scope="module")
def rig():
    return load_rig(RIG)


@pytest.fixture(scope="module")
def pair_json(tmp_path_factory):
    p = tmp_path_factory.mktemp("paper") / "pair.json"
    p.write_text(json.dumps({"gears": {"a": {"teeth": 56}}, "backlash_mm": 0.075}))
    return str(p)


def _v(model) -> np.ndarray:
    v = np.zeros(model.system.n)
    for d, r in zip(model.system.mi, model.system.mr, strict=True):
        v[int(d)] += float(r)
    return v


def _series_compliance(rig) -> float:
    """Loop compliance seen by the test mesh, ``sum L_i^2 / k_i`` over the loop's springs.

    ``L_i`` is the load in spring ``i`` per unit test-mesh force (the torque
    ``r_b11`` scaled by the speed ratios; a mesh's force is its torque over the
    base radius). The motor's branch (1-2, 2-3) carries nothing under a pair that
    does no work on the rigid rotation.
    """
    rho = loop_ratios(rig)
    test = rig.test_mesh
    i11 = rig.index(test.a)
    r11 = rig.element(test.a).base_radius_m
    h = 0.0
    for c in rig.connections:
        if c is test or 1 in (c.a, c.b) or {c.a, c.b} == {2, 3}:
            continue
        ia = rig.index(c.a)
        torque_a = r11 * abs(rho[i11] / rho[ia])
        if c.kind == "mesh":
            load = torque_a / rig.element(c.a).base_radius_m
        else:
            load = torque_a
        h += load**2 / c.stiffness
    return h


def _constant_tables(k: float, n: int = 32):
    """LTCA and force-approach tables with constant stiffness ``k`` and no TE ripple."""
    phase = np.arange(n) / n
    ltca = LtcaTable(
        phase,
        np.full(n, F0 / k),
        np.zeros(n),
        np.full(n, k),
        "constant",
        np.full(n, k),
    )
    loads = np.linspace(0.0, 3.0 * F0, 7)
    fa = ForceApproachTable(phase, [loads] * n, [loads / k] * n, "constant")
    return ltca, fa


def test_pair_preload_statics_mesh_loop_and_motor(rig):
    """Pair on 11/12: the mesh takes k h / (1 + k h) of M, the loop the rest, the motor 0."""
    k = 30.8e6
    ltca, _ = _constant_tables(k)
    law = linear_law(ltca, F0)  # e = lste - F0 / k = 0
    m = rig_model(rig, law, 56, 37.5e-6, 0.05, 1000.0, preload="pair", initial="static")
    h = _series_compliance(rig)
    assert loop_compliance(m.K, _v(m)) == pytest.approx(h, rel=1e-9)
    share = k * h / (1.0 + k * h)
    assert m.mean_static_force_N / F0 == pytest.approx(share, rel=1e-9)
    # the static state itself: mesh force, loop torques, motor reaction
    y0 = m.y0
    q = np.zeros(rig.n_dof)
    q[m.free] = y0[: m.system.n]
    F = k * float(_v(m) @ y0[: m.system.n])
    assert F / F0 == pytest.approx(share, rel=1e-9)
    loop_torque = 150.0 - R_B * F  # what goes around the loop, at gear 11's speed
    rho = loop_ratios(rig)
    i11 = rig.index(11)
    for c in rig.connections:
        if c.kind != "shaft":
            continue
        t = c.stiffness * (q[rig.index(c.a)] - q[rig.index(c.b)])
        if {c.a, c.b} & {1, 2} and c.a != 4:
            assert abs(t) < 1e-9 * 150.0, c.label  # motor branch: nothing
        else:
            scale = abs(rho[i11] / rho[rig.index(c.a)])
            assert abs(t) == pytest.approx(loop_torque * scale, rel=1e-7), c.label
    K_full = assemble(rig, k_test_N_per_m=k).K
    motor = rig.index(1)
    # the torque the speed source applies: its row of K q (q_motor = 0), mesh included
    assert abs(float(K_full[motor] @ q)) < 1e-9 * 150.0


def test_paper_law_static_state_closed_form(rig):
    """Paper law on the FE table at the table's phases: F = k (h F0 - lste) / (1 + k h).

    And with the torque servo the statics is determinate: F = F0 and the approach is
    ``lste + F0 / k_sec`` (= 2 lste: the FE deflection counted twice).
    """
    table = load_ltca(FE_LTCA)
    law = paper_law(table, F0)
    m = rig_model(rig, law, 56, 37.5e-6, 0.05, 1000.0, preload="pair")
    P = m.system._replace(pgain=0.0)  # the phase stays at the table's node
    h = loop_compliance(m.K, _v(m))
    for i in range(0, len(table.phase), 7):
        xi = float(table.phase[i])
        y, mode = static_state(P._replace(xi0=xi), m.K, _v(m), law)
        F = float(law.force(xi, _v(m) @ y[: P.n] - law.excitation(xi)))
        k, lste = table.k_secant_N_per_m[i], table.lste_m[i]
        assert mode == 1
        assert F == pytest.approx(k * (h * F0 - lste) / (1 + k * h), rel=1e-6)
    # the torque servo: the branch statics fixes F0 and the approach doubles lste
    mt = rig_model(rig, law, 56, 37.5e-6, 0.05, 1000.0, preload="torque")
    Pt = mt.system._replace(pgain=0.0)
    for i in (0, 20, 41):
        xi = float(table.phase[i])
        y, _ = static_state(Pt._replace(xi0=xi), mt.K, _v(mt), law)
        a = float(_v(mt) @ y[: Pt.n])
        # 2 lste when the table's k_sec lste is exactly this rig's M / r_b (the FE's base
        # radius differs from the rig file's by 0.06 %)
        assert a == pytest.approx(table.lste_m[i] + F0 / table.k_secant_N_per_m[i], rel=1e-6)
        assert a == pytest.approx(2.0 * table.lste_m[i], rel=1e-3)
    # and the static share of M through the mesh is about (k h - 1) / (k h + 1)
    kh = table.k_secant_N_per_m.mean() * h
    assert m.mean_static_force_N / F0 == pytest.approx((kh - 1) / (kh + 1), rel=0.03)


@pytest.mark.parametrize("f_mesh", [140.0, 6533.0])
def test_paper_law_harmonic_balance_matches_time_integration(pair_json, f_mesh):
    """Started on the periodic orbit of the paper law (pair preload), the integrator stays."""
    p = section_defaults("dynamics")
    p["mesh_model"] = "paper"
    setup = runs.prepare(p, FE_LTCA, None, pair_json, RIG, f_mesh, 0.0, f_mesh, 1e-8)
    m = setup.model
    assert m.preload == "pair" and m.law.model == "paper"
    m.system = m.system._replace(pgain=0.0)
    pr = periodic_response(m, f_mesh, n_harmonics=100)
    sol = run_from_orbit(setup, m, pr, f_mesh)
    assert np.all(sol.contact_state == 1)
    dF = np.max(np.abs(sol.mesh_force_N - pr.mesh_force(sol.time_s))) / F0
    assert dF < 1e-6
    # the published law's mean force is the pair's share, not M / r_b
    assert np.mean(sol.mesh_force_N) / F0 == pytest.approx(m.mean_static_force_N / F0, abs=0.02)


@pytest.mark.parametrize("preload", ["twist", "torque"])
def test_three_laws_agree_with_constant_tables(rig, preload):
    """Constant k and TE: the same free vibration; paper's approach offset by F0 / k.

    (The same preload for all three: under ``pair`` the paper law's static offset
    also changes the static force, see test_paper_law_static_state_closed_form.)
    """
    k = 30.8e6
    ltca, fa = _constant_tables(k)
    laws = {
        "linear": linear_law(ltca, F0),
        "nonlinear": nonlinear_law(fa, F0),
        "paper": paper_law(ltca, F0),
    }
    f = 3000.0
    out = {}
    for name, law in laws.items():
        m = rig_model(rig, law, 56, 37.5e-6, 0.05, f, preload=preload)
        y0 = m.y0.copy()
        d12 = int(m.system.mi[1])
        # 100 um less approach: the flanks start apart (static s = F0 / k = 75 um), a free
        # vibration through contact events
        y0[d12] -= 100e-6 / m.system.mr[1]
        atol = np.full(2 * m.system.n, 1e-13)
        atol[m.system.n :] *= 2 * math.pi * f
        sol = integrate(
            m.system, y0, 0, 0.0, 0.01, 1e-9, atol, 0.0, 1e-5, h_max=0.5 / f, y_ref=m.y_ref
        )
        out[name] = sol
    ref = out["linear"]
    assert np.ptp(ref.mesh_force_N) > 0.5 * F0  # the response is not trivial
    assert np.any(ref.contact_state == 0) and ref.n_events > 0  # through contact loss
    for name in ("nonlinear", "paper"):
        sol = out[name]
        assert np.max(np.abs(sol.mesh_force_N - ref.mesh_force_N)) < 1e-6 * F0, name
        offset = F0 / k if name == "paper" else 0.0
        assert np.max(np.abs(sol.approach_m - ref.approach_m - offset)) < 1e-12 + 1e-6 * F0 / k
