"""Mesh tables: periodic smooth interpolation, the two mesh laws, compiled = NumPy."""

from __future__ import annotations

import numpy as np
import pytest
from numba import njit

from dynamics.equations import make_system, mesh_g, pack, spline_slope, spline_value
from dynamics.meshtable import (
    MeshTableError,
    PeriodicSpline,
    check_phase_grid,
    linear_from_force_approach,
    linear_law,
    load_force_approach,
    load_ltca,
    nonlinear_law,
    synthetic_law_arrays,
    write_synthetic_tables,
)
from formats import force_approach as force_approach_file
from tests.conftest import F0


@pytest.fixture(scope="module")
def tables(tmp_path_factory):
    d = tmp_path_factory.mktemp("tables")
    ltca, fa = write_synthetic_tables(d)
    return load_ltca(ltca), load_force_approach(fa)


@pytest.mark.parametrize("degree", [3, 5])
def test_periodic_spline_interpolates_is_periodic_and_smooth(degree):
    phase = np.arange(40) / 40 + 0.01
    values = np.sin(2 * np.pi * phase) + 0.3 * np.cos(6 * np.pi * phase)
    sp = PeriodicSpline.fit(phase, values, degree=degree)
    assert np.allclose(sp(phase), values, atol=1e-12)
    x = np.linspace(-2, 3, 1001)
    assert np.allclose(sp(x), sp(x + 1.0), atol=1e-12)
    exact = np.sin(2 * np.pi * x) + 0.3 * np.cos(6 * np.pi * x)
    assert np.max(np.abs(sp(x) - exact)) < 2e-4
    # continuous first derivative across every knot, including the wrap
    knots = phase[0] + np.arange(40) / 40
    eps = 1e-9
    assert np.allclose(sp(knots - eps, 1), sp(knots + eps, 1), atol=1e-4)
    assert sp.mean() == pytest.approx(0.0, abs=1e-10)


def test_compiled_spline_and_laws_equal_numpy(tables):
    ltca, fa = tables
    rng = np.random.default_rng(0)
    xi = rng.uniform(-3, 3, 200)

    @njit
    def values(coef, x0, x):
        out = np.empty((2, x.shape[0]))
        for i in range(x.shape[0]):
            out[0, i] = spline_value(coef, x0, x[i])
            out[1, i] = spline_slope(coef, x0, x[i])
        return out

    sp = linear_law(ltca, F0).stiffness
    got = values(sp.coef, sp.x0, xi)
    assert np.allclose(got[0], sp(xi), rtol=1e-13)
    assert np.allclose(got[1], sp(xi, 1), rtol=1e-10, atol=1e-6 * np.abs(sp(xi, 1)).max())

    @njit
    def forces(floats, ints, splines, fa_table, kc_dense, x, s):
        out = np.empty(x.shape[0])
        for i in range(x.shape[0]):
            out[i] = mesh_g(floats, ints, splines, fa_table, kc_dense, x[i], s[i])
        return out

    for law in (linear_law(ltca, F0), nonlinear_law(fa, F0)):
        P = make_system(
            np.ones(2), np.eye(2), np.zeros((2, 2)), np.zeros(2), (0, 1), (1.0, 1.0), law, 0.0, 0.0
        )
        s = rng.uniform(-20e-6, 250e-6, 200)
        assert np.allclose(forces(*pack(P), xi, s), law.force(xi, s), rtol=1e-12, atol=1e-9)


def test_linear_law_static_force_at_lste(tables):
    ltca, _ = tables
    law = linear_law(ltca, F0)
    xi = np.linspace(0, 1, 333)
    # the linear law's force at the FE loaded approach is F0 (exact at the nodes)
    s = ltca.lste_m - law.excitation(ltca.phase)
    assert np.allclose(law.force(ltca.phase, s), F0, rtol=1e-12)
    s_mid = law.lste(xi) - law.excitation(xi)
    assert np.max(np.abs(law.force(xi, s_mid) / F0 - 1)) < 2e-3


def test_nonlinear_law_reproduces_force_approach_table(tables):
    _, fa = tables
    law = nonlinear_law(fa, F0)
    for i in range(0, len(fa.phase), 7):
        ph, f, a = fa.phase[i], fa.force_N[i], fa.approach_m[i]
        s = a - law.excitation(ph)
        inside = s <= law.s_step_m * (law.force_nodes.shape[0] - 1)
        got = law.force(np.full(len(f), ph), s)
        assert np.allclose(got[inside], f[inside], rtol=1e-3, atol=0.5)
    # beyond the largest load it continues with its tangent (monotone)
    s = np.linspace(0, 2 * law.s_step_m * law.force_nodes.shape[0], 50)
    assert np.all(np.diff(law.force(np.full(50, 0.3), s)) > 0)


def test_force_approach_gives_ltca_at_its_torque(tables):
    ltca, fa = tables
    derived = linear_from_force_approach(fa, F0)
    assert np.allclose(derived.lste_m, ltca.lste_m, rtol=0, atol=2e-9)
    assert np.allclose(derived.k_tangent_N_per_m, ltca.k_tangent_N_per_m, rtol=2e-2)


def test_te_amplitude_scale_keeps_shape_and_mean(tables):
    ltca, _ = tables
    a, b = linear_law(ltca, F0), linear_law(ltca, F0, te_scale=2.0)
    x = np.linspace(0, 1, 101)
    ea, eb = a.excitation(x), b.excitation(x)
    assert a.excitation.mean() == pytest.approx(b.excitation.mean(), rel=1e-12)
    assert np.allclose(eb - eb.mean(), 2 * (ea - ea.mean()), atol=1e-12)


def test_synthetic_law_is_monotone_in_load():
    phase = np.arange(16) / 16
    a, e0, k = synthetic_law_arrays(phase, np.linspace(0, 3 * F0, 10), F0)
    assert np.all(np.diff(a, axis=1) > 0) and np.all(e0 >= 0)
    assert k.min() == pytest.approx(24e6, rel=0.02) and k.max() == pytest.approx(36e6, rel=0.02)


@pytest.mark.parametrize(
    ("phase", "message"),
    [
        (np.arange(5) / 5, "at least"),
        (np.delete(np.arange(32) / 32, [10, 11]), "gap"),
        (np.r_[np.arange(31) / 32, 1.0], r"\[0, 1\)"),
        (np.r_[0.0, 0.5, 0.25, np.arange(3, 32) / 32], "increase strictly"),
    ],
)
def test_phase_grid_checks(phase, message):
    with pytest.raises(MeshTableError, match=message):
        check_phase_grid(phase, "t.csv")


def test_force_approach_non_monotone_is_refused(tmp_path):
    p = tmp_path / force_approach_file.NAME
    loads = [(0, 1.0), (100, 5.0), (200, 4.0)]
    force_approach_file.write(p, [(i / 16, f, a) for i in range(16) for f, a in loads])
    with pytest.raises(MeshTableError, match="approach_um must increase"):
        load_force_approach(p)
