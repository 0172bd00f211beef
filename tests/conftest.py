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

#: The rig of the published model (table 4 of the paper), as a path and as a string.
RIG_FILE = ROOT / "data" / "rig_table4.yaml"
RIG = str(RIG_FILE)
#: Base radius of the test gears (m) and the static mesh force at 150 N m (N).
R_B = 0.0645
F0 = 150.0 / R_B

# Two cores are shared by the whole suite: keep BLAS from oversubscribing them.
os.environ.setdefault("OMP_NUM_THREADS", "1")


def hostile_settings():
    """Hypothesis settings of the hostile-input tests.

    derandomize: the same examples on every run, so CI pass/fail does not flip between
    runs (the known hostile cases found by random search are pinned as explicit tests).
    """
    from hypothesis import HealthCheck, settings

    return settings(
        max_examples=60,
        deadline=None,
        derandomize=True,
        database=None,
        suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
    )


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
