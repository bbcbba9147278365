"""Drawing a full-viewport triangle with a post-processing fragment program."""

from __future__ import annotations

import moderngl

from luciole.gl.programs import ProgramCache

FULLSCREEN_VERTEX = "fullscreen.vert"


class FullscreenTriangle:
    """One triangle covering the viewport, made from ``gl_VertexID`` (no vertex buffer).

    Vertex arrays are kept per program; :meth:`forget_programs` drops them after a shader
    reload (program ids may be reused).
    """

    def __init__(self, ctx: moderngl.Context, programs: ProgramCache):
        self.ctx = ctx
        self.programs = programs
        self._vaos: dict[int, moderngl.VertexArray] = {}

    def program(self, fragment: str, defines: dict | None = None) -> moderngl.Program:
        return self.programs.get(FULLSCREEN_VERTEX, fragment, defines)

    def draw(self, program: moderngl.Program, framebuffer: moderngl.Framebuffer) -> None:
        """Run ``program`` on every pixel of ``framebuffer`` (no depth test, no blending)."""
        vao = self._vaos.get(program.glo)
        if vao is None:
            vao = self._vaos[program.glo] = self.ctx.vertex_array(program, [])
        framebuffer.use()
        self.ctx.viewport = (0, 0, *framebuffer.size)
        self.ctx.enable_only(moderngl.NOTHING)
        vao.render(moderngl.TRIANGLES, vertices=3)

    def forget_programs(self) -> None:
        for vao in self._vaos.values():
            vao.release()
        self._vaos.clear()

    def release(self) -> None:
        self.forget_programs()
