"""Per-vertex tangent frames from positions and texture coordinates (pure NumPy).

A tangent-space normal map stores, per texel, a normal in the frame ``(T, B, N)`` of the
surface: ``T = dP/du`` (red), ``B = dP/dv`` (green), ``N`` the surface normal (blue). The
vertex stage receives ``T`` and the handedness ``w = ±1`` and rebuilds
``B = w * cross(N, T)`` (glTF's ``TANGENT`` attribute and MikkTSpace store the same).

:func:`vertex_tangents` follows MikkTSpace on the usual meshes (smooth surfaces whose uv
charts do not fold): per triangle corner, the triangle's ``dP/du`` and ``dP/dv`` projected
onto the plane of the vertex normal and normalized, summed with the corner's angle as weight;
the sum orthonormalized against ``N`` (Gram-Schmidt); ``w`` the sign of
``dot(cross(N, T), B)``. Unlike MikkTSpace it never splits vertices: a vertex shared by uv
charts of opposite orientation (a mirrored uv seam that shares vertices) gets one average.
"""

from __future__ import annotations

import numpy as np


def vertex_tangents(positions, normals, uvs, indices) -> np.ndarray:
    """(N, 4) float32 unit tangents ``(Tx, Ty, Tz, w)`` of an indexed triangle mesh.

    Parameters
    ----------
    positions, normals : (N, 3) arrays
        Vertex positions and unit normals.
    uvs : (N, 2) array
        Texture coordinates (``v`` up, as in OpenGL): ``T`` points along growing ``u``.
    indices : (M, 3) integer array
        Counter-clockwise triangles.

    Returns
    -------
    numpy.ndarray
        ``T`` is perpendicular to the vertex normal; ``w`` is +1 when ``(T, B, N)`` with
        ``B = dP/dv`` is right-handed, -1 when the uv chart is mirrored. Vertices no
        triangle with non-degenerate uvs touches get an arbitrary unit ``T`` perpendicular
        to ``N`` and ``w = 1``.
    """
    p = np.asarray(positions, np.float64).reshape(-1, 3)
    n = _unit(np.asarray(normals, np.float64).reshape(-1, 3))
    uv = np.asarray(uvs, np.float64).reshape(-1, 2)
    tri = np.asarray(indices, np.int64).reshape(-1, 3)
    tangent_sum = np.zeros_like(p)
    bitangent_sum = np.zeros_like(p)
    if len(tri):
        p0, p1, p2 = (p[tri[:, k]] for k in range(3))
        t0, t1, t2 = (uv[tri[:, k]] for k in range(3))
        e1, e2 = p1 - p0, p2 - p0
        (du1, dv1), (du2, dv2) = (t1 - t0).T, (t2 - t0).T
        area = du1 * dv2 - du2 * dv1  # twice the signed uv area
        usable = np.abs(area) > 1e-20
        inverse = np.where(usable, 1.0 / np.where(usable, area, 1.0), 0.0)[:, None]
        face_tangent = (e1 * dv2[:, None] - e2 * dv1[:, None]) * inverse  # dP/du
        face_bitangent = (e2 * du1[:, None] - e1 * du2[:, None]) * inverse  # dP/dv
        corners = (p0, p1, p2)
        for k in range(3):
            vertex = tri[:, k]
            here, after, before = corners[k], corners[(k + 1) % 3], corners[(k + 2) % 3]
            weight = _angle(after - here, before - here) * usable
            normal = n[vertex]
            for face_vector, total in ((face_tangent, tangent_sum),
                                       (face_bitangent, bitangent_sum)):  # fmt: skip
                projected = _unit(face_vector - normal * _dot(normal, face_vector)[:, None])
                np.add.at(total, vertex, projected * weight[:, None])
    tangent = tangent_sum - n * _dot(n, tangent_sum)[:, None]
    length = np.linalg.norm(tangent, axis=1)
    missing = length < 1e-12
    if np.any(missing):
        tangent[missing] = _any_perpendicular(n[missing])
        length[missing] = 1.0
    tangent /= length[:, None]
    handedness = np.where(_dot(np.cross(n, tangent), bitangent_sum) < 0.0, -1.0, 1.0)
    return np.column_stack([tangent, handedness]).astype(np.float32)


def _dot(a, b):
    return np.einsum("ij,ij->i", a, b)


def _unit(v):
    length = np.linalg.norm(v, axis=-1, keepdims=True)
    return np.where(length > 1e-30, v / np.maximum(length, 1e-30), 0.0)


def _angle(a, b):
    """The angle between the rows of ``a`` and ``b`` (0 for degenerate edges)."""
    cosine = _dot(_unit(a), _unit(b))
    return np.arccos(np.clip(cosine, -1.0, 1.0))


def _any_perpendicular(n):
    """A unit vector perpendicular to each row of ``n``."""
    helper = np.where(np.abs(n[:, :1]) < 0.9, [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
    return _unit(np.cross(n, helper))
