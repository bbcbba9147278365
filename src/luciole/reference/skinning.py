"""NumPy reference of skinning and morph targets (float64), as the vertex stage does them.

Order per vertex (glTF 2.0, three.js's ``morphtarget_vertex`` then ``skinning_vertex``)::

    p = p0 + sum_t m_t dP_t          n = n0 + sum_t m_t dN_t        # morph weights m
    S = sum_k w_k J_{j_k}                                             # up to 4 joints
    p' = S p                         n' = normalize(mat3(S) n)

then the mesh's model matrix places ``p'`` and its normal matrix turns ``n'``, as for any
mesh. ``J`` are the skin's joint matrices (:meth:`luciole.scene.skin.Skin.joint_matrices`).
"""

from __future__ import annotations

import numpy as np


def morph_vertices(positions, normals, position_deltas, normal_deltas, weights):
    """Positions and normals (N, 3) after morph targets (K, N, 3) with weights (K,).

    ``normal_deltas`` may be None (the normals stay); normals come back unnormalized (the
    skinning or the fragment stage normalizes them).
    """
    w = np.asarray(weights, np.float64)
    p = np.asarray(positions, np.float64)
    n = np.asarray(normals, np.float64)
    if position_deltas is not None and len(w):
        p = p + np.einsum("k,knc->nc", w, np.asarray(position_deltas, np.float64))
    if normal_deltas is not None and len(w):
        n = n + np.einsum("k,knc->nc", w, np.asarray(normal_deltas, np.float64))
    return p, n


def skin_matrices(joints, weights, joint_matrices) -> np.ndarray:
    """(N, 4, 4) ``S = sum_k w_k J_{j_k}`` of vertices with (N, 4) joints and weights."""
    j = np.asarray(joints, np.int64)
    w = np.asarray(weights, np.float64)
    matrices = np.asarray(joint_matrices, np.float64)
    return np.einsum("nk,nkab->nab", w, matrices[j])


def skin_vertices(positions, normals, joints, weights, joint_matrices):
    """Skinned positions (N, 3) and unit normals (N, 3), in the mesh's geometry space."""
    s = skin_matrices(joints, weights, joint_matrices)
    p = np.asarray(positions, np.float64)
    n = np.asarray(normals, np.float64)
    moved = np.einsum("nab,nb->na", s[:, :3, :3], p) + s[:, :3, 3]
    turned = np.einsum("nab,nb->na", s[:, :3, :3], n)
    length = np.linalg.norm(turned, axis=1, keepdims=True)
    return moved, turned / np.where(length > 0, length, 1.0)


def deformed_vertices(mesh):
    """A mesh's vertices as drawn now: morphed, then skinned (geometry space, float64)."""
    geometry = mesh.geometry
    p, n = geometry.positions, geometry.normals
    weights = getattr(mesh, "morph_weights", None)
    if geometry.morph_positions is not None and weights is not None:
        p, n = morph_vertices(p, n, geometry.morph_positions, geometry.morph_normals, weights)
    skin = getattr(mesh, "skin", None)
    if skin is not None:
        matrices = skin.joint_matrices(mesh.geometry_world_matrix)
        p, n = skin_vertices(p, n, geometry.joints, geometry.weights, matrices)
    else:
        n = np.asarray(n, np.float64)
        n = n / np.linalg.norm(n, axis=1, keepdims=True)
    return np.asarray(p, np.float64), n
