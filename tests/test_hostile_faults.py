"""Faults a new user runs into: a clear message or a correct result, never a traceback.

One test per case: the speed label of the summary's K_V rows, a truncated FE table
read by the modal analysis, numbers written as ``1e-6``, an empty or malformed
config.yaml, a rig whose loop is open, truncated ``.npz`` / ``.h5`` intermediates,
and stage arguments the config schema refuses. Property-based tests over the
readers (mesh tables as the modal analysis and the runs read them, rig files,
``--params``) assert "a clear error naming the file or key, or a valid result".
The kill -9 recovery is in test_e2e_recovery.py (it needs a built workflow).
"""

from __future__ import annotations

import copy
import csv
import io
import json
import subprocess
import sys

import h5py
import numpy as np
import pytest
import scipy.linalg
import yaml
from hypothesis import given
from hypothesis import strategies as st

from pipeline import cli
from pipeline import config as cfg
from tests.conftest import ROOT, fresh_path, hostile_settings
from tests.workflow_utils import SNAKEMAKE, copy_project

SETTINGS = hostile_settings()


def _clear(exc: BaseException, *names: str) -> str:
    """A ValueError subclass whose message names one of ``names``; returns the message."""
    assert isinstance(exc, ValueError), f"{type(exc).__name__}: {exc}"
    text = str(exc)
    assert any(n in text for n in names), f"message names none of {names}: {text!r}"
    return text


# --------------------------------------------------------------------------- summary labels


def _summary_with_gauge_run_at(tmp_path, f_run_Hz: float) -> str:
    from report.summary import build_summary

    gauges = tmp_path / "gauges.json"
    gauges.write_text(
        json.dumps(
            {
                "static": {"fe_pp_microstrain": 1000.0},
                "dynamic": {
                    "mesh_frequency_Hz": f_run_Hz,
                    "kv_gauge_predicted": 1.234,
                    "kv_mesh_force": 1.111,
                },
            }
        )
    )
    return build_summary(ROOT / "data" / "published_results.yaml", gauges=gauges)


def _row(text: str, start: str) -> list[str]:
    rows = [r for r in text.splitlines() if r.startswith(start)]
    assert len(rows) == 1, (start, rows)
    return [c.strip() for c in rows[0].strip("|").split("|")]


def test_summary_kv_rows_carry_the_run_speed_and_compare_only_at_the_measured_speed(tmp_path):
    text = _summary_with_gauge_run_at(tmp_path, 12000.0)
    assert "K_V at 6533 Hz from the gauge signal" not in text
    row = _row(text, "| K_V at 12000 Hz from the gauge signal")
    assert row[1:] == ["1.234", "n/a", "-", "n/a"]  # no measured K_V at 12 kHz
    row = _row(text, "| K_V at 12000 Hz from the mesh force")
    assert row[2] == "n/a"
    row = _row(text, "| K_V at 6533 Hz (the measured speed)")
    assert "no steady run at 6533 Hz" in row[1] and row[2] == "1.360"


def test_summary_kv_rows_at_the_measured_speed_compare_with_the_measurement(tmp_path):
    text = _summary_with_gauge_run_at(tmp_path, 6533.3)
    row = _row(text, "| K_V at 6533 Hz from the gauge signal")
    assert row[1:3] == ["1.234", "1.360"]
    assert row[4] == f"{100 * (1.234 - 1.36) / 1.36:+.1f} %"
    assert "the measured speed" not in text


# --------------------------------------------------------------------------- FE tables


def _ltca_text(n: int = 16) -> str:
    """A valid LTCA table: one mesh period, k_secant from 22 to 39.6 MN/m."""
    phase = np.arange(n) / n
    k = 30.8e6 - 8.8e6 * np.cos(2 * np.pi * phase)
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["mesh_phase", "lste_um", "e0_um", "k_secant_N_per_m", "k_tangent_N_per_m"])
    for p, kk in zip(phase, k, strict=True):
        w.writerow([f"{p:.17g}", "60.5", f"{0.5 * np.sin(2 * np.pi * p):.17g}", kk, 1.1 * kk])
    return buf.getvalue()


def test_modal_refuses_a_table_cut_to_four_rows_as_the_runs_do(tmp_path):
    from dynamics.meshtable import MeshTableError, load_ltca
    from dynamics.modal import TableError, fe_cases

    path = tmp_path / "ltca_150Nm.csv"
    path.write_text("".join(_ltca_text().splitlines(keepends=True)[:5]))  # header + 4 rows
    with pytest.raises(MeshTableError, match="mesh phases"):
        load_ltca(path)
    with pytest.raises(TableError, match="ltca_150Nm.csv.*mesh phases"):
        fe_cases([path])


def test_modal_refuses_a_table_cut_mid_line(tmp_path):
    from dynamics.modal import TableError, fe_cases

    full = _ltca_text()
    path = tmp_path / "ltca_150Nm.csv"
    path.write_text(full[: len(full) - 7])  # the last number shortened, no line end
    with pytest.raises(TableError, match="cut short"):
        fe_cases([path])


def test_modal_midrange_of_a_complete_table(tmp_path):
    from dynamics.modal import fe_cases

    path = tmp_path / "ltca_150Nm.csv"
    path.write_text(_ltca_text())
    k = {c.name: c.k_mesh_N_per_m for c in fe_cases([path])}
    assert k["fe_150Nm_midrange"] == pytest.approx(30.8e6, rel=1e-12)  # (22 + 39.6) / 2


@SETTINGS
@given(cut=st.integers(min_value=0, max_value=len(_ltca_text()) - 1))
def test_every_truncation_of_an_ltca_table_is_refused_by_runs_and_modal(tmp_path_factory, cut):
    """A file cut anywhere (mid-line or at a line end) never gives a result."""
    from dynamics.meshtable import load_ltca
    from dynamics.modal import fe_cases

    path = fresh_path(tmp_path_factory, "faults", "ltca_150Nm.csv")
    path.write_text(_ltca_text()[:cut])
    for reader in (load_ltca, lambda p: fe_cases([p])):
        with pytest.raises(ValueError) as err:
            reader(path)
        _clear(err.value, str(path))


_CELLS = ["", "nan", "inf", "-1", "0", "abc", "1e400", "3.0e7", "0.5", "1.0"]


@SETTINGS
@given(
    edits=st.lists(
        st.tuples(
            st.sampled_from(["cell", "drop_row", "dup_row", "drop_col"]),
            st.integers(1, 16),
            st.integers(0, 4),
            st.sampled_from(_CELLS),
        ),
        min_size=1,
        max_size=3,
    )
)
def test_modal_accepts_no_table_the_runs_refuse(tmp_path_factory, edits):
    """Same decision as the runs' reader; an accepted table gives the file's midrange."""
    from dynamics.meshtable import read_ltca_table
    from dynamics.modal import fe_cases

    rows = list(csv.reader(io.StringIO(_ltca_text())))
    for kind, i, j, text in edits:
        i = min(i, len(rows) - 1)
        if kind == "cell" and i >= 1:
            rows[i][j] = text
        elif kind == "drop_row" and len(rows) > 1:
            del rows[i]
        elif kind == "dup_row" and len(rows) > 1:
            rows.insert(i, list(rows[i]))
        elif kind == "drop_col":
            rows = [r[:j] + r[j + 1 :] for r in rows]
    buf = io.StringIO()
    csv.writer(buf, lineterminator="\n").writerows(rows)
    path = fresh_path(tmp_path_factory, "faults", "ltca_150Nm.csv")
    path.write_text(buf.getvalue())
    try:
        read_ltca_table(path)  # the reader of every run (dynamics.setup.build_law)
        runs_ok = True
    except ValueError as exc:
        _clear(exc, str(path))
        runs_ok = False
    try:
        cases = fe_cases([path])
    except ValueError as exc:
        _clear(exc, str(path))
        return
    assert runs_ok, "modal accepted a table the runs refuse"
    # the secant stiffness, or the tangent one where a table carries only that
    col = "k_secant_N_per_m" if "k_secant_N_per_m" in rows[0] else "k_tangent_N_per_m"
    k = np.array([float(r[rows[0].index(col)]) for r in rows[1:]])
    (mid,) = [c.k_mesh_N_per_m for c in cases if c.name.endswith("_midrange")]
    assert mid == pytest.approx(0.5 * (k.min() + k.max()), rel=1e-15)


# --------------------------------------------------------------------------- 1e-6 and --params


def test_params_json_file_is_read_as_json(tmp_path):
    path = tmp_path / "p.json"
    path.write_text(json.dumps({"steady": {"rtol": 1e-6}}))  # json writes 1e-06
    assert "1e-06" in path.read_text()
    assert cli.parse_params(f"@{path}", "dynamics")["steady"]["rtol"] == 1e-6


def test_params_yaml_file_reads_exponent_numbers(tmp_path):
    path = tmp_path / "p.yaml"
    path.write_text("steady: {rtol: 1e-6, mesh_frequencies_Hz: [6.5e3]}\n")
    steady = cli.parse_params(f"@{path}", "dynamics")["steady"]
    assert steady["rtol"] == 1e-6 and steady["mesh_frequencies_Hz"] == [6500.0]


def test_config_text_1e_minus_6_as_yaml_1_1_gives_it_is_read_as_a_number(capsys):
    data = yaml.safe_load("dynamics: {steady: {rtol: 1e-6}}")
    assert data["dynamics"]["steady"]["rtol"] == "1e-6"  # what Snakemake's loader gives
    cfg.validate(data)
    assert data["dynamics"]["steady"]["rtol"] == 1e-6
    assert "dynamics.steady.rtol" in capsys.readouterr().err  # with a note
    with pytest.raises(cfg.ConfigError, match="dynamics.steady.rtol"):
        cfg.validate({"dynamics": {"steady": {"rtol": "1e-1"}}})  # still range-checked
    with pytest.raises(cfg.ConfigError, match="finite"):
        cfg.validate({"dynamics": {"steady": {"rtol": "1e999"}}})


_PARAM_KEYS = st.sampled_from(["steady", "survey", "torque_Nm", "rtol", "modal", "cases", "x"])
_PARAM_VALUES = st.recursive(
    st.none()
    | st.booleans()
    | st.floats(allow_nan=True, allow_infinity=True)
    | st.integers(-(10**6), 10**6)
    | st.sampled_from(["1e-6", "1e6", "-1e-3", "abc", ""]),
    lambda inner: st.lists(inner, max_size=3) | st.dictionaries(_PARAM_KEYS, inner, max_size=3),
    max_leaves=8,
)


@SETTINGS
@given(
    value=_PARAM_VALUES,
    form=st.sampled_from(["json", "json_file", "yaml_file"]),
    cut=st.integers(0, 200) | st.none(),
)
def test_params_valid_or_clear_error(tmp_path_factory, value, form, cut):
    """Any --params text or file, whole or cut short: a valid section or a ConfigError."""
    data = {"steady": value} if not isinstance(value, dict) else value
    if form == "yaml_file":
        text = yaml.safe_dump(data)
    else:
        text = json.dumps(data)  # NaN / Infinity: not JSON, must be refused clearly
    if cut is not None:
        text = text[:cut]
    if form == "json":
        arg = text
    else:
        path = fresh_path(
            tmp_path_factory, "faults", "p." + ("json" if form == "json_file" else "yaml")
        )
        path.write_text(text)
        arg = f"@{path}"
    try:
        section = cli.parse_params(arg, "dynamics")
    except cfg.ConfigError as exc:
        assert "--params" in str(exc), str(exc)
        return
    full = cfg.validate({"dynamics": copy.deepcopy(section)})  # a valid, filled section
    assert full["dynamics"] == section


# --------------------------------------------------------------------------- config.yaml


@pytest.mark.parametrize(
    "text, expect",
    [
        ("", "is empty"),
        ("geometry:\n  module_mm: [2.5\nfem: {}\n", "line 3, column 4"),
        ("geometry:\n\tmodule_mm: 2.5\n", "line 2, column 1"),
        ("- a\n- b\n", "must be a mapping"),
    ],
    ids=["empty", "unclosed_list", "tab", "list"],
)
def test_config_file_errors_name_file_line_and_column(tmp_path, text, expect):
    path = tmp_path / "config.yaml"
    path.write_text(text)
    with pytest.raises(cfg.ConfigError) as err:
        cfg.load(path)
    assert str(path) in str(err.value) and expect in str(err.value), str(err.value)


def _open_loop_rig(path) -> None:
    data = yaml.safe_load((ROOT / "data" / "rig_table4.yaml").read_text())
    data["connections"] = [c for c in data["connections"] if c["between"] != [17, 3]]
    path.write_text(yaml.safe_dump(data, sort_keys=False))


@pytest.mark.slow
@pytest.mark.parametrize("case", ["malformed", "empty", "open_loop_rig"])
def test_workflow_stops_with_a_message_before_any_job(tmp_path, case):
    """Snakemake on a broken config.yaml or rig file: one clear line, no traceback, no job."""
    work = copy_project(tmp_path / "w")
    config = work / "config.yaml"
    if case == "malformed":
        config.write_text(config.read_text().replace("dynamics:", "dynamics: [", 1))
        expect = "config.yaml, line"
    elif case == "empty":
        config.write_text("")
        expect = "config.yaml: the config file is empty"
    else:
        _open_loop_rig(work / "data" / "rig_table4.yaml")
        expect = "dynamics.rig_file"
    proc = subprocess.run(
        [*SNAKEMAKE, "-n", "--cores", "1"],
        cwd=work,
        capture_output=True,
        text=True,
        timeout=300,
    )
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0
    assert expect in out, out[-3000:]
    assert "Traceback" not in out and "Job stats" not in out, out[-3000:]


# --------------------------------------------------------------------------- rig loop


def test_rig_with_an_open_loop_is_refused_when_loaded_and_when_the_config_is_checked(tmp_path):
    from dynamics.rig import RigError, load_rig

    path = tmp_path / "rig.yaml"
    _open_loop_rig(path)
    with pytest.raises(RigError, match="loop is open"):
        load_rig(path)
    with pytest.raises(cfg.ConfigError, match=r"dynamics\.rig_file.*loop is open"):
        cfg.validate({"dynamics": {"rig_file": str(path)}}, check_files=True)
    cfg.validate({"dynamics": {"rig_file": str(ROOT / "data" / "rig_table4.yaml")}}, True, True)


def _self_stress_in_test_mesh(rig) -> bool:
    """Independent reference: connection forces in equilibrium with no external load.

    Such a self-stress state with a force in the test mesh is what locking a torque
    into the loop means; it exists only when the test mesh lies on a closed loop
    whose gear ratios close (null space of the transposed compatibility matrix).
    """
    from dynamics.rig import coupling_vector

    B = np.array([coupling_vector(rig, c) for c in rig.connections])
    null = scipy.linalg.null_space(B.T)
    return null.size > 0 and bool(np.max(np.abs(null[rig.test_mesh_index])) > 1e-9)


@SETTINGS
@given(
    drop=st.sets(st.integers(0, 16), max_size=3),
    radius=st.sampled_from([None, 56.0, 60.0, 172.0]),
)
def test_rig_loop_check_matches_the_self_stress_reference(tmp_path_factory, drop, radius):
    """Drop connections or change a pinion radius: accepted iff a loop torque can exist."""
    from dynamics.rig import RigError, load_rig, rig_from_dict

    data = yaml.safe_load((ROOT / "data" / "rig_table4.yaml").read_text())
    data["connections"] = [c for i, c in enumerate(data["connections"]) if i not in drop]
    if radius is not None:
        data["elements"][16]["base_radius_mm"] = radius  # element 17, the slave pinion
    path = fresh_path(tmp_path_factory, "faults", "rig.yaml")
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    try:
        structural = rig_from_dict(copy.deepcopy(data), str(path))
    except RigError as exc:  # disconnected, no test mesh: refused before the loop check
        _clear(exc, str(path))
        with pytest.raises(RigError):
            load_rig(path)
        return
    try:
        load_rig(path)
        accepted = True
    except RigError as exc:
        _clear(exc, str(path))
        accepted = False
    assert accepted == _self_stress_in_test_mesh(structural), (sorted(drop), radius)


# --------------------------------------------------------------------------- intermediates


def _truncated_copy(src, dest, fraction: float = 0.5) -> None:
    blob = src.read_bytes()
    dest.write_bytes(blob[: int(len(blob) * fraction)])


def test_truncated_npz_names_the_file_and_what_to_do(tmp_path):
    good = tmp_path / "compliance.npz"
    np.savez(good, a=np.arange(50_000.0), meta=np.array("{}"))
    assert set(cli.load_npz(good)) == {"a", "meta"}
    bad = tmp_path / "chunk.npz"
    _truncated_copy(good, bad)
    with pytest.raises(cli.InputFileError, match="chunk.npz.*truncated.*delete"):
        cli.load_npz(bad)
    with pytest.raises(cli.InputFileError, match="expected an .npz"):
        cli.load_npz(ROOT / "README.md")


def test_fem_stage_on_a_truncated_model_exits_2_naming_it(tmp_path, capsys):
    from fem.cli import main

    pair = tmp_path / "pair.json"
    pair.write_text(json.dumps({"params": {}}))
    model = tmp_path / "compliance.npz"
    np.savez(model, a=np.arange(50_000.0))
    _truncated_copy(model, model, 0.3)
    rc = main(
        [
            "sweep",
            "--pair",
            str(pair),
            "--model",
            str(model),
            "--torque",
            "150",
            "--out",
            str(tmp_path / "out.npz"),
        ]  # fmt: skip
    )
    err = capsys.readouterr().err
    assert rc == 2 and str(model) in err and "rerun" in err, err


@pytest.mark.parametrize("fraction", [0.02, 0.3, 0.9])
def test_truncated_h5_run_names_the_file(tmp_path, fraction):
    from formats.history import read as read_run
    from formats.table import ContractError

    good = tmp_path / "good.h5"
    with h5py.File(good, "w") as h5:
        h5["time_s"] = np.arange(200_000.0)
    bad = tmp_path / "steady_6533Hz.h5"
    _truncated_copy(good, bad, fraction)
    with pytest.raises(ContractError, match=r"steady_6533Hz\.h5.*delete it and rerun"):
        read_run(bad, ("time_s",))


# --------------------------------------------------------------------------- stage arguments


@pytest.mark.parametrize(
    "argv, expect",
    [
        (["sweep", "--torque", "-150"], "argument --torque = -150.0 is not allowed: must be > 0"),
        (["sweep", "--torque", "nan"], "--torque = nan is not allowed: must be a finite"),
        (["sweep", "--torque", "150", "--chunk", "5", "--chunks", "2"], "--chunk = 5"),
        (
            ["sweep", "--torque", "150", "--chunks", "0"],
            "--chunks = 0 is not allowed: must be >= 1",
        ),
        (["sweep", "--torque", "150", "--params", "{bad"], "--params (JSON text"),
        (["sweep", "--torque", "150", "--params", '{"torques_Nm": -1}'], "fem.torques_Nm"),
        (["sweep", "--torque", "150", "--model", "README.md"], "expected an .npz"),
    ],
    ids=[
        "negative_torque",
        "nan_torque",
        "chunk_5_of_2",
        "zero_chunks",
        "bad_json",
        "bad_params_value",
        "wrong_file_type",
    ],  # fmt: skip
)
def test_fem_arguments_pass_the_config_rules(tmp_path, capsys, argv, expect):
    from fem.cli import main

    pair = tmp_path / "pair.json"
    pair.write_text(json.dumps({"params": {}}))
    base = ["--pair", str(pair), "--out", str(tmp_path / "o.npz")]
    if "--model" not in argv:
        base += ["--model", str(tmp_path / "missing.npz")]
    rc = main([*argv, *base])
    err = capsys.readouterr().err
    assert rc == 2 and expect in err, err


@pytest.mark.parametrize(
    "argv, expect",
    [
        (["modal", "--k-mesh=-3e7"], "--k-mesh = -30000000.0 is not allowed"),
        (["steady", "--frequency-Hz", "-10"], "--frequency-Hz = -10.0 is not allowed"),
        (["steady", "--frequency-Hz", "90000"], "above dynamics.max_speed_rpm"),
        (["steady", "--frequency-Hz", "6533", "--params", "@nope.yaml"], "nope.yaml"),
    ],
    ids=["negative_k", "negative_f", "f_above_speed_limit", "missing_params_file"],
)
def test_dynamics_arguments_pass_the_config_rules(tmp_path, capsys, argv, expect):
    from dynamics.__main__ import main

    extra = []
    if argv[0] == "steady":
        extra = ["--geometry", str(tmp_path / "pair.json"), "--rig", str(ROOT / "data" /
                 "rig_table4.yaml"), "--out-json", str(tmp_path / "s.json")]  # fmt: skip
    rc = main([*argv, *extra])
    err = capsys.readouterr().err
    assert rc == 2 and expect in err and "Traceback" not in err, err
    assert not (tmp_path / "s.json").exists()


def test_stage_entry_point_prints_no_traceback_for_a_bad_argument(tmp_path):
    """The real entry point, as a rule runs it (one subprocess)."""
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "fem",
            "sweep",
            "--pair",
            "x.json",
            "--model",
            "m.npz",
            "--torque",
            "-5",
            "--out",
            str(tmp_path / "o.npz"),
        ],  # fmt: skip
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 2 and "--torque = -5.0" in proc.stderr, proc.stderr
    assert "Traceback" not in proc.stderr


def test_report_torque_argument_passes_the_config_rule(tmp_path, capsys):
    from report.cli import main

    rc = main(["kv", "--kv", f"linear={tmp_path / 'kv.csv'}", "--torque-Nm", "-5",
               "--out-fig", str(tmp_path / "kv.png")])  # fmt: skip
    err = capsys.readouterr().err
    assert rc == 2 and "--torque-Nm = -5.0 is not allowed: must be > 0" in err, err
