"""Lines in NumPy: the pixels a segment of a width in pixels covers (``lines.vert``).

A segment from window position ``a`` to ``b`` (origin bottom-left) of width ``w`` covers the
pixels whose centres ``p`` satisfy ``0 < (p - a) . u < |b - a|`` and ``|(p - a) x u| < w / 2``
with ``u = (b - a) / |b - a|``: the rectangle around it, no caps.
"""

from __future__ import annotations

import numpy as np


def segment_coverage(a, b, width: float, image_width: int, image_height: int) -> np.ndarray:
    """(height, width) bool, row 0 at the top: the pixels the segment covers."""
    a = np.asarray(a, np.float64)
    b = np.asarray(b, np.float64)
    length = float(np.linalg.norm(b - a))
    u = (b - a) / length if length > 0 else np.array([1.0, 0.0])
    x = np.arange(image_width) + 0.5 - a[0]
    y = np.arange(image_height) + 0.5 - a[1]
    along = x[None, :] * u[0] + y[:, None] * u[1]
    across = x[None, :] * u[1] - y[:, None] * u[0]
    inside = (along > 0) & (along < length) & (np.abs(across) < width / 2.0)
    return inside[::-1]


def clip_segment_near(a, b, view_projection: np.ndarray):
    """The part of the world segment ``a``-``b`` in front of the near plane, as clip-space
    ends ``(clip_a, clip_b)`` (4,) each, or None when it lies wholly behind it (GL's near
    plane ``z = -w``; ``lines.vert`` moves an end behind it along the segment onto it)."""
    vp = np.asarray(view_projection, np.float64)
    clip_a = vp @ np.append(np.asarray(a, np.float64), 1.0)
    clip_b = vp @ np.append(np.asarray(b, np.float64), 1.0)
    near_a, near_b = clip_a[2] + clip_a[3], clip_b[2] + clip_b[3]
    if near_a < 0 and near_b < 0:
        return None
    if near_a < 0:
        clip_a = clip_a + near_a / (near_a - near_b) * (clip_b - clip_a)
    elif near_b < 0:
        clip_b = clip_b + near_b / (near_b - near_a) * (clip_a - clip_b)
    return clip_a, clip_b


def window_of_clip(clip, width: int, height: int) -> np.ndarray:
    """Window coordinates (origin bottom-left) of a clip-space point (4,)."""
    ndc = np.asarray(clip[:2], np.float64) / clip[3]
    return (ndc * 0.5 + 0.5) * np.array([width, height], np.float64)


def segment_distances(a, b, image_width: int, image_height: int):
    """``(along, across, length)`` of every pixel centre for the window segment ``a``-``b``
    (see :func:`segment_coverage`): for tests that leave edge pixels undecided."""
    a = np.asarray(a, np.float64)
    b = np.asarray(b, np.float64)
    length = float(np.linalg.norm(b - a))
    u = (b - a) / length if length > 0 else np.array([1.0, 0.0])
    x = np.arange(image_width) + 0.5 - a[0]
    y = np.arange(image_height) + 0.5 - a[1]
    along = x[None, :] * u[0] + y[:, None] * u[1]
    across = x[None, :] * u[1] - y[:, None] * u[0]
    return along[::-1], across[::-1], length
