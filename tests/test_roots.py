"""The bracketed root finder of the static states against ``scipy.optimize.brentq``."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq as scipy_brentq

from pipeline.roots import RTOL, RootError, brentq


def _functions(rng: np.random.Generator):
    """Smooth, steep, flat-ended and kinked functions with a root in (-3, 3)."""
    for i in range(600):
        c, s = rng.normal(), rng.uniform(0.1, 10.0)
        yield [
            lambda x, c=c, s=s: math.tanh(s * (x - c)) + 1e-3 * x**3,
            lambda x, c=c, s=s: (x - c) ** 3 - s * 1e-3,
            lambda x, c=c, s=s: math.exp(s * x) - 2.0 - c,
            lambda x, c=c: (x - c) * abs(x - c) ** 0.2 + 1e-9,
            lambda x, c=c: math.sin(3.0 * x) + 0.3 * c,
        ][i % 5]


def test_brentq_is_scipys_to_the_bit():
    """Same root, bit for bit, over random brackets and the tolerances the statics use."""
    rng = np.random.default_rng(7)
    compared = 0
    for f in _functions(rng):
        a, b = rng.uniform(-3.0, 3.0, 2)
        if f(a) * f(b) >= 0:
            continue
        xtol, rtol = 10 ** rng.uniform(-16, -6), 10 ** rng.uniform(math.log10(RTOL), -10)
        assert brentq(f, a, b, xtol=xtol, rtol=rtol) == scipy_brentq(f, a, b, xtol=xtol, rtol=rtol)
        assert brentq(f, a, b) == scipy_brentq(f, a, b)
        compared += 1
    assert compared > 250


def test_brentq_refuses_what_scipy_refuses():
    with pytest.raises(RootError, match="different signs"):
        brentq(lambda x: x * x + 1.0, -1.0, 1.0)
    with pytest.raises(RootError, match="NaN"):
        brentq(lambda x: math.nan if x > 0 else -1.0, -1.0, 1.0)
    with pytest.raises(ValueError, match="rtol too small"):
        brentq(lambda x: x, -1.0, 1.0, rtol=RTOL / 2)
    with pytest.raises(RuntimeError, match="no convergence"):
        brentq(lambda x: math.tanh(5.0 * (x - 0.3)), -1.0, 1.0, maxiter=2)
    assert brentq(lambda x: x, 0.0, 1.0) == 0.0  # a root on the bracket
