"""Rig loader limits, element roles, the default loop reference and the damping override.

Each assertion is a rule written in the loader's documentation (the plausible-range
bounds are inclusive, an element keeps its role, the loop reference without a motor
is the first element, ``with_damping`` touches only the chosen class), checked
against hand values (gear ratio of a two-gear pair).
"""

from __future__ import annotations

import copy
from pathlib import Path

import pytest

from dynamics.rig import RigError, load_rig, loop_ratios, rig_from_dict, with_damping

RIG_FILE = Path(__file__).resolve().parents[1] / "data" / "rig_table4.yaml"


def _pair(inertia: float = 0.01) -> dict:
    return {
        "elements": [
            {"id": 1, "inertia": inertia, "kind": "gear", "base_radius_mm": 50.0},
            {"id": 2, "inertia": 0.04, "kind": "gear", "base_radius_mm": 100.0},
        ],
        "connections": [
            {"between": [1, 2], "kind": "mesh", "stiffness": 200.0, "role": "test"},
        ],
    }


@pytest.mark.parametrize("inertia", [1e-12, 1e12])
def test_magnitude_bounds_are_inclusive(inertia):
    assert rig_from_dict(_pair(inertia)).elements[0].inertia_kg_m2 == inertia


@pytest.mark.parametrize("inertia", [1e-13, 1e13])
def test_inertia_outside_the_plausible_range_is_rejected(inertia):
    with pytest.raises(RigError, match=r"element 1: inertia \(kg m\^2\) = .* plausible range"):
        rig_from_dict(_pair(inertia))


@pytest.mark.parametrize("radius_mm", [1e-12, 1.0, 1e12])
def test_base_radius_bounds(radius_mm):
    raw = _pair()
    raw["elements"][0]["base_radius_mm"] = radius_mm
    assert rig_from_dict(raw).elements[0].base_radius_m == pytest.approx(radius_mm * 1e-3)


@pytest.mark.parametrize("radius_mm", [0.0, 1e13])
def test_base_radius_outside_the_range_is_rejected(radius_mm):
    raw = _pair()
    raw["elements"][0]["base_radius_mm"] = radius_mm
    with pytest.raises(RigError, match=r"element 1: base_radius_mm"):
        rig_from_dict(raw)


@pytest.mark.parametrize(("kind", "unit"), [("shaft", "MN m/rad"), ("mesh", "MN/m")])
def test_missing_stiffness_names_its_unit(kind, unit):
    raw = _pair()
    raw["connections"][0]["kind"] = kind
    del raw["connections"][0]["stiffness"]
    with pytest.raises(RigError, match=rf"missing 'stiffness' \({unit}\)$"):
        rig_from_dict(raw)


def test_yaml_error_names_line_and_column(tmp_path):
    bad = tmp_path / "bad.yaml"
    second = "  - {id: 1, inertia: [0.3}"  # the flow sequence is closed by '}'
    bad.write_text(f"elements:\n{second}\n")
    column = second.index("}") + 1  # counted from 1, as editors show it
    with pytest.raises(RigError, match=rf"bad.yaml, line 2, column {column}: not valid YAML"):
        load_rig(bad)


def test_elements_keep_their_role():
    rig = load_rig(RIG_FILE)
    roles = {e.id: e.role for e in rig.elements}
    assert roles[11] == roles[12] == "test"
    assert all(r is None for i, r in roles.items() if i not in (11, 12))


def test_loop_reference_without_a_motor_is_the_first_element():
    # external mesh r1 = 50 mm, r2 = 100 mm: theta_2 = -(r1 / r2) theta_1
    theta = loop_ratios(rig_from_dict(_pair()))
    assert theta.tolist() == pytest.approx([1.0, -0.5], rel=1e-12)
    reversed_pair = copy.deepcopy(_pair())
    reversed_pair["elements"].reverse()
    assert loop_ratios(rig_from_dict(reversed_pair)).tolist() == pytest.approx([1.0, -2.0])


def test_with_damping_meshes_and_shafts_are_separate_classes():
    rig = load_rig(RIG_FILE)
    test = rig.test_mesh_index
    meshes = with_damping(rig, meshes=0.2)
    shafts = with_damping(rig, shafts=0.3)
    for i, (c, cm, cs) in enumerate(
        zip(rig.connections, meshes.connections, shafts.connections, strict=True)
    ):
        if i == test:
            assert cm.damping_ratio == cs.damping_ratio == c.damping_ratio
        elif c.kind == "mesh":
            assert (cm.damping_ratio, cs.damping_ratio) == (0.2, c.damping_ratio)
        else:
            assert (cm.damping_ratio, cs.damping_ratio) == (c.damping_ratio, 0.3)


@pytest.mark.parametrize(("mismatch", "closes"), [(1e-9, True), (4e-9, False)])
def test_loop_closure_tolerance_is_relative(mismatch, closes):
    """Gear 17's radius off by ``mismatch``: the loop's ratios miss by ``mismatch / 2``.

    Against the default ``rtol = 1e-9`` of the deformation over its scale
    ``sum |v_i theta_i|`` (two equal terms around the loop, hence the half).
    """
    import yaml

    raw = yaml.safe_load(RIG_FILE.read_text())
    for e in raw["elements"]:
        if e["id"] == 17:
            e["base_radius_mm"] *= 1.0 + mismatch
    rig = rig_from_dict(raw)
    if closes:
        assert loop_ratios(rig)[rig.index(3)] == pytest.approx(1.0)
    else:
        with pytest.raises(RigError, match="does not close"):
            loop_ratios(rig)
