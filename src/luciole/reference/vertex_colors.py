"""NumPy reference of vertex colours (``Geometry.colors``), float64.

The vertex stage passes each vertex's linear RGBA colour on; the rasterizer interpolates it
over the triangle (perspective-correct: barycentric weights of the surface point itself),
and the material multiplies its base colour by it before lighting::

    c      = w0 c0 + w1 c1 + w2 c2              # the point's barycentric weights w
    Phong:    Ka' = Ka * c.rgb,  Kd' = Kd * c.rgb  (Ks unchanged)
    toon:     colour' = colour * c.rgb,  ambient' = ambient * c.rgb
    cartoon:  texel' = texel * c (before the posterized brightness)
    alpha' = alpha * c.a                        # matters where the material blends

(three.js's ``vertexColors``: ``diffuseColor *= vColor``.)
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np


def barycentric_weights(points, a, b, c) -> np.ndarray:
    """Weights ``(w0, w1, w2)`` (..., 3) of ``points`` (..., 3) in the triangle ``a b c``.

    The points are taken in the triangle's plane (projected onto it); weights sum to 1.
    """
    a, b, c = (np.asarray(v, np.float64) for v in (a, b, c))
    p = np.asarray(points, np.float64)
    e1, e2, d = b - a, c - a, p - a
    d11, d12, d22 = e1 @ e1, e1 @ e2, e2 @ e2
    d1, d2 = d @ e1, d @ e2
    denominator = d11 * d22 - d12 * d12
    w1 = (d22 * d1 - d12 * d2) / denominator
    w2 = (d11 * d2 - d12 * d1) / denominator
    return np.stack([1.0 - w1 - w2, w1, w2], axis=-1)


def interpolate_vertex_colors(colors, weights) -> np.ndarray:
    """``sum_k w_k c_k``: (..., 4) RGBA of points with barycentric ``weights`` (..., 3) in a
    triangle whose corners have the RGBA ``colors`` (3, 4) (RGB rows get alpha 1)."""
    colors = np.asarray(colors, np.float64)
    if colors.shape[-1] == 3:
        colors = np.concatenate([colors, np.ones((*colors.shape[:-1], 1))], axis=-1)
    return np.asarray(weights, np.float64) @ colors


def vertex_colored_phong(material, color) -> SimpleNamespace:
    """A Phong material's coefficients with ``Ka`` and ``Kd`` times the points' vertex
    colours (..., 3 or 4), for :func:`luciole.reference.phong.shade_surface`."""
    rgb = np.asarray(color, np.float64)[..., :3]
    return SimpleNamespace(
        ambient=np.asarray(material.ambient, np.float64) * rgb,
        diffuse=np.asarray(material.diffuse, np.float64) * rgb,
        specular=np.asarray(material.specular, np.float64),
        shininess=material.shininess,
        shading=getattr(material, "shading", "phong"),
    )
