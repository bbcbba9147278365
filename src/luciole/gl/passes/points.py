"""Draws a frame's points (:mod:`luciole.render.point_draws`) into the bound scene framebuffer."""

from __future__ import annotations

import weakref

import moderngl
import numpy as np

from luciole.gl.passes.fog_pass import fog_uniforms
from luciole.gl.programs import ProgramCache
from luciole.gl.texture_cache import TextureCache
from luciole.gl.uniforms import matrix_bytes, set_uniform
from luciole.render.point_draws import PointDraw

SPRITE_UNIT = 13  # units no surface program uses
DEPTH_UNIT = 14
_RECORD = np.dtype([("position", "f4", 3), ("color", "f4", 4), ("size", "f4")])
_LAYOUT = ("3f 4f 1f", "a_position", "a_color", "a_size")


class _PointBuffer:
    """One source's vertex buffer and its vertex arrays (one per program)."""

    def __init__(self, ctx: moderngl.Context, owner):
        self.ctx = ctx
        self.owner = weakref.ref(owner)
        self.buffer: moderngl.Buffer | None = None
        self.content: tuple | None = None
        self.records: np.ndarray | None = None  # the source's records, interleaved, as stored
        self.vaos: dict[int, moderngl.VertexArray] = {}

    def fill(self, draw: PointDraw) -> None:
        same = draw.content is not None and draw.content == self.content
        if same and draw.order is None:
            return  # unchanged and unsorted: the buffer holds it
        if not same:
            records = np.empty(draw.count, _RECORD)
            records["position"] = draw.positions
            records["color"] = draw.colors
            records["size"] = draw.sizes
            self.records = records
        records = self.records if draw.order is None else self.records[draw.order]
        data = records.tobytes()
        if self.buffer is None or self.buffer.size < len(data):
            self.release()
            self.buffer = self.ctx.buffer(reserve=max(len(data), _RECORD.itemsize))
        self.buffer.write(data)
        self.content = draw.content

    def vao(self, program: moderngl.Program, quads: bool) -> moderngl.VertexArray:
        vao = self.vaos.get(program.glo)
        if vao is None:
            layout = _LAYOUT[0] + ("/i" if quads else "")
            vao = self.vaos[program.glo] = self.ctx.vertex_array(
                program, [(self.buffer, layout, *_LAYOUT[1:])]
            )
        return vao

    def release(self) -> None:
        for vao in self.vaos.values():
            vao.release()
        self.vaos.clear()
        if self.buffer is not None:
            self.buffer.release()
            self.buffer = None
        self.content = None


class PointsPass:
    """Points as GL_POINTS where ``gl_PointSize`` reaches their size, else as quads.

    Blend state per phase: ``"opaque"`` none (depth written), ``"blended"`` premultiplied
    "over" (``ONE, ONE_MINUS_SRC_ALPHA``), ``"additive"`` ``ONE, ONE``; the last two test
    depth without writing it. Buffers are kept per source and written again only when its
    content changes (a Points node's version) or when it is sorted or an emitter.
    """

    def __init__(self, ctx: moderngl.Context, programs: ProgramCache, textures: TextureCache):
        self.ctx = ctx
        self.programs = programs
        self.textures = textures
        self.max_point_size = float(ctx.info.get("GL_POINT_SIZE_RANGE", (1.0, 1.0))[1])
        self._buffers: dict[int, _PointBuffer] = {}
        self._seen: set[int] = set()
        self._depth_copy: tuple | None = None  # (size, texture, framebuffer) for soft points

    def draw(self, draws: list[PointDraw], phase: str, frame, target: moderngl.Framebuffer,
             fog=None) -> int:  # fmt: skip
        """Draw the ``phase`` draws of ``draws`` with ``frame``'s camera; returns the count.
        ``fog``: the Fog or UnderwaterFog to apply in the shader (translucent and additive
        points drawn after the fog pass, :mod:`luciole.gl.passes.fogged_points`)."""
        chosen = [d for d in draws if d.phase == phase]
        if not chosen:
            return 0
        ctx = self.ctx
        ctx.enable_only(moderngl.DEPTH_TEST | moderngl.PROGRAM_POINT_SIZE)
        if phase != "opaque":
            ctx.enable(moderngl.BLEND)
            ctx.blend_func = (moderngl.ONE, moderngl.ONE) if phase == "additive" else (
                moderngl.ONE, moderngl.ONE_MINUS_SRC_ALPHA)  # fmt: skip
            target.depth_mask = False
        viewport = target.size
        view_projection = frame.view_projection
        world_to_pixels = float(frame.projection[1, 1]) * viewport[1] / 2.0
        soft = phase != "opaque" and any(d.source.soft > 0 for d in chosen)
        if soft:
            self._copy_depth(target)
        fogging = None if fog is None else fog_uniforms(frame, fog, viewport)
        for draw in chosen:
            soft_frame = frame if soft and draw.source.soft > 0 else None
            self._draw_one(draw, phase, view_projection, viewport, world_to_pixels, soft_frame,
                           fogging)  # fmt: skip
        target.depth_mask = True
        ctx.enable_only(moderngl.DEPTH_TEST)
        return len(chosen)

    def _copy_depth(self, target: moderngl.Framebuffer) -> None:
        """Copy the depth drawn so far (resolved from MSAA) for soft points to sample."""
        size = target.size
        if self._depth_copy is None or self._depth_copy[0] != size:
            self.release_depth_copy()
            texture = self.ctx.depth_texture(size)
            texture.compare_func = ""
            colour = self.ctx.renderbuffer(size, 4)  # the blit copies colour too: a sink
            framebuffer = self.ctx.framebuffer([colour], texture)
            self._depth_copy = (size, texture, framebuffer, colour)
        self.ctx.copy_framebuffer(self._depth_copy[2], target)
        target.use()

    def release_depth_copy(self) -> None:
        if self._depth_copy is not None:
            for resource in self._depth_copy[:0:-1]:
                resource.release()
            self._depth_copy = None

    def _draw_one(self, draw: PointDraw, phase, view_projection, viewport, world_to_pixels,
                  soft_frame=None, fogging: dict | None = None):  # fmt: skip
        style = draw.source
        world = style.size_space == "world"
        quads = world or draw.aspect != 1.0 or float(draw.sizes.max()) > self.max_point_size
        defines = {}
        if quads:
            defines["POINT_QUADS"] = 1
        if world:
            defines["WORLD_SIZE"] = 1
        if style.shape == "circle":
            defines["CIRCLE"] = 1
        if style.sprite is not None:
            defines["SPRITE"] = 1
        if phase == "blended":
            defines["BLENDED"] = 1
        elif phase == "additive":
            defines["ADDITIVE"] = 1
        if soft_frame is not None:
            defines["SOFT"] = 1
        if fogging is not None:
            defines["FOG"] = 1
        program = self.programs.get("points.vert", "points.frag", defines)
        for name, value in (fogging or {}).items():
            set_uniform(program, name, value)
        if soft_frame is not None:
            self._depth_copy[1].use(DEPTH_UNIT)
            set_uniform(program, "u_scene_depth", DEPTH_UNIT)
            set_uniform(program, "u_soft", float(style.soft))
            set_uniform(program, "u_camera_near", float(soft_frame.camera.near))
            set_uniform(program, "u_camera_far", float(soft_frame.camera.far))
            set_uniform(program, "u_perspective", bool(soft_frame.projection[3, 3] == 0.0))
        mvp = np.asarray(view_projection, np.float64) @ draw.model
        program["u_model_view_projection"].write(matrix_bytes(mvp))
        set_uniform(program, "u_viewport", (float(viewport[0]), float(viewport[1])))
        set_uniform(program, "u_world_to_pixels", world_to_pixels)
        set_uniform(program, "u_aspect", float(draw.aspect))
        set_uniform(program, "u_opacity", float(draw.opacity))
        if style.sprite is not None:
            self.textures.use(style.sprite, SPRITE_UNIT)
            set_uniform(program, "u_sprite", SPRITE_UNIT)
        key = id(draw.source)
        entry = self._buffers.get(key)
        if entry is None or entry.owner() is not draw.source:
            if entry is not None:
                entry.release()
            entry = self._buffers[key] = _PointBuffer(self.ctx, draw.source)
        entry.fill(draw)
        self._seen.add(key)
        vao = entry.vao(program, quads)
        if quads:
            vao.render(moderngl.TRIANGLE_STRIP, vertices=4, instances=draw.count)
        else:
            vao.render(moderngl.POINTS, vertices=draw.count)

    def end_frame(self) -> None:
        """Release the buffers of sources not drawn this frame."""
        for key in [k for k in self._buffers if k not in self._seen]:
            self._buffers.pop(key).release()
        self._seen = set()

    def release(self) -> None:
        self.release_depth_copy()
        for entry in self._buffers.values():
            entry.release()
        self._buffers.clear()
