"""Save and reload the condensed gear model (the per-mesh factorisation result).

The condensed compliances are small (a few hundred points per body), so the
sweep jobs of every torque and position chunk reuse one ``compliance.npz``
instead of re-meshing and re-factorising.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from fem.condense import Compliance, ContactGrid
from fem.flanks import InvoluteFlank
from fem.gears import FemSettings, GearModel
from geometry.gear import GearPair
from pipeline.atomic import atomic_path


def save_model(model: GearModel, path: str | Path) -> None:
    data = {}
    meta = {"pairs": model.pairs, "timings": model.timings, "grids": {}, "quality": {}}
    for g in ("a", "b"):
        c = model.comp[g]
        for k in ("Gn", "Gt", "En", "Et"):
            data[f"{g}_{k}"] = getattr(c, k)
        meta["grids"][g] = [[gr.name, gr.surface.k, gr.s0, gr.h, gr.n] for gr in c.grids]
        sm = model.meshes.get(g) if model.meshes else None
        if sm is not None:
            data[f"{g}_p"] = sm.mesh.p
            data[f"{g}_t"] = sm.mesh.t
            meta["quality"][g] = {k: float(v) for k, v in getattr(sm, "quality", {}).items()}
        body = model.bodies.get(g)
        if body is not None and "gauge_facets" in body.info:
            data[f"{g}_gauge_facets"] = body.info["gauge_facets"]
        meta["timings"][f"condense_{g}"] = c.timings
    data["meta"] = np.array(json.dumps(meta))
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as fh:
            np.savez(fh, **data)


def load_model(path: str | Path, pair: GearPair, settings: FemSettings) -> GearModel:
    from pipeline.cli import load_npz  # a truncated file: a message naming it

    z = load_npz(path)
    meta = json.loads(str(z["meta"]))
    comp, meshes = {}, {}
    for g in ("a", "b"):
        grids = []
        for name, k, s0, h, n in meta["grids"][g]:
            grids.append(
                ContactGrid(
                    InvoluteFlank(pair.gear(g), int(k), "left"),
                    np.array([], int),
                    float(s0),
                    float(h),
                    int(n),
                    name,
                )
            )
        comp[g] = Compliance(grids, z[f"{g}_Gn"], z[f"{g}_Gt"], z[f"{g}_En"], z[f"{g}_Et"])
        if f"{g}_p" in z:
            meshes[g] = {
                "p": z[f"{g}_p"],
                "t": z[f"{g}_t"],
                "gauge_facets": z[f"{g}_gauge_facets"] if f"{g}_gauge_facets" in z else None,
            }
    model = GearModel(
        pair, settings, meshes, {}, comp, [int(j) for j in meta["pairs"]], pair.a.face_width_m
    )
    model.timings = meta["timings"]
    model.timings["quality"] = meta.get("quality", {})
    return model
