"""Inverted-hull outlines, drawn in the scene pass after the opaque geometry.

Each outlined mesh is drawn again from its welded copy (:mod:`luciole.render.hull_mesh`), with
front faces culled, every vertex pushed out by the outline width in pixels along its smoothed
normal in clip space (``shaders/chunks/outline_extrude.glsl``), in the outline colour. Only the
part of the hull's back that sticks out around the silhouette survives the depth test: a ring of
constant width on screen, closed even around hard edges. It is drawn into the scene's draw
framebuffer, so it is multisampled, depth-tested and fogged like any surface.
"""

from __future__ import annotations

import moderngl
import numpy as np

from luciole.effects import Outline
from luciole.geometry.geometry import Geometry
from luciole.gl.gpu_cache import GeometryCache
from luciole.gl.programs import ProgramCache
from luciole.gl.uniforms import matrix_bytes
from luciole.render.frame_state import DrawItem
from luciole.render.hull_mesh import HullMesh, weld_for_outline

HULL_VERTEX = "outline_hull.vert"
HULL_FRAGMENT = "outline_hull.frag"


def _welded(geometry: Geometry) -> HullMesh:
    return weld_for_outline(geometry.positions, geometry.normals, geometry.indices)


class HullOutlines:
    """The hull pass and the GPU copies of welded meshes (rebuilt when a geometry changes)."""

    def __init__(self, ctx: moderngl.Context, programs: ProgramCache):
        self.ctx = ctx
        self.programs = programs
        self._hulls = GeometryCache(
            ctx,
            layout="3f 3f",
            attributes=("a_position", "a_smooth_normal"),
            prepare=_welded,
            skip_errors=False,
        )

    @property
    def uploads(self) -> int:
        """Welded meshes built and uploaded (for tests and stats)."""
        return self._hulls.uploads

    def draw(self, items: list[tuple[DrawItem, Outline]], view_projection: np.ndarray,
             viewport: tuple[int, int]) -> None:  # fmt: skip
        """Draw the hulls of ``items`` into the bound framebuffer (depth test on, '<')."""
        ctx = self.ctx
        program = self.programs.get(HULL_VERTEX, HULL_FRAGMENT)
        program["u_view_projection"].write(matrix_bytes(view_projection))
        program["u_viewport"].value = tuple(float(v) for v in viewport)
        ctx.enable_only(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        ctx.depth_func = "<"
        ctx.front_face = "ccw"
        for item, outline in items:
            program["u_width"].value = float(outline.width)
            program["u_outline_color"].value = tuple(float(c) for c in outline.color)
            vao = self._hulls.vertex_array(item.mesh.geometry, program)
            if item.instances is None:
                matrices = [(matrix_bytes(item.model), matrix_bytes(item.normal_matrix),
                             np.linalg.det(item.model[:3, :3]))]  # fmt: skip
            else:  # an InstancedMesh: a hull per instance, from its streams (column-major)
                models = item.instances.models()
                normals = np.ascontiguousarray(item.instances.normal_matrices())
                dets = np.linalg.det(models.reshape(-1, 4, 4)[:, :3, :3].astype(float))
                pairs = zip(models, normals, dets.tolist(), strict=True)
                matrices = [(m.tobytes(), n.tobytes(), d) for m, n, d in pairs]
            for model, normal_matrix, det in matrices:
                # A mirroring transform turns the winding over: cull the other side then.
                ctx.cull_face = "back" if det < 0.0 else "front"
                program["u_model"].write(model)
                program["u_normal_matrix"].write(normal_matrix)
                vao.render(moderngl.TRIANGLES)
        ctx.cull_face = "back"
        ctx.enable_only(moderngl.DEPTH_TEST)

    def collect_garbage(self) -> None:
        """Free the hulls of geometries that no longer exist."""
        self._hulls.collect_garbage()

    def forget_programs(self) -> None:
        self._hulls.forget_all_programs()

    def release(self) -> None:
        self._hulls.release()
