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
