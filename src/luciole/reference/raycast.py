"""A NumPy ray caster over analytic shapes: primary rays of a luciole camera, nearest hits
per pixel (depth, world position, world normal, shape index) and occlusion of segments.

The primary ray of a pixel runs from its point on the near clip plane to its point on the far
clip plane, unprojected through the inverse of the camera's ``projection @ view`` at the
pixel centre (``x_ndc = 2 (col + 0.5) / W - 1``, ``y_ndc = 1 - 2 (row + 0.5) / H``, row 0 at
the top as in rendered images). So perspective and orthographic cameras are handled alike,
the parameter ``t`` in [0, 1] covers exactly what OpenGL keeps after clipping, and the depth
along the view axis is ``near + t (far - near)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from luciole.reference.raycast_shapes import Box, Plane, Shape, Sphere

__all__ = [
    "Box",
    "CameraRays",
    "PixelHits",
    "Plane",
    "Shape",
    "Sphere",
    "camera_rays",
    "nearest_hits",
    "occluded",
    "pixel_hits",
]


@dataclass(frozen=True)
class CameraRays:
    """Rays through the pixel centres: ``origin`` on the near plane, ``direction`` to the far
    plane (not unit: ``t = 1`` is the far plane), both (H, W, 3) world space."""

    origin: np.ndarray
    direction: np.ndarray
    near: float
    far: float
    eye: np.ndarray


def camera_rays(camera, width: int, height: int) -> CameraRays:
    """The primary rays of ``camera`` rendering ``width`` x ``height`` pixels (its own aspect
    if set, else ``width / height``, as the renderer does)."""
    projection = camera.projection_matrix(width / height)
    inverse = np.linalg.inv(projection @ camera.view_matrix)
    cols, rows = np.meshgrid(np.arange(width) + 0.5, np.arange(height) + 0.5)
    x, y = 2.0 * cols / width - 1.0, 1.0 - 2.0 * rows / height

    def unproject(z_ndc: float) -> np.ndarray:
        ndc = np.stack([x, y, np.full_like(x, z_ndc), np.ones_like(x)], axis=-1)
        clip = ndc @ inverse.T
        return clip[..., :3] / clip[..., 3:]

    near_points, far_points = unproject(-1.0), unproject(1.0)
    return CameraRays(
        near_points,
        far_points - near_points,
        float(camera.near),
        float(camera.far),
        np.asarray(camera.world_position, np.float64),
    )


@dataclass(frozen=True)
class Hits:
    """The nearest hit of each ray: ``t`` (inf where none), ``index`` into the shapes (-1
    where none), world ``position`` and unit ``normal`` facing the ray's origin (NaN where
    none; the side OpenGL lights on a two-sided surface), texture coordinates ``uv``."""

    t: np.ndarray
    index: np.ndarray
    position: np.ndarray
    normal: np.ndarray
    uv: np.ndarray

    @property
    def mask(self) -> np.ndarray:
        """True where the ray met a shape."""
        return self.index >= 0


def nearest_hits(shapes, origin, direction, t_min=0.0, t_max=np.inf) -> Hits:
    """The nearest of ``shapes`` along each ray ``origin + t direction``, ``t_min < t < t_max``."""
    origin = np.asarray(origin, np.float64)
    direction = np.asarray(direction, np.float64)
    shape = origin.shape[:-1]
    best = np.full(shape, np.inf)
    index = np.full(shape, -1, np.int64)
    for k, item in enumerate(shapes):
        t = item.intersect(origin, direction, t_min, t_max)
        closer = t < best
        best = np.where(closer, t, best)
        index = np.where(closer, k, index)
    position = np.full(shape + (3,), np.nan)
    normal = np.full(shape + (3,), np.nan)
    uv = np.full(shape + (2,), np.nan)
    for k, item in enumerate(shapes):
        mine = index == k
        if not mine.any():
            continue
        points = origin[mine] + best[mine][:, None] * direction[mine]
        n, uv[mine] = item.surface(points)
        facing_away = np.sum(n * direction[mine], axis=-1) > 0.0
        normal[mine] = np.where(facing_away[:, None], -n, n)
        position[mine] = points
    return Hits(best, index, position, normal, uv)


def occluded(shapes, origin, direction, t_max=np.inf) -> np.ndarray:
    """True where the segment ``origin + t direction``, ``0 < t < t_max``, meets any shape that
    casts shadows (``shape.cast_shadow``)."""
    origin = np.asarray(origin, np.float64)
    blocked = np.zeros(origin.shape[:-1], bool)
    for item in shapes:
        if item.cast_shadow:
            blocked |= np.isfinite(item.intersect(origin, direction, 0.0, t_max))
    return blocked


@dataclass(frozen=True)
class PixelHits(Hits):
    """:class:`Hits` of a camera's pixels (arrays (H, W, ...)) with ``depth``: the distance
    along the view axis (scene units, like a linearized depth buffer; inf on the background),
    and the ``rays`` they came from."""

    depth: np.ndarray = None
    rays: CameraRays = None


def pixel_hits(shapes, camera, width: int, height: int) -> PixelHits:
    """What each pixel of ``camera`` at ``width`` x ``height`` sees among ``shapes``.

    Returns depth (float64 (H, W), along the view axis, inf where nothing is hit), world
    position and unit world normal facing the camera ((H, W, 3), NaN where nothing is hit)
    and the index of the shape in ``shapes`` ((H, W) int64, -1 for the background), exactly
    at the pixel centres and clipped by the camera's near and far planes.
    """
    rays = camera_rays(camera, width, height)
    hits = nearest_hits(shapes, rays.origin, rays.direction, 0.0, 1.0)
    # Hits exactly at t = 0 (on the near plane) are kept by OpenGL; t_min = 0 is exclusive.
    depth = np.where(hits.mask, rays.near + hits.t * (rays.far - rays.near), np.inf)
    return PixelHits(hits.t, hits.index, hits.position, hits.normal, hits.uv, depth, rays)
