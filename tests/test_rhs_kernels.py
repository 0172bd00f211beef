"""The compiled right-hand side, kernel by kernel, against independent references.

The NumPy right-hand side (its own spline evaluation, contact state from ``s``),
the mesh-law tables themselves, finite differences and the analytic speed
schedule, at states in drive contact, in the free play and on the back flank,
for both mesh laws, at constant speed and during a ramp. No integration: these
run in a second, also with ``NUMBA_DISABLE_JIT=1`` (the mutation run).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from dynamics.assembly import rig_model
from dynamics.equations import (
    NumpyRHS,
    acceleration,
    compression_rate,
    mesh_eval,
    mesh_g,
    mesh_phase,
    pack,
    rhs,
    spline_slope,
    spline_value,
)
from dynamics.meshtable import (
    PeriodicSpline,
    linear_law,
    load_force_approach,
    load_ltca,
    nonlinear_law,
    write_synthetic_tables,
)
from dynamics.rig import load_rig
from tests.conftest import F0, RIG

B = 40e-6  # half backlash


@pytest.fixture(scope="module")
def tables(tmp_path_factory):
    d = tmp_path_factory.mktemp("kernels")
    ltca, fa = write_synthetic_tables(d, lste_ripple_m=3e-6)
    return load_ltca(ltca), load_force_approach(fa)


@pytest.fixture(scope="module", params=["linear", "nonlinear"])
def model(request, tables):
    ltca, fa = tables
    law = linear_law(ltca, F0) if request.param == "linear" else nonlinear_law(fa, F0)
    # a ramp, so that the phase has its alpha t^2 / 2 term; damping, so the damper counts
    return rig_model(load_rig(RIG), law, 56, B, 0.05, 3000.0, 4.0e4, preload="twist")


def _states(m, rng, n=12):
    """States around the static one: random vibration, compression set per regime."""
    P = m.system
    ref = NumpyRHS(P, m.law, m.M, m.K, m.C)
    d12, r12 = int(P.mi[1]), float(P.mr[1])
    out = []
    for k in range(n):
        y = m.y0.copy()
        y[: P.n] += rng.normal(0.0, 2e-6, P.n) / 0.0645
        y[P.n :] += rng.normal(0.0, 2e-2, P.n) / 0.0645
        t = float(rng.uniform(0.0, 0.01))
        target = (30e-6, 3e-6, -0.5 * B, -1.9 * B, -2.0 * B - 5e-6, -2.0 * B - 30e-6)[k % 6]
        s = ref.force(t, y)  # not needed for s itself; keeps the reference warm
        del s
        xi = P.xi0 + t * (P.f0 + 0.5 * P.alpha * t) + P.pgain * y[P.pidx]
        s_now = float(P.mr @ y[P.mi] - m.law.excitation(xi))
        y[d12] += (target - s_now) / r12
        out.append((t, y))
    return ref, out


def _mode(s: float) -> int:
    return 1 if s >= 0 else (-1 if s <= -2 * B else 0)


def test_rhs_equals_numpy_reference_in_every_contact_regime(model):
    m = model
    P = m.system
    Q = pack(P)
    ref, states = _states(m, np.random.default_rng(3))
    seen = set()
    for t, y in states:
        F_ref, mode = ref.force(t, y)
        seen.add(mode)
        dy = np.empty_like(y)
        F = rhs(t, y, mode, *Q, dy)
        assert F == pytest.approx(F_ref, rel=1e-9, abs=1e-9 * F0)
        expect = ref(t, y)
        scale = np.maximum(np.abs(expect), 1e-300)
        assert np.all(np.abs(dy - expect) <= 1e-9 * scale + 1e-12 * np.max(np.abs(expect)))
        # per-row acceleration kernel = the rhs rows
        for i in range(P.n):
            assert acceleration(y, i, F, *Q) == pytest.approx(dy[P.n + i], rel=1e-9, abs=1e-12)
    assert seen == {-1, 0, 1}


def test_mesh_eval_force_law_per_mode(model):
    """Drive: G(xi, s) + c a'; free play: 0; back flank: -G(xi, -s - 2b) + c a'."""
    m = model
    P = m.system
    Q = pack(P)
    _, states = _states(m, np.random.default_rng(5))
    for t, y in states:
        F1, s, e, xi = mesh_eval(t, y, 1, *Q)
        xi_exact = P.f0 * t + 0.5 * P.alpha * t * t + P.pgain * y[P.pidx]
        assert xi == pytest.approx(xi_exact, rel=1e-12)
        assert e == pytest.approx(float(m.law.excitation(xi)), abs=1e-15)
        assert s == pytest.approx(float(P.mr @ y[P.mi]) - e, abs=1e-15)
        aw = float(P.mr @ y[P.n + P.mi])
        damper = P.c_mesh * aw
        assert P.c_mesh > 0 and abs(damper) > 1e-3
        assert F1 == pytest.approx(float(m.law.force(xi, s)) + damper, rel=1e-9, abs=1e-9)
        F0_, s0, _, _ = mesh_eval(t, y, 0, *Q)
        assert F0_ == 0.0 and s0 == s
        Fm, _, _, _ = mesh_eval(t, y, -1, *Q)
        assert Fm == pytest.approx(-float(m.law.force(xi, -s - 2 * B)) + damper, rel=1e-9)
        assert _mode(s) in (-1, 0, 1)


def test_mesh_phase_is_the_speed_schedule_plus_gear_feedback(model):
    m = model
    P = m.system
    Q = pack(P)
    y = m.y0.copy()
    y[P.pidx] += 1e-3
    for t in (0.0, 1e-3, 0.0123):
        expect = P.xi0 + P.f0 * t + 0.5 * P.alpha * t**2 + P.pgain * y[P.pidx]
        assert mesh_phase(t, y, *Q) == pytest.approx(expect, rel=1e-13)
    assert P.pgain == pytest.approx(56 / (2 * math.pi)) or P.pgain == pytest.approx(
        -56 / (2 * math.pi)
    )


def test_compression_rate_is_the_time_derivative_of_s(model):
    """ds/dt along the state's own motion, against a central difference of s(t, y(t))."""
    m = model
    P = m.system
    Q = pack(P)
    _, states = _states(m, np.random.default_rng(11), n=6)
    for t, y in states:
        dy = np.empty_like(y)
        rhs(t, y, 1, *Q, dy)
        h = 1e-9
        sp = mesh_eval(t + h, y + h * dy, 1, *Q)[1]
        sm = mesh_eval(t - h, y - h * dy, 1, *Q)[1]
        fd = (sp - sm) / (2 * h)
        rate = compression_rate(t, y, dy, *Q)
        assert rate == pytest.approx(fd, rel=1e-5, abs=1e-9)


def test_table_law_kernel_reproduces_its_nodes_and_the_numpy_law(tables):
    """G at s = j h is the tabulated force; between nodes the NumPy law; below 0 its tangent."""
    _, fa = tables
    law = nonlinear_law(fa, F0)
    m = rig_model(load_rig(RIG), law, 56, B, 0.05, 3000.0, preload="torque")
    Q = pack(m.system)
    h = law.s_step_m
    ns = law.force_nodes.shape[0]
    for xi in (0.0, 0.137, 0.5, 0.91):
        for j in (0, 1, ns // 2, ns - 1):
            node = float(PeriodicSpline(law.force_nodes[j], law.excitation.x0)(xi))
            assert mesh_g(*Q, xi, j * h) == pytest.approx(node, rel=1e-12, abs=1e-9)
        for s in (-3e-6, 0.37 * h, 5.5 * h, (ns - 0.5) * h, (ns + 3.2) * h):
            assert mesh_g(*Q, xi, s) == pytest.approx(float(law.force(xi, s)), rel=1e-10)
    # continuity at the nodes (Hermite pieces meet) and a positive slope in load
    for xi in (0.2, 0.7):
        for j in (1, 4, ns - 2):
            lo, hi = mesh_g(*Q, xi, j * h - 1e-12), mesh_g(*Q, xi, j * h + 1e-12)
            assert hi == pytest.approx(lo, rel=1e-6)
        g = [mesh_g(*Q, xi, s) for s in np.linspace(1e-7, (ns - 1) * h, 40)]
        assert np.all(np.diff(g) > 0)


@pytest.mark.parametrize("degree", [3, 5])
def test_compiled_spline_value_and_slope(degree):
    n = 24
    phase = np.arange(n) / n + 0.01
    vals = np.sin(2 * np.pi * phase) + 0.3 * np.cos(6 * np.pi * phase)
    sp = PeriodicSpline.fit(phase, vals, degree=degree)
    # x0 - 1e-17 wraps to u = 1.0 of the last segment in floating point (index n, clamped)
    for x in (-0.73, 0.0, 0.01, 0.01 - 1e-17, 0.2, 0.5 + 1e-9, 0.999, 1.0, 3.41):
        assert spline_value(sp.coef, sp.x0, x) == pytest.approx(float(sp(x)), rel=1e-12, abs=1e-14)
        assert spline_slope(sp.coef, sp.x0, x) == pytest.approx(float(sp(x, 1)), rel=1e-10)
        exact = 2 * np.pi * np.cos(2 * np.pi * x) - 1.8 * np.pi * np.sin(6 * np.pi * x)
        assert spline_slope(sp.coef, sp.x0, x) == pytest.approx(exact, abs=0.05 * 2 * np.pi)
        assert spline_value(sp.coef, sp.x0, x) == pytest.approx(
            np.sin(2 * np.pi * x) + 0.3 * np.cos(6 * np.pi * x), abs=0.01
        )


def test_bilateral_contact_law_ignores_the_mode(tables):
    """``contact = 0`` (always in contact, the tests' linear reference): F = k s + c a' in
    every mode and for s < 0 too, as in the NumPy reference."""
    from dynamics.equations import make_system

    ltca, _ = tables
    law = linear_law(ltca, F0)
    m = rig_model(load_rig(RIG), law, 56, B, 0.05, 3000.0, preload="torque")
    P0 = m.system
    P = make_system(
        m.M,
        m.K,
        m.C,
        P0.load,
        tuple(P0.mi),
        tuple(P0.mr),
        law,
        P0.c_mesh,
        B,
        contact=0,
        f0=P0.f0,
        phase_dof=int(P0.pidx),
        phase_gain=P0.pgain,
    )
    Q = pack(P)
    ref = NumpyRHS(P, law, m.M, m.K, m.C)
    _, states = _states(m, np.random.default_rng(13), n=6)
    for t, y in states:
        F_ref, st = ref.force(t, y)
        assert st == 1
        for mode in (-1, 0, 1):
            F, s, _, xi = mesh_eval(t, y, mode, *Q)
            assert F == pytest.approx(F_ref, rel=1e-9, abs=1e-9)
            k = float(law.stiffness(xi))
            assert F == pytest.approx(k * s + P.c_mesh * float(P.mr @ y[P.n + P.mi]), rel=1e-9)


def test_rhs_with_cubic_mesh_law_splines(tables):
    """The generic (non-quintic) spline evaluation of the kernels: cubic e(xi) and k(xi)."""
    from dynamics.meshtable import MeshLaw

    ltca, _ = tables
    ph = ltca.phase
    e = PeriodicSpline.fit(ph, ltca.lste_m - F0 / ltca.k_tangent_N_per_m, degree=3)
    k = PeriodicSpline.fit(ph, ltca.k_tangent_N_per_m, degree=3)
    law = MeshLaw("linear", e, k, F0, e.scaled(1.0, 0.0))
    assert law.excitation.coef.shape[1] == 4
    m = rig_model(load_rig(RIG), law, 56, B, 0.05, 3000.0, 4.0e4, preload="twist")
    Q = pack(m.system)
    ref, states = _states(m, np.random.default_rng(17), n=6)
    for t, y in states:
        F_ref, mode = ref.force(t, y)
        dy = np.empty_like(y)
        assert rhs(t, y, mode, *Q, dy) == pytest.approx(F_ref, rel=1e-9, abs=1e-9 * F0)
        assert np.allclose(dy, ref(t, y), rtol=1e-9, atol=0.0)


def test_linear_law_kernel_is_k_times_s(tables):
    ltca, _ = tables
    law = linear_law(ltca, F0)
    Q = pack(rig_model(load_rig(RIG), law, 56, B, 0.05, 3000.0, preload="torque").system)
    for xi in (0.0, 0.31, 0.77):
        k = float(law.stiffness(xi))
        for s in (-4e-6, 2.5e-5, 8e-5):
            assert mesh_g(*Q, xi, s) == pytest.approx(k * s, rel=1e-12)
