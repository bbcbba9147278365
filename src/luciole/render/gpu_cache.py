"""GPU copies of geometries, uploaded lazily and again only when their version changes."""

from __future__ import annotations

import weakref
from dataclasses import dataclass, field

import moderngl
import numpy as np

from luciole.geometry.geometry import Geometry


@dataclass
class GpuGeometry:
    version: int
    vbo: moderngl.Buffer
    ibo: moderngl.Buffer
    index_count: int
    owner: weakref.ref
    vaos: dict[int, moderngl.VertexArray] = field(default_factory=dict)

    def release(self) -> None:
        for vao in self.vaos.values():
            vao.release()
        self.vbo.release()
        self.ibo.release()


class GeometryCache:
    """Vertex/index buffers and vertex arrays of every geometry drawn with this context."""

    def __init__(self, ctx: moderngl.Context):
        self.ctx = ctx
        self._entries: dict[int, GpuGeometry] = {}
        self.uploads = 0  # how many times geometry data was sent to the GPU (for tests/stats)

    def vertex_array(self, geometry: Geometry, program: moderngl.Program) -> moderngl.VertexArray:
        entry = self._entries.get(geometry.id)
        if entry is None or entry.version != geometry.version:
            if entry is not None:
                entry.release()
            entry = self._entries[geometry.id] = self._upload(geometry)
        vao = entry.vaos.get(program.glo)
        if vao is None:
            vao = self.ctx.vertex_array(
                program,
                [(entry.vbo, "3f 3f 2f", "a_position", "a_normal", "a_uv")],
                index_buffer=entry.ibo,
                index_element_size=4,
                skip_errors=True,  # programs that do not read every attribute
            )
            entry.vaos[program.glo] = vao
        return vao

    def _upload(self, geometry: Geometry) -> GpuGeometry:
        self.uploads += 1
        vbo = self.ctx.buffer(geometry.interleaved().tobytes())
        ibo = self.ctx.buffer(np.ascontiguousarray(geometry.indices, np.uint32).tobytes())
        return GpuGeometry(geometry.version, vbo, ibo, geometry.indices.size, weakref.ref(geometry))

    def collect_garbage(self) -> None:
        """Free the buffers of geometries that no longer exist."""
        for key in [k for k, e in self._entries.items() if e.owner() is None]:
            self._entries.pop(key).release()

    def forget_all_programs(self) -> None:
        """Drop every vertex array (after programs were rebuilt: their ids may be reused)."""
        for entry in self._entries.values():
            for vao in entry.vaos.values():
                vao.release()
            entry.vaos.clear()

    def release(self) -> None:
        for entry in self._entries.values():
            entry.release()
        self._entries.clear()
