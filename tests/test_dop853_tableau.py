"""The vendored DOP853 tableau: SciPy's coefficients to the bit, and the order conditions."""

from __future__ import annotations

import math

import numpy as np
import pytest

from dynamics.dop853_tableau import N_STAGES, tableau

T = tableau()


@pytest.mark.parametrize("name", ["A", "B", "C", "E3", "E5", "D"])
def test_same_bits_as_scipy(name):
    dc = pytest.importorskip("scipy.integrate._ivp.dop853_coefficients")
    ours, theirs = T[name], np.asarray(getattr(dc, name), dtype=np.float64)
    assert ours.shape == theirs.shape
    assert np.array_equal(ours, theirs)


def test_stage_abscissae_are_row_sums():
    # c_i = sum_j a_ij: every stage is consistent with y' = 1
    assert np.allclose(T["A"].sum(axis=1), T["C"], rtol=0, atol=1e-14)


@pytest.mark.parametrize("q", range(1, 9))
def test_quadrature_order_conditions(q):
    # sum_i b_i c_i^(q-1) = 1/q up to the order 8 of the method
    b, c = T["B"], T["C"][:N_STAGES]
    assert math.isclose(float(b @ c ** (q - 1)), 1.0 / q, rel_tol=0, abs_tol=1e-13)


def test_order_conditions_of_the_tall_trees():
    # sum b_i a_ij c_j^(q-1) = 1/(q (q+1)): the simplest non-bushy conditions up to order 8
    A, b, c = T["A"][:N_STAGES, :N_STAGES], T["B"], T["C"][:N_STAGES]
    for q in range(1, 8):
        assert math.isclose(float(b @ A @ c ** (q - 1)), 1.0 / (q * (q + 1)), abs_tol=1e-13)


def test_error_estimators_vanish_on_polynomials_they_integrate_exactly():
    # the error weights (b - bhat) annihilate low-order quadrature: sum e_i = 0
    for e in (T["E3"], T["E5"]):
        assert abs(float(e.sum())) < 1e-14


def test_stage_12_is_the_step_end_with_the_solution_weights():
    # the step loop takes y_new from its stage loop: row 12 of A must be B to the bit, at c = 1
    assert np.array_equal(T["A"][N_STAGES, :N_STAGES], T["B"])
    assert not np.any(T["A"][N_STAGES, N_STAGES:])
    assert T["C"][N_STAGES] == 1.0
