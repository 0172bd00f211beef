"""The integrator on a real FE mesh table: its kinks, its jitter and the steady transient.

``tests/data/fe_ltca_150Nm.csv`` has kinks where the second tooth pair engages and
leaves and a ~1 % finite-difference jitter in ``k_tangent``; its quintic splines put
content into every harmonic up to the table's 32nd. These are what set the
integrator's step (about 30 steps per mesh period at the survey's rtol 1e-6), so a
change of the step selection is checked here against SciPy's DOP853 on a plain NumPy
right-hand side at a tight tolerance; and the transient the steady runs discard
(``dynamics.steady.transient_s``) against a run five times as long.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from dynamics.assembly import rig_model
from dynamics.equations import NumpyRHS
from dynamics.integrator import integrate
from dynamics.meshtable import linear_law, read_ltca_table
from dynamics.rig import load_rig
from dynamics.setup import ATOL_ANGLE_RAD
from pipeline.config import section_defaults
from tests.conftest import R_B, RIG, ROOT

FE_LTCA = ROOT / "tests" / "data" / "fe_ltca_150Nm.csv"
F0 = 150.0 / R_B


@pytest.fixture(scope="module")
def model():
    return rig_model(
        load_rig(RIG),
        linear_law(read_ltca_table(FE_LTCA), F0),
        56,
        40e-6,
        0.05,
        6533.0,
        preload="twist",
    )


def _atol(m, rtol, f_max=6533.0, q=ATOL_ANGLE_RAD):
    """The runs' absolute tolerances (``dynamics.setup``'s scale unless ``q`` is given)."""
    n = m.system.n
    return np.concatenate([np.full(n, rtol * q), np.full(n, rtol * q * 2 * np.pi * f_max)])


def test_fe_table_kinks_match_scipy_dop853(model):
    """20 mesh periods at 6533 Hz across the kinks: the survey's rtol 1e-6 is within
    2e-5 F0 of SciPy's DOP853 at 1e-10, and a tight run (1e-10) within 1e-6 F0."""
    m = model
    t1 = 20 / 6533.0
    ref = NumpyRHS(m.system, m.law, m.M, m.K, m.C)
    y0 = m.y0
    sol_ref = solve_ivp(
        lambda t, u: ref(t, u + y0),
        (0.0, t1),
        np.zeros_like(y0),
        method="DOP853",
        rtol=1e-10,
        atol=_atol(m, 1e-10, q=0.1 * ATOL_ANGLE_RAD),  # a floor ten times tighter still
        t_eval=np.arange(0.0, t1, 1e-5),
    )
    assert sol_ref.success
    F_ref = np.array([ref.force(t, u + y0)[0] for t, u in zip(sol_ref.t, sol_ref.y.T, strict=True)])
    assert np.ptp(F_ref) > 0.01 * F0  # the window is dynamic
    for rtol, bound in ((1e-6, 2e-5), (1e-10, 1e-6)):
        sol = integrate(
            m.system, m.y0, m.mode0, 0.0, t1, rtol, _atol(m, rtol), 0.0, 1e-5, y_ref=m.y_ref
        )
        assert len(sol.mesh_force_N) == len(F_ref)
        assert np.max(np.abs(sol.mesh_force_N - F_ref)) < bound * F0, rtol


def test_steady_transient_is_long_enough(model):
    """K_V and TE peak-to-peak of the record after the default transient equal those
    after a transient of 1 s (five times the default) at 6533 Hz, default (twist) servo.

    (With the torque servo the branch it frees has a lightly damped mode that decays over
    seconds: on this table K_V moves by 1.4e-4 from 0.2 s to 1 s.)"""
    sd = section_defaults("dynamics")["steady"]
    t_tr, t_rec = float(sd["transient_s"]), float(sd["record_s"])
    assert t_tr <= 0.5  # this test is about the short default
    m = model
    t_long = 1.0
    sol = integrate(
        m.system,
        m.y0,
        m.mode0,
        0.0,
        t_long + t_rec,
        1e-6,
        _atol(m, 1e-6),
        0.0,
        1e-5,
        y_ref=m.y_ref,
    )
    t = sol.time_s

    def record(start):
        w = (t >= start) & (t <= start + t_rec)
        return sol.mesh_force_N[w].max() / F0, np.ptp(sol.approach_m[w]) * 1e6

    kv_short, te_short = record(t_tr)
    kv_long, te_long = record(t_long)
    assert kv_short == pytest.approx(kv_long, abs=5e-5)
    assert te_short == pytest.approx(te_long, abs=2e-3)
    # the check can fail: without a transient the start-up is in the record
    kv_start, te_start = record(0.0)
    assert abs(te_start - te_long) > 2e-3
