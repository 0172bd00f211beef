"""A bracketed scalar root: Brent's method as ``scipy.optimize.brentq`` runs it.

The tooth flanks' tip corner (:mod:`geometry.profile`) and the static states of a run
(:mod:`dynamics.statics`, :mod:`dynamics.assembly`) need a few one-dimensional roots;
importing ``scipy.optimize`` for them cost a dynamics job more than its whole steady
integration. It sits here, below every stage, as a numerical helper they all may import.

:func:`brentq` is the same algorithm, step for step (Brent 1973, "Algorithms for
minimization without derivatives", chapter 4, in the form of SciPy's
``Zeros/brentq.c``: inverse quadratic extrapolation from the three last points, a
secant step when two coincide, bisection when a step would not shrink the bracket fast
enough), in plain floats, so its iterates and its root are SciPy's to the bit
(tests/test_roots.py).
"""

from __future__ import annotations

import math
from collections.abc import Callable

#: SciPy's defaults and its smallest admissible relative tolerance (4 eps).
XTOL, RTOL, MAXITER = 2e-12, 4 * 2.220446049250313e-16, 100


class RootError(ValueError):
    """The bracket holds no sign change or ``f`` gave NaN (SciPy's ValueError cases)."""


def _value(f: Callable[[float], float], x: float) -> float:
    v = float(f(x))
    if math.isnan(v):
        raise RootError(f"the function is NaN at x = {x!r}")
    return v


def brentq(
    f: Callable[[float], float],
    a: float,
    b: float,
    xtol: float = XTOL,
    rtol: float = RTOL,
    maxiter: int = MAXITER,
) -> float:
    """A root of ``f`` in ``[a, b]`` (``f(a)``, ``f(b)`` of opposite signs) to
    ``xtol + rtol |x|``.

    Raises
    ------
    ValueError
        ``xtol <= 0`` or ``rtol`` below 4 machine epsilons (SciPy's limits).
    RootError
        No sign change over the bracket, or a NaN value.
    RuntimeError
        No convergence in ``maxiter`` iterations.
    """
    if not xtol > 0:
        raise ValueError(f"xtol too small ({xtol:g} <= 0)")
    if not rtol >= RTOL:
        raise ValueError(f"rtol too small ({rtol:g} < {RTOL:g})")
    xpre, xcur = float(a), float(b)
    fpre, fcur = _value(f, xpre), _value(f, xcur)
    if fpre == 0:
        return xpre
    if fcur == 0:
        return xcur
    if math.copysign(1.0, fpre) == math.copysign(1.0, fcur):
        raise RootError(f"f(a) and f(b) must have different signs (f({a!r}) = {fpre!r}, "
                        f"f({b!r}) = {fcur!r})")  # fmt: skip
    xblk = fblk = spre = scur = 0.0
    for _ in range(maxiter):
        if fpre != 0 and fcur != 0 and math.copysign(1.0, fpre) != math.copysign(1.0, fcur):
            xblk, fblk = xpre, fpre
            spre = scur = xcur - xpre
        if abs(fblk) < abs(fcur):
            xpre, xcur, xblk = xcur, xblk, xcur
            fpre, fcur, fblk = fcur, fblk, fcur
        delta = (xtol + rtol * abs(xcur)) / 2
        sbis = (xblk - xcur) / 2
        if fcur == 0 or abs(sbis) < delta:
            return xcur
        if abs(spre) > delta and abs(fcur) < abs(fpre):
            if xpre == xblk:  # secant (interpolation between the two points)
                stry = -fcur * (xcur - xpre) / (fcur - fpre)
            else:  # inverse quadratic extrapolation
                dpre = (fpre - fcur) / (xpre - xcur)
                dblk = (fblk - fcur) / (xblk - xcur)
                stry = -fcur * (fblk * dblk - fpre * dpre) / (dblk * dpre * (fblk - fpre))
            if 2 * abs(stry) < min(abs(spre), 3 * abs(sbis) - delta):
                spre, scur = scur, stry  # a good short step
            else:
                spre = scur = sbis
        else:
            spre = scur = sbis
        xpre, fpre = xcur, fcur
        if abs(scur) > delta:
            xcur += scur
        else:
            xcur += delta if sbis > 0 else -delta
        fcur = _value(f, xcur)
    raise RuntimeError(f"brentq: no convergence in {maxiter} iterations (last x = {xcur!r})")
