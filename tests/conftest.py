"""Shared test fixtures."""

from __future__ import annotations

import itertools
import os
import sys
from pathlib import Path

import matplotlib
import pytest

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


@pytest.fixture(scope="session")
def session_root(tmp_path_factory) -> Path:
    """A temporary folder shared by every pytest-xdist worker of this session.

    Each worker's base temporary folder lies in the session's (``.../pytest-N/popen-gw0``);
    without xdist the session's own is used.
    """
    base = tmp_path_factory.getbasetemp()
    return base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base


@pytest.fixture(scope="session")
def tiny_workflow(session_root):
    """A scratch project on which the whole tiny workflow (tests/data/tiny_overrides.yaml,
    the default target and one Poincare map, ``workflow_utils.TINY_POINCARE_MAP``) ran
    once: built by the first worker that needs it, then shared.

    Read only: a test that changes the project, its config or its results, works on a
    copy (``workflow_utils.copy_workflow``); a test that wrote into it fails the session's
    end of the worker that ran it (the sizes and times of results/ are checked).
    """
    from tests import workflow_utils as wf

    def build(work: Path) -> None:
        wf.copy_project(work, wf.tiny_config())
        wf.snakemake(work, "--cores", "2", "all", wf.TINY_POINCARE_MAP, timeout=1500)

    work = wf.shared_workflow(session_root, "tiny", build)
    yield work
    wf.check_unchanged(work)


#: The long test files, in the order the workers take them. xdist's loadfile hands a worker
#: the next file whenever it has two tests or fewer left. The first worker gets
#: test_e2e.py, which builds the shared tiny workflow (``tiny_workflow``); the second runs
#: files that need no shared workflow meanwhile (the report rules, the unknowns study).
#: Then come the files that start from the tiny workflow, the longest first: the two halves
#: of the rerun matrix (the first of them builds the matrix workflow from the tiny one),
#: the reduced reproduction, the SLURM run and the kill-and-recover test, one worker or the
#: other taking each as it frees up; the other long files and the short ones fill the gaps
#: left at the end.
LONGEST = (
    "test_e2e.py",
    "test_report_rules.py",
    "test_unknowns_workflow.py",
    "test_rerun_matrix.py",
    "test_rerun_matrix_modules.py",
    "test_e2e_reproduction.py",
    "test_slurm.py",
    "test_e2e_recovery.py",
    "test_sweeps.py",
    "test_unknowns.py",
    "test_fem_workflow.py",
    "test_space_in_path.py",
    "test_mesh_tables.py",
    "test_report.py",
    "test_cluster.py",
)


def pytest_collection_modifyitems(config, items):
    """The longest files first, then the other files with slow tests, then the rest;
    each file's tests kept together and in their order.

    ``make test`` runs two workers that take one file at a time: starting the long
    workflow files first keeps both busy to the end instead of leaving one of them
    with a workflow file after the other has run out of work.
    """
    first_of: dict[str, int] = {}
    slow_files = set()
    for i, item in enumerate(items):
        path = str(item.path)
        first_of.setdefault(path, i)
        if item.get_closest_marker("slow"):
            slow_files.add(path)

    def rank(item) -> tuple[int, int]:
        path = str(item.path)
        name = item.path.name
        if name in LONGEST:
            return LONGEST.index(name), first_of[path]
        return len(LONGEST) + (path not in slow_files), first_of[path]

    items.sort(key=rank)
