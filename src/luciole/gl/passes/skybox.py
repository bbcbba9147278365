"""The skybox: a scene's background :class:`~luciole.CubeTexture` behind every surface."""

from __future__ import annotations

import moderngl
import numpy as np

from luciole.gl.cube_texture_cache import CubeTextureCache
from luciole.gl.programs import ProgramCache
from luciole.gl.uniforms import matrix_bytes, set_uniform
from luciole.render.layouts import TEXTURE_UNITS

SKYBOX_UNIT = TEXTURE_UNITS["skybox"]  # a unit no surface program uses


class Skybox:
    """Draws the background cube into the bound scene framebuffer, after the opaque meshes.

    A triangle at the far plane with depth test ``<=`` and no depth write covers exactly the
    pixels no opaque surface covers (each shaded once); transparent meshes come after it,
    blended over the sky.
    """

    def __init__(self, ctx: moderngl.Context, programs: ProgramCache, cubes: CubeTextureCache):
        self.ctx = ctx
        self.programs = programs
        self.cubes = cubes
        self._vao: tuple[int, moderngl.VertexArray] | None = None

    def draw(self, cube, view_projection: np.ndarray, viewport: tuple[int, int]) -> None:
        program = self.programs.get("skybox.vert", "skybox.frag")
        if self._vao is None or self._vao[0] != program.glo:
            self.forget_programs()
            self._vao = (program.glo, self.ctx.vertex_array(program, []))
        self.cubes.use(cube, SKYBOX_UNIT)
        set_uniform(program, "u_skybox", SKYBOX_UNIT)
        inverse = np.linalg.inv(np.asarray(view_projection, np.float64))
        program["u_inverse_view_projection"].write(matrix_bytes(inverse))
        set_uniform(program, "u_viewport", tuple(float(v) for v in viewport))
        ctx = self.ctx
        ctx.enable_only(moderngl.DEPTH_TEST)
        ctx.depth_func = "<="
        self._vao[1].render(moderngl.TRIANGLES, vertices=3)
        ctx.depth_func = "<"

    def forget_programs(self) -> None:
        if self._vao is not None:
            self._vao[1].release()
            self._vao = None

    def release(self) -> None:
        self.forget_programs()
