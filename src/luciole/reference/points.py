"""Points in NumPy: projection, pixel coverage and blending, as ``points.vert/frag`` draw them.

Window coordinates have their origin at the bottom-left corner (GL's); images are returned
with row 0 at the top, as luciole's renders. A point of diameter ``d`` pixels at window
position ``(x_w, y_w)`` covers the pixels whose centres ``(i + 1/2, j + 1/2)`` lie inside the
square of side ``d`` centred on it (the GL point rule), or with ``shape="circle"`` within
``d / 2`` of its centre.
"""

from __future__ import annotations

import numpy as np


def window_positions(world: np.ndarray, view_projection: np.ndarray, width: int, height: int):
    """``(xy, clip_w)``: window coordinates (N, 2) and clip w (N,) of world points (N, 3)."""
    world = np.asarray(world, dtype=np.float64)
    clip = np.c_[world, np.ones(len(world))] @ np.asarray(view_projection, np.float64).T
    ndc = clip[:, :2] / clip[:, 3:4]
    xy = (ndc * 0.5 + 0.5) * np.array([width, height], dtype=np.float64)
    return xy, clip[:, 3]


def point_diameter_px(size, clip_w, projection: np.ndarray, height: int, size_space: str):
    """Diameters in pixels: ``size`` itself, or ``size P[1][1] (height / 2) / clip_w``."""
    if size_space == "screen":
        return np.broadcast_to(np.asarray(size, np.float64), np.shape(clip_w))
    return np.asarray(size, np.float64) * projection[1, 1] * height / 2.0 / clip_w


def point_coverage(centre, diameter: float, width: int, height: int, shape: str = "square"):
    """(height, width) bool: the pixels one point covers (row 0 at the top)."""
    x = np.arange(width) + 0.5 - centre[0]
    y = np.arange(height) + 0.5 - centre[1]
    half = diameter / 2.0
    if shape == "circle":
        inside = x[None, :] ** 2 + y[:, None] ** 2 <= half * half
    else:
        inside = (np.abs(x)[None, :] < half) & (np.abs(y)[:, None] < half)
    return inside[::-1]


def blend_over(destination, rgb, alpha):
    """``alpha * clamp(rgb) + (1 - alpha) * destination`` (premultiplied "over")."""
    return np.clip(rgb, 0.0, 1.0) * alpha + np.asarray(destination) * (1.0 - alpha)


def blend_additive(destination, rgb, alpha):
    """``destination + alpha * clamp(rgb)``, clamped to [0, 1] by the 8-bit target."""
    return np.minimum(np.asarray(destination) + np.clip(rgb, 0.0, 1.0) * alpha, 1.0)


def draw_points(image, xy, diameters, colors, *, shape="square", blending="opaque",
                opacity=1.0):  # fmt: skip
    """Draw points into ``image`` (H, W, 3 floats in [0, 1], row 0 at the top) in order,
    each blend rounded to 8 bits as an RGBA8 target stores it; returns the image."""
    height, width = image.shape[:2]
    image = np.array(image, dtype=np.float64)
    for centre, diameter, color in zip(xy, diameters, colors, strict=True):
        mask = point_coverage(centre, diameter, width, height, shape)
        rgb = np.asarray(color[:3], np.float64)
        alpha = (float(color[3]) if len(color) > 3 else 1.0) * opacity
        if blending == "opaque":
            image[mask] = np.clip(rgb, 0.0, 1.0)
        elif blending == "blended":
            image[mask] = blend_over(image[mask], rgb, alpha)
        else:
            image[mask] = blend_additive(image[mask], rgb, alpha)
        image[mask] = np.round(image[mask] * 255.0) / 255.0
    return image


def soft_fade(surface_depth, point_depth, soft: float):
    """The soft-particle alpha factor: ``clamp((surface - point) / soft, 0, 1)`` (view depths)."""
    return np.clip((np.asarray(surface_depth) - np.asarray(point_depth)) / soft, 0.0, 1.0)
