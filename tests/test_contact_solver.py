"""The active-set contact solver (fem/contact.py) against an exhaustive reference.

The reference enumerates every active set of a small problem and keeps the one
whose pressures are >= 0 and whose open gaps are >= 0 (the complementarity
conditions themselves, no iteration). Problems: influence matrices of an elastic
foundation with a friction skew (not symmetric), scaled by 1e-9 and 1e9 (the
tolerances are relative), a point just outside contact, a duplicated point (a
singular system), a P-matrix on which plain block pivoting cycles, the warm
start and the iteration budget. The batch solver (many problems sharing one matrix, the
turn tables' case) against the scalar one, and its tangent against a closed form and the
difference quotient.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from fem.contact import ContactError, set_holds, solve_contact, solve_contact_batch


def enumerate_contact(g0, C, a, m, load):
    """``(p, q)`` from the one active set meeting every complementarity condition."""
    n = len(g0)
    found = []
    for k in range(1, n + 1):
        for idx in itertools.combinations(range(n), k):
            idx = list(idx)
            A = np.block([[C[np.ix_(idx, idx)], -a[idx, None]], [m[None, idx], np.zeros((1, 1))]])
            sol = np.linalg.solve(A, np.concatenate([-g0[idx], [load]]))
            p = np.zeros(n)
            p[idx] = sol[:k]
            gap = g0 - sol[k] * a + C @ p
            scale = np.abs(g0).max() + abs(sol[k])
            if p.min() >= -1e-12 * p.max() and gap.min() >= -1e-12 * scale:
                found.append((p, float(sol[k])))
    assert len(found) == 1, f"{len(found)} solutions"
    return found[0]


def elastic_problem(seed: int):
    """Candidate points on a line, an influence decaying with distance, friction skew."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(4, 8))
    x = np.sort(rng.uniform(0.0, 1.0, n))
    C = 1.0 / (1.0 + 20.0 * np.abs(x[:, None] - x[None, :]))
    C = C + rng.uniform(-0.3, 0.3) * np.sign(x[:, None] - x[None, :]) * C
    a = np.ones(n)
    m = 1.0 + rng.uniform(-0.2, 0.2, n)
    g0 = 0.05 * rng.uniform(0.0, 1.0, n)
    return g0, C, a, m, float(rng.uniform(0.2, 3.0))


@pytest.mark.parametrize("scale", [1.0, 1e-9, 1e9])
def test_matches_enumeration_on_elastic_problems(scale):
    several = 0
    for seed in range(25):
        g0, C, a, m, load = elastic_problem(seed)
        p_ref, q_ref = enumerate_contact(g0, C, a, m, load)
        # gaps and load scaled together: pressures and approach scale with them
        sol = solve_contact(scale * g0, C, a, m, scale * load)
        assert sol.p == pytest.approx(scale * p_ref, rel=1e-9, abs=1e-12 * scale * p_ref.max())
        assert sol.q == pytest.approx(scale * q_ref, rel=1e-9)
        assert np.array_equal(sol.active, p_ref > 0)
        assert sol.p.min() >= 0.0  # no tension, not even round-off
        several += int(np.count_nonzero(p_ref) > 1)
    assert several >= 10  # most problems close several points


def test_point_just_outside_contact_stays_open():
    """Foundation (C = c I): one point loaded, the next 0.5 tolerance short of touching."""
    c, load = 2.0, 1.0
    q = c * load  # the approach with only point 0 in contact
    tol_g = 1e-9 * c * load / 2.0  # the solver's gap tolerance: 1e-9 c load / sum(m)
    g0 = np.array([0.0, q + 0.5 * tol_g])
    sol = solve_contact(g0, c * np.eye(2), np.ones(2), np.ones(2), load)
    assert sol.active.tolist() == [True, False]
    assert sol.p.tolist() == pytest.approx([load, 0.0])
    assert sol.q == pytest.approx(q, rel=1e-12)


def test_duplicated_point_shares_its_load():
    """The same point twice (a singular active system): the pair acts as the single point.

    Compliance c at the point, a third point 10 away and open: approach q = c load,
    the load split evenly (the least-squares solution of the singular system).
    """
    c, load = 2.0, 3.0
    C = np.array([[c, c, 0.1], [c, c, 0.1], [0.1, 0.1, c]])
    g0, a, m = np.array([0.0, 0.0, 10.0]), np.ones(3), np.ones(3)
    sol = solve_contact(g0, C, a, m, load, active0=np.array([True, True, False]))
    assert sol.p.tolist() == pytest.approx([load / 2, load / 2, 0.0], rel=1e-12)
    assert sol.q == pytest.approx(c * load, rel=1e-12)
    assert sol.gap[2] == pytest.approx(10.0 - c * load + 0.1 * load, rel=1e-12)


def test_block_pivoting_closes_every_penetrating_point_at_once():
    """Foundation C = c I, every point penetrated: two solves (start point, then all)."""
    n, c, load = 6, 1.0, 10.0
    g0 = 0.01 * np.arange(n)
    sol = solve_contact(g0, c * np.eye(n), np.ones(n), np.ones(n), load)
    q = (load * c + g0.sum()) / n  # sum (q - g0_i) / c = load
    assert sol.p == pytest.approx((q - g0) / c, rel=1e-12)
    assert sol.iterations == 2


def test_cycling_problem_is_finished_by_single_pivots():
    """A P-matrix on which block pivoting alone cycles (found by search); Murty's rule ends it."""
    C = np.array([[1.0, 0.0, 1.978], [0.0, 1.0, 0.0], [0.0, -1.09, 1.0]])
    g0 = np.array([0.1, 0.356, 0.348])
    a = m = np.ones(3)
    p_ref, q_ref = enumerate_contact(g0, C, a, m, 3.24)
    sol = solve_contact(g0, C, a, m, 3.24)
    assert sol.p == pytest.approx(p_ref, rel=1e-9)
    assert sol.q == pytest.approx(q_ref, rel=1e-9)


def test_warm_start_and_iteration_budget():
    g0, C, a, m, load = elastic_problem(1)
    p_ref, _ = enumerate_contact(g0, C, a, m, load)
    cold = solve_contact(g0, C, a, m, load)
    assert cold.iterations >= 3
    # started on the solution's active set: done in one solve
    assert solve_contact(g0, C, a, m, load, active0=p_ref > 0).iterations == 1
    # an empty warm start is no warm start
    empty = solve_contact(g0, C, a, m, load, active0=np.zeros(len(g0), bool))
    assert empty.iterations == cold.iterations
    assert solve_contact(g0, C, a, m, load, max_iter=cold.iterations).p == pytest.approx(cold.p)
    with pytest.raises(ContactError, match=f"in {cold.iterations - 1} iterations"):
        solve_contact(g0, C, a, m, load, max_iter=cold.iterations - 1)


def test_no_load_closes_rigidly_without_a_solve():
    g0 = np.array([0.3, 0.1, 0.2])
    a = np.array([1.0, 0.5, 2.0])
    sol = solve_contact(g0, np.eye(3), a, np.ones(3), 0.0)
    # the approach that closes the first point (min g0 / a = 0.1) and nothing pressed
    assert sol.q == pytest.approx(0.1)
    assert sol.gap.tolist() == pytest.approx([0.2, 0.05, 0.0])
    assert (sol.p.tolist(), sol.active.any(), sol.iterations) == ([0.0] * 3, False, 0)


def test_batch_solves_every_row_as_the_scalar_solver():
    """Rows of shifted gaps on one elastic problem, including the cycling one's matrix:
    the same active sets, pressures and approach as solve_contact row by row."""
    for seed in range(6):
        g0, C, a, m, load = elastic_problem(seed)
        rng = np.random.default_rng(100 + seed)
        rows = g0[None, :] + 0.04 * rng.uniform(-1.0, 1.0, (40, g0.size))
        start = solve_contact(g0, C, a, m, load).active
        batch = solve_contact_batch(rows, C, a, m, load, start)
        for i, row in enumerate(rows):
            ref = solve_contact(row, C, a, m, load, start)
            assert np.array_equal(batch.active[i], ref.active)
            assert batch.p[i] == pytest.approx(ref.p, rel=1e-12, abs=1e-15 * ref.p.max())
            assert batch.q[i] == pytest.approx(ref.q, rel=1e-12)
    C = np.array([[1.0, 0.0, 1.978], [0.0, 1.0, 0.0], [0.0, -1.09, 1.0]])
    g0, a = np.array([0.1, 0.356, 0.348]), np.ones(3)
    p_ref, q_ref = enumerate_contact(g0, C, a, a, 3.24)
    batch = solve_contact_batch(np.stack([g0, g0 + 0.01]), C, a, a, 3.24)
    assert batch.p[0] == pytest.approx(p_ref, rel=1e-9) and batch.q[0] == pytest.approx(q_ref)


def test_tangent_on_the_active_set_and_the_difference_quotient():
    """Foundation C = diag(c): with points 0..k-1 in contact ``q = (L + sum g0_i / c_i) /
    sum(1 / c_i)``, so ``dq/dL = 1 / sum(1 / c_i)`` on that set. Point 2 closes at
    ``L2 = (g0_2 - g0_0) / c_0 + (g0_2 - g0_1) / c_1``: a row loaded 0.5 % below it has a
    set that fails within +1 % (``set_holds``), and there the +-1 % difference quotient
    (two solves) mixes the two sets' compliances, as the closed form says."""
    c = np.array([2.0, 3.0, 1.5])
    C, a, m = np.diag(c), np.ones(3), np.ones(3)
    g0 = np.array([0.0, 0.3, 2.0])
    L2 = (g0[2] - g0[0]) / c[0] + (g0[2] - g0[1]) / c[1]

    def q_of(load):  # closed form, the points closed at that load
        k = 3 if load > L2 else 2
        return (load + np.sum(g0[:k] / c[:k])) / np.sum(1.0 / c[:k])

    rel = 0.01
    for load, holds in ((0.6 * L2, True), (0.995 * L2, False), (1.3 * L2, True)):
        sol = solve_contact_batch(g0[None, :], C, a, m, load)
        assert sol.q[0] == pytest.approx(q_of(load), rel=1e-12)
        k = 3 if load > L2 else 2
        assert sol.dq[0] == pytest.approx(1.0 / np.sum(1.0 / c[:k]), rel=1e-12)
        ends = [set_holds(sol, C, m, load, load * (1 + s))[0] for s in (-rel, rel)]
        assert all(ends) == holds
        lo, hi = (solve_contact(g0, C, a, m, load * (1 + s)).q for s in (-rel, rel))
        quotient = (hi - lo) / (2 * rel * load)
        assert quotient == pytest.approx((q_of(load * 1.01) - q_of(load * 0.99)) / (0.02 * load))
        if holds:
            assert quotient == pytest.approx(sol.dq[0], rel=1e-9)
        else:
            # the quotient spans the kink: between the two sets' compliances
            assert 1.0 / np.sum(1.0 / c) < quotient < sol.dq[0]
