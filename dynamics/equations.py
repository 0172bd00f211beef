"""Right-hand side of the rig's vibratory equations of motion (docs/model.md, section 4).

Coordinates
-----------
Each element turns as ``theta_i = rho_i phi(t) + q_i``: ``phi`` is the motor
angle imposed by the speed schedule, ``rho`` the loop ratios (the rigid-body
mode, :func:`dynamics.rig.loop_ratios`) and ``q`` the vibratory part, which is
all that is integrated. The motor is a perfect speed source: ``q_motor = 0``
(an infinitely stiff speed controller), so its row is dropped and the free
coordinates obey

    J_f q_f'' + C_ff q_f' + K_ff q_f = eps k_p (e_a - e_b)_f - J_f rho_f phi'' - v_f F.

``K``/``C`` are the rig without the test mesh (the rigid rotation stretches
no spring, ``K rho = 0``). ``phi''`` is constant for a linear mesh-frequency
ramp and zero at constant speed.

Preload
-------
The servo locks the loop torque in at the common shaft of the two
opposite-hand slave gears (the shaft connection whose ends are both non-test
gears; elements 4-5 in table 4). Two servo laws and the published pair,
``dynamics.preload``:

``torque`` (default)
    A force-controlled servo: it holds the *torque* in the slave shaft, not
    its twist (axially shifting opposite-hand helical gears with a constant
    actuator force twists the loop by whatever the teeth need while the torque
    stays put). The 4-5 connection is therefore a torque source: its elastic
    and damping terms leave ``K``/``C`` (the shaft's own compliance is in
    series with the actuator's free travel) and a constant pair ``+T`` on
    gear 4, ``-T`` on gear 5 (sign per loop) takes their place. The loop cut
    there is statically determinate, so in static equilibrium every element
    of the loop carries the loop torque scaled by the gear ratios and the test
    mesh carries ``F0 = M / r_b`` *exactly, at every phase, whatever the
    transmission error* -- the requirement of docs/model.md section 4.3 ("the locked-in loop
    torque M must appear in every element of the loop ... the test mesh then
    carries M / r_b"), and the reason the quasi-static run reproduces
    ``lste(xi)``. The pair must act on the slave shaft: the paper's pair on
    11/12 loads the test mesh through the loop's compliance and puts only part
    of M through the loop. With the motor a perfect speed source the static
    state is unique: the branch 5-6-...-11 is held by the test mesh alone
    (``K`` without the mesh is singular there, ``K + k v v^T`` is not).
    Dynamic consequences (measured, see tests/test_runs.py): the freed branch
    adds a 100 Hz mode (zeta 0.08 %, 16 % test-mesh strain energy) that the
    closed-loop modal analysis (dynamics.modal) does not have, and shifts the
    main mesh mode 900 -> 878 Hz; and during a speed ramp the test mesh alone
    accelerates the branch (``ramp_mesh_force_N``: -4.8 % of ``F0`` for the
    default 15 s survey).
``twist``
    A position-controlled servo: an imposed relative twist ``eps`` of that
    shaft, which stores ``k_p (theta_a - theta_b - eps)^2 / 2``. ``eps`` is
    sized once so that the loop closes with the test mesh carrying ``F0`` at
    the constant approach whose phase-averaged mesh force is ``F0``
    (:func:`mean_force_approach`). Because the loop is ~4.5x more compliant
    than the mesh, the static mesh force then follows the transmission error
    by ~2.5 % with the FE tables. (A constant torque pair on 4/5 with the
    shaft kept elastic is the same model, ``eps = T / k_p``.)

``pair``
    The published loading (the paper's appendix A): the torque ``M`` applied on
    each test gear (generalized force ``F0 v``, ``v = (r_b11, r_b12)``), the loop
    closed and elastic (``K`` regular, the closed-loop modes). The pair does no
    work on the rigid rotation (``v . rho = 0``), so in static equilibrium the
    motor reacts nothing; the mesh and the loop share ``M`` as two springs in
    parallel: with ``h = v . K^-1 v`` the loop's compliance seen by the mesh
    (:func:`loop_compliance`; ~4.5 / 30.8 MN/m here), the approach is
    ``a = h (F0 - F)``, the test mesh carries ``r_b F`` of ``M`` and the rest,
    ``M - r_b F``, goes around the loop (every loop element carries it, scaled by
    the gear ratios). With ``e = 0`` the mesh's share is ``k h / (1 + k h)``
    (~82 %). The paper law (``e = lste = F0 / k_sec``) gives the static force
    ``F = k_sec (h F0 - lste) / (1 + k_sec h)``, ``F0 (k h - 1) / (k h + 1)`` for
    constant tables: its excitation's static offset takes ``lste`` of the approach
    back, so only ~64 % of ``M`` passes through the test mesh and ~36 % around
    the loop (tests/test_paper_model.py). The mean static force is
    ``RigModel.mean_static_force_N`` (:func:`pair_mean_force`); K_V stays
    peak / ``(M / r_b)``.

Test mesh
---------
``a = r_11 q_11 + r_12 q_12`` is the approach (dynamic transmission error,
relative to the rigid rotation) and ``s = a - e(xi)`` the drive-flank
compression; with half the backlash ``b`` (so the spec's
``delta = s + b``):

- drive contact ``s >= 0``: ``F = G(xi, s) + c a'``;
- separated ``-2b < s < 0``: ``F = 0``;
- back-side contact ``s <= -2b``: ``F = -G(xi, -s - 2b) + c a'``,

``G`` from :mod:`dynamics.meshtable` (``k(xi) s`` for the linear model). The
damper acts on the approach rate ``a'`` only in contact (on the physical
tooth deflection rate, not on the fictitious rate of the linear model's
excitation). Like any Kelvin-Voigt contact it can pull slightly just before
separation. The mesh phase follows the actual rotation of gear 11:
``xi = xi_rigid(t) + sign(rho_11) z q_11 / (2 pi)``.

The contact state is a discrete ``mode`` (1, 0, -1) held constant inside an
integration step, so the right-hand side is smooth there; the integrator
locates the switching events (:mod:`dynamics.integrator`).
"""

from __future__ import annotations

import math
from collections import namedtuple
from dataclasses import dataclass

import numpy as np
from numba import njit
from scipy.optimize import brentq

from dynamics.meshtable import LINEAR_KERNEL, MeshLaw
from dynamics.rig import Rig, assemble, equivalent_mass, loop_ratios

#: Everything the compiled right-hand side needs (arrays and scalars, SI units).
System = namedtuple(
    "System",
    [
        "n",  # number of free coordinates (state has 2n entries)
        "minv",  # 1 / J of each free coordinate
        "kp",
        "ki",
        "kd",  # K_ff in CSR form
        "cp",
        "ci",
        "cd",  # C_ff in CSR form
        "load",  # constant generalized force (preload + ramp inertia)
        "mi",
        "mr",  # test-mesh coordinates and base radii (coupling vector)
        "c_mesh",  # mesh damper (N s/m), in contact only
        "half_backlash",  # b (m)
        "contact",  # 0: bilateral, always in contact (tests); 1: unilateral with backlash
        "model",  # 0: linear k(xi) s; 1: force-approach table
        "x0",  # origin of the phase grids
        "ecoef",
        "kcoef",  # periodic splines e(xi) (m), k(xi) (N/m)
        "fnodes",
        "dnodes",
        "s_step",  # table law: G and dG/ds at s = j s_step
        "xi0",
        "f0",
        "alpha",  # rigid mesh phase xi0 + f0 t + alpha t^2 / 2 (cycles)
        "pidx",
        "pgain",  # phase feedback: cycles per rad of coordinate pidx
    ],
)


def _csr(A: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    rows, cols = np.nonzero(A)
    indptr = np.zeros(A.shape[0] + 1, np.int64)
    np.add.at(indptr, rows + 1, 1)
    return np.cumsum(indptr), cols.astype(np.int64), A[rows, cols].astype(float)


def make_system(
    M_diag: np.ndarray,
    K: np.ndarray,
    C: np.ndarray,
    load: np.ndarray,
    mesh_dofs: tuple[int, int],
    mesh_radii: tuple[float, float],
    law: MeshLaw,
    c_mesh: float,
    half_backlash: float,
    contact: int = 1,
    f0: float = 0.0,
    alpha: float = 0.0,
    xi0: float = 0.0,
    phase_dof: int = 0,
    phase_gain: float = 0.0,
) -> System:
    """Pack a (free-coordinate) model into a :data:`System` for the compiled RHS."""
    kp, ki, kd = _csr(np.asarray(K, float))
    cp, ci, cd = _csr(np.asarray(C, float))
    if law.model in LINEAR_KERNEL:
        d = law.stiffness.coef.shape[1]
        model, fn, dn, hs = 0, np.zeros((1, 1, d)), np.zeros((1, 1, d)), 1.0
    else:
        model, fn, dn, hs = 1, law.force_nodes, law.slope_nodes, law.s_step_m
    if abs(law.excitation.x0 - law.stiffness.x0) > 1e-12:
        raise ValueError("the mesh law's splines must share one phase grid")
    return System(
        int(len(M_diag)),
        1.0 / np.asarray(M_diag, float),
        kp,
        ki,
        kd,
        cp,
        ci,
        cd,
        np.asarray(load, float).copy(),
        np.array(mesh_dofs, np.int64),
        np.array(mesh_radii, float),
        float(c_mesh),
        float(half_backlash),
        int(contact),
        int(model),
        float(law.excitation.x0),
        np.ascontiguousarray(law.excitation.coef),
        np.ascontiguousarray(law.stiffness.coef),
        np.ascontiguousarray(fn),
        np.ascontiguousarray(dn),
        float(hs),
        float(xi0),
        float(f0),
        float(alpha),
        int(phase_dof),
        float(phase_gain),
    )


# --------------------------------------------------------------------------- compiled kernels
#
# The compiled code gets the system as five arrays ``Q = (fv, iv, sp, tab, kc)``:
# passing a namedtuple of ~20 arrays costs a reference-count update per array
# per call, which dominated the right-hand side (the non-inlined kernels below are
# also compiled with ``_nrt=False``, which drops those updates altogether; see
# dynamics/integrator.py). Offsets into ``fv``/``iv``:

#: Reassociation and FMA contraction only (vectorised sums); NaN/inf semantics kept so
#: that a blow-up is still detected.
_FAST = {"reassoc", "contract"}

I_N, I_CONTACT, I_MODEL, I_PIDX, I_MI0, I_MI1 = 0, 1, 2, 3, 4, 5
I_KP, I_KI, I_CP, I_CI, I_MINV, I_LOAD, I_KD, I_CD = 6, 7, 8, 9, 10, 11, 12, 13
# 14, 15: unused (formerly a sparse layout of K and C)
F_CMESH, F_HB, F_X0, F_SSTEP, F_XI0, F_F0, F_ALPHA, F_PGAIN, F_MR0, F_MR1 = range(10)
_HEAD = 16


def pack(P: System) -> tuple[np.ndarray, ...]:
    """The compiled-code form ``(fv, iv, sp, tab, kc)`` of a :data:`System`."""
    n = P.n
    fv = [np.zeros(_HEAD)]
    iv = [np.zeros(_HEAD, np.int64)]
    head_f, head_i = fv[0], iv[0]
    head_f[[F_CMESH, F_HB, F_X0, F_SSTEP, F_XI0, F_F0, F_ALPHA, F_PGAIN, F_MR0, F_MR1]] = [
        P.c_mesh,
        P.half_backlash,
        P.x0,
        P.s_step,
        P.xi0,
        P.f0,
        P.alpha,
        P.pgain,
        P.mr[0],
        P.mr[1],
    ]
    head_i[[I_N, I_CONTACT, I_MODEL, I_PIDX, I_MI0, I_MI1]] = [
        n,
        P.contact,
        P.model,
        P.pidx,
        P.mi[0],
        P.mi[1],
    ]
    fo, io = _HEAD, _HEAD
    for key, arr in ((I_KP, P.kp), (I_KI, P.ki), (I_CP, P.cp), (I_CI, P.ci)):
        head_i[key] = io
        iv.append(np.asarray(arr, np.int64))
        io += len(arr)
    for key, arr in ((I_MINV, P.minv), (I_LOAD, P.load), (I_KD, P.kd), (I_CD, P.cd)):
        head_i[key] = fo
        fv.append(np.asarray(arr, float))
        fo += len(arr)
    if P.ecoef.shape[0] != P.kcoef.shape[0]:
        raise ValueError("e(xi) and k(xi) must share one phase grid")
    sp = np.ascontiguousarray(np.stack([P.ecoef, P.kcoef]))
    tab = np.ascontiguousarray(np.stack([P.fnodes, P.dnodes]))
    # [K | C] as one dense, row-major (n, 2n) array: each row's force is then a
    # contiguous dot product that the compiler vectorises. (A padded sparse layout with
    # 4 entries per row does 1/8 of the multiplications but gathers through an index
    # array; measured ~1.6x slower per right-hand side on this 16-coordinate rig.)
    K = np.zeros((n, n))
    Cm = np.zeros((n, n))
    for i in range(n):
        for jj in range(P.kp[i], P.kp[i + 1]):
            K[i, P.ki[jj]] += P.kd[jj]
        for jj in range(P.cp[i], P.cp[i + 1]):
            Cm[i, P.ci[jj]] += P.cd[jj]
    kc = np.ascontiguousarray(np.hstack([K, Cm]))
    return np.concatenate(fv), np.concatenate(iv), sp, tab, kc


@njit(cache=True, inline="always")
def _seg(n, x0, x):
    u = x - x0
    u = (u - math.floor(u)) * n
    i = int(u)
    if i >= n:
        i = n - 1
    return i, u - i


@njit(cache=True, inline="always")
def _poly(c, i, u):
    # row i of a (n, degree + 1) coefficient array; no slicing (a view costs a refcount)
    m = c.shape[1]
    v = c[i, m - 1]
    for p in range(m - 2, -1, -1):
        v = v * u + c[i, p]
    return v


@njit(cache=True, inline="always")
def _poly4(c, k, j, i, u):
    m = c.shape[3]
    v = c[k, j, i, m - 1]
    for p in range(m - 2, -1, -1):
        v = v * u + c[k, j, i, p]
    return v


@njit(cache=True, inline="always")
def _poly3(c, j, i, u):
    m = c.shape[2]
    if m == 6:
        # Estrin's scheme for the default quintic: 3 dependent multiply-adds instead of 5
        # (the mesh force is on the critical path of every stage)
        u2 = u * u
        return (
            (c[j, i, 0] + c[j, i, 1] * u)
            + u2 * (c[j, i, 2] + c[j, i, 3] * u)
            + u2 * u2 * (c[j, i, 4] + c[j, i, 5] * u)
        )
    v = c[j, i, m - 1]
    for p in range(m - 2, -1, -1):
        v = v * u + c[j, i, p]
    return v


@njit(cache=True, inline="always")
def spline_value(coef, x0, x):
    """Periodic spline value at phase ``x``."""
    i, u = _seg(coef.shape[0], x0, x)
    return _poly(coef, i, u)


@njit(cache=True, inline="always")
def spline_slope(coef, x0, x):
    """Periodic spline derivative d/dx at phase ``x``."""
    n, m = coef.shape
    i, u = _seg(n, x0, x)
    v = (m - 1) * coef[i, m - 1]
    for p in range(m - 2, 0, -1):
        v = v * u + p * coef[i, p]
    return n * v


@njit(cache=True, inline="always")
def n_free(iv):
    """Number of free coordinates (the state has twice as many entries)."""
    return iv[I_N]


@njit(cache=True, inline="always")
def half_backlash(fv):
    return fv[F_HB]


@njit(cache=True, inline="always")
def contact_law(iv):
    return iv[I_CONTACT]


@njit(cache=True, inline="always")
def mesh_dof(iv, m):
    return iv[I_MI0 + m]


@njit(cache=True, inline="always")
def phase_dof(iv):
    return iv[I_PIDX]


@njit(cache=True, inline="always")
def mesh_g(fv, iv, sp, tab, kc, xi, s):
    """Contact force ``G(xi, s)`` of the drive flank, smoothly extended to ``s < 0``."""
    x0 = fv[F_X0]
    if iv[I_MODEL] == 0:
        i, u = _seg(sp.shape[1], x0, xi)
        return _poly3(sp, 1, i, u) * s
    i, u = _seg(tab.shape[2], x0, xi)
    h = fv[F_SSTEP]
    ns = tab.shape[1]
    if s <= 0.0:
        return _poly4(tab, 1, 0, i, u) * s
    w = s / h
    j = int(w)
    if j >= ns - 1:
        return _poly4(tab, 0, ns - 1, i, u) + _poly4(tab, 1, ns - 1, i, u) * (s - (ns - 1) * h)
    w -= j
    f0 = _poly4(tab, 0, j, i, u)
    f1 = _poly4(tab, 0, j + 1, i, u)
    d0 = _poly4(tab, 1, j, i, u) * h
    d1 = _poly4(tab, 1, j + 1, i, u) * h
    w2 = w * w
    w3 = w2 * w
    return (
        (2.0 * w3 - 3.0 * w2 + 1.0) * f0
        + (w3 - 2.0 * w2 + w) * d0
        + (-2.0 * w3 + 3.0 * w2) * f1
        + (w3 - w2) * d1
    )


@njit(cache=True, inline="always")
def mesh_phase(t, y, fv, iv, sp, tab, kc):
    """Mesh phase (cycles, not wrapped) from the rigid schedule and gear 11's vibration."""
    return fv[F_XI0] + t * (fv[F_F0] + 0.5 * fv[F_ALPHA] * t) + fv[F_PGAIN] * y[iv[I_PIDX]]


@njit(cache=True, inline="always")
def mesh_eval(t, y, mode, fv, iv, sp, tab, kc):
    """``(F, s, e, xi)``: mesh force in ``mode``, compression, excitation, phase."""
    n = iv[I_N]
    m0, m1 = iv[I_MI0], iv[I_MI1]
    r0, r1 = fv[F_MR0], fv[F_MR1]
    xi = mesh_phase(t, y, fv, iv, sp, tab, kc)
    ie, ue = _seg(sp.shape[1], fv[F_X0], xi)
    e = _poly3(sp, 0, ie, ue)
    s = r0 * y[m0] + r1 * y[m1] - e
    if mode == 0 and iv[I_CONTACT] != 0:
        return 0.0, s, e, xi
    damper = fv[F_CMESH] * (r0 * y[n + m0] + r1 * y[n + m1])
    if iv[I_CONTACT] == 0 or mode == 1:
        sc, sign = s, 1.0
    else:
        sc, sign = -s - 2.0 * fv[F_HB], -1.0
    if iv[I_MODEL] == 0:
        # linear law: k(xi) shares the grid of e(xi), reuse its segment
        G = _poly3(sp, 1, ie, ue) * sc
    else:
        G = mesh_g(fv, iv, sp, tab, kc, xi, sc)
    return sign * G + damper, s, e, xi


@njit(cache=True, inline="always")
def compression_rate(t, y, dy, fv, iv, sp, tab, kc):
    """``ds/dt`` from the state and its derivative (for event bracketing)."""
    n = iv[I_N]
    xi = mesh_phase(t, y, fv, iv, sp, tab, kc)
    aw = fv[F_MR0] * y[n + iv[I_MI0]] + fv[F_MR1] * y[n + iv[I_MI1]]
    xid = fv[F_F0] + fv[F_ALPHA] * t + fv[F_PGAIN] * dy[iv[I_PIDX]]
    n_sp, m = sp.shape[1], sp.shape[2]
    i, u = _seg(n_sp, fv[F_X0], xi)
    v = (m - 1) * sp[0, i, m - 1]
    for p in range(m - 2, 0, -1):
        v = v * u + p * sp[0, i, p]
    return aw - n_sp * v * xid


@njit(cache=True, fastmath=_FAST, inline="always")
def _row_force(i, y, fv, iv, kc):
    """``load_i - ([K | C] y)_i`` of row ``i`` (dense row-major ``kc``, see :func:`pack`)."""
    acc = 0.0
    for j in range(kc.shape[1]):
        acc += kc[i, j] * y[j]
    return fv[iv[I_LOAD] + i] - acc


@njit(cache=True, fastmath=_FAST, _nrt=False)
def acceleration(y, i, F, fv, iv, sp, tab, kc):
    """Vibratory acceleration of free coordinate ``i`` given the mesh force ``F``."""
    acc = _row_force(i, y, fv, iv, kc)
    if i == iv[I_MI0]:
        acc -= fv[F_MR0] * F
    if i == iv[I_MI1]:
        acc -= fv[F_MR1] * F
    return acc * fv[iv[I_MINV] + i]


@njit(cache=True, fastmath=_FAST, _nrt=False)
def rhs(t, y, mode, fv, iv, sp, tab, kc, dy):
    """Write ``dy/dt`` into ``dy``; return the mesh force (N)."""
    return rhs_row(t, y, mode, fv, iv, sp, tab, kc, dy.reshape((1, dy.shape[0])), 0)


@njit(cache=True, fastmath=_FAST, _nrt=False)
def rhs_row(t, y, mode, fv, iv, sp, tab, kc, out, r):
    """``dy/dt`` into row ``r`` of ``out`` (the integrator's stage array); the mesh force."""
    n = iv[I_N]
    F = mesh_eval(t, y, mode, fv, iv, sp, tab, kc)[0]
    ominv = iv[I_MINV]
    for i in range(n):
        out[r, n + i] = _row_force(i, y, fv, iv, kc) * fv[ominv + i]
    m0, m1 = iv[I_MI0], iv[I_MI1]
    out[r, n + m0] -= fv[F_MR0] * F * fv[ominv + m0]
    out[r, n + m1] -= fv[F_MR1] * F * fv[ominv + m1]
    for i in range(n):
        out[r, i] = y[n + i]
    return F


# --------------------------------------------------------------------------- NumPy reference


class NumpyRHS:
    """The same equations in plain NumPy, for ``scipy.integrate.solve_ivp`` references.

    Written to be reasonably fast in Python (one dense ``[K | C]`` product,
    the splines evaluated on Python floats), but independent of the compiled
    kernels: its own spline evaluation, and the contact state decided afresh
    from ``s`` at every call (the spec's law literally, no event handling).
    """

    def __init__(self, system: System, law: MeshLaw, M: np.ndarray, K: np.ndarray, C: np.ndarray):
        self.P = system
        self.law = law
        self.minv = 1.0 / np.asarray(M, float)
        self.KC = np.hstack([np.asarray(K, float), np.asarray(C, float)])
        self.n = system.n
        self.v = np.zeros(system.n)
        for d, r in zip(system.mi, system.mr, strict=True):
            self.v[d] += r
        self.mi = [int(d) for d in system.mi]
        self.mr = [float(r) for r in system.mr]
        self._e = law.excitation.coef.tolist()
        self._k = law.stiffness.coef.tolist() if law.model in LINEAR_KERNEL else None
        self.x0 = float(law.excitation.x0)
        self.load = np.asarray(system.load, float)
        self.nfev = 0

    def _spline(self, rows: list, x: float) -> float:
        n = len(rows)
        u = (x - self.x0) % 1.0 * n
        i = min(int(u), n - 1)
        u -= i
        v = 0.0
        for c in reversed(rows[i]):
            v = v * u + c
        return v

    def _g(self, xi: float, s: float) -> float:
        if self._k is not None:
            return self._spline(self._k, xi) * s
        return float(self.law.force(xi, s))

    def force(self, t: float, y: np.ndarray) -> tuple[float, int]:
        P = self.P
        n = self.n
        (d0, d1), (r0, r1) = self.mi, self.mr
        xi = P.xi0 + t * (P.f0 + 0.5 * P.alpha * t) + P.pgain * float(y[P.pidx])
        s = r0 * float(y[d0]) + r1 * float(y[d1]) - self._spline(self._e, xi)
        aw = r0 * float(y[n + d0]) + r1 * float(y[n + d1])
        b = P.half_backlash
        if P.contact == 0 or s >= 0.0:
            return self._g(xi, s) + P.c_mesh * aw, 1
        if s <= -2.0 * b:
            return -self._g(xi, -s - 2.0 * b) + P.c_mesh * aw, -1
        return 0.0, 0

    def __call__(self, t: float, y: np.ndarray) -> np.ndarray:
        self.nfev += 1
        n = self.n
        F = self.force(t, y)[0]
        acc = self.load - self.KC @ y
        acc[self.mi[0]] -= self.mr[0] * F
        acc[self.mi[1]] -= self.mr[1] * F
        out = np.empty_like(y)
        out[:n] = y[n:]
        out[n:] = acc * self.minv
        return out


# --------------------------------------------------------------------------- the rig


@dataclass
class RigModel:
    """The rig's vibratory model for one run (speed schedule, preload, mesh law)."""

    system: System
    law: MeshLaw
    free: np.ndarray  # element rows kept (all but the motor)
    ratios: np.ndarray  # loop ratios of all elements
    ids: tuple[int, ...]
    M: np.ndarray  # inertias of the free coordinates
    K: np.ndarray
    C: np.ndarray
    static_force_N: float
    preload_twist_rad: float
    preload_shaft: tuple[int, int]
    motor_accel_rad_per_s2: float
    mesh_rigid_accel: tuple[float, float]  # rigid angular acceleration of gears 11, 12
    inertia_load: np.ndarray  # -J rho phi'' of the free coordinates (part of system.load)
    teeth: int
    y0: np.ndarray  # initial state at t = 0 (see rig_model's ``initial``)
    mode0: int
    y_ref: np.ndarray  # mean static state: the integrator's error reference
    preload: str = "torque"  # servo law: "torque" (force-controlled), "twist" or "pair"
    preload_torque_Nm: float = 0.0  # servo pair on gear a of preload_shaft (-it on gear b);
    # "pair": the external torque on gear 11 (F0 r_b12 on gear 12)
    ramp_mesh_force_N: float = 0.0  # mean static test-mesh force during the speed ramp
    mean_static_force_N: float = 0.0  # phase-mean static test-mesh force at rest (N)

    @property
    def n_state(self) -> int:
        return 2 * self.system.n


def preload_shaft(rig: Rig) -> tuple[int, int]:
    """The shaft between two non-test gears (the servo's common slave shaft)."""
    gears = {e.id for e in rig.elements if e.kind == "gear" and e.role != "test"}
    for c in rig.connections:
        if c.kind == "shaft" and c.a in gears and c.b in gears:
            return c.a, c.b
    raise ValueError("the rig has no shaft between two slave gears to lock the preload into")


PRELOADS = ("torque", "twist", "pair")


def rig_model(
    rig: Rig,
    law: MeshLaw,
    teeth: int,
    half_backlash_m: float,
    damping_ratio: float,
    f0_Hz: float,
    alpha_Hz_per_s: float = 0.0,
    initial: str = "mean",
    *,
    preload: str,
) -> RigModel:
    """Assemble the free-coordinate model, size the preload and find the static state.

    Parameters
    ----------
    law
        Test-mesh law; its ``static_force_N`` is ``M / r_b``.
    teeth
        Tooth count of gear 11 (mesh phase per revolution).
    half_backlash_m
        ``b``: half the total free play along the line of action.
    damping_ratio
        Test-mesh damping ratio; ``c = 2 zeta sqrt(k_mean m_eq)`` at the mean
        stiffness of the law.
    f0_Hz, alpha_Hz_per_s
        Mesh-frequency schedule ``f(t) = f0 + alpha t``.
    initial
        ``"mean"`` (default): start at rest in the mean static state (mesh force
        F0 at the mean loaded approach); ``"static"``: the exact static
        equilibrium at phase 0.
    preload
        ``"torque"`` (force-controlled servo, default), ``"twist"``
        (position-controlled) or ``"pair"`` (the published external torques on
        the test gears), see the module docstring; ``dynamics.preload`` or
        ``dynamics.paper_preload`` (their defaults are the schema's).
    """
    if preload not in PRELOADS:
        raise ValueError(f"preload must be one of {PRELOADS}, got {preload!r}")
    k_mean = law.stiffness.mean()
    mats = assemble(rig, k_test_N_per_m=k_mean)
    test = rig.test_mesh
    c_mesh = 2.0 * damping_ratio * math.sqrt(k_mean * equivalent_mass(rig, test))
    motors = [e.id for e in rig.elements if e.kind == "motor"]
    motor = motors[0] if motors else rig.elements[0].id
    im = rig.index(motor)
    free = np.array([i for i in range(rig.n_dof) if i != im])
    pos = {int(r): k for k, r in enumerate(free)}
    ratios = loop_ratios(rig, motor)
    J = np.diag(mats.M)[free]
    K = mats.K_rest[np.ix_(free, free)].copy()
    C = mats.C_rest[np.ix_(free, free)].copy()
    i11, i12 = rig.index(test.a), rig.index(test.b)
    r11 = rig.element(test.a).base_radius_m
    r12 = rig.element(test.b).base_radius_m
    d11, d12 = pos[i11], pos[i12]
    v = np.zeros(len(free))
    v[d11] += r11
    v[d12] += r12
    n = len(free)

    # Speed schedule: mesh frequency f = z |rho_11| phi' / (2 pi).
    rho11 = ratios[i11]
    phi_dd = 2.0 * math.pi * alpha_Hz_per_s / (teeth * abs(rho11))
    inertia_load = -J * ratios[free] * phi_dd

    pa, pb = preload_shaft(rig)
    kp = next(c.stiffness for c in rig.connections if {c.a, c.b} == {pa, pb})
    ia, ib = pos[rig.index(pa)], pos[rig.index(pb)]
    u = np.zeros(n)  # generalized force of a unit torque pair (+1 on a, -1 on b)
    u[ia], u[ib] = 1.0, -1.0
    F0 = law.static_force_N
    a0 = mean_force_approach(law)
    F_mean = F0  # mean static mesh force (the twist is sized, the torque servo exact)
    if preload == "twist":
        # An imposed twist eps in the slave shaft, sized at rest.
        tvec = kp * u
        A = np.zeros((n + 1, n + 1))
        A[:n, :n] = K
        A[:n, n] = -tvec
        A[n, :n] = v
        sized = np.linalg.solve(A, np.concatenate([-v * F0, [a0]]))
        eps = float(sized[n])
        q_mean = sized[:n]
        pair = eps * kp
        load = eps * tvec + inertia_load
        F_in = v @ np.linalg.solve(K + law.stiffness.mean() * np.outer(v, v), inertia_load)
        ramp_force = F0 - law.stiffness.mean() * float(F_in)
    elif preload == "pair":
        # The published loading: external torques on the test gears, the generalized
        # force F0 v (M on each gear for equal base radii), the loop closed (K regular).
        # The pair does no work on the rigid rotation (v . rho = 0), so the motor reacts
        # nothing statically; the mesh and the loop share M as two springs in parallel.
        eps = 0.0
        pair = F0 * r11
        h_loop = loop_compliance(K, v)
        F_mean = pair_mean_force(law, h_loop)
        q_mean = np.linalg.solve(K, v * (F0 - F_mean))
        load = F0 * v + inertia_load
        F_in = v @ np.linalg.solve(K + k_mean * np.outer(v, v), inertia_load)
        ramp_force = F_mean - k_mean * float(F_in)
    else:
        # The servo holds the slave-shaft torque: the connection leaves K and C and a
        # constant pair T u acts instead. T from the statics of the branch the cut
        # frees (held by the test mesh alone): its rigid rotation ``nb`` does no work
        # against K, so T u . nb = F0 v . nb.
        # (the off-diagonal entries are this connection's alone: its k and c)
        kc_ = np.zeros((n, n))
        kc_[np.ix_([ia, ib], [ia, ib])] = [[1.0, -1.0], [-1.0, 1.0]]
        K = K + K[ia, ib] * kc_
        C = C + C[ia, ib] * kc_
        K[np.abs(K) < 1e-12 * np.abs(K).max()] = 0.0
        C[np.abs(C) < 1e-12 * max(np.abs(C).max(), 1e-300)] = 0.0
        nb = branch_rigid_mode(K, v)
        pair = F0 * float(v @ nb) / float(u @ nb)
        eps = 0.0
        q_mean, _ = bordered_static(K, v, pair * u, a0)
        load = pair * u + inertia_load
        # A speed ramp: the test mesh alone accelerates the freed branch.
        ramp_force = F0 + float(inertia_load @ nb)
    system = make_system(
        J,
        K,
        C,
        load,
        (d11, d12),
        (r11, r12),
        law,
        c_mesh,
        half_backlash_m,
        contact=1,
        f0=f0_Hz,
        alpha=alpha_Hz_per_s,
        xi0=0.0,
        phase_dof=d11,
        phase_gain=math.copysign(teeth / (2.0 * math.pi), rho11),
    )
    if initial == "static":
        y0, mode0 = static_state(system, K, v, law)
    else:
        # The loop at its mean static state (force F0 at the mean approach) plus the
        # ramp's inertia load: the lightly damped low modes (51 Hz, zeta ~0.001) then
        # start near their mean and do not ring for seconds as after a start from the
        # equilibrium at one particular phase.
        if preload == "twist":
            dq = np.linalg.solve(K, inertia_load)
        else:
            dq = np.linalg.solve(K + k_mean * np.outer(v, v), inertia_load)
        q0 = q_mean + dq
        y0 = np.concatenate([q0, np.zeros(n)])
        s0 = float(v @ q0 - law.excitation(system.pgain * q0[d11]))
        mode0 = 1 if s0 >= 0 else (-1 if s0 <= -2 * half_backlash_m else 0)
    return RigModel(
        system=system,
        law=law,
        free=free,
        ratios=ratios,
        ids=rig.ids,
        M=J,
        K=K,
        C=C,
        static_force_N=F0,
        preload_twist_rad=eps,
        preload_shaft=(pa, pb),
        motor_accel_rad_per_s2=phi_dd,
        mesh_rigid_accel=(ratios[i11] * phi_dd, ratios[i12] * phi_dd),
        inertia_load=inertia_load,
        teeth=teeth,
        y0=y0,
        mode0=mode0,
        y_ref=np.concatenate([q_mean, np.zeros(n)]),
        preload=preload,
        preload_torque_Nm=float(pair),
        ramp_mesh_force_N=float(ramp_force),
        mean_static_force_N=float(F_mean),
    )


def loop_compliance(K: np.ndarray, v: np.ndarray) -> float:
    """``h = v . K^-1 v`` (m/N): the approach per unit mesh force of the loop without the mesh."""
    return float(v @ np.linalg.solve(K, v))


def pair_mean_force(law: MeshLaw, h_loop: float, n_phase: int = 512) -> float:
    """Phase-mean static mesh force under the ``pair`` preload (N).

    The pair ``F0 v`` and the mesh force ``F`` on the closed loop give the approach
    ``a = h (F0 - F)``; ``F`` solves ``F = mean_xi G(xi, a - e(xi))`` over the
    contact part (the loop state the vibration is about at speed). For the paper
    law with constant tables this is ``F0 (k h - 1) / (k h + 1)``, for a law with
    ``e = 0`` ``F0 k h / (k h + 1)``.
    """
    xi = (np.arange(n_phase) + 0.5) / n_phase
    e = law.excitation(xi)
    F0 = law.static_force_N

    def excess(F: float) -> float:
        s = h_loop * (F0 - F) - e
        return float(np.mean(np.where(s > 0, law.force(xi, np.maximum(s, 0.0)), 0.0))) - F

    if excess(0.0) <= 0.0:
        raise ValueError(
            "preload pair: the torques on the test gears do not close the test mesh (the "
            "loop is too stiff for the excitation's static offset)"
        )
    return brentq(excess, 0.0, F0, xtol=1e-12 * F0, rtol=1e-13)


def branch_rigid_mode(K: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Null vector of a singular ``K`` (the branch held only by the test mesh), ``v.n = 1``."""
    w, V = np.linalg.eigh(K)
    scale = np.abs(w).max()
    null = np.flatnonzero(np.abs(w) < 1e-9 * scale)
    if len(null) != 1:
        raise ValueError(
            f"cutting the preload shaft must free exactly one branch, got {len(null)} "
            "zero-stiffness modes"
        )
    nb = V[:, null[0]]
    nb[np.abs(nb) < 1e-12 * np.abs(nb).max()] = 0.0
    if abs(float(v @ nb)) < 1e-9 * np.linalg.norm(v) * np.linalg.norm(nb):
        raise ValueError("the test mesh does not hold the branch freed by the preload shaft")
    return nb / float(v @ nb)


def bordered_static(
    K: np.ndarray, v: np.ndarray, load: np.ndarray, approach: float
) -> tuple[np.ndarray, float]:
    """``q, F`` with ``K q = load - v F`` and ``v . q = approach``."""
    n = len(v)
    A = np.zeros((n + 1, n + 1))
    A[:n, :n] = K
    A[:n, n] = v
    A[n, :n] = v
    sol = np.linalg.solve(A, np.concatenate([load, [approach]]))
    return sol[:n], float(sol[n])


def mean_force_approach(law: MeshLaw, n_phase: int = 512) -> float:
    """The constant approach ``a0`` at which the mesh force averages ``F0`` over a period.

    ``mean_xi G(xi, a0 - e(xi)) = F0``: the state the loop vibrates about once the
    speed is well above the mesh resonances (the approach then hardly follows the
    phase). Sizing the preload there makes the mean running mesh force ``M / r_b``;
    sizing at the mean of ``lste`` instead leaves it off by the covariance of the
    stiffness and the transmission error (~2 % with the FE tables).
    """
    xi = (np.arange(n_phase) + 0.5) / n_phase
    e = law.excitation(xi)
    F0 = law.static_force_N

    def excess(a: float) -> float:
        s = a - e
        return float(np.mean(np.where(s > 0, law.force(xi, np.maximum(s, 0.0)), 0.0))) - F0

    lo = float(e.min())
    hi = float(law.lste(xi).max())
    while excess(hi) < 0:
        hi += hi - lo
    return brentq(excess, lo, hi, xtol=1e-15, rtol=1e-13)


def static_state(system: System, K: np.ndarray, v: np.ndarray, law: MeshLaw):
    """Static equilibrium at ``t = 0`` (zero velocities) and its contact mode.

    Twist preload (``K`` regular): ``q = K^-1 (T - v F)`` so the approach is
    ``a = A - B F``; the force solves ``F = G(xi, a - e(xi))`` (``xi`` moves with
    ``q_11``: a few fixed-point passes). Torque preload (``K`` singular on the
    branch the test mesh holds): statics fixes ``F``; the approach solves
    ``G(xi, a - e(xi)) = F``.
    """
    P = system
    w = np.linalg.eigvalsh(K)
    if np.min(np.abs(w)) < 1e-9 * np.max(np.abs(w)):
        nb = branch_rigid_mode(K, v)
        F = float(P.load @ nb)
        if F <= 0.0:
            raise ValueError("the torque preload pulls the test teeth apart (F <= 0)")
        q, _ = bordered_static(K, v, P.load, float(law.lste(0.0)))
        for _ in range(20):
            xi = P.xi0 + P.pgain * q[P.pidx]
            e = float(law.excitation(xi))
            s_top = max(float(law.lste(xi)) - e, F / law.stiffness.mean()) * 4.0 + 1e-9
            s = brentq(lambda s_, xi=xi: float(law.force(xi, s_)) - F, 0.0, s_top, xtol=1e-16)
            q_new, _ = bordered_static(K, v, P.load, e + s)
            done = np.max(np.abs(q_new - q)) <= 1e-13 * np.max(np.abs(q_new))
            q = q_new
            if done:
                break
        return np.concatenate([q, np.zeros_like(q)]), 1
    P = system
    Kinv_T = np.linalg.solve(K, P.load)
    Kinv_v = np.linalg.solve(K, v)
    A, B = float(v @ Kinv_T), float(v @ Kinv_v)
    F = 0.0
    for _ in range(20):
        q = Kinv_T - Kinv_v * F
        xi = P.xi0 + P.pgain * q[P.pidx]
        s0 = A - float(law.excitation(xi))
        if s0 <= 0.0:
            F_new = 0.0
        else:
            F_new = brentq(
                lambda f, xi=xi, s0=s0: float(law.force(xi, s0 - B * f)) - f, 0.0, s0 / B
            )
        if abs(F_new - F) <= 1e-12 * max(1.0, abs(F_new)):
            F = F_new
            break
        F = F_new
    q = Kinv_T - Kinv_v * F
    y0 = np.concatenate([q, np.zeros_like(q)])
    return y0, (1 if F > 0.0 else 0)
