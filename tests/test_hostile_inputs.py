"""Hostile input: random and malformed files and config values fed to every reader.

Property for each reader: it returns a valid result (whose numbers are the file's
numbers, all finite) or raises a ``ValueError`` subclass whose message names the
file, or the key/column at fault. Never a bare ``KeyError``/``IndexError``/
``TypeError``/``ZeroDivisionError``, a ``json``/``yaml``/``numpy`` internal error
without the file name, or a silently wrong number.

Readers: the rig YAML loader (dynamics.rig.load_rig), the geometry pair.json loader
(geometry.pair_from_json), the FE mesh tables read by the dynamics stage
(dynamics.meshtable.load_ltca, load_force_approach), the measured gauge CSV reader
(report.gauges.read_measured_csv), and the geometry/fem/dynamics ``check_config``
functions through pipeline.config.validate (schema-valid random values).
"""

from __future__ import annotations

import copy
import csv
import io
import json
import math

import numpy as np
import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from formats import force_approach as force_approach_file
from formats import kv as kv_file
from pipeline import config as cfg
from tests.conftest import ROOT, fresh_path, hostile_settings

SETTINGS = hostile_settings()

#: Cell texts a CSV writer or a hand-edited file can contain.
BAD_CELLS = ["", " ", "nan", "NaN", "inf", "-inf", "1e400", "-1e400", "abc", "0x10", "1,5",
             "None", "true", "\u22121", "1e-400", "-0", "1.0.0", "\t", "'3'", "1e308"]  # fmt: skip

hostile_value = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(min_value=-(10**20), max_value=10**20),
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0, -1, 1e-300, 1e300, 1e308, -1e308, 5e-324]),
    st.text(max_size=6),
    st.lists(st.integers(-3, 20), max_size=3),
    st.dictionaries(st.text(max_size=3), st.integers(), max_size=2),
)


@pytest.fixture(scope="module", autouse=True)
def _schema_read_once():
    """pipeline.config.validate re-reads the schema files on every call (~0.2 s here);
    the properties validate hundreds of times, so read them once (same schema)."""
    schema = cfg.load_schema()
    original = cfg.load_schema
    cfg.load_schema = lambda: schema
    yield
    cfg.load_schema = original


def assert_clear(exc: BaseException, *names: str) -> None:
    """A ValueError subclass (not a library internal) naming one of ``names``."""
    assert isinstance(exc, ValueError), f"{type(exc).__name__}: {exc}"
    assert not isinstance(exc, (json.JSONDecodeError, UnicodeDecodeError)), (
        f"library error leaked without context: {type(exc).__name__}: {exc}"
    )
    text = str(exc)
    assert any(n and n in text for n in names), f"message names none of {names}: {text!r}"


def _call(fn, *args):
    """``(result, None)`` or ``(None, exception)``; only ValueError subclasses are caught."""
    try:
        return fn(*args), None
    except ValueError as exc:
        return None, exc


# --------------------------------------------------------------------------- CSV mutations


@st.composite
def csv_mutations(draw, n_rows: int, n_cols: int):
    """A short list of edits of a CSV table (header row 0, data rows 1..n_rows)."""
    kinds = ["cell", "cell", "cell", "drop_col", "rename_col", "drop_row", "dup_row", "swap_rows",
             "short_row", "long_row", "header_only", "empty"]  # fmt: skip
    edits = []
    for _ in range(draw(st.integers(1, 3))):
        kind = draw(st.sampled_from(kinds))
        edits.append(
            (
                kind,
                draw(st.integers(1, n_rows)),
                draw(st.integers(0, n_cols - 1)),
                draw(st.sampled_from(BAD_CELLS) | st.text(max_size=5)),
                draw(st.integers(1, n_rows)),
            )
        )
    return edits


def mutate_table(rows: list[list[str]], edits) -> list[list[str]]:
    rows = [list(r) for r in rows]
    for kind, i, j, text, k in edits:
        if len(rows) < 2:
            break
        i = min(i, len(rows) - 1)
        k = min(k, len(rows) - 1)
        j = min(j, len(rows[0]) - 1)
        if kind == "cell":
            if j < len(rows[i]):
                rows[i][j] = text
        elif kind == "drop_col":
            rows = [r[:j] + r[j + 1 :] for r in rows]
        elif kind == "rename_col":
            rows[0][j] = text
        elif kind == "drop_row":
            del rows[i]
        elif kind == "dup_row":
            rows.insert(i, list(rows[i]))
        elif kind == "swap_rows":
            rows[i], rows[k] = rows[k], rows[i]
        elif kind == "short_row":
            rows[i] = rows[i][:j]
        elif kind == "long_row":
            rows[i] = rows[i] + [text]
        elif kind == "header_only":
            rows = rows[:1]
        elif kind == "empty":
            rows = []
    return rows


def to_csv(rows: list[list[str]]) -> str:
    buf = io.StringIO()
    csv.writer(buf, lineterminator="\n").writerows(rows)
    return buf.getvalue()


def column(rows: list[list[str]], name: str) -> np.ndarray:
    """The numbers of column ``name`` as the file states them (oracle; blank lines skipped)."""
    j = rows[0].index(name)
    return np.array([float(r[j]) for r in rows[1:] if r])


# --------------------------------------------------------------------------- mesh tables


def _ltca_rows(n: int = 16) -> list[list[str]]:
    phase = np.arange(n) / n
    k = 3.0e7 + 5e6 * np.cos(2 * np.pi * phase)
    lste = 60.0 + 2.0 * np.sin(2 * np.pi * phase)
    rows = [["mesh_phase", "lste_um", "e0_um", "k_secant_N_per_m", "k_tangent_N_per_m"]]
    for p, a, kk in zip(phase, lste, k, strict=True):
        rows.append([f"{p:.17g}", f"{a:.17g}", f"{a - 58:.17g}", f"{kk * 0.9:.17g}", f"{kk:.17g}"])
    return rows


def _fa_rows(n: int = 10, loads: int = 4) -> list[list[str]]:
    rows = [list(force_approach_file.COLUMNS)]
    for i in range(n):
        for j in range(loads):
            f = 2000.0 * j
            rows.append([f"{i / n:.17g}", f"{f:.17g}", f"{1.0 + i * 0.01 + f / 3e7 * 1e6:.17g}"])
    return rows


@SETTINGS
@given(edits=csv_mutations(16, 5))
def test_ltca_table_reader_valid_or_clear_error(tmp_path_factory, edits):
    from dynamics.meshtable import load_ltca

    rows = mutate_table(_ltca_rows(), edits)
    path = fresh_path(tmp_path_factory, "hostile", "ltca_150Nm.csv")
    path.write_text(to_csv(rows))
    table, err = _call(load_ltca, path)
    if err is not None:
        assert_clear(err, str(path))
        return
    # accepted: the numbers are the file's, finite, on a valid phase grid
    for name, got, scale in (
        ("mesh_phase", table.phase, 1.0),
        ("lste_um", table.lste_m, 1e6),
        ("e0_um", table.e0_m, 1e6),
        ("k_tangent_N_per_m", table.k_tangent_N_per_m, 1.0),
    ):
        np.testing.assert_allclose(got * scale, column(rows, name), rtol=1e-12)
        assert np.all(np.isfinite(got)), name
    assert np.all(np.diff(table.phase) > 0) and 0 <= table.phase[0] and table.phase[-1] < 1
    assert np.all(table.k_tangent_N_per_m > 0)


@SETTINGS
@given(edits=csv_mutations(40, 3))
def test_force_approach_reader_valid_or_clear_error(tmp_path_factory, edits):
    from dynamics.meshtable import load_force_approach

    rows = mutate_table(_fa_rows(), edits)
    path = fresh_path(tmp_path_factory, "hostile", "force_approach.csv")
    path.write_text(to_csv(rows))
    table, err = _call(load_force_approach, path)
    if err is not None:
        assert_clear(err, str(path))
        return
    # accepted: every (phase, force, approach) triple is one of the file's rows
    file_rows = {(round(float(r[0]), 12), float(r[1]), float(r[2])) for r in rows[1:] if r}
    got = set()
    for ph, f, a in zip(table.phase, table.force_N, table.approach_m, strict=True):
        assert np.all(np.isfinite(f)) and np.all(np.isfinite(a))
        assert f[0] == 0 and np.all(np.diff(f) > 0) and np.all(np.diff(a) > 0)
        got |= {(float(ph), float(x), float(y) * 1e6) for x, y in zip(f, a, strict=True)}
    assert {(p, f) for p, f, _ in got} <= {(p, f) for p, f, _ in file_rows}
    assert len(got) == len(file_rows)


@pytest.mark.parametrize("reader", ["load_ltca", "load_force_approach"])
@SETTINGS
@given(blob=st.binary(max_size=64))
def test_mesh_table_readers_on_binary_garbage(tmp_path_factory, reader, blob):
    from dynamics import meshtable

    path = fresh_path(tmp_path_factory, "hostile", "table.csv")
    path.write_bytes(blob)
    _, err = _call(getattr(meshtable, reader), path)
    assert err is not None
    assert_clear(err, str(path))


# --------------------------------------------------------------------------- gauge CSV


def _gauge_rows(n: int = 40) -> list[list[str]]:
    rows = [["time_s", "gauge_1", "gauge_2"]]
    for i in range(n):
        t = i * 1e-5
        rows.append([f"{t:.17g}", f"{300 * math.sin(i / 5):.6f}", f"{-20.0 + i:.6f}"])
    return rows


@SETTINGS
@given(edits=csv_mutations(40, 3))
def test_measured_gauge_csv_reader_valid_or_clear_error(tmp_path_factory, edits):
    from report.gauges import read_measured_csv

    rows = mutate_table(_gauge_rows(), edits)
    path = fresh_path(tmp_path_factory, "hostile", "gauges_speed.csv")
    path.write_text(to_csv(rows))
    rec, err = _call(read_measured_csv, path)
    if err is not None:
        assert_clear(err, str(path))
        return
    np.testing.assert_allclose(rec.time_s, column(rows, "time_s"), rtol=1e-12)
    for name, values in rec.gauges.items():
        assert name.strip() and name in rows[0], (
            f"accepted gauge column {name!r}; the file's header is {rows[0]!r}"
        )
        np.testing.assert_allclose(values, column(rows, name), rtol=1e-12)
        assert np.all(np.isfinite(values))
    assert abs(rec.sample_rate_Hz - 1e5) <= 1e3
    assert np.all(np.diff(rec.time_s) > 0)


def test_measured_gauge_csv_header_with_an_empty_column_name(tmp_path):
    """A trailing comma in the header (spreadsheet export) must not become a gauge named ''."""
    from report.gauges import read_measured_csv

    path = tmp_path / "gauges_speed.csv"
    rows = [f"{i * 1e-5:.8f},{i},{2 * i}" for i in range(20)]
    path.write_text("time_s,gauge_1,\n" + "\n".join(rows) + "\n")
    rec, err = _call(read_measured_csv, path)
    assert err is not None, f"accepted gauge columns {list(rec.gauges)}"
    assert_clear(err, str(path))


@SETTINGS
@given(blob=st.binary(max_size=64))
def test_measured_gauge_csv_reader_on_binary_garbage(tmp_path_factory, blob):
    from report.gauges import read_measured_csv

    path = fresh_path(tmp_path_factory, "hostile", "gauges.csv")
    path.write_bytes(blob)
    _, err = _call(read_measured_csv, path)
    assert err is not None
    assert_clear(err, str(path))


# --------------------------------------------------------------------------- rig YAML


def _rig_data() -> dict:
    return yaml.safe_load((ROOT / "data" / "rig_table4.yaml").read_text())


@st.composite
def rig_edits(draw):
    data = _rig_data()
    edits = []
    for _ in range(draw(st.integers(1, 3))):
        group = draw(st.sampled_from(["elements", "connections", "top"]))
        if group == "top":
            key = draw(st.sampled_from(["elements", "connections", "extra"]))
            edits.append(("top", key, None, draw(st.sampled_from(["set", "delete"])),
                          draw(hostile_value)))  # fmt: skip
            continue
        i = draw(st.integers(0, len(data[group]) - 1))
        keys = sorted(data[group][i]) + ["role", "bogus"]
        key = draw(st.sampled_from(keys))
        action = draw(st.sampled_from(["set", "set", "set", "delete", "drop_item", "dup_item"]))
        edits.append((group, key, i, action, draw(hostile_value)))
    return edits


def _apply_rig_edits(data: dict, edits) -> dict:
    data = copy.deepcopy(data)
    for group, key, i, action, value in edits:
        if group == "top":
            if action == "set":
                data[key] = value
            else:
                data.pop(key, None)
            continue
        items = data.get(group)
        if not isinstance(items, list) or not items:
            continue
        i = min(i, len(items) - 1)
        if action == "drop_item":
            del items[i]
        elif action == "dup_item":
            items.insert(i, copy.deepcopy(items[i]))
        elif not isinstance(items[i], dict):
            continue
        elif action == "set":
            items[i][key] = value
        else:
            items[i].pop(key, None)
    return data


@SETTINGS
@given(edits=rig_edits())
def test_rig_loader_valid_or_clear_error(tmp_path_factory, edits):
    _check_rig_file(tmp_path_factory, edits)


@pytest.mark.parametrize(
    "edits",
    [
        [("connections", "stiffness", 2, "set", 1e308)],  # MN/m -> N/m overflows to inf
        [("elements", "inertia", 10, "set", 1e-320)],  # v^2 / J overflows: m_eq = 0
        [("connections", "kind", 0, "set", [])],  # unhashable kind
        [("connections", "kind", 0, "set", {"a": 1})],
    ],
    ids=["stiffness_1e308", "inertia_1e-320", "kind_list", "kind_dict"],
)
def test_rig_loader_pinned_hostile_cases(tmp_path_factory, edits):
    _check_rig_file(tmp_path_factory, edits)


def _check_rig_file(tmp_path_factory, edits) -> None:
    from dynamics.rig import assemble, equivalent_mass, load_rig

    data = _apply_rig_edits(_rig_data(), edits)
    path = fresh_path(tmp_path_factory, "hostile", "rig.yaml")
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    rig, err = _call(load_rig, path)
    if err is not None:
        assert_clear(err, str(path), "element", "connection")
        return
    # accepted: the SI values are the file's values converted, all finite
    for raw, el in zip(data["elements"], rig.elements, strict=True):
        assert el.id == raw["id"]
        assert el.inertia_kg_m2 == raw["inertia"] and math.isfinite(el.inertia_kg_m2)
        if raw.get("base_radius_mm") is not None:
            assert el.base_radius_m == pytest.approx(raw["base_radius_mm"] * 1e-3, rel=1e-15)
            assert math.isfinite(el.base_radius_m) and el.base_radius_m > 0
    for raw, c in zip(data["connections"], rig.connections, strict=True):
        assert c.stiffness == pytest.approx(raw["stiffness"] * 1e6, rel=1e-15)
        assert math.isfinite(c.stiffness) and c.stiffness > 0, c.label
    for c in rig.connections:  # the damper of every connection rests on m_eq
        m_eq = equivalent_mass(rig, c)
        assert math.isfinite(m_eq) and m_eq > 0, f"{c.label}: m_eq = {m_eq}"
    m, merr = _call(assemble, rig)
    if merr is not None:
        assert_clear(merr, "stiffness", "element", "connection")
        return
    for name in ("M", "K", "C"):
        assert np.all(np.isfinite(getattr(m, name))), f"{name} not finite for {edits}"


@SETTINGS
@given(text=st.text(max_size=80))
def test_rig_loader_on_random_text(tmp_path_factory, text):
    from dynamics.rig import load_rig

    path = fresh_path(tmp_path_factory, "hostile", "rig.yaml")
    path.write_text(text)
    _, err = _call(load_rig, path)
    assert err is not None
    assert_clear(err, str(path))


@SETTINGS
@given(blob=st.binary(min_size=1, max_size=64))
def test_rig_loader_on_binary_garbage(tmp_path_factory, blob):
    from dynamics.rig import load_rig

    path = fresh_path(tmp_path_factory, "hostile", "rig.yaml")
    path.write_bytes(blob)
    _, err = _call(load_rig, path)
    assert err is not None
    assert_clear(err, str(path))


# --------------------------------------------------------------------------- pair.json


@pytest.fixture(scope="module")
def pair_json() -> dict:
    from geometry.gear import build_pair, pair_summary

    params = cfg.section_defaults("geometry")
    params = {k: v for k, v in params.items() if k != "figure"}
    return json.loads(json.dumps(pair_summary(build_pair(params))))


def _geometry_leaves(node, path=()):
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _geometry_leaves(v, (*path, k))
    else:
        yield path


def _check_pair_file(tmp_path_factory, pair_json, kind, leaf, value, text) -> None:
    from geometry import pair_from_json

    doc = copy.deepcopy(pair_json)
    if kind == "param":
        node = doc["params"]
        for k in leaf[:-1]:
            node = node[k]
        node[leaf[-1]] = value
        body = json.dumps(doc)
    elif kind == "no_params":
        del doc["params"]
        body = json.dumps(doc)
    elif kind == "params_type":
        doc["params"] = value
        body = json.dumps(doc)
    elif kind == "top":
        body = json.dumps(value)
    else:
        body = text
    path = fresh_path(tmp_path_factory, "hostile", "pair.json")
    path.write_text(body)
    try:
        pair = pair_from_json(path)
    except ValueError as exc:
        assert_clear(exc, str(path), "geometry.", "config key geometry", "params")
        return
    except Exception as exc:  # noqa: BLE001 - the property is about which exceptions leak
        pytest.fail(f"{kind} {leaf}={value!r} {text!r}: {type(exc).__name__} leaked: {exc}")
    # accepted: the pair is the file's pair
    p = json.loads(body)["params"]
    assert pair.a.teeth == p["gear_a"]["teeth"] and pair.b.teeth == p["gear_b"]["teeth"]
    assert pair.a.module_m == pytest.approx(p["module_mm"] * 1e-3)
    assert pair.a.relief.v_max_m == pytest.approx(p["gear_a"]["relief"]["v_max_um"] * 1e-6)
    assert math.isfinite(pair.transverse_contact_ratio) and pair.transverse_contact_ratio >= 1


@settings(SETTINGS, max_examples=40)
@given(data=st.data())
def test_pair_json_params_mutations_valid_or_clear_error(tmp_path_factory, pair_json, data):
    """One hostile value at one key of ``params``: the pair of the file, or the key named."""
    leaf = data.draw(st.sampled_from(list(_geometry_leaves(pair_json["params"]))))
    _check_pair_file(tmp_path_factory, pair_json, "param", leaf, data.draw(hostile_value), "")


@SETTINGS
@given(
    kind=st.sampled_from(["no_params", "params_type", "top", "text"]),
    value=hostile_value,
    text=st.text(max_size=40),
)
def test_pair_json_corrupt_file_clear_error(tmp_path_factory, pair_json, kind, value, text):
    """No ``params``, ``params`` not a mapping, top level not an object, not JSON at all."""
    _check_pair_file(tmp_path_factory, pair_json, kind, None, value, text)


@SETTINGS
@given(blob=st.binary(min_size=1, max_size=64))
def test_pair_json_loader_on_binary_garbage(tmp_path_factory, blob):
    from geometry import pair_from_json

    path = fresh_path(tmp_path_factory, "hostile", "pair.json")
    path.write_bytes(blob)
    try:
        pair_from_json(path)
    except ValueError as exc:
        assert_clear(exc, str(path))
    except Exception as exc:  # noqa: BLE001
        pytest.fail(f"{type(exc).__name__} leaked: {exc}")
    else:
        pytest.fail("binary garbage accepted as pair.json")


# --------------------------------------------------------------------------- check_config


def _leaves(schema, path=()):
    if schema.get("type") == "object" and "properties" in schema:
        for name, sub in schema["properties"].items():
            yield from _leaves(sub, (*path, name))
    else:
        yield path, schema


def _in_range(sub: dict):
    """A strategy of values the schema of one leaf allows (so the stage check decides)."""
    types = sub.get("type")
    types = types if isinstance(types, list) else [types]
    options = []
    if "enum" in sub:
        options.append(st.sampled_from(sub["enum"]))
    elif "number" in types or "integer" in types:
        lo = sub.get("minimum", sub.get("exclusiveMinimum", -1e6))
        hi = sub.get("maximum", sub.get("exclusiveMaximum", 1e6))
        if "integer" in types:
            lo_i = math.ceil(lo) + (1 if "exclusiveMinimum" in sub and lo == math.ceil(lo) else 0)
            hi_i = math.floor(hi) - (1 if "exclusiveMaximum" in sub and hi == math.floor(hi) else 0)
            options.append(st.integers(lo_i, hi_i))
        else:
            options.append(
                st.floats(
                    lo,
                    hi,
                    exclude_min="exclusiveMinimum" in sub,
                    exclude_max="exclusiveMaximum" in sub,
                    allow_nan=False,
                    allow_subnormal=False,  # subnormals: test_fem_check_config_subnormal_mesh_size
                )  # fmt: skip
                | st.sampled_from([lo, hi]).filter(
                    lambda v, s=sub: (
                        not (v == s.get("exclusiveMinimum") or v == s.get("exclusiveMaximum"))
                    )
                )  # fmt: skip
            )
    elif "boolean" in types:
        options.append(st.booleans())
    if "null" in types:
        options.append(st.none())
    if not options:
        options.append(st.just(copy.deepcopy(sub.get("default"))))
    return st.one_of(options)


def _section_leaves(section: str):
    schema = cfg.load_schema()["properties"][section]
    return [(p, s) for p, s in _leaves(schema) if p and s.get("type") != "array"]


@st.composite
def section_values(draw, section: str):
    leaves = _section_leaves(section)
    chosen = draw(st.lists(st.sampled_from(range(len(leaves))), min_size=1, max_size=4,
                           unique=True))  # fmt: skip
    out = {}
    for i in chosen:
        path, sub = leaves[i]
        out[path] = draw(_in_range(sub))
    return out


def _nest(values: dict) -> dict:
    out: dict = {}
    for path, v in values.items():
        node = out
        for k in path[:-1]:
            node = node.setdefault(k, {})
        node[path[-1]] = v
    return out


def _validate_or_clear(section: str, values: dict):
    """Schema first (values are in range), then the section's own check_config."""
    import importlib

    checks = importlib.import_module(f"{section}.checks")
    try:
        data = cfg.validate({section: _nest(values)}, run_stage_checks=False)
        checks.check_config(data[section])
        return data[section]
    except cfg.ConfigError as exc:
        assert f"{section}." in str(exc) or "config section" in str(exc), str(exc)
        return None
    except Exception as exc:  # noqa: BLE001
        pytest.fail(f"{section} {values}: {type(exc).__name__} leaked from check_config: {exc}")


@settings(SETTINGS, max_examples=40)
@given(values=section_values("geometry"))
def test_geometry_check_config_valid_or_clear_error(values):
    from geometry.gear import build_pair, pair_summary, strip_figure

    section = _validate_or_clear("geometry", values)
    if section is None:
        return
    # accepted by the checks: the pair builds, with sane finite numbers
    pair = build_pair(strip_figure(section))
    summary = pair_summary(pair)
    for key in ("center_distance_mm", "base_pitch_mm", "transverse_contact_ratio", "backlash_mm"):
        assert math.isfinite(summary[key]), (key, values)
    assert pair.transverse_contact_ratio >= 1
    assert summary["backlash_mm"] >= -1e-9, values


@SETTINGS
@given(values=section_values("fem"))
def test_fem_check_config_valid_or_clear_error(values):
    _check_fem(values)


@pytest.mark.parametrize("h", [5e-324, 1e-310])
def test_fem_check_config_subnormal_mesh_size(h):
    """A mesh size that is > 0 in mm but underflows to 0 (or a denormal) in metres."""
    _check_fem({("mesh", "h_contact_mm"): h}, min_h_m=1e-300)  # a normal float in metres


def _check_fem(values, min_h_m: float = 0.0) -> None:
    from fem.gears import FemSettings

    section = _validate_or_clear("fem", values)
    if section is None:
        return
    s = FemSettings.from_config(section)
    assert min_h_m < s.h_contact_m <= s.h_coarse_m, f"{values} gives {s}"
    assert section["position_chunks"] <= section["positions_per_period"]


@SETTINGS
@given(values=section_values("dynamics"))
def test_dynamics_check_config_valid_or_clear_error(values):
    section = _validate_or_clear("dynamics", values)
    if section is None:
        return
    sv = section["survey"]
    assert sv["mesh_frequency_start_Hz"] != sv["mesh_frequency_end_Hz"]
    assert sv["ramp_duration_s"] > 0 and section["steady"]["record_s"] > 0


# --------------------------------------------------------------------------- other readers


@st.composite
def pair_doc_edits(draw):
    """A hostile value at one of the keys the dynamics/report stages read from pair.json."""
    where = draw(st.sampled_from(["gears.a.teeth", "backlash_mm", "gears", "gears.a", "top"]))
    return where, draw(hostile_value | st.sampled_from([56.7, -56, 0, "56", True]))


def _pair_doc(pair_json, where, value) -> str:
    doc = copy.deepcopy(pair_json)
    if where == "top":
        return json.dumps(value)
    node = doc
    parts = where.split(".")
    for k in parts[:-1]:
        node = node[k]
    node[parts[-1]] = value
    return json.dumps(doc)


@SETTINGS
@given(edit=pair_doc_edits())
def test_dynamics_pair_json_reader_valid_or_clear_error(tmp_path_factory, pair_json, edit):
    """dynamics.setup.read_geometry: (teeth of gear a, backlash in m) as the file states them."""
    from dynamics.setup import read_geometry

    where, value = edit
    path = fresh_path(tmp_path_factory, "hostile", "pair.json")
    path.write_text(_pair_doc(pair_json, where, value))
    try:
        teeth, backlash_m = read_geometry(path)
    except ValueError as exc:
        assert_clear(exc, str(path))
        return
    except Exception as exc:  # noqa: BLE001
        pytest.fail(f"{where} = {value!r}: {type(exc).__name__} leaked: {exc}")
    doc = json.loads(path.read_text())
    assert isinstance(doc["gears"]["a"]["teeth"], int) and not isinstance(
        doc["gears"]["a"]["teeth"], bool
    ), f"{where} = {value!r} accepted as {teeth} teeth"
    assert teeth == doc["gears"]["a"]["teeth"] and teeth > 0
    assert math.isfinite(backlash_m) and backlash_m >= 0, f"{where} = {value!r}: {backlash_m}"
    assert backlash_m == pytest.approx(doc["backlash_mm"] * 1e-3)


@SETTINGS
@given(edit=pair_doc_edits())
def test_report_pair_json_reader_valid_or_clear_error(tmp_path_factory, pair_json, edit):
    """formats.pair.teeth_a: the tooth count as the file states it, or a clear error."""
    from formats.pair import teeth_a as teeth_from_pair

    where, value = edit
    path = fresh_path(tmp_path_factory, "hostile", "pair.json")
    path.write_text(_pair_doc(pair_json, where, value))
    try:
        teeth = teeth_from_pair(path)
    except ValueError as exc:
        assert_clear(exc, str(path))
        return
    except Exception as exc:  # noqa: BLE001
        pytest.fail(f"{where} = {value!r}: {type(exc).__name__} leaked: {exc}")
    raw = json.loads(path.read_text())["gears"]["a"]["teeth"]
    assert isinstance(raw, int) and not isinstance(raw, bool) and teeth == raw > 0, (
        f"{where} = {value!r} accepted as {teeth} teeth"
    )


def _kv_rows(n: int = 12) -> list[list[str]]:
    rows = [list(kv_file.COLUMNS)]
    for i in range(n):
        rows.append([f"{1400 + 700 * i:g}", f"{1 + 0.05 * i:.6g}", "0", "0"])
    return rows


@SETTINGS
@given(edits=csv_mutations(12, 4))
def test_kv_table_reader_valid_or_clear_error(tmp_path_factory, edits):
    """report.io.read_kv (kv_{case}.csv): finite numbers equal to the file's, or a clear error."""
    from formats.kv import read as read_kv

    rows = mutate_table(_kv_rows(), edits)
    path = fresh_path(tmp_path_factory, "hostile", "kv_linear.csv")
    path.write_text(to_csv(rows))
    try:
        table = read_kv(path)
    except ValueError as exc:
        assert_clear(exc, str(path))
        return
    except Exception as exc:  # noqa: BLE001
        pytest.fail(f"{edits}: {type(exc).__name__} leaked: {exc}")
    for name in _kv_rows()[0]:
        values = np.asarray(table[name])
        assert values.dtype.kind == "f", f"{name}: {values!r} (edits {edits})"
        assert np.all(np.isfinite(values)), f"{name}: {values!r} (edits {edits})"
        np.testing.assert_allclose(values, column(rows, name), rtol=1e-12)
