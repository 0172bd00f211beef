"""The rig's vibratory model of one run: free coordinates, preload, speed schedule.

:func:`rig_model` assembles the rig without the test mesh (:func:`dynamics.rig.assemble`),
drops the motor (a perfect speed source), sizes the servo preload, adds the test-mesh
law and the speed schedule and returns the :class:`RigModel` whose ``system``
(:func:`dynamics.equations.make_system`) the integrator runs; the static states come
from :mod:`dynamics.statics`. The equations are in :mod:`dynamics.equations`.

Preload
-------
The servo locks the loop torque in at the common shaft of the two
opposite-hand slave gears (the shaft connection whose ends are both non-test
gears; elements 4-5 in table 4). Two servo laws and the published pair,
``dynamics.preload``:

``torque``
    A force-controlled servo: it holds the *torque* in the slave shaft, not
    its twist (axially shifting opposite-hand helical gears with a constant
    actuator force twists the loop by whatever the teeth need while the torque
    stays put). The 4-5 connection is therefore a torque source: its elastic
    and damping terms leave ``K``/``C`` (the shaft's own compliance is in
    series with the actuator's free travel) and a constant pair ``+T`` on
    gear 4, ``-T`` on gear 5 (sign per loop) takes their place. The loop cut
    there is statically determinate, so in static equilibrium every element
    of the loop carries the loop torque scaled by the gear ratios and the test
    mesh carries ``F0 = M / r_b`` *exactly, at every phase, whatever the
    transmission error* -- the requirement of docs/model.md section 4.3 ("the locked-in loop
    torque M must appear in every element of the loop ... the test mesh then
    carries M / r_b"), and the reason the quasi-static run reproduces
    ``lste(xi)``. The pair must act on the slave shaft: the paper's pair on
    11/12 loads the test mesh through the loop's compliance and puts only part
    of M through the loop. With the motor a perfect speed source the static
    state is unique: the branch 5-6-...-11 is held by the test mesh alone
    (``K`` without the mesh is singular there, ``K + k v v^T`` is not).
    Dynamic consequences (measured, see tests/test_runs.py): the freed branch
    adds a 100 Hz mode (zeta 0.08 %, 16 % test-mesh strain energy) that the
    closed-loop modal analysis (dynamics.modal) does not have, and shifts the
    main mesh mode 900 -> 878 Hz; and during a speed ramp the test mesh alone
    accelerates the branch (``ramp_mesh_force_N``: -4.8 % of ``F0`` for the
    default 15 s survey).
``twist``
    A position-controlled servo: an imposed relative twist ``eps`` of that
    shaft, which stores ``k_p (theta_a - theta_b - eps)^2 / 2``. ``eps`` is
    sized once so that the loop closes with the test mesh carrying ``F0`` at
    the constant approach whose phase-averaged mesh force is ``F0``
    (:func:`dynamics.statics.mean_force_approach`). Because the loop is ~4.5x more compliant
    than the mesh, the static mesh force then follows the transmission error
    by ~2.5 % with the FE tables. (A constant torque pair on 4/5 with the
    shaft kept elastic is the same model, ``eps = T / k_p``.)

``pair``
    The published loading (the paper's appendix A): the torque ``M`` applied on
    each test gear (generalized force ``F0 v``, ``v = (r_b11, r_b12)``), the loop
    closed and elastic (``K`` regular, the closed-loop modes). The pair does no
    work on the rigid rotation (``v . rho = 0``), so in static equilibrium the
    motor reacts nothing; the mesh and the loop share ``M`` as two springs in
    parallel: with ``h = v . K^-1 v`` the loop's compliance seen by the mesh
    (:func:`loop_compliance`; ~4.5 / 30.8 MN/m here), the approach is
    ``a = h (F0 - F)``, the test mesh carries ``r_b F`` of ``M`` and the rest,
    ``M - r_b F``, goes around the loop (every loop element carries it, scaled by
    the gear ratios). With ``e = 0`` the mesh's share is ``k h / (1 + k h)``
    (~82 %). The paper law (``e = lste = F0 / k_sec``) gives the static force
    ``F = k_sec (h F0 - lste) / (1 + k_sec h)``, ``F0 (k h - 1) / (k h + 1)`` for
    constant tables: its excitation's static offset takes ``lste`` of the approach
    back, so only ~64 % of ``M`` passes through the test mesh and ~36 % around
    the loop (tests/test_paper_model.py). The mean static force is
    ``RigModel.mean_static_force_N`` (:func:`pair_mean_force`); K_V stays
    peak / ``(M / r_b)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from dynamics.equations import System, make_system
from dynamics.meshtable import MeshLaw
from dynamics.rig import Rig, assemble, equivalent_mass, loop_ratios
from dynamics.statics import (
    bordered_static,
    branch_rigid_mode,
    mean_force_approach,
    rest_contact_mode,
    static_state,
)
from pipeline.roots import brentq


@dataclass
class RigModel:
    """The rig's vibratory model for one run (speed schedule, preload, mesh law)."""

    system: System
    law: MeshLaw
    free: np.ndarray  # element rows kept (all but the motor)
    ratios: np.ndarray  # loop ratios of all elements
    ids: tuple[int, ...]
    M: np.ndarray  # inertias of the free coordinates
    K: np.ndarray
    C: np.ndarray
    static_force_N: float
    preload_twist_rad: float
    preload_shaft: tuple[int, int]
    motor_accel_rad_per_s2: float
    mesh_rigid_accel: tuple[float, float]  # rigid angular acceleration of gears 11, 12
    inertia_load: np.ndarray  # -J rho phi'' of the free coordinates (part of system.load)
    teeth: int
    y0: np.ndarray  # initial state at t = 0 (see rig_model's ``initial``)
    mode0: int
    y_ref: np.ndarray  # mean static state: the integrator's error reference
    preload: str  # servo law: "torque" (force-controlled), "twist" or "pair"
    preload_torque_Nm: float = 0.0  # servo pair on gear a of preload_shaft (-it on gear b);
    # "pair": the external torque on gear 11 (F0 r_b12 on gear 12)
    ramp_mesh_force_N: float = 0.0  # mean static test-mesh force during the speed ramp
    mean_static_force_N: float = 0.0  # phase-mean static test-mesh force at rest (N)

    @property
    def n_state(self) -> int:
        return 2 * self.system.n


def preload_shaft(rig: Rig) -> tuple[int, int]:
    """The shaft between two non-test gears (the servo's common slave shaft)."""
    gears = {e.id for e in rig.elements if e.kind == "gear" and e.role != "test"}
    for c in rig.connections:
        if c.kind == "shaft" and c.a in gears and c.b in gears:
            return c.a, c.b
    raise ValueError("the rig has no shaft between two slave gears to lock the preload into")


PRELOADS = ("torque", "twist", "pair")


def rig_model(
    rig: Rig,
    law: MeshLaw,
    teeth: int,
    half_backlash_m: float,
    damping_ratio: float,
    f0_Hz: float,
    alpha_Hz_per_s: float = 0.0,
    initial: str = "mean",
    *,
    preload: str,
    phase_periods: int = 1,
) -> RigModel:
    """Assemble the free-coordinate model, size the preload and find the static state.

    Parameters
    ----------
    law
        Test-mesh law; its ``static_force_N`` is ``M / r_b``.
    teeth
        Tooth count of gear 11 (mesh phase per revolution).
    half_backlash_m
        ``b``: half the total free play along the line of action.
    damping_ratio
        Test-mesh damping ratio; ``c = 2 zeta sqrt(k_mean m_eq)`` at the mean
        stiffness of the law.
    f0_Hz, alpha_Hz_per_s
        Mesh-frequency schedule ``f(t) = f0 + alpha t``.
    initial
        ``"mean"`` (default): start at rest in the mean static state (mesh force
        F0 at the mean loaded approach); ``"static"``: the exact static
        equilibrium at phase 0.
    preload
        ``"torque"`` (force-controlled servo), ``"twist"`` (position-controlled)
        or ``"pair"`` (the published external torques on the test gears), see the
        module docstring; the runs pass ``dynamics.preload`` or
        ``dynamics.paper_preload`` (defaults in the schema).
    """
    if preload not in PRELOADS:
        raise ValueError(f"preload must be one of {PRELOADS}, got {preload!r}")
    k_mean = law.stiffness.mean()
    mats = assemble(rig, k_test_N_per_m=k_mean)
    test = rig.test_mesh
    c_mesh = 2.0 * damping_ratio * math.sqrt(k_mean * equivalent_mass(rig, test))
    motors = [e.id for e in rig.elements if e.kind == "motor"]
    motor = motors[0] if motors else rig.elements[0].id
    im = rig.index(motor)
    free = np.array([i for i in range(rig.n_dof) if i != im])
    pos = {int(r): k for k, r in enumerate(free)}
    ratios = loop_ratios(rig, motor)
    J = np.diag(mats.M)[free]
    K = mats.K_rest[np.ix_(free, free)].copy()
    C = mats.C_rest[np.ix_(free, free)].copy()
    i11, i12 = rig.index(test.a), rig.index(test.b)
    r11 = rig.element(test.a).base_radius_m
    r12 = rig.element(test.b).base_radius_m
    d11, d12 = pos[i11], pos[i12]
    v = np.zeros(len(free))
    v[d11] += r11
    v[d12] += r12
    n = len(free)

    # Speed schedule: mesh frequency f = z |rho_11| phi' / (2 pi).
    rho11 = ratios[i11]
    phi_dd = 2.0 * math.pi * alpha_Hz_per_s / (teeth * abs(rho11))
    inertia_load = -J * ratios[free] * phi_dd

    pa, pb = preload_shaft(rig)
    kp = next(c.stiffness for c in rig.connections if {c.a, c.b} == {pa, pb})
    ia, ib = pos[rig.index(pa)], pos[rig.index(pb)]
    u = np.zeros(n)  # generalized force of a unit torque pair (+1 on a, -1 on b)
    u[ia], u[ib] = 1.0, -1.0
    F0 = law.static_force_N
    a0 = mean_force_approach(law)
    F_mean = F0  # mean static mesh force (the twist is sized, the torque servo exact)
    if preload == "twist":
        # An imposed twist eps in the slave shaft, sized at rest.
        tvec = kp * u
        A = np.zeros((n + 1, n + 1))
        A[:n, :n] = K
        A[:n, n] = -tvec
        A[n, :n] = v
        sized = np.linalg.solve(A, np.concatenate([-v * F0, [a0]]))
        eps = float(sized[n])
        q_mean = sized[:n]
        pair = eps * kp
        load = eps * tvec + inertia_load
        # the ramp's d'Alembert load deflects the loop with the mesh as a parallel spring:
        # (K + k v v^T) dq = inertia_load, and the mesh force grows by k v . dq
        F_in = v @ np.linalg.solve(K + k_mean * np.outer(v, v), inertia_load)
        ramp_force = F0 + k_mean * float(F_in)
    elif preload == "pair":
        # The published loading: external torques on the test gears, the generalized
        # force F0 v (M on each gear for equal base radii), the loop closed (K regular).
        # The pair does no work on the rigid rotation (v . rho = 0), so the motor reacts
        # nothing statically; the mesh and the loop share M as two springs in parallel.
        eps = 0.0
        pair = F0 * r11
        h_loop = loop_compliance(K, v)
        F_mean = pair_mean_force(law, h_loop)
        q_mean = np.linalg.solve(K, v * (F0 - F_mean))
        load = F0 * v + inertia_load
        F_in = v @ np.linalg.solve(K + k_mean * np.outer(v, v), inertia_load)
        ramp_force = F_mean + k_mean * float(F_in)
    else:
        # The servo holds the slave-shaft torque: the connection leaves K and C and a
        # constant pair T u acts instead. T from the statics of the branch the cut
        # frees (held by the test mesh alone): its rigid rotation ``nb`` does no work
        # against K, so T u . nb = F0 v . nb.
        # (the off-diagonal entries are this connection's alone: its k and c)
        kc_ = np.zeros((n, n))
        kc_[np.ix_([ia, ib], [ia, ib])] = [[1.0, -1.0], [-1.0, 1.0]]
        K = K + K[ia, ib] * kc_
        C = C + C[ia, ib] * kc_
        K[np.abs(K) < 1e-12 * np.abs(K).max()] = 0.0
        C[np.abs(C) < 1e-12 * max(np.abs(C).max(), 1e-300)] = 0.0
        nb = branch_rigid_mode(K, v)
        pair = F0 * float(v @ nb) / float(u @ nb)
        eps = 0.0
        q_mean, _ = bordered_static(K, v, pair * u, a0)
        load = pair * u + inertia_load
        # A speed ramp: the test mesh alone accelerates the freed branch.
        ramp_force = F0 + float(inertia_load @ nb)
    system = make_system(
        J,
        K,
        C,
        load,
        (d11, d12),
        (r11, r12),
        law,
        c_mesh,
        half_backlash_m,
        contact=1,
        f0=f0_Hz / phase_periods,
        alpha=alpha_Hz_per_s / phase_periods,
        xi0=0.0,
        phase_dof=d11,
        phase_gain=math.copysign(teeth / (2.0 * math.pi), rho11) / phase_periods,
    )
    if initial == "static":
        y0, mode0 = static_state(system, K, v, law)
    else:
        # The loop at its mean static state (force F0 at the mean approach) plus the
        # ramp's inertia load: the lightly damped low modes (51 Hz, zeta ~0.001) then
        # start near their mean and do not ring for seconds as after a start from the
        # equilibrium at one particular phase.
        # (every servo law: the mesh is a spring in parallel with the loop)
        dq = np.linalg.solve(K + k_mean * np.outer(v, v), inertia_load)
        q0 = q_mean + dq
        y0 = np.concatenate([q0, np.zeros(n)])
        mode0 = rest_contact_mode(system, law, q0)
    return RigModel(
        system=system,
        law=law,
        free=free,
        ratios=ratios,
        ids=rig.ids,
        M=J,
        K=K,
        C=C,
        static_force_N=F0,
        preload_twist_rad=eps,
        preload_shaft=(pa, pb),
        motor_accel_rad_per_s2=phi_dd,
        mesh_rigid_accel=(ratios[i11] * phi_dd, ratios[i12] * phi_dd),
        inertia_load=inertia_load,
        teeth=teeth,
        y0=y0,
        mode0=mode0,
        y_ref=np.concatenate([q_mean, np.zeros(n)]),
        preload=preload,
        preload_torque_Nm=float(pair),
        ramp_mesh_force_N=float(ramp_force),
        mean_static_force_N=float(F_mean),
    )


def loop_compliance(K: np.ndarray, v: np.ndarray) -> float:
    """``h = v . K^-1 v`` (m/N): the approach per unit mesh force of the loop without the mesh."""
    return float(v @ np.linalg.solve(K, v))


def pair_mean_force(law: MeshLaw, h_loop: float, n_phase: int = 512) -> float:
    """Phase-mean static mesh force under the ``pair`` preload (N).

    The pair ``F0 v`` and the mesh force ``F`` on the closed loop give the approach
    ``a = h (F0 - F)``; ``F`` solves ``F = mean_xi G(xi, a - e(xi))`` over the
    contact part (the loop state the vibration is about at speed). For the paper
    law with constant tables this is ``F0 (k h - 1) / (k h + 1)``, for a law with
    ``e = 0`` ``F0 k h / (k h + 1)``.
    """
    xi = (np.arange(n_phase) + 0.5) / n_phase
    e = law.excitation(xi)
    F0 = law.static_force_N

    def excess(F: float) -> float:
        s = h_loop * (F0 - F) - e
        return float(np.mean(np.where(s > 0, law.force(xi, np.maximum(s, 0.0)), 0.0))) - F

    if excess(0.0) <= 0.0:
        raise ValueError(
            "preload pair: the torques on the test gears do not close the test mesh (the "
            "loop is too stiff for the excitation's static offset)"
        )
    return brentq(excess, 0.0, F0, xtol=1e-12 * F0, rtol=1e-13)
