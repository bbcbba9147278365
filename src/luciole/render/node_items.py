"""The draw items beyond the meshes in the data outputs: points, emitters, sprites, lines.

The data pass (:mod:`luciole.gl.passes.surface_data`) numbers them after the frame's mesh
items: item ``len(frame.draw_items) + k`` is ``NodeItems.nodes[k]``. Each writes its node's
``object_id`` into the ``id`` output and, into the ``instance`` output, which of its
elements covers the pixel: the point's index in ``positions`` (an emitter's particle number
``k``; a Sprite has none: -1), or the segment's index in :meth:`~luciole.Lines.segment_ends`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from luciole.render.point_draws import PointDraw, plan_point_draws
from luciole.scene.lines import Lines
from luciole.scene.sprite import Sprite


@dataclass
class NodeItems:
    """The point draws and Lines nodes of one frame's data pass, in item order."""

    points: list[PointDraw] = field(default_factory=list)
    lines: list[Lines] = field(default_factory=list)

    @property
    def nodes(self) -> list:
        return [draw.source for draw in self.points] + list(self.lines)

    def element_indices(self, k: int, raw: np.ndarray) -> np.ndarray:
        """The ``instance`` output of node item ``k`` from the index the GPU wrote (its
        element's place in the drawn buffer)."""
        if k < len(self.points):
            draw = self.points[k]
            if isinstance(draw.source, Sprite):
                return np.full_like(raw, -1)
            if draw.ids is not None:  # an emitter: particle numbers
                return draw.ids[np.clip(raw, 0, len(draw.ids) - 1)].astype(np.int32)
        return raw


def plan_node_items(nodes, view: np.ndarray) -> NodeItems:
    """The node items of ``nodes`` (a frame's other nodes), drawn unsorted: the data pass
    writes depth, so the nearest element wins whatever the order."""
    points = plan_point_draws(nodes, view, sort=False)
    lines = [n for n in nodes if isinstance(n, Lines) and len(n._points) > 1]
    return NodeItems(points, lines)
