"""Floquet multipliers of the rig held in contact (dynamics/floquet.py) against closed forms
(a constant spring; Mathieu's equation: the principal tongue and its damping threshold) and
against the growth the compiled integrator finds in a parametric resonance of the rig."""

from __future__ import annotations

import math

import numpy as np
import pytest

from dynamics.floquet import coupling_vector, largest_multiplier, monodromy


def _one_dof(k0: float, eps: float, zeta: float, f_Hz: float, m: float = 1.0) -> np.ndarray:
    """Multipliers of m x'' + c x' + k0 (1 + eps cos 2 pi xi) x = 0, xi = f t."""
    c = 2.0 * zeta * math.sqrt(k0 * m)
    stiff = lambda xi: k0 * (1.0 + eps * np.cos(2.0 * np.pi * xi))  # noqa: E731
    phi = monodromy(np.array([m]), np.zeros((1, 1)), np.zeros((1, 1)), np.array([1.0]), c,
                    stiff, f_Hz, n_sub=800)  # fmt: skip
    return np.linalg.eigvals(phi)


def test_constant_stiffness_multipliers_are_the_exponentials_of_the_roots():
    k0, zeta, f = 4.0e6, 0.03, 700.0  # w0 = 2000 rad/s, m = 1 kg
    w0 = math.sqrt(k0)
    lam = complex(-zeta * w0, w0 * math.sqrt(1.0 - zeta**2))
    mu = np.sort_complex(_one_dof(k0, 0.0, zeta, f))
    exact = np.sort_complex(np.exp(np.array([lam, lam.conjugate()]) / f))
    assert mu == pytest.approx(exact, abs=1e-12)


@pytest.mark.parametrize("eps", [0.05, 0.1])
def test_mathieu_principal_tongue(eps):
    """Undamped: unstable for mesh frequencies within 2 f_n (1 -+ eps / 4) (first order in
    eps), |multipliers| = 1 outside; at 2 f_n the growth per period is pi eps / 4."""
    k0 = (2.0 * math.pi * 500.0) ** 2  # f_n = 500 Hz, m = 1 kg
    fn = 500.0
    inside = [2 * fn * (1 + s * 0.6 * eps / 4) for s in (-1, 0, 1)]
    outside = [2 * fn * (1 + s * 1.6 * eps / 4) for s in (-1, 1)]
    for f in inside:
        assert np.max(np.abs(_one_dof(k0, eps, 0.0, f))) > 1.0 + 0.2 * eps, f
    for f in outside:
        assert np.max(np.abs(_one_dof(k0, eps, 0.0, f))) == pytest.approx(1.0, abs=1e-9), f
    growth = math.log(np.max(np.abs(_one_dof(k0, eps, 0.0, 2 * fn))))
    assert growth == pytest.approx(math.pi * eps / 4, rel=0.05)


def test_mathieu_damping_threshold():
    """At f_m = 2 f_n the ripple pumps at eps / 4 against the damping zeta (both relative
    to w0): unstable below zeta = eps / 4, stable above it."""
    k0, fn, eps = (2.0 * math.pi * 500.0) ** 2, 500.0, 0.1
    assert np.max(np.abs(_one_dof(k0, eps, 0.8 * eps / 4, 2 * fn))) > 1.0
    assert np.max(np.abs(_one_dof(k0, eps, 1.2 * eps / 4, 2 * fn))) < 1.0


def test_rig_growth_in_a_parametric_resonance_matches_the_compiled_integrator():
    """The 17-DOF rig with a rippled mesh spring, held in contact (no free play, mesh phase
    of the rigid rotation): where the largest multiplier exceeds 1, a small free vibration
    integrated by the compiled DOP853 grows by that multiplier per mesh period."""
    from dynamics.assembly import rig_model
    from dynamics.integrator import integrate
    from dynamics.meshtable import MeshLaw, PeriodicSpline
    from dynamics.rig import load_rig
    from tests.conftest import RIG

    phase = np.arange(64) / 64
    k = PeriodicSpline.fit(phase, 30.8e6 * (1.0 + 0.3 * np.cos(2 * np.pi * phase)))
    e = PeriodicSpline.fit(phase, np.zeros(64))
    law = MeshLaw("linear", e, k, 0.0, e)
    freqs = np.arange(1400.0, 3000.0, 25.0)
    base = rig_model(load_rig(RIG), law, 56, 40e-6, 0.05, 2000.0, preload="torque")
    rho = [largest_multiplier(base, f, n_sub=200) for f in freqs]
    f = float(freqs[int(np.argmax(rho))])
    m = rig_model(load_rig(RIG), law, 56, 40e-6, 0.05, f, preload="torque")
    mu = largest_multiplier(m, f, n_sub=800)
    assert mu > 1.02  # a parametric resonance of the rig: the test means something
    P = m.system._replace(contact=0, pgain=0.0, load=np.zeros(m.system.n))
    y0 = np.zeros(2 * P.n)
    y0[: P.n] = 1e-9 * np.linspace(1.0, 2.0, P.n)  # a small free vibration of every mode
    periods = 400
    atol = np.full(2 * P.n, 1e-20)
    sol = integrate(P, y0, 1, 0.0, periods / f, 1e-10, atol, 0.0, 1.0 / (40 * f))
    a = np.abs(sol.approach_m - sol.excitation_m)
    per = 40  # samples per mesh period
    env = a[: (len(a) // per) * per].reshape(-1, per).max(axis=1)
    n1, n2 = 200, periods - 20  # after the other modes' transients
    measured = math.log(env[n2:n2 + 10].max() / env[n1:n1 + 10].max()) / (n2 - n1)  # fmt: skip
    # (found: 1650 Hz, twice the 825 Hz mode; multiplier 1.0684 both ways)
    assert measured == pytest.approx(math.log(mu), rel=1e-3)
    assert np.linalg.norm(coupling_vector(m)) == pytest.approx(math.hypot(*m.system.mr))
