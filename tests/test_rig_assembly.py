"""The rig assembly for one run (``rig_model``) against hand statics of the Table 4 rig.

References written from the rig file and the equations, not from the code's
intermediate results: the speed ratios of the loop from the base radii
(172 / 56 at the test gears), the test-mesh damper ``2 zeta sqrt(k m_eq)`` with
``m_eq = J / (2 r_b^2)`` for two equal test gears, the d'Alembert load
``-J_i rho_i phi''`` of a speed ramp, the closed loop's shaft torques (the mesh
torque scaled by the speed ratio, nothing in the motor's branch), the servo's
stiffness (the rig without its slave shaft), the ramp's mesh force from the
freed branch's inertia, and the contact mode of the start state.
"""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest
import yaml

from dynamics.assembly import rig_model
from dynamics.equations import NumpyRHS
from dynamics.meshtable import LtcaTable, linear_law
from dynamics.rig import assemble, load_rig, rig_from_dict
from dynamics.statics import rest_contact_mode
from tests.conftest import ROOT

RIG = ROOT / "data" / "rig_table4.yaml"
K_MESH = 30.8e6  # N/m
R_B = 0.0645  # m, both test gears
J_TEST = 0.0063  # kg m^2, both test gears
F0 = 150.0 / R_B
TEETH = 56
RHO11 = 172.0 / 56.0  # 3-4: -1 (equal radii), 5-6: -172/56, shafts keep the ratio
RHO = {1: 1.0, 2: 1.0, 3: 1.0, 4: -1.0, 5: -1.0, 17: -RHO11}
RHO.update({i: RHO11 for i in range(6, 12)})
RHO.update({i: -RHO11 for i in range(12, 17)})
ALPHA = 1000.0  # Hz/s: about -200 N on the test mesh under the torque servo
BRANCH = range(5, 12)  # what cutting the slave shaft 4-5 frees: held by the test mesh only


@pytest.fixture(scope="module")
def rig():
    return load_rig(RIG)


def constant_law(k: float = K_MESH, ripple_m: float = 0.0):
    """Linear law with constant stiffness, excitation ``ripple cos(2 pi xi)``."""
    n = 64
    phase = np.arange(n) / n
    lste = F0 / k + ripple_m * np.cos(2 * math.pi * phase)
    return linear_law(LtcaTable(phase, lste, None, np.full(n, k), "constant"), F0)


def model(rig, preload: str, alpha: float = 0.0, law=None, b: float = 40e-6):
    law = constant_law() if law is None else law
    return rig_model(rig, law, TEETH, b, 0.05, 3000.0, alpha, preload=preload)


def v_free(m) -> np.ndarray:
    v = np.zeros(m.system.n)
    for d, r in zip(m.system.mi, m.system.mr, strict=True):
        v[int(d)] += float(r)
    return v


def stiffness_without_motor(rig, k: float) -> np.ndarray:
    return assemble(rig, k_test_N_per_m=k).K[1:, 1:]  # element 1 (the motor) is the first


def rig_without_slave_shaft():
    raw = yaml.safe_load(RIG.read_text())
    raw = copy.deepcopy(raw)
    raw["connections"] = [c for c in raw["connections"] if c["between"] != [4, 5]]
    return rig_from_dict(raw)


@pytest.mark.parametrize("preload", ["torque", "twist", "pair"])
def test_mesh_damper_and_rigid_speed_ramp(rig, preload):
    alpha = ALPHA
    m = model(rig, preload, alpha)
    assert m.preload_shaft == (4, 5)
    assert m.system.c_mesh == pytest.approx(
        2 * 0.05 * math.sqrt(K_MESH * J_TEST / (2 * R_B**2)), rel=1e-12
    )
    assert (m.system.half_backlash, m.system.f0, m.system.alpha) == (40e-6, 3000.0, alpha)
    # mesh phase cycles per rad of gear 11: z / (2 pi), positive since rho_11 > 0
    assert m.system.pgain == pytest.approx(TEETH / (2 * math.pi), rel=1e-12)
    # f = z rho_11 phi' / (2 pi) rises at alpha
    phi_dd = 2 * math.pi * alpha / (TEETH * RHO11)
    assert m.motor_accel_rad_per_s2 == pytest.approx(phi_dd, rel=1e-12)
    assert m.mesh_rigid_accel == pytest.approx((RHO11 * phi_dd, -RHO11 * phi_dd), rel=1e-12)
    J = {e.id: e.inertia_kg_m2 for e in rig.elements}
    expected = [-J[i] * RHO[i] * phi_dd for i in range(2, 18)]
    assert m.inertia_load == pytest.approx(expected, rel=1e-12)


def test_twist_preload_closed_loop_statics(rig):
    """Mesh force F0 at rest; every loop shaft carries F0 r_b (rho_11 / rho); the motor nothing."""
    m = model(rig, "twist")
    q = np.r_[0.0, m.y_ref[: m.system.n]]  # the motor at 0
    assert K_MESH * float(v_free(m) @ q[1:]) == pytest.approx(F0, rel=1e-9)
    for c in rig.connections:
        if c.kind != "shaft":
            continue
        twist = q[rig.index(c.a)] - q[rig.index(c.b)]
        if (c.a, c.b) == m.preload_shaft:
            twist -= m.preload_twist_rad  # the imposed twist is not elastic
        t = c.stiffness * twist
        if c.a in (1, 2):
            assert abs(t) < 1e-9 * 150.0, c.label
        else:
            assert abs(t) == pytest.approx(150.0 * RHO11 / abs(RHO[c.a]), rel=1e-7), c.label


def test_torque_servo_replaces_the_slave_shaft(rig):
    m = model(rig, "torque")
    cut = assemble(rig_without_slave_shaft(), k_test_N_per_m=K_MESH)
    assert np.allclose(m.K, cut.K_rest[1:, 1:], rtol=0, atol=1e-12 * np.abs(cut.K_rest).max())
    assert np.allclose(m.C, cut.C_rest[1:, 1:], rtol=0, atol=1e-12 * np.abs(cut.C_rest).max())
    # the pair held by the servo: F0 carried to gear 5 through the freed branch
    # branch statics (rigid mode rho): -T rho_5 - r_b F0 rho_11 = 0
    assert m.preload_torque_Nm == pytest.approx(-150.0 * RHO11 / RHO[5], rel=1e-9)


def ramp_statics(rig, m, preload: str, inertia_load: np.ndarray) -> float:
    """Static test-mesh force of the running loop under its static load plus ``inertia_load``.

    ``K q + v F = load`` with ``F = k v . q`` (constant law, no excitation): the
    statics of the equations of motion (``acc = load - K q - v F``) at rest.
    """
    v = v_free(m)
    n = m.system.n
    if preload == "twist":
        K = stiffness_without_motor(rig, K_MESH)
        a, b = (rig.index(i) - 1 for i in m.preload_shaft)
        kp = next(c.stiffness for c in rig.connections if (c.a, c.b) == m.preload_shaft)
        static = np.zeros(n)
        static[a], static[b] = kp * m.preload_twist_rad, -kp * m.preload_twist_rad
    else:
        K = stiffness_without_motor(rig, K_MESH)
        static = F0 * v  # the external pair: 150 N m on each test gear
    q = np.linalg.solve(K, static + inertia_load)
    return K_MESH * float(v @ q)


def test_ramp_mesh_force_torque_servo(rig):
    """The freed branch is accelerated by the test mesh alone.

    ``F r_11 rho_11`` balances the branch's inertia torques reduced to the motor's
    rotation: ``F = F0 - phi'' sum_branch J_i rho_i^2 / (rho_11 r_b)``.
    """
    m = model(rig, "torque", ALPHA)
    phi_dd = m.motor_accel_rad_per_s2
    J = {e.id: e.inertia_kg_m2 for e in rig.elements}
    ref = F0 - phi_dd * sum(J[i] * RHO[i] ** 2 for i in BRANCH) / (RHO11 * R_B)
    assert F0 - ref > 0.05 * F0
    assert m.ramp_mesh_force_N == pytest.approx(ref, rel=1e-9)


@pytest.mark.parametrize("preload", ["twist", "pair"])
def test_ramp_mesh_force_size_closed_loop(rig, preload):
    """The size of the ramp's correction under the loop-closing preloads (its sign: below)."""
    m = model(rig, preload, ALPHA)
    at_rest = ramp_statics(rig, m, preload, np.zeros(m.system.n))
    ref = ramp_statics(rig, m, preload, m.inertia_load)
    assert m.mean_static_force_N == pytest.approx(at_rest, rel=1e-9)
    assert abs(ref - at_rest) > 1e-3 * F0
    assert abs(m.ramp_mesh_force_N - at_rest) == pytest.approx(abs(ref - at_rest), rel=1e-7)


@pytest.mark.parametrize("preload", ["twist", "pair"])
def test_ramp_mesh_force_closed_loop(rig, preload):
    """The ramp's d'Alembert load adds to the mesh force (the mesh a spring in parallel)."""
    m = model(rig, preload, ALPHA)
    ref = ramp_statics(rig, m, preload, m.inertia_load)
    assert m.ramp_mesh_force_N == pytest.approx(ref, rel=1e-7)


@pytest.mark.parametrize("preload", ["torque", "pair"])
def test_start_state_is_at_rest_in_the_ramp_statics(rig, preload):
    m = model(rig, preload, ALPHA)
    n = m.system.n
    q0 = m.y0[:n]
    assert np.all(m.y0[n:] == 0.0)
    if preload == "torque":
        K = assemble(rig_without_slave_shaft(), k_test_N_per_m=K_MESH).K[1:, 1:]
        a, b = (rig.index(i) - 1 for i in m.preload_shaft)
        static = np.zeros(n)
        static[a], static[b] = m.preload_torque_Nm, -m.preload_torque_Nm
    else:
        K = stiffness_without_motor(rig, K_MESH)
        static = F0 * v_free(m)
    # the equations of motion carry the static load plus the ramp's d'Alembert load
    assert np.asarray(m.system.load) == pytest.approx(static + m.inertia_load, rel=1e-12)
    residual = K @ q0 - static - m.inertia_load
    assert np.abs(residual).max() < 1e-9 * np.abs(static).max()


@pytest.mark.parametrize("preload", ["torque", "twist", "pair"])
def test_start_state_has_no_acceleration_under_the_ramp_load(rig, preload):
    """At the start state (at rest, constant mesh law) the equations of motion give
    q'' = 0 under every servo law: the ramp's deflection includes the mesh spring."""
    m = model(rig, preload, ALPHA)
    n = m.system.n
    rhs = NumpyRHS(m.system, m.law, m.M, m.K, m.C)
    acc = rhs(0.0, m.y0)[n:]
    scale = np.abs(np.asarray(m.system.load) / m.M).max()
    assert np.abs(acc).max() < 1e-9 * scale
    assert m.mode0 == 1


def test_start_contact_mode_follows_the_gap(rig):
    """1 in contact, 0 in the free play, -1 at or past the back flank (s <= -2 b)."""
    law = constant_law(ripple_m=2 * F0 / K_MESH)  # the mesh is open at phase 0
    m = model(rig, "torque", law=law)
    n = m.system.n
    s0 = float(v_free(m) @ m.y0[:n] - law.excitation(m.system.pgain * m.y0[m.system.pidx]))
    assert s0 < -1e-6
    assert model(rig, "torque", law=law, b=-s0 / 1.5).mode0 == 0
    assert model(rig, "torque", law=law, b=-s0 / 3.0).mode0 == -1


def test_rest_contact_mode_thresholds(rig):
    """The start mode switches at s = 0 (drive flank) and s = -2 b (back flank)."""
    b = 40e-6
    m = model(rig, "torque", b=b)
    P, law = m.system, m.law
    q0 = m.y0[: P.n]
    d12, r12 = int(P.mi[1]), float(P.mr[1])
    s0 = float(v_free(m) @ q0 - law.excitation(P.pgain * q0[P.pidx]))

    def mode_at(s: float) -> int:
        q = q0.copy()
        q[d12] += (s - s0) / r12
        return rest_contact_mode(P, law, q)

    eps = 1e-10
    assert [mode_at(x) for x in (eps, -eps, -2 * b + eps, -2 * b - eps)] == [1, 0, 0, -1]


def test_preload_sizes_of_each_servo_law(rig):
    """Pair: 150 N m on gear 11, no twist; twist: the loop's compatibility; torque: no twist."""
    pair = model(rig, "pair")
    assert (pair.preload_torque_Nm, pair.preload_twist_rad) == (pytest.approx(150.0), 0.0)
    assert model(rig, "torque").preload_twist_rad == 0.0
    twist = model(rig, "twist")
    kp = next(c.stiffness for c in rig.connections if (c.a, c.b) == (4, 5))
    assert twist.preload_torque_Nm == pytest.approx(kp * twist.preload_twist_rad, rel=1e-12)
    # compatibility around the loop: the locked-in twist is the loop torque at the slave
    # shaft (150 N m rho_11 / |rho_4|) times the loop's series compliance at that shaft,
    # sum L_i^2 / k_i (L_i: the load of spring i per unit slave-shaft torque)
    h = 0.0
    for c in rig.connections:
        if c.a in (1, 2):
            continue  # the motor's branch is not in the loop
        torque = abs(RHO[4] / RHO[c.a])
        load = torque / rig.element(c.a).base_radius_m if c.kind == "mesh" else torque
        h += load**2 / c.stiffness
    tau = 150.0 * RHO11 / abs(RHO[4])
    assert abs(twist.preload_twist_rad) == pytest.approx(tau * h, rel=1e-9)
    for m in (pair, twist):
        assert m.system.contact == 1  # unilateral: the run's mesh has backlash


def test_first_motor_is_the_speed_source():
    raw = yaml.safe_load(RIG.read_text())
    for e in raw["elements"]:
        if e["id"] == 2:
            e["kind"] = "motor"  # a second "motor": the first listed drives the loop
    m = model(rig_from_dict(raw), "torque")
    assert m.free.tolist() == list(range(1, 17))
    for e in raw["elements"]:
        if e["kind"] == "motor":
            e["kind"] = "joint"  # no motor: the first element is the speed source
    assert model(rig_from_dict(raw), "torque").free.tolist() == list(range(1, 17))


def test_pair_that_barely_closes_the_mesh():
    """Constant e above the loop's approach h F0 less 0.5 N / k: F = 0.5 N / (1 + k h).

    ``h`` the loop compliance without the mesh (from the rig's matrices); with
    ``e`` above ``h F0`` the pair cannot close the mesh and the model says so.
    """
    rig = load_rig(RIG)
    K = assemble(rig).K_rest[1:, 1:]
    v = np.zeros(16)
    v[rig.index(11) - 1], v[rig.index(12) - 1] = R_B, R_B
    h = float(v @ np.linalg.solve(K, v))
    n = 32
    phase = np.arange(n) / n

    def law(offset_m: float):
        lste = np.full(n, F0 / K_MESH + offset_m)  # linear law: e = lste - F0 / k
        return linear_law(LtcaTable(phase, lste, None, np.full(n, K_MESH), "constant"), F0)

    m = model(rig, "pair", law=law(h * F0 - 0.5 / K_MESH))
    assert m.mean_static_force_N == pytest.approx(0.5 / (1 + K_MESH * h), rel=1e-6)
    with pytest.raises(ValueError, match="do not close the test mesh"):
        model(rig, "pair", law=law(h * F0 + 1e-6))


def test_pair_mean_force_is_the_phase_mean_of_the_parallel_springs():
    """Under the pair preload a linear law in contact gives the closed form
    ``F = (h F0 mean(k) - mean(k e)) / (1 + h mean(k))`` (``a = h (F0 - F)``), here with a
    stiffness and an excitation that both ripple over the mesh cycle (means by quad)."""
    from scipy.integrate import quad

    from dynamics.assembly import pair_mean_force

    n = 64
    phase = np.arange(n) / n
    k = K_MESH * (1.0 + 0.3 * np.cos(2 * math.pi * phase))
    lste = 2e-6 + 1e-6 * np.sin(2 * math.pi * phase)
    law = linear_law(LtcaTable(phase, lste, None, k, "ripple"), F0)
    h = 1.0 / (4.5 * K_MESH)  # the loop ~4.5x more compliant than the mesh
    k_bar = quad(lambda x: float(law.stiffness(x)), 0.0, 1.0, limit=200)[0]
    ke = quad(lambda x: float(law.stiffness(x) * law.excitation(x)), 0.0, 1.0, limit=200)[0]
    ref = (h * F0 * k_bar - ke) / (1.0 + h * k_bar)
    assert pair_mean_force(law, h) == pytest.approx(ref, rel=1e-6)
    # the phase matters: the force at one phase differs by far more than the tolerance
    at0 = (h * F0 * k[0] - k[0] * lste[0]) / (1.0 + h * k[0])
    assert abs(at0 - ref) > 1e-2 * ref
