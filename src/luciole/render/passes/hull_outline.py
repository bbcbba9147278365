"""Inverted-hull outlines, drawn in the scene pass after the opaque geometry.

Each outlined mesh is drawn again from its welded copy (:mod:`hull_mesh`), with front faces
culled, every vertex pushed out by the outline width in pixels along its smoothed normal in
clip space (``shaders/chunks/outline_extrude.glsl``), in the outline colour. Only the part of
the hull's back that sticks out around the silhouette survives the depth test: a ring of
constant width on screen, closed even around hard edges. It is drawn into the scene's draw
framebuffer, so it is multisampled, depth-tested and fogged like any surface.
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass, field

import moderngl
import numpy as np

from luciole.effects import Outline
from luciole.geometry.geometry import Geometry
from luciole.render.frame_state import DrawItem
from luciole.render.passes.hull_mesh import weld_for_outline
from luciole.render.programs import ProgramCache

HULL_VERTEX = "outline_hull.vert"
HULL_FRAGMENT = "outline_hull.frag"


def _matrix_bytes(m: np.ndarray) -> bytes:
    return np.ascontiguousarray(m.T, np.float32).tobytes()


@dataclass
class _GpuHull:
    version: int
    vbo: moderngl.Buffer
    ibo: moderngl.Buffer
    owner: weakref.ref
    vaos: dict[int, moderngl.VertexArray] = field(default_factory=dict)

    def release(self) -> None:
        for vao in self.vaos.values():
            vao.release()
        self.vbo.release()
        self.ibo.release()


class HullOutlines:
    """The hull pass and the GPU copies of welded meshes (rebuilt when a geometry changes)."""

    def __init__(self, ctx: moderngl.Context, programs: ProgramCache):
        self.ctx = ctx
        self.programs = programs
        self._hulls: dict[int, _GpuHull] = {}
        self.uploads = 0  # welded meshes built and uploaded (for tests and stats)

    def draw(self, items: list[tuple[DrawItem, Outline]], view_projection: np.ndarray,
             viewport: tuple[int, int]) -> None:  # fmt: skip
        """Draw the hulls of ``items`` into the bound framebuffer (depth test on, '<')."""
        ctx = self.ctx
        program = self.programs.get(HULL_VERTEX, HULL_FRAGMENT)
        program["u_view_projection"].write(_matrix_bytes(view_projection))
        program["u_viewport"].value = tuple(float(v) for v in viewport)
        ctx.enable_only(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        ctx.depth_func = "<"
        ctx.front_face = "ccw"
        for item, outline in items:
            # A mirroring transform turns the winding over: cull the other side then.
            mirrored = np.linalg.det(item.model[:3, :3]) < 0.0
            ctx.cull_face = "back" if mirrored else "front"
            program["u_model"].write(_matrix_bytes(item.model))
            program["u_normal_matrix"].write(
                np.ascontiguousarray(item.normal_matrix.T, np.float32).tobytes()
            )
            program["u_width"].value = float(outline.width)
            program["u_outline_color"].value = tuple(float(c) for c in outline.color)
            self._vertex_array(item.mesh.geometry, program).render(moderngl.TRIANGLES)
        ctx.cull_face = "back"
        ctx.enable_only(moderngl.DEPTH_TEST)

    def _vertex_array(self, geometry: Geometry, program: moderngl.Program):
        hull = self._hulls.get(geometry.id)
        if hull is None or hull.version != geometry.version:
            if hull is not None:
                hull.release()
            hull = self._hulls[geometry.id] = self._upload(geometry)
        vao = hull.vaos.get(program.glo)
        if vao is None:
            vao = hull.vaos[program.glo] = self.ctx.vertex_array(
                program,
                [(hull.vbo, "3f 3f", "a_position", "a_smooth_normal")],
                index_buffer=hull.ibo,
                index_element_size=4,
            )
        return vao

    def _upload(self, geometry: Geometry) -> _GpuHull:
        self.uploads += 1
        welded = weld_for_outline(geometry.positions, geometry.normals, geometry.indices)
        vbo = self.ctx.buffer(welded.interleaved().tobytes())
        ibo = self.ctx.buffer(np.ascontiguousarray(welded.indices, np.uint32).tobytes())
        return _GpuHull(geometry.version, vbo, ibo, weakref.ref(geometry))

    def collect_garbage(self) -> None:
        """Free the hulls of geometries that no longer exist."""
        for key in [k for k, h in self._hulls.items() if h.owner() is None]:
            self._hulls.pop(key).release()

    def forget_programs(self) -> None:
        for hull in self._hulls.values():
            for vao in hull.vaos.values():
                vao.release()
            hull.vaos.clear()

    def release(self) -> None:
        for hull in self._hulls.values():
            hull.release()
        self._hulls.clear()
