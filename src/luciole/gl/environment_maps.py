"""The image-based light of an environment cube, computed once per cube on the GPU and
cached: the prefiltered radiance (a mipmap per roughness), the irradiance in spherical
harmonics, and the split-sum BRDF table shared by all.

The prefiltered cube is drawn level by level and face by face (``prefilter_environment.frag``)
into the GL cube map's faces. moderngl 5 attaches only whole 2D textures to framebuffers,
so each face and level is attached with one ``glFramebufferTexture2D`` call through ctypes
(:func:`attach_cube_face`). The SH coefficients and the BRDF table come from NumPy
(:mod:`luciole.reference.environment`): the same numbers the reference uses.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import functools
import math
import time
import weakref
from dataclasses import dataclass

import moderngl
import numpy as np

from luciole.cube_textures import CubeTexture
from luciole.errors import ContextError
from luciole.gl.native_gl import gl_function
from luciole.gl.owned_entries import OwnedEntries
from luciole.gl.uniforms import set_uniform
from luciole.render.layouts import TEXTURE_UNITS

PREFILTERED_UNIT = TEXTURE_UNITS["environment"]
BRDF_LUT_UNIT = TEXTURE_UNITS["brdf_lut"]
SOURCE_UNIT = 1
#: Levels of the prefiltered cube (roughness 0, 0.2, ..., 1), at most.
LEVELS = 6
#: The largest prefiltered face (the mirror level); smaller sources keep their size.
MAX_SIZE = 128
SAMPLES = 128
LUT_SIZE = 32

_GL_FRAMEBUFFER = 0x8D40
_GL_COLOR_ATTACHMENT0 = 0x8CE0
_GL_TEXTURE_CUBE_MAP_POSITIVE_X = 0x8515


def _gl_framebuffer_texture_2d():
    uint = ctypes.c_uint
    function = gl_function("glFramebufferTexture2D", (uint, uint, uint, uint, ctypes.c_int))
    if function is not None:
        return function
    raise ContextError(
        "image-based light: cannot find glFramebufferTexture2D in libOpenGL or libGL, "
        "needed to prefilter environment cubes"
    )


def attach_cube_face(framebuffer: moderngl.Framebuffer, cube: moderngl.TextureCube,
                     face: int, level: int) -> None:  # fmt: skip
    """Make ``face`` (GL slot 0..5) at mip ``level`` of ``cube`` the colour attachment 0 of
    ``framebuffer`` (bound by this call)."""
    framebuffer.use()
    attach = _gl_framebuffer_texture_2d()
    attach(_GL_FRAMEBUFFER, _GL_COLOR_ATTACHMENT0, _GL_TEXTURE_CUBE_MAP_POSITIVE_X + face,
           cube.glo, level)  # fmt: skip


@functools.cache
def brdf_table() -> np.ndarray:
    """The (32, 32, 2) float32 split-sum table (rows: roughness, columns: N.V)."""
    from luciole.reference.environment import brdf_lut_table

    return brdf_lut_table(LUT_SIZE, 512)


def prefilter_plan(source_size: int) -> tuple[int, int]:
    """(edge of level 0, number of levels) for a source cube of ``source_size`` texels."""
    size = 1 << int(math.floor(math.log2(min(source_size, MAX_SIZE))))
    return size, min(LEVELS, int(math.log2(size)) + 1)


@dataclass
class PrefilteredEnvironment:
    texture: moderngl.TextureCube
    levels: int
    sh: np.ndarray  # (9, 3) float32
    content: tuple
    owner: weakref.ref

    def release(self) -> None:
        self.texture.release()


class EnvironmentMaps(OwnedEntries):
    """Prefiltered environments by :attr:`luciole.CubeTexture.id`, for one context."""

    def __init__(self, ctx: moderngl.Context, programs, cube_textures):
        self.ctx = ctx
        self.programs = programs
        self.cube_textures = cube_textures
        self._entries: dict[int, PrefilteredEnvironment] = {}
        self._lut: moderngl.Texture | None = None
        self._vao = None
        self.prefilters = 0  # how many cubes were prefiltered (tests, stats)
        self.last_prefilter_ms = 0.0

    def get(self, cube: CubeTexture) -> PrefilteredEnvironment:
        output = self.cube_textures.output_colorspace  # how an "auto" cube is read
        content = (cube.version, cube.effective_colorspace(output))
        entry = self._entries.get(cube.id)
        if entry is None or entry.content != content or entry.owner() is not cube:
            if entry is not None:
                entry.release()
            self.collect_garbage()
            entry = self._entries[cube.id] = self._prefilter(cube, content)
        return entry

    def bind(self, program: moderngl.Program, cube: CubeTexture) -> None:
        """The uniforms of ``image_based_light.glsl`` for ``cube`` (but the intensity, a
        per-frame uniform)."""
        entry = self.get(cube)
        entry.texture.use(PREFILTERED_UNIT)
        set_uniform(program, "u_prefiltered_environment", PREFILTERED_UNIT)
        set_uniform(program, "u_prefiltered_max_lod", float(entry.levels - 1))
        self._brdf_lut().use(BRDF_LUT_UNIT)
        set_uniform(program, "u_brdf_lut", BRDF_LUT_UNIT)
        set_uniform(program, "u_irradiance_sh", entry.sh)

    def _brdf_lut(self) -> moderngl.Texture:
        if self._lut is None:
            table = np.ascontiguousarray(brdf_table())
            self._lut = self.ctx.texture((LUT_SIZE, LUT_SIZE), 2, table.tobytes(), dtype="f4")
            self._lut.filter = (moderngl.LINEAR, moderngl.LINEAR)
            self._lut.repeat_x = self._lut.repeat_y = False
        return self._lut

    def _prefilter(self, cube: CubeTexture, content: tuple) -> PrefilteredEnvironment:
        from luciole.reference.environment import irradiance_sh
        from luciole.reference.surface import cube_faces_linear

        start = time.perf_counter()
        size, levels = prefilter_plan(cube.size)
        source = self.cube_textures.use(cube, SOURCE_UNIT)
        if not source.has_mipmaps:
            source.texture.build_mipmaps()
            source.has_mipmaps = True
        source.texture.filter = (moderngl.LINEAR_MIPMAP_LINEAR, moderngl.LINEAR)
        source.filter = None  # the next use sets the cube's own filter again
        texture = self.ctx.texture_cube((size, size), 4, dtype="f2")
        texture.build_mipmaps()  # allocates every level
        texture.filter = (moderngl.LINEAR_MIPMAP_LINEAR, moderngl.LINEAR)
        program = self.programs.get("fullscreen.vert", "prefilter_environment.frag")
        if self._vao is None or self._vao[0] is not program:
            self._vao = (program, self.ctx.vertex_array(program, []))
        set_uniform(program, "u_source", SOURCE_UNIT)
        set_uniform(program, "u_source_size", float(cube.size))
        set_uniform(program, "u_base_lod", max(0.0, math.log2(cube.size / size)))
        set_uniform(program, "u_sample_count", SAMPLES)
        placeholder = self.ctx.texture((size, size), 4, dtype="f2")
        framebuffer = self.ctx.framebuffer(color_attachments=[placeholder])
        try:
            self.ctx.enable_only(moderngl.NOTHING)
            for level in range(levels):
                edge = max(size >> level, 1)
                set_uniform(program, "u_size", float(edge))
                set_uniform(program, "u_roughness", level / (levels - 1) if levels > 1 else 0.0)
                for face in range(6):
                    attach_cube_face(framebuffer, texture, face, level)
                    self.ctx.viewport = (0, 0, edge, edge)
                    set_uniform(program, "u_face", face)
                    self._vao[1].render(moderngl.TRIANGLES, vertices=3)
        finally:
            framebuffer.release()
            placeholder.release()
        faces = cube_faces_linear(cube, self.cube_textures.output_colorspace)
        sh = irradiance_sh(faces).astype(np.float32)
        self.prefilters += 1
        self.ctx.finish()
        self.last_prefilter_ms = (time.perf_counter() - start) * 1000.0
        return PrefilteredEnvironment(texture, levels, sh, content, weakref.ref(cube))

    def release(self) -> None:
        super().release()
        if self._lut is not None:
            self._lut.release()
            self._lut = None
        if self._vao is not None:
            self._vao[1].release()
            self._vao = None
