"""Which meshes a camera can see, and which of their faces to cull (pure NumPy, no GL).

Every test here is conservative: a mesh is dropped, or its back faces culled, only where that
cannot change the picture.

* **Frustum culling**: each geometry's bounding sphere, moved by the world matrix (its radius
  scaled by the matrix's largest singular value, so shear and non-uniform scale stay
  covered), is tested against the six planes of the view-projection matrix (Gribb and
  Hartmann). A sphere entirely outside one plane is culled; a sphere that only misses the
  frustum near a corner is drawn.
* **Face culling** (:func:`cull_faces`) follows the material's ``side``; when it is ``None``,
  back faces are culled on closed geometry whose bounding sphere the camera's near rectangle
  cannot reach: from outside a closed, outward-facing surface every back face lies behind a
  front face, so culling it only saves the shading.
"""

from __future__ import annotations

import numpy as np


def frustum_planes(view_projection: np.ndarray) -> np.ndarray:
    """The six inward planes ``(n, d)`` of a clip matrix, with unit ``n``: (6, 4).

    A world point ``p`` is inside when ``n . p + d >= 0`` for all six (OpenGL's clip volume
    ``-w <= x, y, z <= w``).
    """
    m = np.asarray(view_projection, np.float64)
    rows = np.stack([m[3] + m[0], m[3] - m[0], m[3] + m[1], m[3] - m[1], m[3] + m[2], m[3] - m[2]])
    lengths = np.linalg.norm(rows[:, :3], axis=1, keepdims=True)
    return rows / np.maximum(lengths, 1e-300)


def world_spheres(
    models: np.ndarray, centres: np.ndarray, radii: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Bounding spheres of object-space spheres moved by ``models`` (N, 4, 4).

    Returns ``(centres (N, 3), radii (N,))``; each radius grows by the largest singular value
    of the matrix's 3x3 part, which bounds how far any point can move from the centre.
    """
    models = np.asarray(models, np.float64)
    centres = np.einsum("nij,nj->ni", models[:, :3, :3], centres) + models[:, :3, 3]
    linear = models[:, :3, :3]
    stretch = np.sqrt(np.linalg.eigvalsh(np.einsum("nji,njk->nik", linear, linear))[:, -1])
    return centres, np.asarray(radii, np.float64) * stretch


def in_frustum(planes: np.ndarray, centres: np.ndarray, radii: np.ndarray) -> np.ndarray:
    """Boolean mask of the spheres not entirely outside any of the ``planes``."""
    distances = centres @ planes[:, :3].T + planes[:, 3]
    return np.all(distances >= -radii[:, None], axis=1)


def near_reach(view_projection: np.ndarray, eye: np.ndarray) -> float:
    """The largest distance from ``eye`` to a corner of the near clipping rectangle.

    A sphere farther than this plus its radius from the eye cannot be cut by the near
    plane, for perspective and orthographic cameras alike.
    """
    corners = np.array([[x, y, -1.0, 1.0] for x in (-1.0, 1.0) for y in (-1.0, 1.0)])
    world = corners @ np.linalg.inv(np.asarray(view_projection, np.float64)).T
    world = world[:, :3] / world[:, 3:]
    return float(np.linalg.norm(world - eye, axis=1).max())


def camera_outside(eye: np.ndarray, reach: float, centres: np.ndarray,
                   radii: np.ndarray) -> np.ndarray:  # fmt: skip
    """Mask of the spheres that neither hold the eye nor are cut by the near rectangle."""
    return np.linalg.norm(centres - eye, axis=1) > radii + reach


#: GL face to cull per ``side`` (``None``: nothing culled)
_CULLED_FACE = {"front": "back", "back": "front", "both": None}


def cull_faces(side: str | None, closed: bool, outside: bool) -> str | None:
    """The face GL should cull for a mesh: ``"back"``, ``"front"`` or ``None`` (neither).

    ``side`` is the material's; ``None`` (automatic) culls back faces only where
    ``closed`` geometry is seen from ``outside``.
    """
    if side is None:
        return "back" if closed and outside else None
    return _CULLED_FACE[side]


def world_boxes(models: np.ndarray, lows: np.ndarray, highs: np.ndarray):
    """Axis-aligned world boxes of object-space boxes ``lows``-``highs`` (N, 3) moved by
    ``models`` (N, 4, 4): ``(lows, highs)``, each box holding its transformed corners."""
    models = np.asarray(models, np.float64)
    centres = (np.asarray(lows, np.float64) + highs) / 2.0
    halves = (np.asarray(highs, np.float64) - lows) / 2.0
    linear = models[:, :3, :3]
    moved = np.einsum("nij,nj->ni", linear, centres) + models[:, :3, 3]
    reach = np.einsum("nij,nj->ni", np.abs(linear), halves)
    return moved - reach, moved + reach


def frustum_corners(view_projection: np.ndarray) -> np.ndarray:
    """The eight world corners of a clip matrix's volume (OpenGL's -1..1 cube): (8, 3)."""
    cube = np.array([[x, y, z, 1.0] for x in (-1.0, 1.0) for y in (-1.0, 1.0)
                     for z in (-1.0, 1.0)])  # fmt: skip
    world = cube @ np.linalg.inv(np.asarray(view_projection, np.float64)).T
    return world[:, :3] / world[:, 3:]


def boxes_in_frustum(planes: np.ndarray, corners: np.ndarray, lows: np.ndarray,
                     highs: np.ndarray) -> np.ndarray:  # fmt: skip
    """Mask of the boxes ``lows``-``highs`` (N, 3) that may meet a frustum, given by its
    inward ``planes`` (:func:`frustum_planes`) and ``corners`` (:func:`frustum_corners`).

    A box is out when it lies wholly outside one plane (its corner farthest along the
    plane's normal is outside), or when the frustum lies wholly beyond one of the box's
    faces (every frustum corner past it): the second test catches a large flat box that
    straddles the side planes of a frustum it misses (a floor below a light's upward face).
    """
    lows, highs = np.asarray(lows, np.float64), np.asarray(highs, np.float64)
    normals, offsets = planes[:, :3], planes[:, 3]
    farthest = np.where(normals[None, :, :] >= 0.0, highs[:, None, :], lows[:, None, :])
    reach = np.einsum("npk,pk->np", farthest, normals) + offsets
    inside = np.all(reach >= -1e-9 * (1.0 + np.abs(offsets)), axis=1)
    scale = 1e-9 * (1.0 + np.abs(corners).max())
    beyond_low = np.all(corners[None, :, :] < lows[:, None, :] - scale, axis=1)
    beyond_high = np.all(corners[None, :, :] > highs[:, None, :] + scale, axis=1)
    return inside & ~np.any(beyond_low | beyond_high, axis=1)
