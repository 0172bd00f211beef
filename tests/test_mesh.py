"""Gear-sector mesher: sizes, named groups, exact flank nodes, area, input errors."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fem.mesh import MeshInputError, contact_teeth, mesh_sector
from geometry import flank_points, pair_from_params, sector_polygon, tip_corner_roll, tooth_rotation
from geometry.rack import rotate

H = 0.125e-3
GAUGES = [{"tooth": k, "tangent_angle_deg": 30.0, "length_m": 1e-3} for k in (-1, 0, 1)]


@pytest.fixture(scope="module")
def pair():
    return pair_from_params({})


@pytest.fixture(scope="module")
def meshes(pair):
    return {g: mesh_sector(pair, g, 5, 45e-3, H, 2e-3, gauges=GAUGES) for g in ("a", "b")}


def _facet_lengths(mesh, facets):
    d = mesh.p[:, mesh.facets[0, facets]] - mesh.p[:, mesh.facets[1, facets]]
    return np.linalg.norm(d, axis=0)


def test_groups_present_and_nonempty(meshes):
    for sm in meshes.values():
        names = {"bore", "sides"}
        for k in range(-2, 3):
            names |= {f"flank_left_{k}", f"flank_right_{k}", f"root_{k}", f"tip_{k}"}
        assert names <= set(sm.boundaries)
        for name, f in {**sm.boundaries, **sm.gauges}.items():
            assert f.size > 0, name
            # Every group is made of boundary facets of the skfem mesh.
            assert np.all(np.isin(f, sm.mesh.boundary_facets())), name
        assert set(sm.gauges) == {"gauge_0", "gauge_1", "gauge_2"}
        # The named groups cover the whole boundary exactly once.
        allf = np.concatenate([f for f in sm.boundaries.values()])
        assert allf.size == np.unique(allf).size
        assert np.array_equal(np.sort(allf), np.sort(sm.mesh.boundary_facets()))


def test_element_size_on_contact_flanks_and_gauges(pair, meshes):
    for g, sm in meshes.items():
        for k in contact_teeth(pair, g, 5):
            h = _facet_lengths(sm.mesh, sm.boundaries[f"flank_left_{k}"])
            assert 0.75 * H < h.mean() < 1.1 * H
            assert h.max() < 1.5 * H
        for f in sm.gauges.values():
            assert _facet_lengths(sm.mesh, f).max() < 1.5 * H
            assert _facet_lengths(sm.mesh, f).sum() == pytest.approx(1e-3, rel=0.01)
        assert sm.quality["min_angle_deg"] > 20
        assert sm.quality["n_elements"] == sm.mesh.t.shape[1]


def test_flank_nodes_on_analytic_profile(pair, meshes):
    for g, sm in meshes.items():
        gear = pair.gear(g)
        u = np.linspace(gear.form_roll_rad, tip_corner_roll(gear), 200001)
        for k in (-1, 0, 1):
            for side in ("left", "right"):
                curve = rotate(flank_points(gear, u, side), tooth_rotation(gear, k))
                nodes = np.unique(sm.mesh.facets[:, sm.boundaries[f"flank_{side}_{k}"]])
                pts = sm.mesh.p[:, nodes].T
                # Distance to the densely sampled analytic flank (chord sag ~1e-17 m).
                d = np.array([np.min(np.linalg.norm(curve - q, axis=1)) for q in pts])
                spacing = np.max(np.linalg.norm(np.diff(curve, axis=0), axis=1))
                assert d.max() < spacing / 2 + 1e-10


def test_area_matches_sector_polygon(pair, meshes):
    for g, sm in meshes.items():
        m = sm.mesh
        a, b, c = m.p[:, m.t[0]], m.p[:, m.t[1]], m.p[:, m.t[2]]
        area = 0.5 * np.abs((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])).sum()
        ref = sector_polygon(pair.gear(g), 5, 45e-3, n_bore=4000).area
        assert area == pytest.approx(ref, rel=1e-3)
        # Top-land nodes lie on the tip circle.
        nodes = np.unique(m.facets[:, sm.boundaries["tip_0"]])
        r = np.linalg.norm(m.p[:, nodes], axis=0)
        assert np.max(np.abs(r - pair.gear(g).tip_radius_m)) < 1e-12


def test_gauge_on_left_fillet_of_its_tooth(pair, meshes):
    sm = meshes["a"]
    gear = pair.a
    for i, k in enumerate((-1, 0, 1)):
        f = sm.gauges[f"gauge_{i}"]
        mid = sm.mesh.p[:, sm.mesh.facets[:, f]].mean(axis=1)
        local = rotate(mid.T, -tooth_rotation(gear, k))
        assert np.all(local[:, 0] < 0)  # left side of tooth k
        assert np.all(np.linalg.norm(local, axis=1) < gear.form_radius_m + 0.5e-3)
        assert np.all(
            np.isin(
                f, np.concatenate([sm.boundaries[f"root_{k}"], sm.boundaries[f"flank_left_{k}"]])
            )
        )


@pytest.mark.parametrize(
    "kwargs,pattern",
    [
        ({"n_teeth": 2}, r"n_teeth = 2 is not allowed: must be an integer >= 3"),
        ({"n_teeth": 40}, r"n_teeth = 40 .*<= 28"),
        ({"h_contact_m": 1e-3}, r"h_contact_m = 0\.001 .*larger than the tooth"),
        ({"h_contact_m": -1.0}, r"h_contact_m = -1\.0 .*> 0"),
        ({"h_coarse_m": 1e-5}, r"h_coarse_m = 1e-05 .*>= h_contact_m"),
        ({"bore_radius_m": 0.07}, r"bore_radius_m = 0\.07 .*root radius"),
        ({"gear": "c"}, r"gear = 'c'"),
        (
            {"gauges": [{"tooth": 0, "tangent_angle_deg": 89.0, "length_m": 1e-3}]},
            r"tangent_angle_deg = 89\.0 is not on the fillet",
        ),
        ({"gauges": [{**GAUGES[1], "tooth": 3}]}, r"tooth = 3 is not a tooth of the body"),
        ({"gauges": [{"tooth": 0}]}, r"gauge gauge_0: missing length_m, tangent_angle_deg"),
        ({"gauges": [{**GAUGES[1], "length_m": 0.0}]}, r"length_m = 0\.0 is not allowed"),
        ({"gauges": [{**GAUGES[1], "length_m": 12e-3}]}, r"reaches onto tip_"),
    ],
)
def test_bad_input_raises_before_meshing(pair, kwargs, pattern, monkeypatch):
    import gmsh

    def boom(*a, **k):
        raise AssertionError("gmsh was called")

    monkeypatch.setattr(gmsh.model.mesh, "generate", boom)
    args = {"gear": "a", "n_teeth": 5, "bore_radius_m": 45e-3, "h_contact_m": H, "h_coarse_m": 2e-3}
    args.update(kwargs)
    with pytest.raises(MeshInputError, match=pattern):
        mesh_sector(pair, **args)


def test_other_pair_and_time(pair):
    import time

    odd = pair_from_params(
        {
            "module_mm": 3.0,
            "pressure_angle_deg": 20.0,
            "bore_radius_mm": 30.0,
            "gear_a": {"teeth": 31, "profile_shift_coef": 0.25},
            "gear_b": {"teeth": 47, "relief": {"shape": "linear"}},
        }
    )
    t0 = time.perf_counter()
    sm = mesh_sector(odd, "b", 4, 30e-3, 0.2e-3, 2.5e-3)
    assert time.perf_counter() - t0 < 20
    assert set(sm.boundaries) >= {"flank_left_-1", "flank_left_2", "root_2", "bore", "sides"}
    assert sm.quality["min_angle_deg"] > 20
    assert not math.isnan(sm.quality["h_flank_mean_m"])


@pytest.fixture(scope="module")
def whole(pair):
    from fem.mesh import mesh_body

    gauges = [{"tooth": 0, "tangent_angle_deg": 38.0, "length_m": 1e-3}]
    return {g: mesh_body(pair, g, 45e-3, H, 2e-3, gauges=gauges) for g in ("a", "b")}


def test_whole_gear_body(pair, whole):
    """All z teeth, the bore as the only inner boundary, fine only where contact can be.

    Area = z one-pitch tooth polygons (they tile the gear); measured ~1.0 s per gear.
    """
    from geometry.polygons import tooth_polygon

    for g, sm in whole.items():
        gear = pair.gear(g)
        z = gear.teeth
        assert sm.teeth == list(range(-((z - 1) // 2), z // 2 + 1))
        assert "sides" not in sm.boundaries
        assert {f"tip_{k}" for k in sm.teeth} <= set(sm.boundaries)
        allf = np.concatenate([f for f in sm.boundaries.values()])
        assert allf.size == np.unique(allf).size
        assert np.array_equal(np.sort(allf), np.sort(sm.mesh.boundary_facets()))
        # the bore is a full circle
        nodes = np.unique(sm.mesh.facets[:, sm.boundaries["bore"]])
        r = np.linalg.norm(sm.mesh.p[:, nodes], axis=0)
        assert np.allclose(r, 45e-3, rtol=1e-9)
        ang = np.sort(np.arctan2(*sm.mesh.p[:, nodes][::-1]))
        assert np.max(np.diff(np.concatenate([ang, [ang[0] + 2 * np.pi]]))) < 0.1
        m = sm.mesh
        a, b, c = m.p[:, m.t[0]], m.p[:, m.t[1]], m.p[:, m.t[2]]
        area = 0.5 * np.abs((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])).sum()
        # the one-pitch tooth polygons tile the gear; the mesh's chords of up to 2 mm on
        # the curved outline of the far teeth and on the bore cut ~4e-4 of the area
        ref = z * tooth_polygon(gear, 45e-3).area
        assert area == pytest.approx(ref, rel=1e-3)
        # fine only on the contact flanks: a far tooth's flank is coarse
        for k in contact_teeth(pair, g, None):
            assert _facet_lengths(m, sm.boundaries[f"flank_left_{k}"]).max() < 1.5 * H
        far = z // 2  # the tooth opposite tooth 0
        assert _facet_lengths(m, sm.boundaries[f"flank_left_{far}"]).mean() > 4 * H
        assert sm.quality["min_angle_deg"] > 20
    assert _facet_lengths(whole["a"].mesh, whole["a"].gauges["gauge_0"]).sum() == pytest.approx(
        1e-3, rel=0.01
    )
