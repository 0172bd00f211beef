"""Compiled adaptive Dormand-Prince 8(5,3) integrator with contact events.

The scheme is the explicit Runge-Kutta pair of Dormand and Prince of order 8
with the 5th/3rd-order combined error estimate and the 7th-order dense output
(Hairer, Norsett, Wanner, *Solving ODEs I*, section II.10), the method of
``scipy.integrate.solve_ivp(method="DOP853")``; its tableau
(:mod:`dynamics.dop853_tableau`) holds the same coefficients to the last bit. The
step loop, the error control, the dense output and the event handling are
compiled with numba for the rig's right-hand side :func:`dynamics.equations.rhs`.

Contact events
--------------
The contact mode (drive contact, separated, back-side contact) is held fixed
within a step, so the right-hand side the step sees is smooth and the error
controller never has to resolve a kink. After each accepted step the switching
function of the mode (``s`` or ``s + 2 b``) is checked at the step end and, by
a cubic Hermite interpolant of its values and rates, inside the step; a sign
change is bracketed on the dense output and bisected to round-off, the step is
cut at the event, the mode switches and the integration restarts there (the
restart point is taken just on the new side of the switching surface).

Output
------
The solution is resampled on a fixed grid ``t_k = t_s + k dt`` (the rig's 100 kHz
acquisition by default): approach, excitation, mesh force, mode and the two test
gears' vibratory accelerations (and, optionally, the whole state), from the 7th-order
dense output, or, where the caller asks for it (the surveys), from the cubic Hermite
interpolant of each step's end states and rates. The dense output costs three
right-hand sides more in every step that holds a sample, a quarter of a survey's
integration; the Hermite samples cost none, and are less accurate, by an amount a
survey's own tolerance hides: on the default survey at rtol 1e-6 its K_V windows are
within 4.3e-5 of the dense output's (1.3e-6 at rtol 1e-9), where the windows at rtol
1e-6 are 6.3e-4 from those of a run at rtol 1e-9; on an analytic single-DOF response a
sample is 3.3e-5 of the amplitude off, within the cubic's interpolation bound, where the
dense output holds 1e-5 (tests/test_integrator.py).
Steady runs keep the dense output: their K_V, spectra and gauge records are verified to
2e-5 (docs/performance.md). Events are always located on the dense output. Long runs
are integrated in chunks so a progress bar can be updated; the state carries over
exactly.

Failures (step-size underflow, a non-finite state, endless event chattering)
return a status code that :func:`integrate` turns into :class:`IntegrationError`
naming the run and the time.

Kernels
-------
The compiled functions take their arrays in a few named groups:

- ``y``, ``f``: the state ``[q_free (n), q_free' (n)]`` (vibratory angles of the
  free coordinates and their rates, rad and rad/s) and its derivative, float64
  of length ``2 n``; ``st = [t, h, mode]`` carries time, suggested step and
  contact mode (1 drive contact, 0 separated, -1 back-side contact) across calls;
- ``model = (floats, ints, splines, fa_table, kc_band)``: the packed rig of
  :func:`dynamics.equations.pack` (float and integer scalars with the matrices'
  sparse parts, the periodic splines of ``e`` and ``k``, the force-approach
  table and ``[K | C] / J`` as three diagonals each and the loop-closing entries),
  read-only;
- ``ctrl`` (:data:`Control`): tolerances (``rtol``, ``atol`` per component,
  ``h_max``), the output grid (``sample_start + k sample_dt``), the reference
  state ``y_ref`` the error is measured from, the step budget and ``need``, the
  state entries an output sample reads;
- ``out`` (:data:`Outputs`): one entry per output sample (approach, excitation,
  mesh force, contact state, the two test gears' vibratory accelerations,
  optionally the whole state, actual mesh phase), the event log, the counters
  ``stats = [accepted, rejected, rhs evaluations, events, events logged]`` and
  ``cursor[0]``, the next sample to write;
- ``work`` (:data:`Work`): scratch of the step loop, all views into one block:
  ``stages`` (16 x 2n, rows 0..12 the stage derivatives, 13..15 the dense-output
  stages), ``dense`` (7 x 2n, the dense-output polynomial), stage and trial
  states, error vectors and the cached switching functions, built in Python
  (:func:`work_block`) so that no compiled kernel allocates.

The step loop :func:`_advance` is the one kernel the driver calls (once per
chunk); the starting step (:func:`initial_step`) is Python around one compiled
right-hand side.

Each kernel has a plain-NumPy counterpart for testing: the right-hand side is
mirrored by :class:`dynamics.equations.NumpyRHS`, the whole scheme by
``scipy.integrate.solve_ivp(method="DOP853")`` (tests/test_integrator.py).
"""

from __future__ import annotations

import hashlib
import math
import os
import time
from collections import namedtuple
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numba import njit

from dynamics.dop853_tableau import N_STAGES, tableau
from dynamics.equations import (
    System,
    acceleration,
    compression_rate,
    contact_law,
    half_backlash,
    mesh_dof,
    mesh_eval,
    n_free,
    pack,
    phase_dof,
    rhs,
    rhs_row,
    rhs_stage,
)

_NS = N_STAGES  # 12


def _drop_stale_kernel_cache() -> None:
    """Delete the numba cache of these kernels when their sources changed.

    ``cache=True`` keys a compiled function on its own file only, but the kernels
    here inline :mod:`dynamics.equations`' right-hand side: after an edit there
    they would silently run the old machine code (seen: NaNs after a change of
    the packed K/C layout). A hash of the sources guards the cache files.
    """
    if os.environ.get("NUMBA_CACHE_DIR") or os.environ.get("NUMBA_DISABLE_JIT"):
        return
    here = Path(__file__).resolve().parent
    digest = hashlib.sha1(
        b"".join(
            (here / name).read_bytes()
            for name in ("equations.py", "integrator.py", "dop853_tableau.py")
        )
    ).hexdigest()
    cache = here / "__pycache__"
    stamp = cache / "numba_kernels.sha1"
    try:
        if stamp.read_text() == digest:
            return
    except OSError:
        pass
    try:
        cache.mkdir(exist_ok=True)
        for f in list(cache.glob("integrator.*.nb?")) + list(cache.glob("equations.*.nb?")):
            f.unlink(missing_ok=True)
        stamp.write_text(digest)
    except OSError:  # a read-only or racing cache: numba recompiles what it misses
        pass


_drop_stale_kernel_cache()

_TABLEAU = tableau()
_A = _TABLEAU["A"]  # (16, 16), rows 13..15: dense-output stages
_B = _TABLEAU["B"]
_C = _TABLEAU["C"]
_E3 = _TABLEAU["E3"]
_E5 = _TABLEAU["E5"]
_D = _TABLEAU["D"]  # (4, 16)

# Step-size controller: a safety factor of 0.8 and growth <= 4x per step (instead of the
# usual 0.9 / 10x): on the FE tables, whose stiffness jumps where tooth pairs enter or
# leave contact, the usual values rejected ~30 % of the attempts; these need ~6 % fewer
# right-hand-side evaluations for the same accuracy (benchmarks/integrator.py).
SAFETY, MIN_FACTOR, MAX_FACTOR = 0.8, 0.2, 4.0
OK, STEP_UNDERFLOW, NOT_FINITE, CHATTER, TOO_MANY_STEPS = 0, 1, 2, 3, 4
_STATUS = {
    STEP_UNDERFLOW: "step size underflow (the step controller cannot meet the tolerance)",
    NOT_FINITE: "non-finite state (NaN or inf) and step size underflow",
    CHATTER: "endless contact-event chattering (events without time progress)",
    TOO_MANY_STEPS: "too many steps in one chunk",
}
# stats[]: accepted, rejected, rhs evaluations, events, events stored
N_STATS = 5

#: Step control and output grid of one run (see the module docstring, "Kernels").
Control = namedtuple(
    "Control",
    ["rtol", "atol", "h_max", "sample_start", "sample_dt", "max_steps", "y_ref", "need", "samples"],
)
#: How the output samples are interpolated inside a step (``Control.samples``; module
#: docstring, "Output"): the 7th-order dense output, or the cubic Hermite of the step's ends.
SAMPLES_DENSE, SAMPLES_HERMITE = 0, 1
SAMPLE_INTERPOLANTS = {"dense": SAMPLES_DENSE, "hermite": SAMPLES_HERMITE}
#: Output arrays of one run, filled sample by sample (``cursor[0]`` = next sample).
Outputs = namedtuple(
    "Outputs",
    [
        "approach",
        "excitation",
        "force",
        "state",
        "acc11",
        "acc12",
        "states",
        "phase",
        "event_time",
        "event_mode",
        "stats",
        "cursor",
    ],
)
#: Scratch arrays of the step loop, all views into one block (see work_block).
Work = namedtuple(
    "Work",
    [
        "stages",
        "dense",
        "y_stage",
        "y_dense_stage",
        "y_new",
        "err5",
        "err3",
        "y_dense",
        "g_cache",
        "g_next",
        "dense_ready",
        "needed",
    ],
)


class IntegrationError(RuntimeError):
    """The integration failed numerically; the message names the run and the time."""


# --------------------------------------------------------------------------- kernels
# The kernels allocate nothing (the work block is built in Python, :func:`work_block`) and
# are compiled with ``_nrt=False`` (no numba runtime): with it, each call updated the
# reference counts of its array arguments atomically, and `perf` put half of the
# integrator's samples in NRT_incref/NRT_decref (1.5x faster without,
# benchmarks/integrator.py).


def _norm_scaled(x: np.ndarray, y: np.ndarray, atol: np.ndarray, rtol: float) -> float:
    # summed in order, like a compiled loop, so the starting step does not depend on
    # NumPy's pairwise summation
    acc = 0.0
    for xi, yi, ai in zip(x.tolist(), y.tolist(), atol.tolist(), strict=True):
        acc += (xi / (ai + rtol * abs(yi))) ** 2
    return math.sqrt(acc / x.shape[0])


def initial_step(
    t: float,
    y: np.ndarray,
    f: np.ndarray,
    mode: int,
    model: tuple[np.ndarray, ...],
    rtol: float,
    atol: np.ndarray,
    h_max: float,
    y_ref: np.ndarray,
) -> float:
    """Hairer's starting step estimate for an 8th-order method (one right-hand side)."""
    u = y - y_ref
    d0 = _norm_scaled(u, u, atol, rtol)
    d1 = _norm_scaled(f, u, atol, rtol)
    if d0 < 1e-5 or d1 < 1e-5:
        h0 = 1e-6
    else:
        h0 = 0.01 * d0 / d1
    h0 = min(h0, h_max)
    y1 = y + h0 * f
    f1 = np.empty(y.shape[0])
    rhs(t + h0, y1, mode, *model, f1)
    d2 = _norm_scaled(f1 - f, u, atol, rtol) / h0
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** (1.0 / 8.0)
    return min(100 * h0, h1, h_max)


#: Column indices of the non-zero entries of each row of the tableau's A (row s:
#: ``_A_NZ[s, :_A_NNZ[s]]``): the stage sums loop over these instead of testing every
#: coefficient for zero (a branch per coefficient, mispredicted from stage to stage).
_A_NNZ = np.array([np.count_nonzero(_A[s, :s]) for s in range(_A.shape[0])], np.int64)
_A_NZ = np.zeros((_A.shape[0], max(1, int(_A_NNZ.max()))), np.int64)
for _s in range(_A.shape[0]):
    _A_NZ[_s, : _A_NNZ[_s]] = np.nonzero(_A[_s, :_s])[0]
#: The stages the dense output weighs (non-zero in a row of ``_D``).
_D_NZ = np.array([j for j in range(_D.shape[1]) if np.any(_D[:, j] != 0.0)], np.int64)
#: The stages the error estimate weighs (non-zero in ``_E5`` or ``_E3``).
_E_NZ = np.array([j for j in range(_NS + 1) if _E5[j] != 0.0 or _E3[j] != 0.0], np.int64)


@njit(cache=True, forceinline=True)
def _stages(t, y, h, first, end, mode, model, K, y_stage):
    """Stages ``first .. end - 1`` of the tableau into the rows of ``K``.

    Row ``s``: ``f(t + c_s h, y + h sum_j a_sj K[j])``, the stage sums row by row
    (contiguous, vectorisable); rows below ``first`` must hold their stages already.
    """
    floats, ints, splines, fa_table, kc_band = model
    ny = y.shape[0]
    for s in range(first, end):
        for i in range(ny):
            y_stage[i] = y[i]
        for k in range(_A_NNZ[s]):
            j = _A_NZ[s, k]
            a = h * _A[s, j]
            Kj = K[j]  # 1-d rows: the loops over them vectorise, over K[j, i] not
            for i in range(ny):
                y_stage[i] += a * Kj[i]
        rhs_row(t + _C[s] * h, y_stage, mode, floats, ints, splines, fa_table, kc_band, K, s)


@njit(cache=True, forceinline=True)
def _dense_stages(t, y, h, mode, model, K, y_stage):
    """The dense output's three extra stages (rows 13..15), as :func:`_stages` does them
    but through the called :func:`dynamics.equations.rhs_stage`: 3 of the 15 right-hand
    sides of a step with output samples, not worth a second inlined copy to compile."""
    floats, ints, splines, fa_table, kc_band = model
    ny = y.shape[0]
    for s in range(_NS + 1, _NS + 4):
        for i in range(ny):
            y_stage[i] = y[i]
        for k in range(_A_NNZ[s]):
            j = _A_NZ[s, k]
            a = h * _A[s, j]
            Kj = K[j]
            for i in range(ny):
                y_stage[i] += a * Kj[i]
        rhs_stage(t + _C[s] * h, y_stage, mode, floats, ints, splines, fa_table, kc_band, K, s)


@njit(cache=True, _nrt=False)
def _dense_coefficients(t, y, y_new, f, f_new, h, mode, model, work):
    """The 7 dense-output rows of the step ``(t, y) -> (t + h, y_new)`` into ``work.dense``.

    Evaluates the 3 extra stages (rows 13..15 of ``work.stages``).
    """
    ny = y.shape[0]
    K, Fd = work.stages, work.dense
    _dense_stages(t, y, h, mode, model, K, work.y_dense_stage)
    for i in range(ny):
        dy = y_new[i] - y[i]
        Fd[0, i] = dy
        Fd[1, i] = h * f[i] - dy
        Fd[2, i] = 2.0 * dy - h * (f_new[i] + f[i])
    # the four rows in one pass per stage (the stages they weigh are the same: _D_NZ)
    F3, F4, F5, F6 = Fd[3], Fd[4], Fd[5], Fd[6]
    for i in range(ny):
        F3[i] = 0.0
        F4[i] = 0.0
        F5[i] = 0.0
        F6[i] = 0.0
    for k in range(_D_NZ.shape[0]):
        j = _D_NZ[k]
        d3, d4, d5, d6 = h * _D[0, j], h * _D[1, j], h * _D[2, j], h * _D[3, j]
        Kj = K[j]
        for i in range(ny):
            kj = Kj[i]
            F3[i] += d3 * kj
            F4[i] += d4 * kj
            F5[i] += d5 * kj
            F6[i] += d6 * kj


@njit(cache=True, _nrt=False)
def _dense_component(Fd, y, i, x):
    """Component ``i`` of the dense output at the step fraction ``x``."""
    v = 0.0
    for r in range(6, -1, -1):
        v += Fd[r, i]
        if (6 - r) % 2 == 0:
            v *= x
        else:
            v *= 1.0 - x
    return v + y[i]


@njit(cache=True, _nrt=False)
def _dense_state(Fd, y, x, out):
    """The whole dense-output state at the step fraction ``x`` into ``out``."""
    ny = y.shape[0]
    for i in range(ny):
        out[i] = 0.0
    for r in range(6, -1, -1):
        w = x if (6 - r) % 2 == 0 else 1.0 - x
        for i in range(ny):
            out[i] = (out[i] + Fd[r, i]) * w
    for i in range(ny):
        out[i] += y[i]


@njit(cache=True, _nrt=False)
def _switch_value(t, y, model, which):
    """Switching function: ``s`` (drive flank, ``which = 0``) or ``s + 2 b`` (back flank)."""
    floats, ints, splines, fa_table, kc_band = model
    s = mesh_eval(t, y, 0, floats, ints, splines, fa_table, kc_band)[1]
    if which == 0:
        return s
    return s + 2.0 * half_backlash(floats)


@njit(cache=True, _nrt=False)
def _g_dense(y, t0, h, x, model, work, which):
    """The switching function on the dense output at the step fraction ``x``."""
    # Only the mesh and phase coordinates are needed for the switching function.
    ints = model[1]
    n = n_free(ints)
    y_x = work.y_dense
    for d in (mesh_dof(ints, 0), mesh_dof(ints, 1), phase_dof(ints)):
        y_x[d] = _dense_component(work.dense, y, d, x)
        y_x[n + d] = 0.0
    return _switch_value(t0 + x * h, y_x, model, which)


@njit(cache=True, _nrt=False)
def _hermite(g0, g1, d0, d1, h, x):
    """The cubic Hermite interpolant of values ``g0, g1`` and rates ``d0, d1`` at fraction ``x``."""
    x2 = x * x
    x3 = x2 * x
    return (
        (2 * x3 - 3 * x2 + 1) * g0
        + (x3 - 2 * x2 + x) * h * d0
        + (-2 * x3 + 3 * x2) * g1
        + (x3 - x2) * h * d1
    )


@njit(cache=True, _nrt=False)
def _find_event(t, y, y_new, f, f_new, h, mode, model, work):
    """Earliest switching event in the step: ``(x in (0,1], new mode)`` or ``(2, mode)``.

    ``work.dense_ready[0]`` tells whether ``work.dense`` already holds this step's
    dense output. ``work.g_cache = [valid, g_0, g'_0, g_1, g'_1]``: the switching
    functions and rates at the step start (those of the previous step's end;
    ``valid = 0`` after an event); on return it holds them at the step end.
    """
    floats, ints, splines, fa_table, kc_band = model
    if contact_law(ints) == 0:
        return 2.0, mode
    gcache, gnext, needed = work.g_cache, work.g_next, work.needed
    best_x = 2.0
    best_mode = mode
    needed[0] = False
    needed[1] = False
    for which in range(2):
        # sign: +1 when the function must stay positive in this mode.
        if mode == 1:
            if which == 1:
                continue
            sign, new = 1.0, 0
        elif mode == 0:
            if which == 0:
                sign, new = -1.0, 1
            else:
                sign, new = 1.0, -1
        else:
            if which == 0:
                continue
            sign, new = -1.0, 0
        needed[which] = True
        # the step start is the previous step's end: reuse its values (bit-identical)
        if gcache[0] != 0.0:
            g0, d0 = sign * gcache[1 + 2 * which], sign * gcache[2 + 2 * which]
        else:
            g0 = sign * _switch_value(t, y, model, which)
            d0 = sign * compression_rate(t, y, f, floats, ints, splines, fa_table, kc_band)
        g1u = _switch_value(t + h, y_new, model, which)
        d1u = compression_rate(t + h, y_new, f_new, floats, ints, splines, fa_table, kc_band)
        gnext[2 * which] = g1u
        gnext[1 + 2 * which] = d1u
        g1, d1 = sign * g1u, sign * d1u
        x_hi = -1.0
        x_lo = 0.0
        if g1 < 0.0:
            x_hi = 1.0
        else:
            for k in range(1, 8):
                xk = k / 8.0
                if _hermite(g0, g1, d0, d1, h, xk) < 0.0:
                    x_hi = xk
                    x_lo = (k - 1) / 8.0
                    break
        if x_hi < 0.0:
            continue
        if not work.dense_ready[0]:
            _dense_coefficients(t, y, y_new, f, f_new, h, mode, model, work)
            work.dense_ready[0] = True
        if x_hi < 1.0:
            # A suspected dip inside the step: confirm it on the dense output.
            if sign * _g_dense(y, t, h, x_hi, model, work, which) >= 0.0:
                continue
        if x_lo > 0.0 and sign * _g_dense(y, t, h, x_lo, model, work, which) < 0.0:
            x_lo = 0.0
        for _ in range(60):
            xm = 0.5 * (x_lo + x_hi)
            if sign * _g_dense(y, t, h, xm, model, work, which) < 0.0:
                x_hi = xm
            else:
                x_lo = xm
            if x_hi - x_lo < 1e-14:
                break
        if x_hi < best_x:
            best_x = x_hi
            best_mode = new
    # the mode keeps the same switching functions for the next step unless an event occurs
    gcache[0] = 1.0 if best_x > 1.0 else 0.0
    for which in range(2):
        if needed[which]:
            gcache[1 + 2 * which] = gnext[2 * which]
            gcache[2 + 2 * which] = gnext[1 + 2 * which]
    return best_x, best_mode


@njit(cache=True, _nrt=False)
def _sample(t, y, mode, model, out):
    """Write output sample ``out.cursor[0]`` of the state ``(t, y)``."""
    floats, ints, splines, fa_table, kc_band = model
    k = out.cursor[0]
    F, s, e, xi = mesh_eval(t, y, mode, floats, ints, splines, fa_table, kc_band)
    out.phase[k] = xi - math.floor(xi)
    out.approach[k] = s + e
    out.excitation[k] = e
    out.force[k] = F
    out.state[k] = 1 if contact_law(ints) == 0 else mode
    out.acc11[k] = acceleration(y, mesh_dof(ints, 0), F, floats, ints, splines, fa_table, kc_band)
    out.acc12[k] = acceleration(y, mesh_dof(ints, 1), F, floats, ints, splines, fa_table, kc_band)
    if out.states.shape[0] > 0:
        for i in range(y.shape[0]):
            out.states[k, i] = y[i]


@njit(cache=True, _nrt=False)
def _advance(st, y, f, t_end, model, ctrl, out, work):
    """Advance ``(st[0] = t, y, f)`` to ``t_end``; fill output samples; return a status.

    ``st = [t, h_suggested, mode]``; ``out.cursor[0]`` is the next output sample
    (``t_k = ctrl.sample_start + k ctrl.sample_dt``, ``k < len(out.approach)``);
    ``f`` is ``rhs`` at ``(t, y)``. The error is measured relative to
    ``|y - ctrl.y_ref|``. ``y``, ``f``, ``model``, ``ctrl`` and ``work`` are the views
    of :func:`work_block`.
    """
    floats, ints, splines, fa_table, kc_band = model
    ny = y.shape[0]
    n_out = out.approach.shape[0]
    K = work.stages
    y_stage, y_new, y_dense = work.y_stage, work.y_new, work.y_dense
    err5, err3 = work.err5, work.err3
    atol, rtol, y_ref = ctrl.atol, ctrl.rtol, ctrl.y_ref
    ts0, dt = ctrl.sample_start, ctrl.sample_dt
    cursor, stats = out.cursor, out.stats
    t = st[0]
    h = st[1]
    mode = int(st[2])
    err_exp = -1.0 / 8.0
    steps = 0
    stalls = 0
    saw_nan = False
    rejected = False
    # samples exactly at the start
    while cursor[0] < n_out and ts0 + cursor[0] * dt <= t:
        if ts0 + cursor[0] * dt >= t - 1e-12 * dt:
            _sample(t, y, mode, model, out)
        cursor[0] += 1
    while t < t_end:
        steps += 1
        if steps > ctrl.max_steps:
            st[0], st[1], st[2] = t, h, mode
            return TOO_MANY_STEPS
        min_step = 10.0 * abs(np.nextafter(t, np.inf) - t)
        h = min(h, ctrl.h_max)
        last = False
        if t + h >= t_end:
            h_try = t_end - t
            last = True
        else:
            h_try = h
        if h_try < min_step and not last:
            st[0], st[1], st[2] = t, h, mode
            return NOT_FINITE if saw_nan else STEP_UNDERFLOW
        # --- one step attempt (stage sums row by row: contiguous, vectorisable)
        for i in range(ny):
            K[0, i] = f[i]
        # stage 12 is f(t + h, y_new): row 12 of the tableau is the weights B, so the
        # stage loop computes y_new itself (one inlined right-hand side fewer to compile)
        _stages(t, y, h_try, 1, _NS + 1, mode, model, K, y_stage)
        for i in range(ny):
            y_new[i] = y_stage[i]
        stats[2] += _NS
        # error estimate (5th and 3rd order combination, as in DOP853)
        for i in range(ny):
            err5[i] = 0.0
            err3[i] = 0.0
        for k in range(_E_NZ.shape[0]):
            j = _E_NZ[k]
            c5 = _E5[j]
            c3 = _E3[j]
            Kj = K[j]
            for i in range(ny):
                err5[i] += c5 * Kj[i]
                err3[i] += c3 * Kj[i]
        e5 = 0.0
        e3 = 0.0
        for i in range(ny):
            sc = atol[i] + rtol * max(abs(y[i] - y_ref[i]), abs(y_new[i] - y_ref[i]))
            e5 += (err5[i] / sc) ** 2
            e3 += (err3[i] / sc) ** 2
        if e5 == 0.0 and e3 == 0.0:
            err = 0.0
        else:
            err = h_try * e5 / math.sqrt((e5 + 0.01 * e3) * ny)
        if not math.isfinite(err):
            saw_nan = True
            rejected = True
            stats[1] += 1
            h = h_try * MIN_FACTOR
            if h < min_step:
                st[0], st[1], st[2] = t, h, mode
                return NOT_FINITE
            continue
        if err > 1.0:
            rejected = True
            stats[1] += 1
            h = h_try * max(MIN_FACTOR, SAFETY * err**err_exp)
            if h < min_step:
                st[0], st[1], st[2] = t, h, mode
                return STEP_UNDERFLOW
            continue
        # --- accepted
        stats[0] += 1
        if err == 0.0:
            factor = MAX_FACTOR
        else:
            factor = min(MAX_FACTOR, SAFETY * err**err_exp)
        if rejected:
            # no growth right after a rejection (as Hairer's and SciPy's codes do)
            factor = min(1.0, factor)
            rejected = False
        h_next = h_try * factor if not last else max(h, h_try * factor)
        work.dense_ready[0] = False
        f_new = K[_NS]
        x_ev, new_mode = _find_event(t, y, y_new, f, f_new, h_try, mode, model, work)
        t_valid = t + h_try if x_ev > 1.0 else t + x_ev * h_try
        # output samples inside (t, t_valid]
        # (a sample a hair beyond the step end, from round-off in k dt, is taken here)
        while cursor[0] < n_out and ts0 + cursor[0] * dt <= t_valid + 1e-9 * dt:
            tk = ts0 + cursor[0] * dt
            xk = (tk - t) / h_try
            if ctrl.samples == SAMPLES_HERMITE and out.states.shape[0] == 0:
                # only the coordinates the outputs read, from the step's ends: no stage
                for c in ctrl.need:
                    y_dense[c] = _hermite(y[c], y_new[c], f[c], f_new[c], h_try, xk)
            else:
                if not work.dense_ready[0]:
                    _dense_coefficients(t, y, y_new, f, f_new, h_try, mode, model, work)
                    work.dense_ready[0] = True
                if out.states.shape[0] > 0:
                    _dense_state(work.dense, y, xk, y_dense)
                else:
                    # only the coordinates the outputs read (mesh, phase, their neighbours)
                    for c in ctrl.need:
                        y_dense[c] = _dense_component(work.dense, y, c, xk)
            _sample(tk, y_dense, mode, model, out)
            cursor[0] += 1
        if x_ev > 1.0:
            t = t + h_try if not last else t_end
            for i in range(ny):
                y[i] = y_new[i]
                f[i] = f_new[i]
            h = h_next
            stalls = 0
        else:
            _dense_state(work.dense, y, x_ev, y_dense)
            for i in range(ny):
                y[i] = y_dense[i]
            t = t_valid
            mode = new_mode
            rhs(t, y, mode, floats, ints, splines, fa_table, kc_band, f)
            stats[2] += 1
            k = stats[3]
            if k < out.event_time.shape[0]:
                out.event_time[k] = t
                out.event_mode[k] = mode
                stats[4] = k + 1
            stats[3] += 1
            h = min(h_next, h_try)
            if x_ev * h_try <= 1e-13 * (1.0 + abs(t)):
                stalls += 1
                if stalls > 1000:
                    st[0], st[1], st[2] = t, h, mode
                    return CHATTER
            else:
                stalls = 0
    st[0], st[1], st[2] = t, h, mode
    return OK


#: Doubles between consecutive arrays of the work block (see :func:`work_block`).
_GAP = 40
#: Alignment of the work block (bytes): a cache line, whatever NumPy's allocator returns.
_ALIGN = 64


def work_block(
    model: tuple[np.ndarray, ...], y: np.ndarray, f: np.ndarray, atol: np.ndarray, y_ref: np.ndarray
) -> tuple[np.ndarray, np.ndarray, tuple[np.ndarray, ...], np.ndarray, np.ndarray, Work]:
    """The arrays the step loop touches at every stage, copied into one block.

    Returns ``(y, f, model, atol, y_ref, work)`` as views into one cache-line aligned
    block, each array followed by a gap of :data:`_GAP` doubles, so that their relative
    addresses are fixed and not multiples of 4 KiB: with separate allocations the run
    time varied by up to 1.5x from one run to the next (4K aliasing of the stage loads
    and stores). Built here, in Python, so that the compiled code allocates nothing
    (and compiles faster: no allocation, reshape or slice-copy code to generate).
    """
    floats, ints, splines, fa_table, kc_band = model
    ny = y.shape[0]
    nk = kc_band.size
    sizes = (ny, ny, ny, ny, (_NS + 4) * ny, ny, ny, ny, ny, nk, 7 * ny, ny, ny, 16)
    offs = np.concatenate([[0], np.cumsum(np.add(sizes, _GAP))])
    raw = np.zeros(int(offs[-1]) + _ALIGN // 8)
    skip = (-raw.ctypes.data % _ALIGN) // 8
    buf = raw[skip : skip + int(offs[-1])]

    def part(k: int, shape: tuple[int, ...] | None = None) -> np.ndarray:
        view = buf[offs[k] : offs[k] + sizes[k]]
        return view if shape is None else view.reshape(shape)

    yb, fb, atb, yrb = part(0), part(1), part(2), part(3)
    kc_block = part(9, kc_band.shape)
    yb[:], fb[:], atb[:], yrb[:], kc_block[:] = y, f, atol, y_ref, kc_band
    small = part(13)
    flags = np.zeros(3, np.bool_)
    work = Work(
        stages=part(4, (_NS + 4, ny)),
        dense=part(10, (7, ny)),
        y_stage=part(5),
        y_dense_stage=part(6),
        y_new=part(7),
        err5=part(8),
        err3=part(11),
        y_dense=part(12),
        g_cache=small[0:5],
        g_next=small[5:9],
        dense_ready=flags[0:1],
        needed=flags[1:3],
    )
    return yb, fb, (floats, ints, splines, fa_table, kc_block), atb, yrb, work


# --------------------------------------------------------------------------- driver


def _output_components(P: System) -> np.ndarray:
    """State entries a sample reads: mesh and phase coordinates and the mesh rows' couplings."""
    n = P.n
    rows = {int(d) for d in P.mi}
    cols = set(rows) | {int(P.pidx)}
    for r in rows:
        cols |= {int(j) for j in P.ki[P.kp[r] : P.kp[r + 1]]}
        cols |= {int(j) for j in P.ci[P.cp[r] : P.cp[r + 1]]}
    return np.array(sorted(cols | {n + c for c in cols}), np.int64)


@dataclass
class Solution:
    """Resampled output of a run (SI units) and integration statistics."""

    time_s: np.ndarray
    approach_m: np.ndarray
    excitation_m: np.ndarray
    mesh_force_N: np.ndarray
    contact_state: np.ndarray
    mesh_phase: np.ndarray  # actual mesh phase xi in [0, 1) (gear 11's rotation)
    acc_mesh: np.ndarray  # (N, 2) vibratory angular accelerations of the two mesh coordinates
    y: np.ndarray | None
    y_end: np.ndarray
    t_end: float
    mode_end: int
    event_time_s: np.ndarray
    event_mode: np.ndarray
    n_steps: int
    n_rejected: int
    n_rhs: int
    n_events: int
    wall_s: float
    info: dict = field(default_factory=dict)


def integrate(
    P: System,
    y0: np.ndarray,
    mode0: int,
    t0: float,
    t1: float,
    rtol: float,
    atol: np.ndarray | float,
    sample_start: float,
    sample_dt: float,
    n_samples: int | None = None,
    h_max: float = np.inf,
    h0: float | None = None,
    keep_state: bool = False,
    n_chunks: int = 1,
    progress: bool = False,
    label: str = "run",
    max_events_logged: int = 100000,
    y_ref: np.ndarray | None = None,
    samples: str = "dense",
) -> Solution:
    """Integrate ``P`` from ``(t0, y0)`` to ``t1`` and resample on ``sample_start + k dt``.

    The local error of each component is controlled to ``atol + rtol |y - y_ref|``:
    with ``y_ref`` the static equilibrium the tolerance is spent on the vibration,
    not on the static loop twist (which is hundreds of times larger). ``samples``: the
    interpolant of the output samples inside a step, ``"dense"`` (7th order) or
    ``"hermite"`` (cubic, from the step's ends; the whole state of ``keep_state`` is
    always from the dense output); module docstring, "Output".

    Raises
    ------
    IntegrationError
        On a numerical failure, naming ``label`` and the time reached.
    """
    if not (t1 > t0):
        raise ValueError(f"{label}: end time {t1} must be after the start time {t0}")
    if not (rtol > 0):
        raise ValueError(f"{label}: rtol must be > 0, got {rtol}")
    if samples not in SAMPLE_INTERPOLANTS:
        raise ValueError(
            f"{label}: samples must be one of {sorted(SAMPLE_INTERPOLANTS)}, got {samples!r}"
        )
    ny = 2 * P.n
    Q = pack(P)
    y = np.array(y0, float).copy()
    if y.shape != (ny,):
        raise ValueError(f"{label}: initial state must have {ny} entries, got {y.shape}")
    if not np.all(np.isfinite(y)):
        raise IntegrationError(f"{label}: non-finite initial state at t = {t0} s")
    atol = np.broadcast_to(np.asarray(atol, float), (ny,)).copy()
    yref = np.zeros(ny) if y_ref is None else np.asarray(y_ref, float).copy()
    need = _output_components(P)
    if n_samples is None:
        n_samples = int(math.floor((t1 - sample_start) / sample_dt * (1 + 1e-12))) + 1
    n_samples = max(int(n_samples), 0)
    out = Outputs(
        approach=np.zeros(n_samples),
        excitation=np.zeros(n_samples),
        force=np.zeros(n_samples),
        state=np.zeros(n_samples, np.int8),
        acc11=np.zeros(n_samples),
        acc12=np.zeros(n_samples),
        states=np.zeros((n_samples if keep_state else 0, ny)),
        phase=np.zeros(n_samples),
        event_time=np.zeros(max_events_logged),
        event_mode=np.zeros(max_events_logged, np.int8),
        stats=np.zeros(N_STATS, np.int64),
        cursor=np.zeros(1, np.int64),
    )
    f = np.empty(ny)
    rhs(t0, y, mode0, *Q, f)
    if h0 is None:
        h0 = initial_step(t0, y, f, mode0, Q, rtol, atol, min(h_max, t1 - t0), yref)
    st = np.array([t0, h0, float(mode0)])
    ctrl = Control(
        rtol=float(rtol),
        atol=atol,
        h_max=float(h_max),
        sample_start=float(sample_start),
        sample_dt=float(sample_dt),
        max_steps=200_000_000,
        y_ref=yref,
        need=need,
        samples=SAMPLE_INTERPOLANTS[samples],
    )
    edges = np.linspace(t0, t1, max(1, n_chunks) + 1)
    yb, fb, Qb, atb, yrb, work = work_block(Q, y, f, atol, yref)
    ctrl = ctrl._replace(atol=atb, y_ref=yrb)
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(
            total=t1 - t0,
            desc=label,
            leave=False,
            bar_format="{l_bar}{bar}| {n:.4g}/{total:.4g} s simulated [{elapsed}<{remaining}]",
        )
    start = time.perf_counter()
    try:
        for t_end in edges[1:]:
            status = _advance(st, yb, fb, float(t_end), Qb, ctrl, out, work)
            if status != OK:
                raise IntegrationError(
                    f"{label}: integration failed at t = {st[0]:.9g} s "
                    f"(step {st[1]:.3g} s, contact mode {int(st[2])}): {_STATUS[status]}"
                )
            if not np.all(np.isfinite(yb)):
                raise IntegrationError(f"{label}: non-finite state at t = {st[0]:.9g} s")
            if bar is not None:
                bar.update(float(t_end) - bar.n)
    finally:
        if bar is not None:
            bar.close()
    y[:] = yb
    wall = time.perf_counter() - start
    filled = int(out.cursor[0])
    n_logged = int(out.stats[4])
    stats = out.stats
    return Solution(
        time_s=sample_start + np.arange(filled) * sample_dt,
        approach_m=out.approach[:filled],
        excitation_m=out.excitation[:filled],
        mesh_force_N=out.force[:filled],
        contact_state=out.state[:filled],
        mesh_phase=out.phase[:filled],
        acc_mesh=np.column_stack([out.acc11[:filled], out.acc12[:filled]]),
        y=out.states[:filled] if keep_state else None,
        y_end=y,
        t_end=float(st[0]),
        mode_end=int(st[2]),
        event_time_s=out.event_time[:n_logged],
        event_mode=out.event_mode[:n_logged],
        n_steps=int(stats[0]),
        n_rejected=int(stats[1]),
        n_rhs=int(stats[2]),
        n_events=int(stats[3]),
        wall_s=wall,
    )
