"""Right-hand side of the rig's vibratory equations of motion (docs/model.md, section 4).

The system arrays (:func:`make_system`), the compiled kernels and their NumPy twin
(:class:`NumpyRHS`). The model of one run is assembled in :mod:`dynamics.assembly`
(preload, speed schedule) and its static state solved in :mod:`dynamics.statics`.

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

Test mesh
---------
``a = r_11 q_11 + r_12 q_12`` is the approach (dynamic transmission error,
relative to the rigid rotation) and ``s = a - e(xi)`` the drive-flank
compression; with half the backlash ``b`` (so docs/model.md's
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

import numpy as np
from numba import njit

from dynamics.meshtable import LINEAR_KERNEL, MeshLaw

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
# The compiled code gets the system as five arrays ``Q`` (the ``model`` of
# dynamics/integrator.py), read-only:
#
# - ``floats``: the float scalars at the ``F_*`` offsets below (mesh damping, half
#   backlash, phase grid, ramp, phase gain, mesh radii), then the inverse masses, the
#   loads and the CSR values of K and C, each starting at the offset ``ints[I_*]``;
# - ``ints``: the integer scalars at the ``I_*`` offsets (coordinates, contact and
#   mesh model, phase and mesh coordinates, where each block of ``floats`` starts),
#   then the CSR row pointers and column indices of K and C;
# - ``splines``: ``(2, n_seg, degree + 1)``, the periodic splines of e(xi) (row 0)
#   and k(xi) (row 1) on one phase grid (monomials of the local coordinate);
# - ``fa_table``: ``(2, n_s, n_seg, degree + 1)``, the force-approach law of the
#   nonlinear mesh model: F(xi, s_j) (row 0) and dF/ds (row 1) at the approach nodes
#   s_j = j s_step, each a periodic spline in xi;
# - ``kc_band``: ``[K | C]`` and the loads divided by the inertias, flat: three rows of
#   ``2 n``, the sub-, main and super-diagonal of ``J^-1 K`` followed by the same of
#   ``J^-1 C`` (so that one pass over the state ``[q | q']`` multiplies both), then
#   ``J^-1 load`` (``n``), then ``(J^-1 K)_ij, (J^-1 C)_ij`` of each entry off the three
#   diagonals, whose ``(i, j)`` pairs are in ``ints`` at ``ints[I_EX]``, ``ints[I_NEX]``
#   of them (the rig is a chain: two such entries, where its loop closes).
#
# Passing a namedtuple of ~20 arrays costs a reference-count update per array per
# call, which dominated the right-hand side (the non-inlined kernels below are also
# compiled with ``_nrt=False``, which drops those updates altogether).
#
# The small helpers are ``forceinline`` (LLVM's always-inline), not numba's
# ``inline="always"``: the latter re-typed and re-lowered each helper at every call site,
# and made up about a third of the kernels' compile time; LLVM inlines the same code
# (same speed, benchmarks/integrator.py).

#: Reassociation and FMA contraction only (vectorised sums); NaN/inf semantics kept so
#: that a blow-up is still detected.
_FAST = {"reassoc", "contract"}

I_N, I_CONTACT, I_MODEL, I_PIDX, I_MI0, I_MI1 = 0, 1, 2, 3, 4, 5
I_KP, I_KI, I_CP, I_CI, I_MINV, I_LOAD, I_KD, I_CD = 6, 7, 8, 9, 10, 11, 12, 13
I_NEX, I_EX = 14, 15  # off-band entries of [K | C] (see kc_band above)
F_CMESH, F_HB, F_X0, F_SSTEP, F_XI0, F_F0, F_ALPHA, F_PGAIN, F_MR0, F_MR1 = range(10)
_HEAD = 16


def pack(P: System) -> tuple[np.ndarray, ...]:
    """The compiled-code form ``(floats, ints, splines, fa_table, kc_band)`` of a System."""
    n = P.n
    floats = [np.zeros(_HEAD)]
    ints = [np.zeros(_HEAD, np.int64)]
    head_f, head_i = floats[0], ints[0]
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
        ints.append(np.asarray(arr, np.int64))
        io += len(arr)
    for key, arr in ((I_MINV, P.minv), (I_LOAD, P.load), (I_KD, P.kd), (I_CD, P.cd)):
        head_i[key] = fo
        floats.append(np.asarray(arr, float))
        fo += len(arr)
    if P.ecoef.shape[0] != P.kcoef.shape[0]:
        raise ValueError("e(xi) and k(xi) must share one phase grid")
    splines = np.ascontiguousarray(np.stack([P.ecoef, P.kcoef]))
    fa_table = np.ascontiguousarray(np.stack([P.fnodes, P.dnodes]))
    # [K | C] / J as three diagonals each plus a list of the few other entries: the rows
    # of the chain couple only neighbours, so a right-hand side does ~100 multiply-adds
    # instead of the 2 n^2 of a dense product, in loops over contiguous, equally offset
    # slices that the compiler vectorises (no index arrays in the loop; a padded sparse
    # layout that gathered through column indices was slower than the dense product).
    K = np.zeros((n, n))
    Cm = np.zeros((n, n))
    for i in range(n):
        for jj in range(P.kp[i], P.kp[i + 1]):
            K[i, P.ki[jj]] += P.kd[jj]
        for jj in range(P.cp[i], P.cp[i + 1]):
            Cm[i, P.ci[jj]] += P.cd[jj]
    minv = np.asarray(P.minv, float)
    band = np.zeros((3, 2 * n))
    extra_at, extra_value = [], []
    for i in range(n):
        for j in sorted(set(np.nonzero(K[i])[0]) | set(np.nonzero(Cm[i])[0])):
            j = int(j)
            if abs(j - i) <= 1:
                band[1 + j - i, i] = K[i, j] * minv[i]
                band[1 + j - i, n + i] = Cm[i, j] * minv[i]
            else:
                extra_at += [i, j]
                extra_value += [K[i, j] * minv[i], Cm[i, j] * minv[i]]
    head_i[I_NEX] = len(extra_at) // 2
    head_i[I_EX] = io
    ints.append(np.asarray(extra_at, np.int64))
    loads = np.asarray(P.load, float) * minv
    kc_band = np.concatenate([band.ravel(), loads, np.asarray(extra_value, float)])
    return np.concatenate(floats), np.concatenate(ints), splines, fa_table, kc_band


@njit(cache=True, forceinline=True)
def _seg(n, x0, x):
    u = x - x0
    u = (u - math.floor(u)) * n
    i = int(u)
    if i >= n:
        i = n - 1
    return i, u - i


@njit(cache=True, forceinline=True)
def _poly(c, i, u):
    # row i of a (n, degree + 1) coefficient array; no slicing (a view costs a refcount)
    m = c.shape[1]
    v = c[i, m - 1]
    for p in range(m - 2, -1, -1):
        v = v * u + c[i, p]
    return v


@njit(cache=True, forceinline=True)
def _poly4(c, k, j, i, u):
    m = c.shape[3]
    v = c[k, j, i, m - 1]
    for p in range(m - 2, -1, -1):
        v = v * u + c[k, j, i, p]
    return v


@njit(cache=True, forceinline=True)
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


@njit(cache=True, forceinline=True)
def spline_value(coef, x0, x):
    """Periodic spline value at phase ``x``."""
    i, u = _seg(coef.shape[0], x0, x)
    return _poly(coef, i, u)


@njit(cache=True, forceinline=True)
def spline_slope(coef, x0, x):
    """Periodic spline derivative d/dx at phase ``x``."""
    n, m = coef.shape
    i, u = _seg(n, x0, x)
    v = (m - 1) * coef[i, m - 1]
    for p in range(m - 2, 0, -1):
        v = v * u + p * coef[i, p]
    return n * v


@njit(cache=True, forceinline=True)
def n_free(ints):
    """Number of free coordinates (the state has twice as many entries)."""
    return ints[I_N]


@njit(cache=True, forceinline=True)
def half_backlash(floats):
    return floats[F_HB]


@njit(cache=True, forceinline=True)
def contact_law(ints):
    return ints[I_CONTACT]


@njit(cache=True, forceinline=True)
def mesh_dof(ints, m):
    return ints[I_MI0 + m]


@njit(cache=True, forceinline=True)
def phase_dof(ints):
    return ints[I_PIDX]


@njit(cache=True, forceinline=True)
def mesh_g(floats, ints, splines, fa_table, kc_band, xi, s):
    """Contact force ``G(xi, s)`` of the drive flank, smoothly extended to ``s < 0``."""
    x0 = floats[F_X0]
    if ints[I_MODEL] == 0:
        i, u = _seg(splines.shape[1], x0, xi)
        return _poly3(splines, 1, i, u) * s
    i, u = _seg(fa_table.shape[2], x0, xi)
    h = floats[F_SSTEP]
    ns = fa_table.shape[1]
    if s <= 0.0:
        return _poly4(fa_table, 1, 0, i, u) * s
    w = s / h
    j = int(w)
    if j >= ns - 1:
        return _poly4(fa_table, 0, ns - 1, i, u) + _poly4(fa_table, 1, ns - 1, i, u) * (
            s - (ns - 1) * h
        )
    w -= j
    f0 = _poly4(fa_table, 0, j, i, u)
    f1 = _poly4(fa_table, 0, j + 1, i, u)
    d0 = _poly4(fa_table, 1, j, i, u) * h
    d1 = _poly4(fa_table, 1, j + 1, i, u) * h
    w2 = w * w
    w3 = w2 * w
    return (
        (2.0 * w3 - 3.0 * w2 + 1.0) * f0
        + (w3 - 2.0 * w2 + w) * d0
        + (-2.0 * w3 + 3.0 * w2) * f1
        + (w3 - w2) * d1
    )


@njit(cache=True, forceinline=True)
def mesh_phase(t, y, floats, ints, splines, fa_table, kc_band):
    """Mesh phase (cycles, not wrapped) from the rigid schedule and gear 11's vibration."""
    return (
        floats[F_XI0]
        + t * (floats[F_F0] + 0.5 * floats[F_ALPHA] * t)
        + floats[F_PGAIN] * y[ints[I_PIDX]]
    )


@njit(cache=True, forceinline=True)
def mesh_eval(t, y, mode, floats, ints, splines, fa_table, kc_band):
    """``(F, s, e, xi)``: mesh force in ``mode``, compression, excitation, phase."""
    n = ints[I_N]
    m0, m1 = ints[I_MI0], ints[I_MI1]
    r0, r1 = floats[F_MR0], floats[F_MR1]
    xi = mesh_phase(t, y, floats, ints, splines, fa_table, kc_band)
    ie, ue = _seg(splines.shape[1], floats[F_X0], xi)
    e = _poly3(splines, 0, ie, ue)
    s = r0 * y[m0] + r1 * y[m1] - e
    if mode == 0 and ints[I_CONTACT] != 0:
        return 0.0, s, e, xi
    damper = floats[F_CMESH] * (r0 * y[n + m0] + r1 * y[n + m1])
    if ints[I_CONTACT] == 0 or mode == 1:
        sc, sign = s, 1.0
    else:
        sc, sign = -s - 2.0 * floats[F_HB], -1.0
    if ints[I_MODEL] == 0:
        # linear law: k(xi) shares the grid of e(xi), reuse its segment
        G = _poly3(splines, 1, ie, ue) * sc
    else:
        G = mesh_g(floats, ints, splines, fa_table, kc_band, xi, sc)
    return sign * G + damper, s, e, xi


@njit(cache=True, forceinline=True)
def compression_rate(t, y, dy, floats, ints, splines, fa_table, kc_band):
    """``ds/dt`` from the state and its derivative (for event bracketing)."""
    n = ints[I_N]
    xi = mesh_phase(t, y, floats, ints, splines, fa_table, kc_band)
    aw = floats[F_MR0] * y[n + ints[I_MI0]] + floats[F_MR1] * y[n + ints[I_MI1]]
    xid = floats[F_F0] + floats[F_ALPHA] * t + floats[F_PGAIN] * dy[ints[I_PIDX]]
    n_sp, m = splines.shape[1], splines.shape[2]
    i, u = _seg(n_sp, floats[F_X0], xi)
    v = (m - 1) * splines[0, i, m - 1]
    for p in range(m - 2, 0, -1):
        v = v * u + p * splines[0, i, p]
    return aw - n_sp * v * xid


@njit(cache=True, fastmath=_FAST, forceinline=True)
def _band_row(i, y, ints, kc_band):
    """``(J^-1 (load - [K | C] y))_i`` of one row from the band of :func:`pack`, any ``i``."""
    n = ints[I_N]
    ny = 2 * n
    acc = kc_band[3 * ny + i] - kc_band[ny + i] * y[i] - kc_band[ny + n + i] * y[n + i]
    if i > 0:
        acc -= kc_band[i] * y[i - 1] + kc_band[n + i] * y[n + i - 1]
    if i < n - 1:
        acc -= kc_band[2 * ny + i] * y[i + 1] + kc_band[2 * ny + n + i] * y[n + i + 1]
    at, nb = ints[I_EX], 3 * ny + n
    for e in range(ints[I_NEX]):
        if ints[at + 2 * e] == i:
            j = ints[at + 2 * e + 1]
            acc -= kc_band[nb + 2 * e] * y[j] + kc_band[nb + 2 * e + 1] * y[n + j]
    return acc


@njit(cache=True, fastmath=_FAST, forceinline=True)
def _band_rows(y, ints, kc_band, o):
    """``o[n:] = J^-1 (load - [K | C] y)``, all rows (the band of :func:`pack`); ``o[:n]``
    is overwritten (scratch)."""
    n = ints[I_N]
    ny = 2 * n
    # First the three diagonals' products over the whole state [q | q'] into o (one
    # pass, 2 n long: the compiler's vector loop needs ~26 iterations before it pays,
    # and it takes loops over views that start at the loop's first element, not at
    # offsets like [2 n + i] into one array). The products that cross from q to q' have
    # zero coefficients (no row couples q_{n-1} to q'_0).
    p = o[1:]
    t_lo, t_mid, t_hi = kc_band[1:], kc_band[ny + 1 :], kc_band[2 * ny + 1 :]
    y_lo, y_mid, y_hi = y[0:], y[1:], y[2:]
    for j in range(ny - 2):
        p[j] = t_lo[j] * y_lo[j] + t_mid[j] * y_mid[j] + t_hi[j] * y_hi[j]
    o[0] = kc_band[ny] * y[0] + kc_band[2 * ny] * y[1]
    o[ny - 1] = kc_band[ny - 1] * y[ny - 2] + kc_band[2 * ny - 1] * y[ny - 1]
    load = kc_band[3 * ny :]
    for i in range(n):
        o[n + i] = load[i] - (o[i] + o[n + i])
    at, nb = ints[I_EX], 3 * ny + n
    for e in range(ints[I_NEX]):
        j = ints[at + 2 * e + 1]
        o[n + ints[at + 2 * e]] -= kc_band[nb + 2 * e] * y[j] + kc_band[nb + 2 * e + 1] * y[n + j]


@njit(cache=True, fastmath=_FAST, _nrt=False)
def acceleration(y, i, F, floats, ints, splines, fa_table, kc_band):
    """Vibratory acceleration of free coordinate ``i`` given the mesh force ``F``."""
    acc = _band_row(i, y, ints, kc_band)
    if i == ints[I_MI0]:
        acc -= floats[F_MR0] * F * floats[ints[I_MINV] + i]
    if i == ints[I_MI1]:
        acc -= floats[F_MR1] * F * floats[ints[I_MINV] + i]
    return acc


@njit(cache=True, fastmath=_FAST, _nrt=False)
def rhs(t, y, mode, floats, ints, splines, fa_table, kc_band, dy):
    """Write ``dy/dt`` into ``dy``; return the mesh force (N)."""
    # a typed (not literal) row index: rhs_row is then compiled once for every caller
    # (a literal 0 here and 12 in the step loop were two more compilations of it, ~1/4 of
    # the kernels' compile time)
    return rhs_stage(t, y, mode, floats, ints, splines, fa_table, kc_band, dy[None, :], np.int64(0))


@njit(cache=True, fastmath=_FAST, _nrt=False)
def rhs_stage(t, y, mode, floats, ints, splines, fa_table, kc_band, out, r):
    """:func:`rhs_row` as a called (not inlined) kernel: one compiled copy for the callers
    whose speed matters less than their compile time (the dense output, :func:`rhs`)."""
    return rhs_row(t, y, mode, floats, ints, splines, fa_table, kc_band, out, r)


@njit(cache=True, fastmath=_FAST, forceinline=True)
def rhs_row(t, y, mode, floats, ints, splines, fa_table, kc_band, out, r):
    """``dy/dt`` into row ``r`` of ``out`` (the integrator's stage array); the mesh force.

    Inlined into its callers: a call passed ~60 words of array descriptors, and its
    inlined stage loop lets the compiler keep them in registers (0.9x the integration).
    """
    n = ints[I_N]
    F = mesh_eval(t, y, mode, floats, ints, splines, fa_table, kc_band)[0]
    # a 1-d view: the band loop vectorises on it, not on the 2-d array's rows
    o = out[r]
    _band_rows(y, ints, kc_band, o)
    ominv = ints[I_MINV]
    m0, m1 = ints[I_MI0], ints[I_MI1]
    o[n + m0] -= floats[F_MR0] * F * floats[ominv + m0]
    o[n + m1] -= floats[F_MR1] * F * floats[ominv + m1]
    for i in range(n):
        o[i] = y[n + i]
    return F


# --------------------------------------------------------------------------- NumPy reference


class NumpyRHS:
    """The same equations in plain NumPy, for ``scipy.integrate.solve_ivp`` references.

    Written to be reasonably fast in Python (one dense ``[K | C]`` product,
    the splines evaluated on Python floats), but independent of the compiled
    kernels: its own spline evaluation, and the contact state decided afresh
    from ``s`` at every call (the law of docs/model.md literally, no event handling).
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
