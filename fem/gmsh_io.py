"""Turn the current gmsh model into a scikit-fem ``MeshTri`` with named facet sets."""

from __future__ import annotations

import gmsh
import numpy as np
from skfem import MeshTri


def model_to_meshtri(scale: float = 1.0) -> tuple[MeshTri, dict[str, np.ndarray]]:
    """Linear triangles of the current gmsh model; physical curves become facet index sets.

    ``scale`` multiplies the coordinates (e.g. 1e-3 for a model built in mm).
    """
    tags, coords, _ = gmsh.model.mesh.getNodes()
    xyz = coords.reshape(-1, 3)[:, :2] * scale
    index = {int(t): i for i, t in enumerate(tags)}
    etypes, _, enodes = gmsh.model.mesh.getElements(2)
    tri = None
    for et, nodes in zip(etypes, enodes, strict=True):
        if et == 2:
            tri = np.array([index[int(n)] for n in nodes]).reshape(-1, 3)
    if tri is None:
        raise RuntimeError("gmsh model has no 3-node triangles")
    used = np.unique(tri)
    remap = -np.ones(len(xyz), int)
    remap[used] = np.arange(used.size)
    p = xyz[used].T.copy()
    t = remap[tri].T.copy()
    # orient counter-clockwise
    a, b, c = p[:, t[0]], p[:, t[1]], p[:, t[2]]
    area = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    neg = area < 0
    t[1, neg], t[2, neg] = t[2, neg].copy(), t[1, neg].copy()
    mesh = MeshTri(p, t)
    lookup = {tuple(sorted(f)): i for i, f in enumerate(mesh.facets.T)}
    boundaries: dict[str, np.ndarray] = {}
    for dim, ptag in gmsh.model.getPhysicalGroups(1):
        name = gmsh.model.getPhysicalName(dim, ptag) or f"curve_{ptag}"
        facets = []
        for ent in gmsh.model.getEntitiesForPhysicalGroup(dim, ptag):
            ets, _, ens = gmsh.model.mesh.getElements(1, ent)
            for et, nodes in zip(ets, ens, strict=True):
                if et != 1:
                    continue
                for n0, n1 in np.array(nodes).reshape(-1, 2):
                    key = tuple(sorted((remap[index[int(n0)]], remap[index[int(n1)]])))
                    facets.append(lookup[key])
        boundaries[name] = np.unique(np.array(facets, int))
    return mesh, boundaries
