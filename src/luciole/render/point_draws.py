"""What a frame draws of its points: one record per Points node or emitter (no GL).

Each :class:`PointDraw` holds local positions with the model matrix that places them (an
emitter's particles are already in world space: identity), colours, sizes and the style, and
the order to draw them in (``order``: back to front when the style sorts). Draws go in three
phases after the opaque surfaces: ``"opaque"`` (normal blending, every point opaque: depth written),
``"blended"`` (normal blending with translucency: "over", after the transparent surfaces)
and ``"additive"`` (added last, depth tested, never written).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from luciole.scene.emitter import ParticleEmitter
from luciole.scene.points import Points
from luciole.scene.sprite import Sprite

PHASES = ("opaque", "blended", "additive")
_IDENTITY = np.eye(4)


@dataclass
class PointDraw:
    """One set of points to draw (see the module notes)."""

    source: object
    model: np.ndarray
    positions: np.ndarray  # (N, 3) float32, local
    colors: np.ndarray  # (N, 4) float32 linear RGBA
    sizes: np.ndarray  # (N,) float32
    phase: str
    opacity: float = 1.0  # multiplies every alpha (an emitter's is in its colours)
    aspect: float = 1.0  # width / height of each quad (a Sprite's; points are square)
    #: (id, version) when the arrays are the source's own (kept interleaved), else None
    content: tuple | None = None
    #: the drawing order (back to front) when the style sorts, else None (as stored)
    order: np.ndarray | None = None
    #: an emitter's particle numbers (the ``instance`` output), else None (the index)
    ids: np.ndarray | None = None

    @property
    def count(self) -> int:
        return len(self.positions)


def point_phase(style) -> str:
    if style.blending == "additive":
        return "additive"
    return "blended" if style.translucent() else "opaque"


def back_to_front(positions: np.ndarray, model_view: np.ndarray) -> np.ndarray:
    """The order drawing ``positions`` farthest first (view-space z ascending; stable)."""
    z = positions.astype(np.float64) @ model_view[2, :3] + model_view[2, 3]
    return np.argsort(z, kind="stable")


def plan_point_draws(nodes, view: np.ndarray, *, sort: bool = True) -> list[PointDraw]:
    """The :class:`PointDraw` of every visible Points node, emitter and Sprite in ``nodes``
    (``sort=False``: never ordered, for the data pass)."""
    draws = []
    for node in nodes:
        if isinstance(node, Points):
            if node.count == 0:
                continue
            draw = PointDraw(node, node.world_matrix, node._positions, node._colors,
                             node._sizes, point_phase(node), node.opacity,
                             content=(id(node), node.version))  # fmt: skip
        elif isinstance(node, ParticleEmitter):
            frame = node.frame_at(node.time)
            if frame.count == 0:
                continue
            draw = PointDraw(node, _IDENTITY, frame.positions.astype(np.float32),
                             frame.colors.astype(np.float32), frame.sizes.astype(np.float32),
                             point_phase(node), ids=frame.ids)  # fmt: skip
        elif isinstance(node, Sprite):
            width, height = node.size
            colour = np.append(node.color, 1.0).astype(np.float32)[None]
            draw = PointDraw(node, node.world_matrix, np.zeros((1, 3), np.float32), colour,
                             np.array([height], np.float32), point_phase(node), node.opacity,
                             aspect=float(width / height))  # fmt: skip
        else:
            continue
        if sort and node.resolved_sort == "back_to_front" and draw.count > 1:
            draw.order = back_to_front(draw.positions, view @ draw.model)
        draws.append(draw)
    return draws
