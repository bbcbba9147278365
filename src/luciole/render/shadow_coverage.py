"""Where in a shadow map its casters can have been drawn: the rect that gates the lookups
(no GL).

A map is cleared to the far depth and only its casters are drawn into it, so a lookup
whose every filter tap lands outside the casters' texels is fully lit, and the filter's
taps (each a software comparison on a CPU driver) would only confirm it. The casters'
world boxes, projected by the view, bound those texels; :func:`caster_rect` widens that
bound by the filter's reach and the bilinear footprint, and the record's ``caster_rect``
lets ``shadow_sampling.glsl`` skip the taps of every lookup outside it: the same factor
(1), without the work.
"""

from __future__ import annotations

import numpy as np

from luciole.render.shadow_fitting import ShadowView

#: Lookups read 2x2 texels around each tap (bilinear comparison): one texel beyond the tap,
#: and half a texel more for the float rounding of the projection.
BILINEAR_REACH_TEXELS = 1.5
#: A caster rect that gates every lookup (a map with no caster).
EMPTY_RECT = (2.0, 2.0, -1.0, -1.0)
_BOX_CORNERS = np.array([[(i >> 0) & 1, (i >> 1) & 1, (i >> 2) & 1] for i in range(8)], bool)


def caster_rect(view: ShadowView, lows: np.ndarray, highs: np.ndarray, reach_texels: float,
                side: int) -> tuple[float, float, float, float] | None:  # fmt: skip
    """The rect ``(low_u, low_v, high_u, high_v)`` of the map's [0, 1] coordinates outside
    which no lookup of ``view`` (a map of ``side`` texels, whose filter reaches
    ``reach_texels`` from the lookup's centre) reads a texel of the casters whose world
    boxes are ``lows``, ``highs`` (k, 3); None when no such rect is known (a box reaches
    behind a perspective view's eye, where the projection folds over)."""
    if not len(lows):
        return EMPTY_RECT
    corners = np.where(_BOX_CORNERS[None], highs[:, None, :], lows[:, None, :]).reshape(-1, 3)
    rows = np.asarray(view.view_projection, np.float64)[[0, 1, 3]]  # clip x, y and w
    clip = corners @ rows[:, :3].T + rows[:, 3]
    w = clip[:, 2]
    if not np.all(w > 1e-9 * max(1.0, float(np.abs(w).max()))):
        return None
    local = clip[:, :2] / w[:, None] * 0.5 + 0.5
    margin = (reach_texels + BILINEAR_REACH_TEXELS) / side
    low = local.min(axis=0) - margin
    high = local.max(axis=0) + margin
    if np.any(low > 1.0) or np.any(high < 0.0):
        return EMPTY_RECT
    low, high = np.maximum(low, -1.0), np.minimum(high, 2.0)
    return (float(low[0]), float(low[1]), float(high[0]), float(high[1]))
