"""Geometry stage: involute, rack-generated fillet, relief, pair quantities, e0, config checks.

References are independent of the implementation: the involute's polar
equation, closed-form gear formulas written out here, brute-force sweeps of the
rack cutter and a brute-force rigid contact search for the transmission error.
"""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest
import shapely
from shapely.geometry import LineString

from geometry import (
    fillet_points,
    fillet_xy_phi,
    flank_normals,
    flank_points,
    gear_angles,
    pair_from_params,
    roll_of_point,
    sector_polygon,
    tip_corner_roll,
    to_pair_frame,
    tooth_polygon,
    tooth_profile,
    tooth_rotation,
    unloaded_te,
)
from geometry.rack import fillet_phi_range
from pipeline import config as cfg

MM = 1e-3
TOL_1E9_MM = 1e-9 * MM  # 1e-9 mm in metres

#: A pair with everything non-default: different teeth, shifts, cutter radii, reliefs.
ODD = {
    "module_mm": 3.0,
    "pressure_angle_deg": 20.0,
    "backlash_mm": 0.1,
    "bore_radius_mm": 30.0,
    "gear_a": {
        "teeth": 31,
        "profile_shift_coef": 0.25,
        "cutter_tip_radius_coef": 0.25,
        "relief": {"shape": "linear", "v_max_um": 15.0, "start_roll_angle_deg": 22.0},
    },
    "gear_b": {
        "teeth": 47,
        "profile_shift_coef": 0.1,
        "addendum_coef": 0.95,
        "relief": {"v_max_um": 30.0},
    },
}


@pytest.fixture(scope="module")
def pair():
    return pair_from_params({})


@pytest.fixture(scope="module")
def odd():
    return pair_from_params(ODD)


def _gears(pair, odd):
    return [pair.a, odd.a, odd.b]


# --- involute -----------------------------------------------------------------------------


def test_involute_normal_tangent_to_base_circle_and_polar_equation(pair, odd):
    for g in _gears(pair, odd):
        u = np.linspace(max(g.form_roll_rad, 0.0), g.tip_roll_rad, 50)
        for side, sign in (("right", 1.0), ("left", -1.0)):
            p = flank_points(g, u, side, relieved=False)
            n = flank_normals(g, u, side, relieved=False)
            # Distance of the normal line from the centre = base radius.
            dist = np.abs(p[:, 0] * n[:, 1] - p[:, 1] * n[:, 0])
            assert np.max(np.abs(dist - g.base_radius_m)) < TOL_1E9_MM
            # The normal is perpendicular to the curve (central differences of the points).
            h = 1e-6
            tan = flank_points(g, u + h, side, False) - flank_points(g, u - h, side, False)
            tan /= np.linalg.norm(tan, axis=1)[:, None]
            assert np.max(np.abs(np.sum(tan * n, axis=1))) < 1e-8
            # Polar equation: r = rb / cos(alpha), angle from the centre line = psi_b - inv(alpha).
            r = np.linalg.norm(p, axis=1)
            alpha = np.arccos(g.base_radius_m / r)
            theta = np.arctan2(sign * p[:, 0], p[:, 1])
            expected = g.psi_b - (np.tan(alpha) - alpha)
            assert np.max(np.abs(theta - expected) * r) < TOL_1E9_MM
            assert np.max(np.abs(r - g.base_radius_m * np.sqrt(1 + u**2))) < TOL_1E9_MM
            # Outward: the normal of the right flank points away from the tooth centre line.
            assert np.all(sign * n[:, 0] > 0)


def test_involute_is_generated_by_the_rack_flank(pair, odd):
    """Every involute point is touched, never cut, by the straight flank of the swept rack."""
    for g in _gears(pair, odd):
        m, a, r = g.module_m, g.pressure_angle_rad, g.pitch_radius_m
        y_datum = r + g.generating_shift_coef * m
        u = np.linspace(g.form_roll_rad + 1e-3, g.tip_roll_rad, 12)
        pts = flank_points(g, u, "right", relieved=False)
        for p in pts:
            phi = np.linspace(-0.3, 0.4, 70001)
            c, s = np.cos(phi), np.sin(phi)
            wx, wy = c * p[0] - s * p[1], s * p[0] + c * p[1]  # world = R(phi) gear
            x_line = math.pi * m / 4 - r * phi + (y_datum - wy) * math.tan(a)
            signed = (x_line - wx) * math.cos(a)
            assert signed.min() > -1e-9 * MM * 1e3  # never cut (1e-9 m)
            assert abs(signed.min()) < 1e-9  # and touched


# --- relief -------------------------------------------------------------------------------


def test_relief_offsets_along_normal_by_v(pair, odd):
    from scipy.optimize import minimize_scalar

    for g in _gears(pair, odd):
        rel = g.relief
        u = np.linspace(rel.start_roll_rad - 0.01, g.tip_roll_rad, 25)
        v = g.relief.amount(u)
        for side in ("left", "right"):
            pr = flank_points(g, u, side)
            p0 = flank_points(g, u, side, relieved=False)
            n0 = flank_normals(g, u, side, relieved=False)
            off = p0 - pr
            assert np.allclose(np.linalg.norm(off, axis=1), v, rtol=0, atol=1e-15)
            # Along the normal, inwards.
            assert np.allclose(off, v[:, None] * n0, rtol=0, atol=1e-15)
            # The nearest point of the perfect involute is at the same roll angle, distance v.
            for ui, vi, q in zip(u[::6], v[::6], pr[::6], strict=True):
                res = minimize_scalar(
                    lambda w, q=q, side=side, g=g: float(
                        np.linalg.norm(flank_points(g, w, side, False)[0] - q)
                    ),
                    bounds=(ui - 0.01, ui + 0.01),
                    method="bounded",
                    options={"xatol": 1e-13},
                )
                assert abs(res.fun - vi) < 1e-10
    # The law itself: parabolic quarter at mid-range, linear half, v_max at the tip.
    ga, gb = odd.a, odd.b
    mid_a = (ga.relief.start_roll_rad + ga.tip_roll_rad) / 2
    mid_b = (gb.relief.start_roll_rad + gb.tip_roll_rad) / 2
    assert ga.relief.shape == "linear" and gb.relief.shape == "parabolic"
    assert ga.relief.amount(mid_a) == pytest.approx(15e-6 / 2, rel=1e-12)
    assert gb.relief.amount(mid_b) == pytest.approx(30e-6 / 4, rel=1e-12)
    assert gb.relief.amount(gb.tip_roll_rad) == pytest.approx(30e-6, rel=1e-12)
    assert ga.relief.amount(ga.relief.start_roll_rad - 1e-3) == 0.0
    assert ga.relief.start_roll_rad == pytest.approx(math.radians(22.0))
    # Default start: the operating pitch point.
    assert pair.a.relief.start_roll_rad == pytest.approx(math.tan(pair.working_pressure_angle_rad))


def test_relieved_normal_and_roll_inverse(pair):
    g = pair.a
    u = np.linspace(g.relief.start_roll_rad + 1e-3, g.tip_roll_rad, 20)
    n = flank_normals(g, u, "right")
    h = 1e-7
    tan = flank_points(g, u + h) - flank_points(g, u - h)
    assert np.max(np.abs(np.sum(tan * n, axis=1)) / np.linalg.norm(tan, axis=1)) < 1e-8
    assert np.allclose(roll_of_point(g, flank_points(g, u)), u, atol=1e-12)


# --- fillet -------------------------------------------------------------------------------


def _rack_tip_centre_independent(g):
    """Tip-round centre of the basic rack, from the rack's own dimensions."""
    m, a, rho = g.module_m, g.pressure_angle_rad, g.cutter_tip_radius_m
    hf = g.dedendum_coef * m
    y_datum = g.pitch_radius_m + g.generating_shift_coef * m
    y_tip = y_datum - hf
    yc = y_tip + rho
    # Left flank of the rack tooth: X = pi m / 4 + (y_datum - Y) tan(a);
    # the centre lies at distance rho inside it.
    xc = math.pi * m / 4 + (y_datum - yc) * math.tan(a) + rho / math.cos(a)
    return xc, yc


def test_fillet_is_envelope_of_swept_cutter_tip(pair, odd):
    from scipy.optimize import minimize_scalar

    for g in _gears(pair, odd):
        xc, yc = _rack_tip_centre_independent(g)
        r, rho = g.pitch_radius_m, g.cutter_tip_radius_m

        def centre(phi, xc=xc, yc=yc, r=r):
            phi = np.asarray(phi, dtype=float)
            wx, wy = xc - r * phi, np.full_like(phi, yc)  # rack translated by -r phi
            c, s = np.cos(phi), np.sin(phi)
            return np.column_stack([c * wx + s * wy, -s * wx + c * wy])  # gear = R(-phi) world

        pts, _ = fillet_points(g, 30)
        phis = np.linspace(-0.2, 0.3, 200001)
        ctr = centre(phis)
        for p in pts:
            d = np.linalg.norm(ctr - p, axis=1) - rho
            i = int(np.argmin(d))
            res = minimize_scalar(
                lambda f, p=p, rho=rho, centre=centre: (
                    float(np.linalg.norm(centre([f])[0] - p)) - rho
                ),
                bounds=(phis[max(i - 2, 0)], phis[min(i + 2, len(phis) - 1)]),
                method="bounded",
                options={"xatol": 1e-14},
            )
            assert abs(res.fun) < TOL_1E9_MM * 1e3  # touched (1e-9 m)
            assert d.min() > -TOL_1E9_MM * 1e3  # never cut by any cutter position


def test_fillet_meets_involute_with_continuous_tangent(pair, odd):
    for g in _gears(pair, odd):
        _, phi_f = fillet_phi_range(g)
        uf = g.form_roll_rad
        junction = fillet_xy_phi(g, phi_f)[0]
        assert np.linalg.norm(junction - flank_points(g, uf, relieved=False)[0]) < TOL_1E9_MM
        h = 1e-6
        tf = fillet_xy_phi(g, phi_f + h)[0] - fillet_xy_phi(g, phi_f - h)[0]  # towards the tip
        ti = flank_points(g, uf + h, relieved=False)[0] - flank_points(g, uf - h, relieved=False)[0]
        cross = tf[0] * ti[1] - tf[1] * ti[0]
        jump = abs(math.atan2(cross, float(tf @ ti)))
        assert jump < 1e-6
        # ... and meets the root circle tangentially at its bottom point.
        phi_b, _ = fillet_phi_range(g)
        bottom = fillet_xy_phi(g, phi_b)[0]
        assert abs(np.linalg.norm(bottom) - g.root_radius_m) < TOL_1E9_MM
        tb = fillet_xy_phi(g, phi_b + h)[0] - fillet_xy_phi(g, phi_b - h)[0]
        assert abs(tb @ bottom) / np.linalg.norm(tb) / np.linalg.norm(bottom) < 1e-6


# --- pair quantities ----------------------------------------------------------------------


def test_default_pair_closed_forms(pair):
    m, a, z = 2.54e-3, math.radians(25), 56
    rb = m * z / 2 * math.cos(a)
    ra = m * z / 2 + m
    cd = m * z
    assert pair.a.base_radius_m == pytest.approx(rb, rel=1e-14)
    assert rb * 1e3 == pytest.approx(64.46, abs=0.005)
    assert pair.center_distance_m == pytest.approx(cd, rel=1e-14)
    assert pair.base_pitch_m == pytest.approx(math.pi * m * math.cos(a), rel=1e-14)
    eps = (2 * math.sqrt(ra**2 - rb**2) - cd * math.sin(a)) / (math.pi * m * math.cos(a))
    assert pair.transverse_contact_ratio == pytest.approx(eps, rel=1e-12)
    assert eps == pytest.approx(1.546, abs=0.002)
    # Tooth thickness at the pitch circle: half pitch minus the backlash thinning
    # (j_bn / 2 / cos a).
    s = math.pi * m / 2 - 0.075e-3 / 2 / math.cos(a)
    assert pair.a.thickness_at(pair.a.pitch_radius_m) == pytest.approx(s, rel=1e-12)


def test_shifted_pair_center_distance_and_backlash(odd):
    m, a = 3e-3, math.radians(20)
    z1, z2, x1, x2 = 31, 47, 0.25, 0.1
    inv = lambda t: math.tan(t) - t  # noqa: E731
    from scipy.optimize import brentq

    aw = brentq(lambda t: inv(t) - inv(a) - 2 * math.tan(a) * (x1 + x2) / (z1 + z2), 0.1, 0.8)
    cd = m * (z1 + z2) / 2 * math.cos(a) / math.cos(aw)
    assert odd.center_distance_m == pytest.approx(cd, rel=1e-13)
    assert odd.working_pressure_angle_rad == pytest.approx(aw, rel=1e-12)
    # Backlash from the textbook circular thicknesses on the working pitch circles (nominal
    # thickness minus the thinning): j_bn = (p_w - s_w1 - s_w2) cos(aw).
    rw1 = odd.a.base_radius_m / math.cos(aw)
    rw2 = odd.b.base_radius_m / math.cos(aw)
    pw = 2 * math.pi * rw1 / z1
    sw1 = odd.a.thickness_at(rw1)
    sw2 = odd.b.thickness_at(rw2)
    assert (pw - sw1 - sw2) * math.cos(aw) == pytest.approx(0.1e-3, rel=1e-9)
    # Nominal teeth (x, not thinned): zero backlash at this centre distance.
    s_nom = [m * (math.pi / 2 + 2 * x * math.tan(a)) for x in (x1, x2)]
    sw_nom = [
        2 * rw * (s / (2 * m * z / 2) + inv(a) - inv(aw))
        for rw, s, z in zip((rw1, rw2), s_nom, (z1, z2), strict=True)
    ]
    assert pw - sum(sw_nom) == pytest.approx(0.0, abs=1e-12)


def test_backlash_and_conjugacy_from_polygons():
    """Place the two (unrelieved) sectors at the conjugate position: drive flanks touch,
    back flanks are the backlash apart along the back line of action."""
    p = pair_from_params(
        {"gear_a": {"relief": {"shape": "none"}}, "gear_b": {"relief": {"shape": "none"}}}
    )
    aw = p.working_pressure_angle_rad
    for xi in (0.1, 0.6):
        ta, tb = (float(t) for t in gear_angles(p, xi))
        polys = {}
        for name, th in (("a", ta), ("b", tb)):
            prof = tooth_profile(p.gear(name), n_flank=400)
            poly = sector_polygon(p.gear(name), 5, 45e-3, prof)
            polys[name] = shapely.Polygon(
                to_pair_frame(p, name, np.asarray(poly.exterior.coords), th)
            )
        assert polys["a"].intersection(polys["b"]).area < 1e-13  # no overlap (m^2)
        assert polys["a"].distance(polys["b"]) < 1e-8
        # Back line of action: tangent to base a at rb (-sin aw, cos aw),
        # direction (cos aw, sin aw).
        t0 = p.a.base_radius_m * np.array([-math.sin(aw), math.cos(aw)])
        e = np.array([math.cos(aw), math.sin(aw)])
        line = LineString([t0, t0 + e * p.line_of_action_length_m])
        hits = []
        for name in ("a", "b"):
            inter = polys[name].boundary.intersection(line)
            for g in getattr(inter, "geoms", [inter]):
                hits.append((float((np.asarray(g.coords)[0] - t0) @ e), name))
        hits.sort()
        gaps = [
            h2[0] - h1[0]
            for h1, h2 in zip(hits, hits[1:], strict=False)
            if h1[1] == "a" and h2[1] == "b"
        ]
        # Between an a flank and the next b flank along the back line there is air: the backlash.
        assert min(gaps) == pytest.approx(0.075e-3, abs=0.2e-6)


def test_tooth_symmetric_and_polygons_valid(pair, odd):
    for g in _gears(pair, odd):
        prof = tooth_profile(g)
        mirrored = prof.xy[::-1] * [-1, 1]
        assert np.max(np.abs(mirrored - prof.xy)) < 1e-15
        assert list(prof.segment[::-1]) == [
            s.replace("left", "L").replace("right", "left").replace("L", "right")
            for s in prof.segment
        ]
        tooth = tooth_polygon(g, 30e-3)
        assert tooth.is_valid and tooth.area > 0
        for n in (3, 5, 6):
            sec = sector_polygon(g, n, 30e-3)
            assert sec.is_valid

            # n teeth: area = n x one-tooth area (teeth congruent), after removing the
            # chord segments of the polygonal bore arcs (60 and 8 points).
            def exact(poly, teeth, n_bore, g=g):
                d = teeth * g.angular_pitch_rad / (n_bore - 1)
                return poly.area - (n_bore - 1) * (30e-3) ** 2 * (d - math.sin(d)) / 2

            one = exact(tooth_polygon(g, 30e-3), 1, 8)
            assert exact(sec, n, 60) == pytest.approx(n * one, rel=1e-10)
        # Tooth k is tooth 0 turned clockwise by k pitches.
        assert tooth_rotation(g, 1) == pytest.approx(-2 * math.pi / g.teeth)
        # Relieved tip corner lies on the tip circle.
        corner = flank_points(g, tip_corner_roll(g))[0]
        assert np.linalg.norm(corner) == pytest.approx(g.tip_radius_m, abs=1e-12)


# --- unloaded transmission error ----------------------------------------------------------


def _brute_force_e0(p, xi, n=3000):
    """Smallest counter-clockwise rotation of b bringing any relieved b flank onto an a flank."""
    ta, tb = (float(t) for t in gear_angles(p, xi))
    ob = np.array([0.0, p.center_distance_m])
    best = np.inf
    for j in (-2, -1, 0, 1, 2):
        ga, gb = p.a, p.b
        ua = np.linspace(ga.form_roll_rad, tip_corner_roll(ga), n)
        ub = np.linspace(gb.form_roll_rad, tip_corner_roll(gb), n)
        pa = to_pair_frame(p, "a", _rot(flank_points(ga, ua, "left"), tooth_rotation(ga, j)), ta)
        pb = to_pair_frame(p, "b", _rot(flank_points(gb, ub, "left"), tooth_rotation(gb, -j)), tb)
        da = np.linalg.norm(pa - ob, axis=1)  # decreasing from a's root to a's tip
        db = np.linalg.norm(pb - ob, axis=1)
        ok = (db <= da.max()) & (db >= da.min())
        if not ok.any():
            continue
        ang_a = np.unwrap(np.arctan2(pa[:, 1] - ob[1], pa[:, 0] - ob[0]))
        target = np.interp(db[ok], da[::-1], ang_a[::-1])
        ang_b = np.arctan2(pb[ok, 1] - ob[1], pb[ok, 0] - ob[0])
        delta = (target - ang_b + np.pi) % (2 * np.pi) - np.pi
        best = min(best, float(delta.min()))
    return best * p.b.base_radius_m


def _rot(xy, ang):
    c, s = math.cos(ang), math.sin(ang)
    return np.column_stack([c * xy[:, 0] - s * xy[:, 1], s * xy[:, 0] + c * xy[:, 1]])


def test_unloaded_te_against_brute_force_contact(pair, odd):
    from geometry.kinematics import unloaded_te_loa

    for p in (pair, odd):
        xi = np.linspace(0.0, 0.95, 9)
        e0 = unloaded_te(p, xi)
        bf = np.array([_brute_force_e0(p, x) for x in xi])
        pp = e0.max() - e0.min()
        assert pp > 1e-6
        assert np.max(np.abs(e0 - bf)) < 1e-3 * pp, (e0 * 1e6, bf * 1e6)
        # The line-of-action shortcut min_j (v_a + v_b) is an upper bound; how far above
        # grows with the relief (relieved flanks first touch off the line of action), so
        # only the bound is a property.
        loa = unloaded_te_loa(p, xi)
        assert np.all(loa >= e0 - 1e-12)


def test_unloaded_te_zero_without_relief_and_periodic(pair):
    p = pair_from_params(
        {"gear_a": {"relief": {"v_max_um": 0.0}}, "gear_b": {"relief": {"shape": "none"}}}
    )
    xi = np.linspace(0, 1, 13)
    from geometry.kinematics import unloaded_te_loa

    assert np.max(np.abs(unloaded_te_loa(p, xi))) == 0.0
    assert abs(_brute_force_e0(p, 0.3)) < 1e-9
    assert np.max(np.abs(unloaded_te(p, xi))) < 1e-10
    e = unloaded_te(pair, np.array([0.0, 1.0]))
    assert e[0] == pytest.approx(e[1], abs=1e-15)
    # Default pair: double contact at xi = 0, the relief-free pitch point in single contact -> 0.
    assert unloaded_te(pair, np.linspace(0.7, 0.85, 31)).min() == pytest.approx(0.0, abs=1e-9)


# --- configuration errors -----------------------------------------------------------------


def _geom(**over):
    data = {"geometry": copy.deepcopy(over)}
    return data


@pytest.mark.parametrize(
    "section,pattern",
    [
        ({"module_mm": -2.0}, r"geometry\.module_mm = -2\.0.*> 0"),
        ({"modul_mm": 2.0}, r"geometry\.modul_mm"),
        (
            {"gear_a": {"relief": {"v_max_um": -1.0}}},
            r"geometry\.gear_a\.relief\.v_max_um = -1\.0.*>= 0",
        ),
        (
            {"min_top_land_coef": 0.4, "gear_b": {"relief": {"v_max_um": 400.0}}},
            r"geometry\.gear_b\.relief\.v_max_um = 400\.0.*"
            r"relief larger than the tooth allows: must be <= \d",
        ),
        (
            {"gear_a": {"relief": {"start_roll_angle_deg": 40.0}}},
            r"start_roll_angle_deg = 40\.0.*tip roll angle",
        ),
        (
            {"gear_a": {"relief": {"shape": "cubic"}}},
            r"geometry\.gear_a\.relief\.shape = 'cubic'.*one of",
        ),
        (
            {"gear_a": {"teeth": 10}, "pressure_angle_deg": 20},
            r"geometry\.gear_a\.profile_shift_coef = 0\.0.*undercut: must be >= 0\.\d+",
        ),
        (
            {"gear_b": {"addendum_coef": 1.8}},
            r"geometry\.gear_b\.profile_shift_coef = 0\.0.*pointed tip.*addendum_coef = 1\.8",
        ),
        (
            {"gear_a": {"cutter_tip_radius_coef": 0.45}},
            r"cutter_tip_radius_coef = 0\.45.*must be <= 0\.31",
        ),
        (
            {"gear_b": {"addendum_coef": 1.2}},
            r"geometry\.gear_b\.addendum_coef = 1\.2.*tip interference",
        ),
        ({"center_distance_mm": 146.0}, r"center_distance_mm = 146\.0.*contact ratio 0\.\d+ < 1"),
        ({"bore_radius_mm": 70.0}, r"geometry\.bore_radius_mm = 70\.0.*must be <= 65\.\d+"),
        ({"sector_teeth": 2}, r"geometry\.sector_teeth = 2.*>= 3"),
        ({"face_width_mm": float("nan")}, r"geometry\.face_width_mm = nan.*finite"),
    ],
)
def test_bad_config_gives_clear_error(section, pattern):
    with pytest.raises(cfg.ConfigError, match=pattern):
        cfg.validate(_geom(**section))


def test_default_config_passes_checks_fast():
    import time

    from geometry.checks import check_config

    section = cfg.validate({"geometry": {}})["geometry"]
    t0 = time.perf_counter()
    for _ in range(20):
        check_config(section)
    assert (time.perf_counter() - t0) / 20 < 0.01
