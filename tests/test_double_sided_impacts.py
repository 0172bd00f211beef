"""Both flanks striking in a parametric resonance: the compiled integrator against a slow
reference that locates every contact switch as a terminal event of SciPy's DOP853
(dynamics/reference.py). The regime of the published law's spikes at a lowered preload
(docs/published-model.md): large vibration through the free play, impacts on the back
flank at every response period, the mesh phase following gear 11."""

from __future__ import annotations

import numpy as np

from dynamics.assembly import rig_model
from dynamics.equations import NumpyRHS
from dynamics.floquet import largest_multiplier
from dynamics.integrator import integrate
from dynamics.meshtable import MeshLaw, PeriodicSpline
from dynamics.reference import solve_with_events
from dynamics.rig import load_rig
from tests.conftest import RIG


def test_double_sided_impacts_match_the_event_located_reference():
    phase = np.arange(64) / 64
    k0 = 30.8e6
    k = PeriodicSpline.fit(phase, k0 * (1.0 + 0.3 * np.cos(2 * np.pi * phase)))
    e = PeriodicSpline.fit(phase, np.zeros(64))
    law = MeshLaw("linear", e, k, 0.0, e)
    f = 1650.0  # twice the 825 Hz mode: a parametric resonance (tests/test_floquet.py)
    m = rig_model(load_rig(RIG), law, 56, 40e-6, 0.05, f, preload="torque")
    assert largest_multiplier(m, f, n_sub=200) > 1.05
    P = m.system
    y0 = np.zeros(2 * P.n)
    y0[int(P.mi[1])] = 300e-6 / P.mr[1]  # 300 um along the line of action: past both flanks
    t1, rtol = 0.006, 1e-10
    atol = np.full(2 * P.n, 1e-16)
    ours = integrate(P, y0, 1, 0.0, t1, rtol, atol, 0.0, 1e-5, h_max=0.5 / f)
    ref = NumpyRHS(P, law, m.M, m.K, m.C)
    F_ref, state_ref, n_ref = solve_with_events(ref, y0, 1, t1, ours.time_s, rtol, atol)
    late = ours.time_s > 0.003  # the second half: the vibration, not the start
    assert {-1, 0, 1} <= set(np.unique(ours.contact_state[late]))  # still both flanks
    assert ours.n_events == n_ref > 8
    assert np.array_equal(ours.contact_state, state_ref)
    F_scale = k0 * 40e-6  # the force of the free play's half along the mesh spring
    assert np.max(np.abs(ours.mesh_force_N[late])) > 3 * F_scale  # large vibration
    assert np.max(np.abs(ours.mesh_force_N - F_ref)) < 1e-8 * np.max(np.abs(F_ref))
