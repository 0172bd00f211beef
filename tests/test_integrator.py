"""The compiled DOP853 integrator against independent references.

SciPy's DOP853 on a plain NumPy right-hand side (with and without contact
loss), energy conservation, an analytic single-degree-of-freedom forced
response, and free flight / impact times with backlash.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from dynamics.assembly import rig_model
from dynamics.equations import NumpyRHS, make_system
from dynamics.integrator import IntegrationError, integrate
from dynamics.meshtable import (
    MeshLaw,
    PeriodicSpline,
    linear_from_force_approach,
    linear_law,
    load_force_approach,
    load_ltca,
    nonlinear_law,
    write_synthetic_tables,
)
from dynamics.rig import load_rig
from tests.conftest import R_B, RIG


@pytest.fixture(scope="module")
def tables(tmp_path_factory):
    d = tmp_path_factory.mktemp("tables")
    ltca, fa = write_synthetic_tables(d, lste_ripple_m=3e-6)
    return load_ltca(ltca), load_force_approach(fa)


def _atol(model, rtol, f_max=9800.0):
    n = model.system.n
    q = 1e-6 / R_B
    return np.concatenate([np.full(n, rtol * q), np.full(n, rtol * q * 2 * np.pi * f_max)])


def _run(m, t1, rtol, **kw):
    return integrate(
        m.system, m.y0, m.mode0, 0.0, t1, rtol, _atol(m, rtol), 0.0, 1e-5, y_ref=m.y0, **kw
    )


def _scipy_reference(model, t1, t_eval, rtol):
    # solve_ivp controls |y| relative errors: integrate the deviation u = y - y0 instead
    ref = NumpyRHS(model.system, model.law, model.M, model.K, model.C)
    y0 = model.y0
    sol = solve_ivp(
        lambda t, u: ref(t, u + y0),
        (0.0, t1),
        np.zeros_like(y0),
        method="DOP853",
        rtol=rtol,
        atol=_atol(model, rtol),
        t_eval=t_eval,
    )
    assert sol.success
    sol.y = sol.y + y0[:, None]
    out = [ref.force(t, y) for t, y in zip(sol.t, sol.y.T, strict=True)]
    return np.array([o[0] for o in out]), np.array([o[1] for o in out])


def _ramp_matters(m, t1, alpha):
    """The ramp's phase term alpha t^2 / 2 reaches a sizeable part of a mesh cycle."""
    if alpha:
        assert m.system.alpha == alpha and 0.5 * alpha * t1**2 > 0.05


@pytest.mark.parametrize("alpha", [0.0, 2.0e4], ids=["constant", "ramp"])
@pytest.mark.parametrize("model_name", ["linear", "nonlinear"])
def test_matches_scipy_dop853_in_contact(tables, model_name, alpha):
    """Drive contact throughout, at constant speed and during a fast speed ramp
    (6533 -> 6613 Hz in 4 ms: the ramp's phase term alpha t^2 / 2 is 0.16 cycles)."""
    ltca, fa = tables
    F0 = 150.0 / R_B
    law = linear_law(ltca, F0) if model_name == "linear" else nonlinear_law(fa, F0)
    # the twist servo's stiff slave shaft carries the ramp's inertia load (the torque
    # servo leaves it to the test mesh, which then lands on its back flank)
    preload = "twist" if alpha else "torque"
    m = rig_model(load_rig(RIG), law, 56, 40e-6, 0.05, 6533.0, alpha, preload=preload)
    t1 = 0.004 if model_name == "linear" else (0.0025 if alpha else 0.0015)
    _ramp_matters(m, t1, alpha)
    sol = _run(m, t1, 1e-10)
    F_ref, state_ref = _scipy_reference(m, t1, sol.time_s, 1e-10)
    assert np.all(state_ref == 1) and np.all(sol.contact_state == 1)
    assert np.ptp(F_ref) > 0.02 * F0  # the window really is dynamic
    assert np.max(np.abs(sol.mesh_force_N - F_ref)) < 1e-4 * F0


@pytest.mark.parametrize("alpha", [0.0, 1.0e4], ids=["constant", "ramp"])
@pytest.mark.parametrize(
    "model_name",
    # the table law's Python reference takes ~15 s per run on 2 busy cores
    ["linear", pytest.param("nonlinear", marks=pytest.mark.slow)],
)
def test_matches_scipy_dop853_with_contact_loss(tables, model_name, alpha):
    """Separations and back-side impacts near the mesh resonance, at constant speed and
    during a ramp through it (1150 -> 1350 Hz in 20 ms), linear and table mesh laws."""
    _, fa = tables
    F0 = 30.0 / R_B  # light preload, amplified excitation, near the mesh resonance
    if model_name == "linear":
        law = linear_law(linear_from_force_approach(fa, F0), F0, te_scale=3.0)
    else:
        law = nonlinear_law(fa, F0, te_scale=3.0)
    f0 = 1250.0 if alpha == 0 else 1150.0
    m = rig_model(load_rig(RIG), law, 56, 40e-6, 0.05, f0, alpha, preload="torque")
    t1 = 0.02 if model_name == "linear" else 0.008  # the table law's reference is slow
    _ramp_matters(m, t1, alpha)
    sol = _run(m, t1, 1e-10)
    F_ref, state_ref = _scipy_reference(m, t1, sol.time_s, 1e-10)
    assert {-1, 0, 1} <= set(np.unique(sol.contact_state))  # separations and back impacts
    assert {-1, 0, 1} <= set(np.unique(state_ref))
    assert sol.n_events > (20 if model_name == "linear" else 8)
    same = state_ref == sol.contact_state
    assert same.mean() > 0.995
    for side in (1, -1):  # drive and back-side contact both agree
        both = same & (state_ref == side)
        assert both.sum() > 10
        assert np.max(np.abs(sol.mesh_force_N - F_ref)[both]) < 1e-4 * F0


def _constant_law(k: float, e: np.ndarray | None = None) -> MeshLaw:
    n = 32 if e is None else len(e)
    phase = np.arange(n) / n
    kk = PeriodicSpline.fit(phase, np.full(n, k))
    ee = PeriodicSpline.fit(phase, np.zeros(n) if e is None else e)
    return MeshLaw("linear", ee, kk, 0.0, ee)


def _single_gear(J, r, law, c, b, contact, f0, load=0.0):
    """One gear of inertia ``J`` on the test mesh (base radius ``r``), nothing else."""
    return make_system(
        np.array([J]),
        np.zeros((1, 1)),
        np.zeros((1, 1)),
        np.array([load]),
        (0, 0),
        (r, 0.0),
        law,
        c,
        b,
        contact=contact,
        f0=f0,
    )


def test_energy_conserved_undamped_constant_stiffness():
    rig = load_rig(RIG)
    base = rig_model(rig, _constant_law(30.8e6), 56, 0.0, 0.0, 1000.0, preload="torque")
    k = 30.8e6
    n = base.system.n
    P = make_system(
        base.M,
        base.K,
        np.zeros((n, n)),
        np.zeros(n),
        tuple(base.system.mi),
        tuple(base.system.mr),
        _constant_law(k),
        0.0,
        0.0,
        contact=0,
        f0=1000.0,
    )
    rng = np.random.default_rng(1)
    y0 = np.concatenate([rng.normal(0, 1e-5, n), rng.normal(0, 1e-2, n)])
    v = np.zeros(n)
    v[P.mi] = P.mr

    def energy(y):
        q, w = y[:n], y[n:]
        return 0.5 * w @ (base.M * w) + 0.5 * q @ base.K @ q + 0.5 * k * (v @ q) ** 2

    sol = integrate(P, y0, 1, 0.0, 0.5, 1e-11, 1e-16, 0.0, 1e-3, keep_state=True)
    E = np.array([energy(y) for y in sol.y])
    # 25 periods of the slowest mode, ~2000 of the fastest
    assert np.max(np.abs(E - E[0])) / E[0] < 1e-6


def _forced_single_dof():
    """One gear on a mesh with a sinusoidal TE, started on its steady response.

    Returns ``(P, y0, f, w, X)``: ``x = Im(X exp(i w t))`` for ``e = A sin(w t)``.
    """
    J, r, k, zeta, A, f = 0.0063, 0.0645, 30e6, 0.05, 2e-6, 1500.0
    m = J / r**2
    c = 2 * zeta * math.sqrt(k * m)
    law = _constant_law(k, A * np.sin(2 * np.pi * np.arange(64) / 64))
    P = _single_gear(J, r, law, c, 0.0, contact=0, f0=f)
    w = 2 * np.pi * f
    X = k * A / (k - m * w**2 + 1j * c * w)
    y0 = np.array([X.imag / r, (X * 1j * w).imag / r])
    return P, y0, f, w, X


def test_single_dof_forced_response_matches_analytic():
    P, y0, f, w, X = _forced_single_dof()
    sol = integrate(P, y0, 1, 0.0, 20 / f, 1e-10, 1e-16, 0.0, 1e-5)
    x_exact = (X * np.exp(1j * w * sol.time_s)).imag
    # the spline of e(xi) is the only approximation (64 nodes: ~1e-6 relative)
    assert np.max(np.abs(sol.approach_m - x_exact)) < 1e-5 * abs(X)
    assert abs(np.ptp(sol.approach_m) / (2 * abs(X)) - 1) < 1e-4


def test_hermite_samples_keep_within_the_cubic_interpolation_bound():
    """The surveys' samples (cubic Hermite of each step's ends) against the analytic
    response: within h^4 max|x^(4)| / 384 of it (plus the spline's 1e-5), where the
    dense output holds 1e-5 (above)."""
    P, y0, f, w, X = _forced_single_dof()
    dense = integrate(P, y0, 1, 0.0, 20 / f, 1e-10, 1e-16, 0.0, 1e-5)
    cubic = integrate(P, y0, 1, 0.0, 20 / f, 1e-10, 1e-16, 0.0, 1e-5, samples="hermite")
    assert cubic.n_steps == dense.n_steps
    x_exact = (X * np.exp(1j * w * cubic.time_s)).imag
    h = (20 / f) / cubic.n_steps  # the steps are even here (no rejection)
    bound = h**4 * w**4 * abs(X) / 384
    err = np.max(np.abs(cubic.approach_m - x_exact))
    assert err < bound + 1e-5 * abs(X)
    assert err > 2 * np.max(np.abs(dense.approach_m - x_exact))  # the bound is what limits it
    with pytest.raises(ValueError, match="samples must be one of"):
        integrate(P, y0, 1, 0.0, 1 / f, 1e-10, 1e-16, 0.0, 1e-5, samples="linear")


def test_backlash_free_flight_then_impacts_at_predicted_times():
    J, r, k, b = 0.0063, 0.0645, 30e6, 20e-6
    m = J / r**2
    gap, speed = 10e-6, 0.01  # start 10 um from the drive flank, approaching at 10 mm/s
    law = _constant_law(k)
    P = _single_gear(J, r, law, 0.0, b, contact=1, f0=1000.0)
    y0 = np.array([-gap / r, speed / r])
    t_hit = gap / speed
    t_sep = t_hit + math.pi * math.sqrt(m / k)  # half period of the undamped contact
    t_back = t_sep + 2 * b / speed
    sol = integrate(P, y0, 0, 0.0, t_back * 1.02, 1e-10, 1e-14, 0.0, 1e-6)
    ev = sol.event_time_s
    assert list(sol.event_mode[:3]) == [1, 0, -1]
    assert ev[0] == pytest.approx(t_hit, rel=1e-9)
    assert ev[1] == pytest.approx(t_sep, rel=1e-8)
    assert ev[2] == pytest.approx(t_back, rel=1e-8)
    free = sol.time_s < t_hit
    assert np.all(sol.mesh_force_N[free] == 0.0) and np.all(sol.contact_state[free] == 0)
    # elastic impact: the gear leaves with the speed it came with
    i = np.searchsorted(sol.time_s, 0.5 * (t_sep + t_back))
    assert np.all(sol.contact_state[np.searchsorted(sol.time_s, t_sep) + 1 : i] == 0)


def test_chunked_run_equals_single_run(tables):
    ltca, _ = tables
    m = rig_model(
        load_rig(RIG),
        linear_law(ltca, 150 / R_B),
        56,
        40e-6,
        0.05,
        3000.0,
        5000.0,
        preload="torque",
    )
    a = _run(m, 0.01, 1e-8)
    b = _run(m, 0.01, 1e-8, n_chunks=7, progress=True)
    assert len(a.time_s) == len(b.time_s) == 1001
    assert np.max(np.abs(a.mesh_force_N - b.mesh_force_N)) < 1e-5 * 150 / R_B
    # the surveys' Hermite samples on the same steps: within 1e-4 of the static force
    c = _run(m, 0.01, 1e-8, samples="hermite")
    assert (c.n_steps, c.n_rejected) == (a.n_steps, a.n_rejected)
    assert 0 < np.max(np.abs(c.mesh_force_N - a.mesh_force_N)) < 1e-4 * 150 / R_B


def test_numerical_failure_names_run_and_time():
    law = _constant_law(30e6)
    P = _single_gear(0.0063, 0.0645, law, 0.0, 0.0, contact=0, f0=1000.0, load=np.nan)
    with pytest.raises(
        IntegrationError, match=r"case-x: integration failed at t = 0 s.*non-finite"
    ):
        integrate(P, np.zeros(2), 1, 0.0, 0.01, 1e-6, 1e-12, 0.0, 1e-4, h0=1e-5, label="case-x")
    with pytest.raises(ValueError, match="end time"):
        integrate(P, np.zeros(2), 1, 0.0, 0.0, 1e-6, 1e-12, 0.0, 1e-4)
