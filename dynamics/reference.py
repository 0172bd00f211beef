"""A slow reference for runs with contact loss: SciPy's DOP853 with the switches as events.

:class:`dynamics.equations.NumpyRHS` decides the contact state afresh at every call, so a
plain ``solve_ivp`` on it steps across the kinks of the mesh force. Here each contact
state has its own smooth law (drive contact, flanks apart, back-side contact, as in
docs/model.md, section 4.4), the integration stops at the first switching surface it
crosses (``s = 0`` or ``s = -2 b``, located by ``solve_ivp``'s terminal events) and
restarts from there in the new state. Nothing is shared with the compiled integrator's
step control, dense output or event location; only the equations are the same.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

from dynamics.equations import NumpyRHS


def force_in_mode(ref: NumpyRHS, t: float, y: np.ndarray, mode: int) -> tuple[float, float]:
    """``(F, s)``: the mesh force in contact state ``mode`` (1, 0, -1) and the compression."""
    P = ref.P
    n = ref.n
    (d0, d1), (r0, r1) = ref.mi, ref.mr
    xi = P.xi0 + t * (P.f0 + 0.5 * P.alpha * t) + P.pgain * float(y[P.pidx])
    s = r0 * float(y[d0]) + r1 * float(y[d1]) - ref._spline(ref._e, xi)
    if mode == 0:
        return 0.0, s
    rate = r0 * float(y[n + d0]) + r1 * float(y[n + d1])
    if mode == 1:
        return ref._g(xi, s) + P.c_mesh * rate, s
    return -ref._g(xi, -s - 2.0 * P.half_backlash) + P.c_mesh * rate, s


def solve_with_events(
    ref: NumpyRHS,
    y0: np.ndarray,
    mode0: int,
    t1: float,
    t_eval: np.ndarray,
    rtol: float,
    atol: np.ndarray | float,
) -> tuple[np.ndarray, np.ndarray, int]:
    """Integrate from ``(0, y0)`` in state ``mode0`` to ``t1``.

    Returns the mesh force and the contact state at ``t_eval`` (within ``[0, t1]``) and
    the number of contact switches.
    """
    b2 = 2.0 * ref.P.half_backlash

    def rhs(t, y, mode):
        F = force_in_mode(ref, t, y, mode)[0]
        acc = ref.load - ref.KC @ y
        acc[ref.mi[0]] -= ref.mr[0] * F
        acc[ref.mi[1]] -= ref.mr[1] * F
        return np.concatenate([y[ref.n :], acc * ref.minv])

    def drive(t, y, mode):
        return force_in_mode(ref, t, y, 1)[1]

    def back(t, y, mode):
        return drive(t, y, mode) + b2

    def event(fun, direction):
        def g(t, y, mode):
            return fun(t, y, mode)

        g.terminal, g.direction = True, direction
        return g

    # per contact state: (switching function, direction it is crossed, the state after it)
    switches = {1: [(drive, -1, 0)], 0: [(drive, 1, 1), (back, -1, -1)], -1: [(back, 1, 0)]}
    t_eval = np.asarray(t_eval, float)
    force = np.full(t_eval.size, np.nan)
    state = np.zeros(t_eval.size, int)
    t, y, mode, n_switches = 0.0, np.array(y0, float), int(mode0), 0
    while t < t1:
        sol = solve_ivp(
            rhs, (t, t1), y, method="DOP853", args=(mode,), rtol=rtol, atol=atol,
            events=[event(f, d) for f, d, _ in switches[mode]], dense_output=True,
        )  # fmt: skip
        if not sol.success:
            raise RuntimeError(
                f"reference integration failed at t = {sol.t[-1]:.9g} s: {sol.message}"
            )
        t_stop = float(sol.t[-1])
        for i in np.flatnonzero((t_eval >= t) & (t_eval <= t_stop)):
            force[i] = force_in_mode(ref, t_eval[i], sol.sol(t_eval[i]), mode)[0]
            state[i] = mode
        hit = [k for k, te in enumerate(sol.t_events) if len(te)]
        if sol.status != 1 or not hit:
            break
        k = min(hit, key=lambda j: sol.t_events[j][0])
        t, y, mode = float(sol.t_events[k][0]), sol.y_events[k][0].copy(), switches[mode][k][2]
        n_switches += 1
    return force, state, n_switches
