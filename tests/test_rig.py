"""Rig file loader, matrix assembly, damping rule and loop kinematics (dynamics/rig.py)."""

from __future__ import annotations

import copy
import math
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from dynamics.rig import (
    RigError,
    assemble,
    connection_damping,
    coupling_vector,
    load_rig,
    loop_ratios,
    rig_from_dict,
)
from tests.conftest import RIG_FILE

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def raw() -> dict:
    return yaml.safe_load(RIG_FILE.read_text())


@pytest.fixture(scope="module")
def rig():
    return load_rig(RIG_FILE)


def mesh_pair(zeta: float = 0.0) -> dict:
    """Two gears on one test mesh (a minimal valid rig)."""
    return {
        "elements": [
            {"id": 1, "inertia": 0.01, "kind": "gear", "base_radius_mm": 50.0},
            {"id": 2, "inertia": 0.04, "kind": "gear", "base_radius_mm": 100.0},
        ],
        "connections": [
            {
                "between": [1, 2],
                "kind": "mesh",
                "stiffness": 200.0,
                "damping_ratio": zeta,
                "role": "test",
            },
        ],
    }


def shaft_and_mesh(zeta_shaft: float = 0.0) -> dict:
    """Motor -- shaft -- gear A == test mesh == gear B (three inertias)."""
    return {
        "elements": [
            {"id": 1, "inertia": 0.2, "kind": "motor"},
            {"id": 2, "inertia": 0.05, "kind": "gear", "base_radius_mm": 60.0},
            {"id": 3, "inertia": 0.05, "kind": "gear", "base_radius_mm": 60.0},
        ],
        "connections": [
            {"between": [1, 2], "kind": "shaft", "stiffness": 0.3, "damping_ratio": zeta_shaft},
            {
                "between": [2, 3],
                "kind": "mesh",
                "stiffness": 50.0,
                "damping_ratio": 0.0,
                "role": "test",
            },
        ],
    }


def omega_hz(K: np.ndarray, M: np.ndarray) -> np.ndarray:
    lam = scipy.linalg.eigh(K, M, eigvals_only=True)
    return np.sqrt(np.clip(lam, 0.0, None)) / (2 * math.pi)


# --------------------------------------------------------------------------- loading


def test_table4_loads_in_si(rig):
    assert rig.n_dof == 17
    assert len(rig.connections) == 17
    assert rig.ids == tuple(range(1, 18))
    assert rig.index(11) == 10
    assert rig.element(11).base_radius_m == pytest.approx(0.0645)
    assert rig.element(3).base_radius_m == pytest.approx(0.172)
    shaft = rig.connections[0]
    assert (shaft.a, shaft.b, shaft.kind) == (1, 2, "shaft")
    assert shaft.stiffness == pytest.approx(0.0286e6)  # MN m/rad -> N m/rad
    test = rig.test_mesh
    assert (test.a, test.b, test.kind, test.role) == (11, 12, "mesh", "test")
    assert test.stiffness == pytest.approx(30.8e6)  # MN/m -> N/m
    assert rig.connections[rig.test_mesh_index] is test
    assert test.damping_ratio == pytest.approx(0.05)


def test_coupling_vectors(rig):
    v = coupling_vector(rig, rig.connections[0])
    assert v[0] == 1.0 and v[1] == -1.0 and np.count_nonzero(v) == 2
    v = coupling_vector(rig, rig.test_mesh)
    assert v[rig.index(11)] == pytest.approx(0.0645)
    assert v[rig.index(12)] == pytest.approx(0.0645)
    assert np.count_nonzero(v) == 2


def _broken(raw: dict, edit) -> dict:
    data = copy.deepcopy(raw)
    edit(data)
    return data


def _set_conn(i, **kw):
    def edit(d):
        d["connections"][i].update(kw)

    return edit


def _set_elem(i, **kw):
    def edit(d):
        d["elements"][i].update(kw)

    return edit


def _drop_role(d):
    d["connections"][10].pop("role")


def _two_tests(d):
    d["connections"][2]["role"] = "test"


def _isolate_17(d):
    # Remove both connections of element 17 (16-17 and 17-3).
    d["connections"] = [c for c in d["connections"] if 17 not in c["between"]]


def _island(d):
    # 18 and 19 connected to each other only: a separate sub-assembly.
    d["elements"] += [{"id": 18, "inertia": 0.01}, {"id": 19, "inertia": 0.01}]
    d["connections"].append(
        {"between": [18, 19], "kind": "shaft", "stiffness": 1.0, "damping_ratio": 0.0}
    )


def _duplicate(d):
    d["elements"].append({"id": 5, "inertia": 0.1, "kind": "joint"})


def _test_on_shaft(d):
    d["connections"][10]["role"] = None
    d["connections"][0]["role"] = "test"


@pytest.mark.parametrize(
    ("edit", "match"),
    [
        (_set_conn(3, between=[4, 99]), r"unknown element id 99"),
        (_set_elem(4, inertia=0.0), r"element 5: inertia must be > 0"),
        (_set_elem(4, inertia=-1.0), r"element 5: inertia must be > 0"),
        (_set_conn(0, stiffness=0.0), r"shaft 1-2\): stiffness must be > 0"),
        (_set_conn(2, stiffness=-5.0), r"mesh 3-4\): stiffness must be > 0"),
        (_set_conn(5, kind="mesh"), r"mesh 6-7\).*base_radius_mm.*element\(s\) \[7\]"),
        (_isolate_17, r"element\(s\) \[17\] are not connected"),
        (_island, r"element\(s\) \[18, 19\] are disconnected"),
        (_duplicate, r"duplicate element id 5"),
        (_drop_role, r"exactly one .*test.*found 0"),
        (_two_tests, r"exactly one .*found 2: mesh 3-4, mesh 11-12"),
        (_set_conn(4, damping_ratio=-0.01), r"mesh 5-6\): damping_ratio must be >= 0"),
        (_test_on_shaft, r"test connection shaft 1-2 must be a gear mesh"),
        (_set_conn(1, kind="belt"), r"kind must be one of"),
        (_set_elem(0, mass=3.0), r"elements\[0\]: unknown key"),
        (_set_conn(0, stiffness="stiff"), r"stiffness must be a number"),
        (_set_elem(2, base_radius_mm=-172), r"element 3: base_radius_mm must be > 0"),
    ],
)
def test_loader_rejects(raw, edit, match):
    with pytest.raises(RigError, match=match):
        rig_from_dict(_broken(raw, edit))


def test_loader_file_errors(tmp_path):
    with pytest.raises(RigError, match="rig file not found"):
        load_rig(tmp_path / "nope.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("elements: [1, 2\n")
    with pytest.raises(RigError, match="not valid YAML"):
        load_rig(bad)
    with pytest.raises(RigError, match="'connections' must be a non-empty list"):
        rig_from_dict({"elements": [{"id": 1, "inertia": 1.0}]})


# --------------------------------------------------------------------------- assembly


def _assert_sym_psd(A: np.ndarray) -> None:
    assert np.allclose(A, A.T, rtol=0, atol=1e-12 * np.abs(A).max())
    ev = np.linalg.eigvalsh(A)
    assert ev.min() >= -1e-9 * ev.max()


def test_matrices_symmetric_psd_and_split(rig):
    m = assemble(rig)
    for A in (m.K, m.C, m.K_rest, m.C_rest):
        _assert_sym_psd(A)
    assert np.allclose(np.diag(np.diag(m.M)), m.M) and np.all(np.diag(m.M) > 0)
    assert m.k_test == pytest.approx(30.8e6)
    assert np.allclose(m.K, m.K_rest + m.k_test * np.outer(m.v_test, m.v_test))
    assert np.allclose(m.C, m.C_rest + m.c_test * np.outer(m.v_test, m.v_test))
    # One rigid-body mode: K and C have a one-dimensional null space.
    ev = np.linalg.eigvalsh(m.K)
    assert np.sum(ev < 1e-9 * ev.max()) == 1
    m2 = assemble(rig, 20e6)
    assert m2.k_test == 20e6
    assert np.allclose(m2.K_rest, m.K_rest)
    assert m2.c_test == pytest.approx(m.c_test * math.sqrt(20 / 30.8))


def test_test_mesh_damper_value(rig):
    # m_eq of the test mesh: 1 / (r11^2/J11 + r12^2/J12) = J / (2 r^2)
    m_eq = 0.0063 / (2 * 0.0645**2)
    expected = 2 * 0.05 * math.sqrt(30.8e6 * m_eq)
    assert connection_damping(rig, rig.test_mesh) == pytest.approx(expected, rel=1e-12)
    assert assemble(rig).c_test == pytest.approx(expected, rel=1e-12)


def test_loop_ratios_follow_gear_ratios(rig):
    theta = loop_ratios(rig)
    ratio = 172.0 / 56.0
    expected = {
        1: 1,
        2: 1,
        3: 1,
        4: -1,
        5: -1,
        6: ratio,
        10: ratio,
        11: ratio,
        12: -ratio,
        16: -ratio,
        17: -ratio,
    }
    for eid, val in expected.items():
        assert theta[rig.index(eid)] == pytest.approx(val, rel=1e-12), eid
    m = assemble(rig)
    assert np.abs(m.K @ theta).max() < 1e-9 * np.abs(m.K).max()
    assert np.abs(m.C @ theta).max() < 1e-9 * np.abs(m.C).max()


def test_loop_that_does_not_close_is_rejected(raw):
    data = copy.deepcopy(raw)
    data["elements"][16]["base_radius_mm"] = 57.0  # gear 17: 172/57 != 172/56
    with pytest.raises(RigError, match="does not close"):
        loop_ratios(rig_from_dict(data))


# --------------------------------------------------------------------------- hand-computed


def test_two_gear_mesh_frequency():
    r1, r2, j1, j2, k = 0.05, 0.10, 0.01, 0.04, 200e6
    m = assemble(rig_from_dict(mesh_pair()))
    f = omega_hz(m.K, m.M)
    assert f[0] < 1e-6
    assert f[1] == pytest.approx(
        math.sqrt(k * (r1**2 / j1 + r2**2 / j2)) / (2 * math.pi), rel=1e-10
    )


def test_two_inertia_shaft_frequency():
    # With the test mesh made negligibly soft, the shaft 1-2 with J1 = 0.2 and
    # J_2 + J_3 (r_2 = r_3: gear 3 just follows gear 2) is a two-inertia system.
    rig = rig_from_dict(shaft_and_mesh())
    m = assemble(rig, k_test_N_per_m=0.0)
    f = omega_hz(m.K, m.M)
    k = 0.3e6
    assert f[:2] == pytest.approx([0.0, 0.0], abs=1e-6)  # two rigid modes with the mesh cut
    assert f[2] == pytest.approx(math.sqrt(k * (1 / 0.2 + 1 / 0.05)) / (2 * math.pi), rel=1e-10)
    # Rigid-mesh limit: gears 2 and 3 (equal radii) turn as one inertia of 0.1 kg m^2.
    m = assemble(rig, k_test_N_per_m=1e16)
    f = omega_hz(m.K, m.M)
    assert f[1] == pytest.approx(math.sqrt(k * (1 / 0.2 + 1 / 0.1)) / (2 * math.pi), rel=1e-4)


def _state_space_damping(K: np.ndarray, C: np.ndarray, M: np.ndarray) -> np.ndarray:
    """Damping ratios -Re(s)/|s| of the oscillating eigenvalues of x' = A x."""
    n = M.shape[0]
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ C]])
    s = np.linalg.eigvals(A)
    s = s[s.imag > 1e-6 * np.abs(s).max()]
    return -s.real / np.abs(s)


@pytest.mark.parametrize("zeta", [0.001, 0.05, 0.3])
def test_damping_rule_mesh(zeta):
    m = assemble(rig_from_dict(mesh_pair(zeta)))
    ratios = _state_space_damping(m.K, m.C, m.M)
    assert ratios == pytest.approx([zeta], rel=1e-9)


@pytest.mark.parametrize("zeta", [0.001, 0.05])
def test_damping_rule_shaft(zeta):
    m = assemble(rig_from_dict(shaft_and_mesh(zeta)), k_test_N_per_m=0.0)
    ratios = _state_space_damping(m.K, m.C, m.M)
    assert ratios == pytest.approx([zeta], rel=1e-9)


def test_with_damping_replaces_only_the_chosen_ratios(rig):
    from dynamics.rig import with_damping

    low = with_damping(rig, test_mesh=0.01)
    assert low.test_mesh.damping_ratio == 0.01
    assert [c.damping_ratio for i, c in enumerate(low.connections) if i != low.test_mesh_index] == [
        c.damping_ratio for i, c in enumerate(rig.connections) if i != rig.test_mesh_index
    ]
    assert assemble(low).c_test == pytest.approx(assemble(rig).c_test * 0.01 / 0.05)
    both = with_damping(rig, meshes=0.0, shafts=0.0)
    m = assemble(both)
    assert np.allclose(m.C_rest, 0.0)
    assert m.c_test == pytest.approx(assemble(rig).c_test)
    with pytest.raises(RigError, match="shafts must be finite and >= 0"):
        with_damping(rig, shafts=-0.1)


@st.composite
def chain_rigs(draw):
    """Random open chains of 2-8 elements: shafts and external meshes, one test mesh."""
    n = draw(st.integers(2, 8))
    # Ranges kept within ~1e10 of eigenvalue spread, so "zero" is unambiguous.
    inertia = st.floats(1e-2, 1.0)
    kinds = draw(st.lists(st.sampled_from(["shaft", "mesh"]), min_size=n - 1, max_size=n - 1))
    kinds[draw(st.integers(0, n - 2))] = "mesh"
    test = draw(st.sampled_from([i for i, k in enumerate(kinds) if k == "mesh"]))
    elements = [
        {"id": i + 1, "inertia": draw(inertia), "kind": "gear",
         "base_radius_mm": draw(st.floats(20.0, 200.0))}
        for i in range(n)
    ]  # fmt: skip
    connections = []
    for i, kind in enumerate(kinds):
        conn = {"between": [i + 1, i + 2], "kind": kind,
                "stiffness": draw(st.floats(1.0, 1000.0)),
                "damping_ratio": draw(st.floats(0.0, 0.2))}  # fmt: skip
        if i == test:
            conn["role"] = "test"
        connections.append(conn)
    return rig_from_dict({"elements": elements, "connections": connections})


@settings(max_examples=40, deadline=None, derandomize=True)
@given(chain_rigs())
def test_random_chains_have_one_rigid_mode_in_the_null_space(rig):
    m = assemble(rig)
    theta = loop_ratios(rig)
    scale = np.abs(m.K).max() * np.abs(theta).max()
    assert np.abs(m.K @ theta).max() < 1e-9 * scale
    _assert_sym_psd(m.K)
    _assert_sym_psd(m.C)
    lam = scipy.linalg.eigh(m.K, m.M, eigvals_only=True)
    assert np.sum(lam < 1e-12 * lam.max()) == 1
