"""The rerun matrix: every schema key and every source module reruns exactly its readers.

One small workflow runs to the end; then, for every leaf key of the schema (enumerated
from pipeline/schema), a scratch copy gets that key changed to another valid value and a
dry run (in-process, Snakemake API) must schedule exactly the rules declared to read it
plus the rules downstream of them (pipeline/rerun.py); the same for a comment line
appended to every project module (tests/test_rerun_matrix_modules.py). A failure names
the key or module and the rules that rerun without reading it, or read it without
rerunning: fix the command's ``PARAMS`` or the rule's ``dag_key`` (see
pipeline/params.py). Also: docs/rerun.md is up to date.
"""

from __future__ import annotations

import copy
import os
import shutil
from pathlib import Path
from typing import Any

import pytest
import yaml

from pipeline import config as cfg
from pipeline import params, rerun
from tests.conftest import ROOT
from tests.workflow_utils import (
    check_unchanged,
    copy_workflow,
    merge,
    prune_to_dag,
    shared_workflow,
    snakemake,
    tiny_config,
    write_fitted_rig,
)

#: The matrix workflow: the tiny config with one survey case and one value less in each
#: list, so that every list can grow by a valid value.
MATRIX = {
    "dynamics": {"cases": ["linear"]},
    "analysis": {
        "poincare": {"include_peak": False, "mesh_frequencies_Hz": [6533.0]},
        "sensitivity": {
            "cases": ["linear"],
            "mesh_damping_ratio": [0.03],
            "te_amplitude_scale": [2.0],
            "torque_Nm": [150.0],
        },
    },
}

#: Keys whose next valid value the generic rule below cannot guess (a file must exist,
#: or a value must fit another key); the value is set in the scratch copy.
SPECIAL: dict[str, Any] = {
    "dynamics.rig_file": "data/rig_copy.yaml",
    "report.published_file": "data/published_copy.yaml",
    "analysis.gauges.measured_speed_csv": "data/speed.csv",
    "analysis.gauges.measured_reference_csv": "data/reference.csv",
    "analysis.gauges.gauge_column": "gauge_1",
    "geometry.center_distance_mm": 142.3,  # the standard one, 142.24 mm, plus a little
    "dynamics.modal.fe_torques_Nm": [],  # the only other valid value, [150], is null's
    "dynamics.mesh_tables.ltca": "data/example_ltca_150Nm_digitized.csv",
    # read by the deviation jobs whatever the source (checked only with source: table)
    "geometry.deviations.table.gear_a_csv": "data/measured_gear_a.csv",
    "geometry.deviations.table.gear_b_csv": "data/measured_gear_b.csv",
    # dynamics.mesh_tables.force_approach: a copy of the finished run's (set by `finished`)
    "workflow.results_dir": "results_other",
    "report.reproduction.default_results_dir": "results_other",
    "report.reproduction.damping_change_from_to": [0.015, 0.05],
    "analysis.unknowns": [
        {
            "key": "dynamics.mesh_damping_ratio",
            "distribution": "uniform",
            "low": 0.03,
            "high": 0.1,
            "nominal": 0.05,
            "source": "a range",
        },
    ],
    "analysis.measurements": [],
    "analysis.uncertainty.base": {"dynamics.periodic.resolution_Hz": 20.0},
    "sweeps.designs": [
        {"name": "m", "grid": {"fem.material.E_GPa": [200.0, 210.0]}},
    ],
}
#: Keys with no value the matrix workflow accepts alone: the reproduction needs the paper
#: case's studies (report/reproduction_checks.py refuses it without them); its rules run
#: in tests/test_e2e_reproduction.py (the reduced reproduction).
UNCHANGEABLE = {"report.reproduction.enabled"}
#: Keys that need a partner value to stay valid (both measured gauge files or none).
PARTNER: dict[str, dict[str, Any]] = {
    "analysis.gauges.measured_speed_csv": {
        "analysis.gauges.measured_reference_csv": "data/reference.csv"
    },
    "analysis.gauges.measured_reference_csv": {
        "analysis.gauges.measured_speed_csv": "data/speed.csv"
    },
    # the turn tables of manufactured gears are at fem.nominal_torque_Nm: a dynamics torque
    # of its own is refused with them, so these run on ideal gears
    "dynamics.torque_Nm": {"geometry.deviations.source": "none"},
    "fem.nominal_torque_Nm": {"geometry.deviations.source": "none"},
    # the ISO 6336 overlay's grade and the deviations' are one grade unless said otherwise
    "geometry.deviations.accuracy_grade": {"analysis.iso6336.grade_differs_from_deviations": True},
    "analysis.iso6336.accuracy_grade": {"analysis.iso6336.grade_differs_from_deviations": True},
}


#: Keys that move the test gears' base radii: the rig file must then have the new pair's
#: (dynamics.rig.check_test_gears), so the changed config also names a rig copy fitted to
#: it (and the rules that read either key must rerun).
MOVES_TEST_GEARS = (
    "geometry.module_mm",
    "geometry.pressure_angle_deg",
    "geometry.gear_a.teeth",
    "geometry.gear_b.teeth",
)


def _get(config: dict, key: str) -> Any:
    node: Any = config
    for part in key.split("."):
        node = node[part]
    return node


def _set(config: dict, key: str, value: Any) -> None:
    *parents, last = key.split(".")
    node = config
    for part in parents:
        node = node.setdefault(part, {})
    node[last] = value


def _number_candidates(node: dict, value: float | None, integer: bool) -> list[float]:
    lo = node.get("minimum", node.get("exclusiveMinimum"))
    hi = node.get("maximum", node.get("exclusiveMaximum"))
    if value is None:
        base = [1.0, 0.5, 2.0] if lo is None else [lo + 1.0, lo + 0.1, lo + 0.01]
        if hi is not None:
            base = [(lo or 0) / 2 + hi / 2, *base]
        return [round(b) for b in base] if integer else base
    if integer:
        return [value + 1, value - 1, value + 2]
    if value == 0:
        return [0.01, 0.1, 1.0, 0.001]
    return [value * 1.05, value * 0.95, value * 1.01, value * 0.99]


def _candidates(key: str, value: Any) -> list[Any]:
    node = params._node(key)
    types = node.get("type")
    types = types if isinstance(types, list) else [types]
    if key in SPECIAL:
        return [SPECIAL[key]]
    if "enum" in node:
        return [v for v in node["enum"] if v != value]
    if "boolean" in types:
        return [not value]
    if "array" in types and isinstance(value, list):
        items = node.get("items", {})
        if "enum" in items:
            return [value + [v] for v in items["enum"] if v not in value]
        if items.get("type") in ("number", "integer"):
            integer = items.get("type") == "integer"
            top = max(value) if value else None
            return [value + [c] for c in _number_candidates(items, top, integer) if c not in value]
    if "number" in types or "integer" in types:
        return _number_candidates(node, value, "integer" in types and "number" not in types)
    raise AssertionError(f"no rule to change {key} = {value!r}: add it to SPECIAL")


def _changed_config(base: dict, key: str) -> dict:
    """``base`` with ``key`` set to the first candidate value that the config accepts."""
    errors = []
    for value in _candidates(key, _get(base, key)):
        config = copy.deepcopy(base)
        _set(config, key, value)
        for other, v in PARTNER.get(key, {}).items():
            _set(config, other, v)
        try:
            cfg.validate(copy.deepcopy(config))
        except cfg.ConfigError as exc:
            errors.append(str(exc))
            continue
        return config
    raise AssertionError(f"no valid new value for {key}: {errors}")


def _build_matrix(tiny: Path):
    """The build of the matrix workflow, from a copy of the finished tiny workflow ``tiny``:
    the matrix config differs from the tiny one only in the cases and the studies, so the
    geometry, FE, turn-table and linear-case jobs are up to date and only the rest runs.
    The tiny run's files outside the matrix DAG (the other mesh laws') are deleted first,
    so that a key that brings them back (a case added) plans their jobs as after a fresh
    run of the matrix config."""

    def build(work: Path) -> None:
        copy_workflow(tiny, work)
        config = merge(tiny_config(), MATRIX)
        (work / "config.yaml").write_text(yaml.safe_dump(config, sort_keys=False))
        assert prune_to_dag(work, *rerun.TARGETS) > 0
        for name, src in (("rig_copy.yaml", "rig_table4.yaml"),
                          ("published_copy.yaml", "published_results.yaml")):  # fmt: skip
            shutil.copy2(work / "data" / src, work / "data" / name)
        (work / "data" / "speed.csv").write_text("t_s,strain\n0,0\n")
        (work / "data" / "reference.csv").write_text("t_s,strain\n0,0\n")
        snakemake(work, "--cores", "2", *rerun.TARGETS, timeout=2400)
        shutil.copy2(work / "results/fem/force_approach.csv", work / "data" / "fa_copy.csv")

    return build


@pytest.fixture(scope="session")
def matrix_workflow(session_root, tiny_workflow) -> Path:
    """The finished matrix workflow, built once per session and shared (read only) by the
    key matrix here and the module matrix (tests/test_rerun_matrix_modules.py), which
    run on different workers."""
    work = shared_workflow(session_root, "matrix", _build_matrix(tiny_workflow))
    yield work
    check_unchanged(work)


@pytest.fixture
def finished(matrix_workflow, tmp_path) -> tuple[Path, dict]:
    """A private copy of the finished matrix workflow (its config and modules get edited)."""
    work = copy_workflow(matrix_workflow, tmp_path / "matrix")
    SPECIAL["dynamics.mesh_tables.force_approach"] = str(work / "data" / "fa_copy.csv")
    full = cfg.validate(yaml.safe_load((work / "config.yaml").read_text()))
    return work, full


def _dry(work: Path) -> rerun.Plan:
    cwd = os.getcwd()
    try:
        return rerun.plan(work)
    finally:
        os.chdir(cwd)


def _compare(what: str, plan: rerun.Plan, also: tuple[str, ...] = ()) -> str | None:
    expected, got = plan.expected(what), plan.needrun - rerun.TARGET_RULES
    for other in also:  # a partner key changed with it
        expected |= plan.expected(other)
    if expected == got:
        return None
    return (
        f"{what}: reran without reading it {sorted(got - expected)}; "
        f"read it but did not rerun {sorted(expected - got)}"
    )


@pytest.mark.slow
def test_every_config_key_reruns_exactly_its_readers(finished):
    work, base = finished
    assert _dry(work).needrun == set(), "the finished workflow must have nothing to do"
    original = (work / "config.yaml").read_text()
    failures = []
    try:
        for key in params.leaf_keys():
            if key in UNCHANGEABLE:
                continue
            config = _changed_config(base, key)
            also = tuple(PARTNER.get(key, {}))  # a partner key changed with it
            if key in MOVES_TEST_GEARS:
                name = f"data/rig_{key.replace('.', '_')}.yaml"
                config["dynamics"]["rig_file"] = write_fitted_rig(work, config["geometry"], name)
                also += ("dynamics.rig_file",)
            (work / "config.yaml").write_text(yaml.safe_dump(config, sort_keys=False))
            try:
                failure = _compare(key, _dry(work), also)
            except Exception as exc:  # a workflow that does not parse: name the key, go on
                failure = f"{key}: the dry run failed: {type(exc).__name__}: {exc}"
            if failure:
                failures.append(failure)
    finally:
        (work / "config.yaml").write_text(original)
    assert not failures, "\n".join(failures)


def test_rerun_doc_and_readme_table_are_up_to_date():
    for rel, text in rerun.render_all(ROOT).items():
        assert (ROOT / rel).read_text() == text, f"{rel} is stale: run `python -m pipeline.rerun`"
