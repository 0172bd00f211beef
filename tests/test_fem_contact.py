"""Contact core: the small complementarity solver and the NAFEMS/Hertz line contact."""

from __future__ import annotations

import numpy as np
import pytest

from fem.contact import solve_contact
from fem.hertz import hertz_line, nafems_d3613, two_cylinders


def test_two_springs_in_series_analytic():
    # Two independent points (diagonal compliance) with gaps 0 and g: a rigid body
    # pushed by force P closes the gaps; point 2 engages once q > g.
    c1, c2, g = 2e-9, 1e-9, 1e-6
    C = np.diag([c1, c2])
    a = np.ones(2)
    m = np.ones(2)
    # small load: only point 1 carries, q = c1 P
    P = 100.0
    sol = solve_contact(np.array([0.0, g]), C, a, m, P)
    assert sol.p == pytest.approx([P, 0.0])
    assert sol.q == pytest.approx(c1 * P)
    # large load: both carry; q = c1 p1 = g + c2 p2, p1 + p2 = P
    P = 5000.0
    sol = solve_contact(np.array([0.0, g]), C, a, m, P)
    p2 = (c1 * P - g) / (c1 + c2)
    assert sol.p == pytest.approx([P - p2, p2])
    assert sol.q == pytest.approx(c1 * (P - p2))
    assert np.all(sol.gap >= -1e-15)


def test_zero_load_gives_rigid_closing_and_no_pressure():
    sol = solve_contact(np.array([3e-6, 1e-6, 2e-6]), np.eye(3) * 1e-9, np.ones(3), np.ones(3), 0.0)
    assert sol.q == pytest.approx(1e-6)
    assert np.all(sol.p == 0.0)


def test_nafems_d3613_cylinder_on_block():
    """NAFEMS FENET D3613: half width 6.21 mm and peak pressure 3585 MPa within 2 %.

    Solved by the same condensed-compliance contact code as the gears (P2 plane
    strain, half model with a symmetry plane).
    """
    a_ref, p_ref = hertz_line(35e3 / 1e-3, 0.05, np.inf, 70e9, 0.3, 210e9, 0.3)
    assert a_ref == pytest.approx(6.21e-3, rel=2e-3)  # the published values are Hertz's
    assert p_ref == pytest.approx(3585e6, rel=1e-3)
    r = nafems_d3613(h_contact=0.25e-3)
    assert (r.analytic_half_width_m, r.analytic_peak_Pa) == (a_ref, p_ref)
    assert r.s[0] == 0.0 and r.peak_pressure_Pa == r.p[0]  # the peak on the symmetry plane
    assert r.half_width_m == pytest.approx(6.21e-3, rel=0.02)
    assert r.peak_pressure_Pa == pytest.approx(3585e6, rel=0.02)
    # the pressure follows the Hertz ellipse inside the contact
    x = r.s[r.p > 0]
    inner = x < 0.8 * r.half_width_m
    ell = r.peak_pressure_Pa * np.sqrt(1 - (x[inner] / r.half_width_m) ** 2)
    assert np.max(np.abs(r.p[r.p > 0][inner] - ell)) < 0.02 * p_ref


def test_hertz_two_steel_cylinders():
    """Two R = 25 mm steel cylinders, 5 kN/mm: Hertz half width and peak pressure within 2 %."""
    r = two_cylinders(5e6, 0.025, 0.025, h_contact=0.05e-3)
    assert r.s[0] == 0.0 and r.peak_pressure_Pa == r.p[0]  # the peak on the symmetry plane
    assert r.half_width_m == pytest.approx(r.analytic_half_width_m, rel=0.02)
    assert r.peak_pressure_Pa == pytest.approx(r.analytic_peak_Pa, rel=0.02)
