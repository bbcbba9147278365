"""The GPU side of the cluster lists: the cell texture and the lookup's uniforms.

``cells`` (RGBA32UI, tiles across x tiles up times slices) holds, per cluster, the record slot
of its first listed light and its point and spot counts. The listed lights themselves are
copies of their records, stored by the light store after the records in the data texture
(:func:`cluster_records`), so the shader reads a listed light like any other, without an
index to follow. See ``chunks/cluster_lookup.glsl``.
"""

from __future__ import annotations

import moderngl
import numpy as np

from luciole.gl.uniforms import set_uniform
from luciole.render.cluster_grid import ClusterLists
from luciole.render.layouts import TEXTURE_UNITS

CLUSTER_CELLS_UNIT = TEXTURE_UNITS["cluster_cells"]


def cluster_records(records: np.ndarray, lists: ClusterLists) -> tuple[np.ndarray, np.ndarray]:
    """The records followed by the listed lights' copies, and the cells pointing at them.

    ``records`` are this frame's (reordered) records; the cells' first field becomes the
    slot of the cluster's first copy.
    """
    cells = lists.cells.copy()
    cells[..., 0] += len(records)
    return np.concatenate([records, records[lists.indices]]), cells


class ClusterTextures:
    """Uploads the cells of :class:`~luciole.render.clusters.ClusterLists` and sets programs'
    lookup uniforms."""

    def __init__(self, ctx: moderngl.Context):
        self.ctx = ctx
        self.max_size = int(ctx.info.get("GL_MAX_TEXTURE_SIZE", 8192))
        self._cells = self._texture((1, 1))  # keeps the integer sampler on a valid texture
        self._written: bytes | None = None
        self._lists: ClusterLists | None = None
        self._depth_plane = np.zeros(4, np.float32)

    def _texture(self, size: tuple[int, int]) -> moderngl.Texture:
        texture = self.ctx.texture(size, 4, dtype="u4")
        texture.filter = (moderngl.NEAREST, moderngl.NEAREST)  # integer textures: required
        return texture

    def fits(self, lists: ClusterLists) -> bool:
        """Whether the cells fit in a texture this context can create."""
        tiles_x, tiles_y = lists.tiles
        return max(tiles_x, tiles_y * lists.slices) <= self.max_size

    def upload(self, lists: ClusterLists | None, cells: np.ndarray | None, view) -> None:
        """Send this frame's cells (``lists`` None: not clustering) and the depth plane."""
        self._lists = lists
        if lists is None:
            return
        # view depth = -(row 2 of the world-to-view matrix) . (p, 1)
        self._depth_plane = -np.asarray(view, np.float64)[2].astype(np.float32)
        data = np.ascontiguousarray(cells, np.uint32).tobytes()
        if data == self._written:
            return
        height, width = cells.shape[:2]
        if self._cells.size != (width, height):
            self._cells.release()
            self._cells = self._texture((width, height))
        self._cells.write(data)
        self._written = data

    def bind(self, program: moderngl.Program) -> None:
        """Set the lookup's uniforms on ``program`` and bind the cell texture."""
        lists = self._lists
        set_uniform(program, "u_clustered", lists is not None)
        self._cells.use(CLUSTER_CELLS_UNIT)
        set_uniform(program, "u_cluster_cells", CLUSTER_CELLS_UNIT)
        if lists is None:
            return
        set_uniform(program, "u_cluster_tile_scale", 1.0 / lists.tile_size)
        set_uniform(program, "u_cluster_dims", (*lists.tiles, lists.slices))
        set_uniform(program, "u_cluster_depth_plane", self._depth_plane)
        set_uniform(program, "u_cluster_depth_map", (lists.depth_scale, lists.depth_bias))
        set_uniform(program, "u_cluster_log_depth", lists.logarithmic)

    def release(self) -> None:
        self._cells.release()
