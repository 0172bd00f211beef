"""Shared test fixtures."""

from __future__ import annotations

import itertools
import os
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

# Two cores are shared by the whole suite: keep BLAS from oversubscribing them.
os.environ.setdefault("OMP_NUM_THREADS", "1")


_fresh_counter = itertools.count()


def fresh_path(tmp_path_factory, folder: str, name: str) -> Path:
    """A new file path per call (e.g. per hypothesis example) in a session-scoped folder."""
    d = tmp_path_factory.getbasetemp() / folder
    d.mkdir(exist_ok=True)
    return d / f"{next(_fresh_counter)}_{name}"


def run_from_orbit(setup, model, response, f_mesh: float):
    """Integrate ten mesh periods (at most 50 ms) started on a harmonic-balance orbit.

    ``response`` is :func:`dynamics.harmonic.periodic_response` of ``model``; tight
    tolerances (rtol 1e-9), output every 1/100 of a mesh period.
    """
    from dynamics.integrator import integrate

    T = 1.0 / f_mesh
    return integrate(
        model.system,
        response.state(0.0)[0],
        1,
        0.0,
        min(10 * T, 0.05),
        1e-9,
        setup.atol * 1e-2,
        0.0,
        T / 100,
        h_max=setup.h_max,
        y_ref=model.y_ref,
    )
