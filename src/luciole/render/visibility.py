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
