"""The GPU side of the cluster lists: two integer textures and the lookup's uniforms.

``cells`` (RGBA32UI, tiles across x tiles up times slices) holds each cluster's first list
entry and its point and spot counts; ``indices`` (R32UI, :data:`INDEX_ROW` entries a row,
as many rows as needed) holds the lists. Both are re-created only when they must grow, and
rewritten only when their contents change. See ``chunks/cluster_lookup.glsl``.
"""

from __future__ import annotations

import moderngl
import numpy as np

from luciole.gl.clusters import ClusterLists
from luciole.gl.uniforms import set_uniform

CLUSTER_CELLS_UNIT = 3  # texture units: 0 light records, 1 and 2 materials
CLUSTER_INDICES_UNIT = 4
INDEX_ROW = 4096  # list entries per row of the index texture


class ClusterTextures:
    """Uploads :class:`~luciole.gl.clusters.ClusterLists` and points programs at them."""

    def __init__(self, ctx: moderngl.Context):
        self.ctx = ctx
        self.max_size = int(ctx.info.get("GL_MAX_TEXTURE_SIZE", 8192))
        self.index_row = min(INDEX_ROW, self.max_size)
        # 1x1 placeholders keep both integer samplers on valid textures when not clustering.
        self._cells = self._texture((1, 1), 4)
        self._indices = self._texture((1, 1), 1)
        self._written: tuple[bytes, bytes] | None = None
        self._lists: ClusterLists | None = None
        self._depth_plane = np.zeros(4, np.float32)

    def _texture(self, size: tuple[int, int], components: int) -> moderngl.Texture:
        texture = self.ctx.texture(size, components, dtype="u4")
        texture.filter = (moderngl.NEAREST, moderngl.NEAREST)  # integer textures: required
        return texture

    def fits(self, lists: ClusterLists) -> bool:
        """Whether the lists fit in textures this context can create."""
        rows = -(-len(lists.indices) // self.index_row)
        tiles_x, tiles_y = lists.tiles
        return max(tiles_x, tiles_y * lists.slices, rows) <= self.max_size

    def upload(self, lists: ClusterLists | None, view: np.ndarray) -> None:
        """Send this frame's lists (``None``: not clustering) and the camera's depth plane."""
        self._lists = lists
        if lists is None:
            return
        # view depth = -(row 2 of the world-to-view matrix) . (p, 1)
        self._depth_plane = -np.asarray(view, np.float64)[2].astype(np.float32)
        cells = np.ascontiguousarray(lists.cells, np.uint32)
        rows = max(1, -(-len(lists.indices) // self.index_row))
        indices = np.zeros(rows * self.index_row, np.uint32)
        indices[: len(lists.indices)] = lists.indices
        written = (cells.tobytes(), indices.tobytes())
        if written == self._written:
            return
        height, width = cells.shape[:2]
        if self._cells.size != (width, height):
            self._cells.release()
            self._cells = self._texture((width, height), 4)
        if self._indices.size[0] != self.index_row or self._indices.size[1] < rows:
            self._indices.release()
            self._indices = self._texture((self.index_row, max(rows, 2 * self._indices.size[1])), 1)
        self._cells.write(written[0])
        self._indices.write(written[1], viewport=(0, 0, self.index_row, rows))
        self._written = written

    def bind(self, program: moderngl.Program) -> None:
        """Set the lookup's uniforms on ``program`` and bind both textures."""
        lists = self._lists
        set_uniform(program, "u_clustered", lists is not None)
        self._cells.use(CLUSTER_CELLS_UNIT)
        self._indices.use(CLUSTER_INDICES_UNIT)
        set_uniform(program, "u_cluster_cells", CLUSTER_CELLS_UNIT)
        set_uniform(program, "u_cluster_indices", CLUSTER_INDICES_UNIT)
        if lists is None:
            return
        set_uniform(program, "u_cluster_index_width", self.index_row)
        set_uniform(program, "u_cluster_tile_size", lists.tile_size)
        set_uniform(program, "u_cluster_dims", (*lists.tiles, lists.slices))
        set_uniform(program, "u_cluster_depth_plane", self._depth_plane)
        set_uniform(program, "u_cluster_depth_map", (lists.depth_scale, lists.depth_bias))
        set_uniform(program, "u_cluster_log_depth", lists.logarithmic)

    def release(self) -> None:
        self._cells.release()
        self._indices.release()
