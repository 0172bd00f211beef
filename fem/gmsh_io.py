"""The current gmsh model as a scikit-fem ``MeshTri``, with facet index sets per curve or group.

The one converter of the project: the gear-body mesher (:mod:`fem.mesh`) and the
Hertz reference meshes (:mod:`fem.hertz`) both use it.
"""

from __future__ import annotations

import gmsh
import numpy as np
from skfem import MeshTri


def current_meshtri(scale: float = 1.0) -> tuple[MeshTri, np.ndarray]:
    """Linear triangles of the current gmsh model, counter-clockwise.

    Returns the mesh (coordinates times ``scale``, e.g. 1e-3 for a model built
    in mm) and ``tag_to_index``: gmsh node tag -> mesh node index (-1 = unused).
    """
    tags, coords, _ = gmsh.model.mesh.getNodes()
    tags = tags.astype(np.int64)
    xyz = coords.reshape(-1, 3)[:, :2] * scale
    etypes, _, enodes = gmsh.model.mesh.getElements(2)
    tri = None
    for et, nodes in zip(etypes, enodes, strict=True):
        if et == 2:
            tri = np.asarray(nodes, dtype=np.int64).reshape(-1, 3)
    if tri is None:
        raise RuntimeError("gmsh produced no 3-node triangles")
    lookup = np.full(int(tags.max()) + 1, -1, dtype=np.int64)
    lookup[tags] = np.arange(len(tags))
    tri = lookup[tri]
    used = np.unique(tri)
    remap = np.full(len(xyz), -1, dtype=np.int64)
    remap[used] = np.arange(used.size)
    p = xyz[used].T.copy()
    t = remap[tri].T.copy()
    a, b, c = p[:, t[0]], p[:, t[1]], p[:, t[2]]
    area = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    neg = area < 0
    t[1, neg], t[2, neg] = t[2, neg].copy(), t[1, neg].copy()
    tag_to_index = np.full(len(lookup), -1, dtype=np.int64)
    tag_to_index[tags] = remap[lookup[tags]]
    return MeshTri(p, t), tag_to_index


def facets_of_curves(mesh: MeshTri, tag_to_index: np.ndarray, curves: list[int]) -> np.ndarray:
    """Indices into ``mesh.facets`` of the gmsh line elements on the given curve entities."""
    return facets_of_groups(mesh, tag_to_index, {"": curves})[""]


def facets_of_groups(
    mesh: MeshTri, tag_to_index: np.ndarray, groups: dict[str, list[int]]
) -> dict[str, np.ndarray]:
    """:func:`facets_of_curves` for many named curve groups (the facet keys sorted once)."""
    n = mesh.p.shape[1]
    f = np.sort(mesh.facets, axis=0)
    keys = f[0].astype(np.int64) * n + f[1]
    order = np.argsort(keys)
    sorted_keys = keys[order]
    result = {}
    for name, curves in groups.items():
        out = []
        for c in curves:
            etypes, _, enodes = gmsh.model.mesh.getElements(1, c)
            for et, nodes in zip(etypes, enodes, strict=True):
                if et != 1:
                    continue
                e = tag_to_index[np.asarray(nodes, dtype=np.int64).reshape(-1, 2)]
                e.sort(axis=1)
                k = e[:, 0] * n + e[:, 1]
                pos = np.searchsorted(sorted_keys, k)
                if np.any(pos >= len(sorted_keys)) or np.any(
                    sorted_keys[np.minimum(pos, len(keys) - 1)] != k
                ):
                    raise RuntimeError(f"gmsh line elements of curve {c} do not match mesh facets")
                out.append(order[pos])
        result[name] = np.unique(np.concatenate(out)) if out else np.zeros(0, dtype=np.int64)
    return result


def model_to_meshtri(scale: float = 1.0) -> tuple[MeshTri, dict[str, np.ndarray]]:
    """Linear triangles of the current gmsh model; physical curves become facet index sets."""
    mesh, tag_to_index = current_meshtri(scale)
    groups: dict[str, list[int]] = {}
    for dim, ptag in gmsh.model.getPhysicalGroups(1):
        name = gmsh.model.getPhysicalName(dim, ptag) or f"curve_{ptag}"
        groups[name] = [int(e) for e in gmsh.model.getEntitiesForPhysicalGroup(dim, ptag)]
    return mesh, facets_of_groups(mesh, tag_to_index, groups)
