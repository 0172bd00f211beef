"""Loaded tooth contact of the gear pair: model set-up and the solve at one roll position.

Each gear is a whole gear (default) or a free-cut sector (``fem.body``, see
:mod:`fem.mesh`). Gear a is clamped at its bore. Gear b is clamped at its bore in the elastic
solve; its rigid hub rotation ``q`` (rad, positive = the teeth approach, i.e.
counter-clockwise in the pair frame, see :mod:`geometry.kinematics`) is added
by superposition, which is exact in linear elasticity because a rigid rotation
carries no strain. Candidate contact points are the contact-grid points on the
drive (left) flank of each tooth of a; each is paired with gear b's flank along
a's normal using the exact profiles (involute + tip relief) in the rigid,
unloaded, conjugate position.

The compliance is condensed once on the drive flanks of the teeth that can
touch over a mesh cycle (pairs ``j = -floor(eps) .. 1``). A whole gear
clamped at its bore is rotationally symmetric in its boundary conditions, so
the same condensed compliance serves every roll position: turning the gears
by a mesh period only renumbers the teeth.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from fem.condense import Compliance, condense, make_grid
from fem.contact import ContactError, ContactSolution, solve_contact
from fem.elastic import Body, hoop_strain_functional, make_body
from fem.flanks import InvoluteFlank
from fem.gauges import gauge_strip, strip_facets
from fem.material import Material
from fem.mesh import body_teeth, mesh_body
from geometry.gear import GearPair
from geometry.kinematics import gear_angles, gear_center
from geometry.rack import rotate


@dataclass
class FemSettings:
    """The SI view of the ``fem`` config section that the solver needs."""

    h_contact_m: float = 0.125e-3
    h_coarse_m: float = 2.0e-3
    grid_ratio: float = 1.0
    friction: float = 0.2
    analysis: str = "plane_strain"
    E_Pa: float = 206e9
    nu: float = 0.3
    window_m: float = 800e-6
    gauge_angle_deg: float = 30.0
    gauge_length_m: float = 1.0e-3
    solver: str = "auto"
    #: "whole" (the whole gear) or "sector" (free-cut sector of geometry.sector_teeth teeth)
    body: str = "whole"

    @classmethod
    def from_config(cls, fem: dict) -> FemSettings:
        m, c, g = fem["mesh"], fem["contact"], fem["gauges"]
        return cls(
            h_contact_m=m["h_contact_mm"] * 1e-3,
            h_coarse_m=m["h_coarse_mm"] * 1e-3,
            grid_ratio=c["grid_ratio"],
            friction=c["friction_coef"],
            analysis=fem["analysis"],
            E_Pa=fem["material"]["E_GPa"] * 1e9,
            nu=fem["material"]["nu"],
            window_m=c["window_um"] * 1e-6,
            gauge_angle_deg=g["tangent_angle_deg"],
            gauge_length_m=g["length_mm"] * 1e-3,
            solver=fem["solver"],
            body=fem["body"],
        )


@dataclass
class GearModel:
    pair: GearPair
    settings: FemSettings
    meshes: dict
    bodies: dict[str, Body]
    comp: dict[str, Compliance]
    pairs: list[int]
    thickness_m: float
    timings: dict = field(default_factory=dict)

    @property
    def rb(self) -> float:
        return self.pair.b.base_radius_m


def sector_size(pair: GearPair, settings: FemSettings) -> int | None:
    """Teeth of the FE body: ``geometry.sector_teeth`` for a sector, ``None`` = whole gear."""
    if settings.body == "whole":
        return None
    if settings.body == "sector":
        return int(pair.params["sector_teeth"])
    raise ValueError(f"fem.body = {settings.body!r} is not allowed: must be 'whole' or 'sector'")


def mesh_gear(pair: GearPair, name: str, settings: FemSettings):
    """Mesh of gear ``name``, whole or sector (:func:`fem.mesh.mesh_body`)."""
    n = sector_size(pair, settings)
    bore = pair.params["bore_radius_mm"] * 1e-3
    gauges = None
    if name == "a":
        gauges = [
            {
                "name": "gauge_0",
                "tooth": 0,
                "tangent_angle_deg": settings.gauge_angle_deg,
                "length_m": settings.gauge_length_m,
            }
        ]
    return mesh_body(
        pair, name, bore, settings.h_contact_m, settings.h_coarse_m, gauges=gauges, n_teeth=n
    )


def contact_pairs(pair: GearPair, settings: FemSettings | None = None) -> list[int]:
    """Tooth pairs ``j`` (tooth j of a, -j of b) whose drive flanks can touch over a cycle.

    Pair ``j`` is in the path of contact for ``xi - eps <= j <= xi``; with the
    entering pair (extended contact under load) that is ``-floor(eps) .. 1``.
    """
    n = sector_size(pair, settings or FemSettings())
    ta, tb = body_teeth(pair, "a", n), body_teeth(pair, "b", n)
    eps = pair.transverse_contact_ratio
    return [j for j in range(-math.floor(eps), 2) if j in ta and -j in tb]


def build_model(pair: GearPair, settings: FemSettings, meshes: dict | None = None) -> GearModel:
    """Mesh, assemble, factorise and condense both gears (the expensive, reusable part)."""
    t0 = time.perf_counter()
    meshes = meshes or {g: mesh_gear(pair, g, settings) for g in ("a", "b")}
    t1 = time.perf_counter()
    pairs = contact_pairs(pair, settings)
    mat = Material(settings.E_Pa, settings.nu)
    bodies, comp = {}, {}
    for g in ("a", "b"):
        sm = meshes[g]
        body = make_body(sm.mesh, sm.boundaries["bore"], mat, settings.analysis)
        gear = pair.gear(g)
        grids = []
        tol = 5e-6
        # drive flanks of the teeth that can touch; their hats also give the gauge
        # influence of every load (teeth two or more away from the gauge tooth are
        # left out: small on a whole gear, an edge artefact at a sector's free cuts)
        teeth = [j if g == "a" else -j for j in pairs]
        for k in teeth:
            surf = InvoluteFlank(gear, k, "left")
            facets = sm.boundaries.get(f"flank_left_{k}")
            grids.append(
                make_grid(
                    body,
                    surf,
                    settings.grid_ratio * settings.h_contact_m,
                    f"{g}{k}",
                    facet_tol=tol,
                    facets=facets,
                )
            )
        gauges = None
        if g == "a":
            if getattr(sm, "gauges", None) and "gauge_0" in sm.gauges:
                gf = np.asarray(sm.gauges["gauge_0"])
            else:
                strip = gauge_strip(gear, 0, settings.gauge_angle_deg, settings.gauge_length_m)
                gf = strip_facets(sm.mesh, strip, sm.mesh.boundary_facets())
            gauges = hoop_strain_functional(body, gf)[None, :]
            body.info["gauge_facets"] = gf
        body.factorize(settings.solver)
        comp[g] = condense(body, grids, gauges)
        bodies[g] = body
    t2 = time.perf_counter()
    model = GearModel(pair, settings, meshes, bodies, comp, pairs, pair.a.face_width_m)
    model.timings = {
        "mesh_s": t1 - t0,
        "fe_s": t2 - t1,
        "dofs_a": bodies["a"].n_dofs,
        "dofs_b": bodies["b"].n_dofs,
        "solver": bodies["a"].factor.backend,
    }
    return model


@dataclass
class PositionProblem:
    """The candidate contact points of one roll position and their condensed compliance."""

    xi: float
    pair_id: np.ndarray
    ga: np.ndarray
    sa: np.ndarray
    gb: np.ndarray
    sb: np.ndarray
    g0: np.ndarray
    a: np.ndarray
    m: np.ndarray  # per unit thickness
    w: np.ndarray
    ca: np.ndarray
    C: np.ndarray
    e0_m: float
    cb: np.ndarray | None = None

    def gauge_rows(self, model: GearModel) -> np.ndarray:
        """Gauge strain per unit hat pressure of each candidate (n_gauges x n)."""
        En, Et = model.comp["a"].gauge_interp(self.ga, self.sa)
        return En + Et * self.ca[None, :]


def _to_b_frame(pair: GearPair, x_pf: np.ndarray, vec_pf: np.ndarray, theta_b: float):
    ang = -(math.pi + theta_b)
    ob = gear_center(pair, "b")
    return rotate(x_pf - ob, ang).T, rotate(vec_pf, ang).T


def setup_position(model: GearModel, xi: float) -> PositionProblem:
    """Pair the flanks along a's normals at phase ``xi`` and condense the contact problem."""
    pair, st = model.pair, model.settings
    ta, tb = (float(v) for v in gear_angles(pair, xi))
    ob = gear_center(pair, "b")
    ra, rb_ = pair.a.base_radius_m, pair.b.base_radius_m
    w_b = -ra / rb_  # angular velocity of b per unit of a (rigid conjugate mesh)
    cols = {k: [] for k in ("pid", "ga", "sa", "gb", "sb", "g0", "a", "m", "w", "ca", "cb")}
    for gi, j in enumerate(model.pairs):
        grid_a = model.comp["a"].grids[gi]
        grid_b = model.comp["b"].grids[gi]
        sa = grid_a.s
        fa, fb = grid_a.surface, grid_b.surface
        xa = rotate(fa.point(sa).T, ta)  # pair frame, (n, 2)
        na = rotate(fa.normal(sa).T, ta)
        xb_loc, nb_loc = _to_b_frame(pair, xa, na, tb)
        ua = fa.u_of_s(sa)
        ub0 = (pair.line_of_action_length_m - ra * ua) / rb_
        sb, t = fb.intersect_line(xb_loc, nb_loc, fb.s_of_u(np.clip(ub0, 0.0, None)))
        g0 = t  # both flanks are the relieved profiles: the gap is exact
        # keep one grid spacing inside both flanks: a hat cut by the flank end would not
        # carry the same force on both bodies
        hb = grid_b.h
        ok = (sb >= fb.s_min + hb) & (sb <= fb.s_max - hb) & (g0 < st.window_m) & np.isfinite(g0)
        ok &= (sa >= fa.s_min + grid_a.h) & (sa <= fa.s_max - grid_a.h)
        if not ok.any():
            continue
        q = xa[ok] + t[ok, None] * na[ok]  # contact point on b, pair frame
        rot_field = np.column_stack([-(q[:, 1] - ob[1]), q[:, 0] - ob[0]])
        # b's own outward normal at the paired point: the pressure acts along it, and a
        # rigid rotation of b changes the gap by its normal displacement (arm = rb exactly
        # for an involute), consistent with the probes of the elastic approach
        nb_pf = rotate(fb.normal(sb[ok]).T, math.pi + tb)
        arm = np.sum(rot_field * nb_pf, axis=1)
        # sliding of a relative to b (a turning at unit speed counter-clockwise)
        va = np.column_stack([-q[:, 1], q[:, 0]])
        vb = w_b * rot_field
        t_a = rotate(fa.tangent(sa[ok]).T, ta)
        t_b = rotate(fb.tangent(sb[ok]).T, math.pi + tb)
        slide = np.sum((va - vb) * t_a, axis=1)
        sgn = np.sign(slide) * (np.abs(slide) > 1e-9 * ra)
        ca = -st.friction * sgn  # shear on a along +t_a per unit pressure
        cb = st.friction * sgn * np.sum(t_a * t_b, axis=1)  # on b along +t_b
        w = grid_a.weights()[ok]
        m = w * (arm - cb * np.sum(t_b * rot_field, axis=1))
        cols["pid"].append(np.full(ok.sum(), j))
        cols["ga"].append(np.full(ok.sum(), gi))
        cols["sa"].append(sa[ok])
        cols["gb"].append(np.full(ok.sum(), gi))
        cols["sb"].append(sb[ok])
        cols["g0"].append(g0[ok])
        cols["a"].append(arm)
        cols["m"].append(m)
        cols["w"].append(w)
        cols["ca"].append(ca)
        cols["cb"].append(cb)
    c = {k: np.concatenate(v) for k, v in cols.items()}
    CnA, CtA = model.comp["a"].interp(c["ga"], c["sa"], c["ga"], c["sa"])
    CnB, CtB = model.comp["b"].interp(c["gb"], c["sb"], c["gb"], c["sb"])
    C = CnA + CtA * c["ca"][None, :] + CnB + CtB * c["cb"][None, :]
    e0 = float(np.min(c["g0"] / c["a"])) * rb_
    return PositionProblem(
        xi,
        c["pid"],
        c["ga"],
        c["sa"],
        c["gb"],
        c["sb"],
        c["g0"],
        c["a"],
        c["m"],
        c["w"],
        c["ca"],
        C,
        e0,
        c["cb"],
    )


class ContactWindowError(RuntimeError):
    """The loaded approach reaches the edge of the candidate-point window."""


@dataclass
class PositionResult:
    xi: float
    torque_Nm: float
    q: float  # hub rotation, rad (approach positive)
    p: np.ndarray
    pair_force_N: dict[int, float]
    max_pressure_Pa: float
    sol: ContactSolution


def solve_position(
    model: GearModel, prob: PositionProblem, torque_Nm: float, active0=None
) -> PositionResult:
    """Contact solve at one torque (N m) for a prepared position."""
    b = model.thickness_m
    try:
        sol = solve_contact(prob.g0, prob.C, prob.a, prob.m, torque_Nm / b, active0)
    except ContactError as exc:
        # name the case: a sweep must never leave a silent hole in a table
        raise ContactError(f"{exc} at {torque_Nm:g} N m, mesh phase xi = {prob.xi:.4f}") from None
    # points beyond the candidate window (initial gap > window) were not checked for
    # penetration: the rigid approach must stay well inside it
    window = model.settings.window_m
    if sol.q * float(np.max(prob.a)) > 0.8 * window:
        raise ContactWindowError(
            f"approach {sol.q * np.max(prob.a) * 1e6:.0f} um at {torque_Nm:g} N m, xi = "
            f"{prob.xi:.4f} exceeds 80 % of the candidate window: raise fem.contact.window_um "
            f"(now {window * 1e6:g})"
        )
    forces = {}
    for j in model.pairs:
        sel = prob.pair_id == j
        forces[j] = float(np.sum(sol.p[sel] * prob.w[sel]) * b)
    return PositionResult(
        prob.xi, torque_Nm, sol.q, sol.p, forces, float(sol.p.max(initial=0.0)), sol
    )
