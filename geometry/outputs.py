"""Write the geometry stage's result files (all through pipeline.atomic)."""

from __future__ import annotations

import io
from pathlib import Path
from typing import Any

import numpy as np

from geometry.gear import GearPair, pair_summary
from geometry.kinematics import contact_state, unloaded_te, unloaded_te_loa
from geometry.polygons import sector_polygon, to_wkt_mm, tooth_polygon
from geometry.profile import ToothProfile, tooth_profile
from pipeline.atomic import write_json, write_text


def profile_for(pair: GearPair, name: str) -> ToothProfile:
    """The tooth outline of gear ``name`` with the sampling densities of ``pair.params``."""
    pts = pair.params["profile_points"]
    return tooth_profile(
        pair.gear(name),
        n_flank=pts["flank"],
        n_fillet=pts["fillet"],
        n_root=pts["root"],
        n_tip=pts["tip"],
    )


def profile_csv(profile: ToothProfile) -> str:
    """CSV text: x_mm, y_mm, roll_angle_rad, relief_um, segment."""
    buf = io.StringIO()
    buf.write("x_mm,y_mm,roll_angle_rad,relief_um,segment\n")
    for x, y, u, v, s in zip(
        profile.x, profile.y, profile.roll, profile.relief, profile.segment, strict=True
    ):
        roll = "nan" if np.isnan(u) else f"{u:.15g}"
        buf.write(f"{x * 1e3:.12f},{y * 1e3:.12f},{roll},{v * 1e6:.9f},{s}\n")
    return buf.getvalue()


def te_table(pair: GearPair, n_phases: int) -> tuple[np.ndarray, np.ndarray, str]:
    """Mesh phases, e0 (m) and the CSV text of ``unloaded_te.csv``."""
    xi = np.arange(n_phases) / n_phases
    e0 = unloaded_te(pair, xi)
    e0_loa = unloaded_te_loa(pair, xi)
    st = contact_state(pair, xi)
    gap = np.where(st.in_path, st.gap_m, np.inf)
    which = st.pairs[np.argmin(gap, axis=0)]
    n_in = st.in_path.sum(axis=0)
    buf = io.StringIO()
    # e0_loa_um: the line-of-action shortcut min_j (v_a + v_b), for reference.
    buf.write("mesh_phase,e0_um,e0_loa_um,pairs_in_path,touching_pair\n")
    for row in zip(xi, e0, e0_loa, n_in, which, strict=True):
        buf.write(f"{row[0]:.12g},{row[1] * 1e6:.9f},{row[2] * 1e6:.9f},{row[3]},{row[4]}\n")
    return xi, e0, buf.getvalue()


def write_all(pair: GearPair, out_dir: str | Path) -> dict[str, Any]:
    """Write pair.json, profiles, unloaded TE and WKT polygons into ``out_dir``."""
    out = Path(out_dir)
    params = pair.params
    bore = params["bore_radius_mm"] * 1e-3
    n_teeth = params["sector_teeth"]
    summary = pair_summary(pair)
    files: dict[str, str] = {}
    for name in ("a", "b"):
        prof = profile_for(pair, name)
        write_text(out / f"profile_{name}.csv", profile_csv(prof))
        tooth = tooth_polygon(pair.gear(name), bore, prof)
        sector = sector_polygon(pair.gear(name), n_teeth, bore, prof)
        for label, poly in (("tooth", tooth), ("sector", sector)):
            if not poly.is_valid:
                raise RuntimeError(f"{label} polygon of gear {name} is not valid")
            write_text(out / f"{label}_{name}.wkt", to_wkt_mm(poly) + "\n")
        summary["gears"][name]["sector_area_mm2"] = sector.area * 1e6
        files[f"profile_{name}"] = f"profile_{name}.csv"
        files[f"tooth_{name}"] = f"tooth_{name}.wkt"
        files[f"sector_{name}"] = f"sector_{name}.wkt"
    xi, e0, text = te_table(pair, params["te_phases"])
    e0_loa = unloaded_te_loa(pair, xi)
    write_text(out / "unloaded_te.csv", text)
    files["unloaded_te"] = "unloaded_te.csv"
    summary["unloaded_te"] = {
        "peak_to_peak_um": float(np.nanmax(e0) - np.nanmin(e0)) * 1e6,
        "mean_um": float(np.nanmean(e0)) * 1e6,
        "max_um": float(np.nanmax(e0)) * 1e6,
        "peak_to_peak_loa_um": float(np.nanmax(e0_loa) - np.nanmin(e0_loa)) * 1e6,
        "definition": "smallest rigid rotation of b (times rb_b) closing the first relieved pair "
        "(exact rigid contact); e0_loa_um = min over pairs of v_a + v_b on the line of action",
        "sign": "positive = gear b must rotate further towards a "
        "(same sense as the loaded approach)",
        "mesh_phase": "xi = 0: pair 0 enters at the start of the active path (tip of gear b)",
    }
    summary["files"] = files
    write_json(out / "pair.json", summary)
    return summary
