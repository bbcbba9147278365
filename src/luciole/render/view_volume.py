"""A camera's view volume in view space, from its projection matrix (NumPy only).

View space here is ``(x, y, depth)`` with ``depth = -z`` along the viewing axis, so that both
OpenGL perspective and orthographic projections are described by a scale and an offset per
axis (:func:`view_volume`); the light clusters (:mod:`luciole.render.clusters`) test spheres
against it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class ViewVolume:
    """The camera's view volume in view space ``(x, y, depth)``, depth along the view axis.

    A pixel column boundary at NDC ``n`` lies at ``x = (n - x_offset) / x_scale`` times the
    depth for a perspective camera, and at that ``x`` for an orthographic one (same for y).
    """

    perspective: bool
    near: float
    far: float
    x_scale: float
    x_offset: float
    y_scale: float
    y_offset: float

    def edges(self, ndc: np.ndarray, axis: int) -> np.ndarray:
        """Slope (perspective) or coordinate (orthographic) of NDC values along x or y."""
        scale, offset = (
            (self.x_scale, self.x_offset) if axis == 0 else (self.y_scale, self.y_offset)
        )
        return (np.asarray(ndc, np.float64) - offset) / scale

    def ndc(self, coordinate: np.ndarray, depth: np.ndarray, axis: int) -> np.ndarray:
        """NDC of view-space ``coordinate`` at ``depth`` along x (0) or y (1)."""
        scale, offset = (
            (self.x_scale, self.x_offset) if axis == 0 else (self.y_scale, self.y_offset)
        )
        return (coordinate / depth if self.perspective else coordinate) * scale + offset

    def corners(self) -> np.ndarray:
        """The 8 corners of the volume, (8, 3) view-space ``(x, y, depth)``."""
        out = []
        for depth in (self.near, self.far):
            for nx in (-1.0, 1.0):
                for ny in (-1.0, 1.0):
                    x, y = self.edges(nx, 0), self.edges(ny, 1)
                    if self.perspective:
                        x, y = x * depth, y * depth
                    out.append((x, y, depth))
        return np.array(out, np.float64)


def view_volume(projection: np.ndarray) -> ViewVolume | None:
    """The view volume of an OpenGL perspective or orthographic matrix; None for others."""
    p = np.asarray(projection, np.float64)
    if np.allclose(p[3], (0, 0, -1, 0)) and p[0, 1] == p[1, 0] == p[0, 3] == p[1, 3] == 0:
        near, far = p[2, 3] / (p[2, 2] - 1.0), p[2, 3] / (p[2, 2] + 1.0)
        # ndc_x = (P00 x + P02 z) / -z with depth = -z: P00 * x / depth - P02
        volume = ViewVolume(True, near, far, p[0, 0], -p[0, 2], p[1, 1], -p[1, 2])
    elif np.allclose(p[3], (0, 0, 0, 1)) and p[0, 1] == p[1, 0] == p[0, 2] == p[1, 2] == 0:
        near, far = (p[2, 3] + 1.0) / p[2, 2], (p[2, 3] - 1.0) / p[2, 2]
        volume = ViewVolume(False, near, far, p[0, 0], p[0, 3], p[1, 1], p[1, 3])
    else:
        return None
    usable = np.isfinite([near, far]).all() and 0.0 < near < far
    return volume if usable and volume.x_scale > 0 and volume.y_scale > 0 else None


def misses(volume: ViewVolume, centre: np.ndarray, radius: np.ndarray) -> np.ndarray:
    """Spheres wholly outside the volume (beyond one of its six planes)."""
    x, y, depth = centre.T
    outside = (depth + radius < volume.near) | (depth - radius > volume.far)
    for axis, coordinate in ((0, x), (1, y)):
        low, high = volume.edges(-1.0, axis), volume.edges(1.0, axis)
        if volume.perspective:  # side planes through the eye: coordinate = slope * depth
            outside |= (coordinate - low * depth) / np.hypot(1.0, low) < -radius
            outside |= (high * depth - coordinate) / np.hypot(1.0, high) < -radius
        else:
            outside |= (coordinate + radius < low) | (coordinate - radius > high)
    return outside


def holds(volume: ViewVolume, centre: np.ndarray, radius: np.ndarray) -> np.ndarray:
    """Spheres that contain the whole volume (all 8 corners of the convex volume)."""
    corners = volume.corners()
    distance = np.linalg.norm(centre[:, None, :] - corners[None], axis=2).max(axis=1)
    return distance < radius
