"""Lines: polylines or segment lists with a width in pixels (drawn as screen-space quads)."""

from __future__ import annotations

import numpy as np

from luciole.errors import ValidationError
from luciole.scene import live_drawables
from luciole.scene.node import Node
from luciole.scene.object_ids import ObjectIdentified
from luciole.scene.points import as_point_colours, as_positions
from luciole.validated import scalar_property, uploaded_array_property


class Lines(ObjectIdentified, Node):
    """A node drawing lines through ``points``, unlit, ``width`` pixels wide.

    Each segment from ``a`` to ``b`` covers the pixels whose centres lie within ``width / 2``
    of the projected segment, measured across it, and between its ends (a rectangle: no caps,
    so thick polylines show notches at sharp corners). Colours are interpolated along each
    segment. Core profiles cap ``glLineWidth`` at 1, so every segment is two triangles.

    Parameters
    ----------
    points : (N, 3) numbers
        Local-space points.
    colors : None, one RGB, or (N, 3) / (N, 4) per point
        Linear RGB (alpha ignored); None: white.
    width : float > 0, default 1
        Pixels.
    segments : bool, default False
        False: one polyline through the points in order (N - 1 segments); True: the pairs
        ``(points[0], points[1]), (points[2], points[3]), ...`` (N even).

    Notes
    -----
    A segment crossing the camera's near plane is clipped there (its visible part drawn);
    one wholly behind it is not drawn.
    """

    animation_excluded = {
        "points": "per-point arrays are assigned, not keyed",
        "colors": "per-point arrays are assigned, not keyed",
        "object_id": "an object id is a label, not a quantity",
    }

    width = scalar_property("width", "Line width in pixels (> 0).", minimum=0,
                            exclusive_minimum=True)  # fmt: skip

    def __init__(self, points, colors=None, width: float = 1.0, *, segments: bool = False,
                 object_id: int | None = None, **node_kwargs):  # fmt: skip
        super().__init__(**node_kwargs)
        self._segments = bool(segments)
        self.version = 0
        self.points = points
        self.colors = colors
        self.width = width
        live_drawables.register(self)
        self._init_object_id(object_id)

    @property
    def segments(self) -> bool:
        return self._segments

    def _store_points(self, value) -> np.ndarray:
        points = as_positions(value, "Lines.points")
        if self._segments and len(points) % 2:
            raise ValidationError(
                f"Lines.points: segments=True takes pairs of points, got {len(points)} points"
            )
        if getattr(self, "_colors", None) is not None and len(self._colors) != len(points):
            self._colors = np.repeat(self._colors[:1], len(points), axis=0)
        return points

    points = uploaded_array_property(
        "points",
        _store_points,
        "(N, 3) float32 local points (read-only view; assign to "
        "change: colours follow a new count).",
    )
    colors = uploaded_array_property(
        "colors",
        lambda self, value: as_point_colours(value, len(self._points), "Lines.colors"),
        "(N, 4) float32 linear RGBA (read-only view; assign to change).",
    )

    def segment_ends(self) -> tuple[np.ndarray, np.ndarray]:
        """``(starts, ends)``: index arrays of each segment's two points."""
        n = len(self._points)
        if self._segments:
            first = np.arange(0, n - 1, 2)
            return first, first + 1
        first = np.arange(max(n - 1, 0))
        return first, first + 1
