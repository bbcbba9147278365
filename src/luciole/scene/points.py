"""Points: N unlit points drawn from NumPy arrays (screen- or world-size, square or round)."""

from __future__ import annotations

import numpy as np

from luciole.errors import ValidationError
from luciole.math.vectors import require_finite
from luciole.scene import live_drawables
from luciole.scene.node import Node
from luciole.scene.object_ids import ObjectIdentified
from luciole.scene.point_style import PointStyle
from luciole.validated import uploaded_array_property


def as_positions(value, where: str) -> np.ndarray:
    """(N, 3) float32 finite positions (N may be 0)."""
    try:
        array = np.array(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValidationError(f"{where}: expected (N, 3) numbers, got {value!r}") from None
    if array.size == 0:
        return np.zeros((0, 3), dtype=np.float32)
    if array.ndim == 1 and array.shape == (3,):
        array = array[None]
    if array.ndim != 2 or array.shape[1] != 3:
        raise ValidationError(f"{where}: expected (N, 3) numbers, got shape {array.shape}")
    return require_finite(array, where, float32=True).astype(np.float32)


def as_point_colours(value, count: int, where: str) -> np.ndarray:
    """(count, 4) float32 linear RGBA from None (white), one RGB(A) or (count, 3 | 4)."""
    if value is None:
        return np.ones((count, 4), dtype=np.float32)
    try:
        array = np.array(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValidationError(f"{where}: expected RGB or RGBA numbers, got {value!r}") from None
    if array.ndim == 0:
        array = np.full(3, float(array))
    if array.ndim == 1:
        if array.shape[0] not in (3, 4):
            raise ValidationError(f"{where}: expected 3 or 4 numbers, got {array.shape[0]}")
        array = np.broadcast_to(array, (count, array.shape[0]))
    if array.ndim != 2 or array.shape[0] != count or array.shape[1] not in (3, 4):
        raise ValidationError(
            f"{where}: expected ({count}, 3) or ({count}, 4) colours, got shape {array.shape}"
        )
    require_finite(array, where, minimum=0, what="colours")
    if array.shape[1] == 3:
        array = np.concatenate([array, np.ones((count, 1))], axis=1)
    if np.any(array[:, 3] > 1):
        raise ValidationError(f"{where}: alpha must be in [0, 1]")
    return np.ascontiguousarray(array, dtype=np.float32)


def as_point_sizes(value, count: int, where: str) -> np.ndarray:
    """(count,) float32 diameters > 0 from one number or (count,)."""
    try:
        array = np.array(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValidationError(f"{where}: expected a number or {count} numbers") from None
    if array.ndim == 0:
        array = np.full(count, float(array))
    if array.shape != (count,):
        raise ValidationError(f"{where}: expected one number or {count}, got shape {array.shape}")
    return require_finite(array, where, above=0, float32=True, what="sizes").astype(np.float32)


class Points(ObjectIdentified, Node, PointStyle):
    """A node drawing N points from NumPy arrays, unlit.

    Parameters
    ----------
    positions : (N, 3) numbers
        Local-space centres (the node's world matrix places them).
    colors : None, one RGB/RGBA, or (N, 3) / (N, 4)
        Linear RGB(A) added as it is (no lighting), then fog and the clamp as for surfaces;
        None: white.
    sizes : float or (N,) floats > 0, default 4
        Diameters: pixels (``size_space="screen"``: a point of size ``s`` covers the
        ``s x s`` pixels centred on its projection) or world units (``"world"``: the
        projected diameter is ``s * focal_px / depth`` for a perspective camera,
        ``s * height_px / (top - bottom)`` for an orthographic one).
    size_space, shape, sprite, opacity, blending, sort, soft
        See :class:`~luciole.scene.point_style.PointStyle`.
    object_id : int, optional
        What the points write into the ``id`` output (``instance``: the point's index).

    Notes
    -----
    Assigning ``positions``, ``colors`` or ``sizes`` uploads them again (their ``version``
    grows).
    """

    animation_excluded = {
        "positions": "per-point arrays are assigned, not keyed",
        "colors": "per-point arrays are assigned, not keyed",
        "sizes": "per-point arrays are assigned, not keyed",
        "object_id": "an object id is a label, not a quantity",
    }

    def __init__(self, positions, colors=None, sizes=4.0, *, size_space="screen",
                 shape="square", sprite=None, opacity=1.0, blending="normal", sort=None,
                 soft=0.0, object_id: int | None = None, **node_kwargs):  # fmt: skip
        super().__init__(**node_kwargs)
        self.version = 0
        self._positions = as_positions(positions, "Points.positions")
        self._colors = as_point_colours(colors, self.count, "Points.colors")
        self._sizes = as_point_sizes(sizes, self.count, "Points.sizes")
        self._set_style(size_space, shape, sprite, opacity, blending, sort, soft)
        live_drawables.register(self)
        self._init_object_id(object_id)

    @property
    def count(self) -> int:
        return len(self._positions)

    def _store_positions(self, value) -> np.ndarray:
        positions = as_positions(value, "Points.positions")
        if len(positions) != self.count:  # new count: colours and sizes follow if uniform
            self._colors = _resized(self._colors, len(positions), "Points.colors")
            self._sizes = _resized(self._sizes, len(positions), "Points.sizes")
        return positions

    positions = uploaded_array_property(
        "positions",
        _store_positions,
        "(N, 3) float32 local positions (read-only view; "
        "assign to change: colours and sizes follow a new count when uniform).",
    )
    colors = uploaded_array_property(
        "colors",
        lambda self, value: as_point_colours(value, self.count, "Points.colors"),
        "(N, 4) float32 linear RGBA (read-only view; assign to change).",
    )
    sizes = uploaded_array_property(
        "sizes",
        lambda self, value: as_point_sizes(value, self.count, "Points.sizes"),
        "(N,) float32 diameters (read-only view; assign to change).",
    )

    def translucent(self) -> bool:
        return super().translucent() or bool(np.any(self._colors[:, 3] < 1.0))


def _resized(values: np.ndarray, count: int, where: str) -> np.ndarray:
    if len(values) and np.all(values == values[0]):
        return np.repeat(values[:1], count, axis=0)
    raise ValidationError(
        f"{where}: the new positions hold {count} points; assign matching per-point values "
        f"first or give uniform ones"
    )
