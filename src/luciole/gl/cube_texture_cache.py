"""GPU copies of :class:`luciole.CubeTexture` faces, uploaded lazily, as GL cube maps.

The faces are stored for a lookup with the x axis flipped (``cube_sampling.glsl``): a GL
cube map is a left-handed set (seen from inside in a right-handed world its faces appear
mirrored), and three.js flips x for the same reason. With the flip, GL's -X slot is seen
looking along +X, upright and unmirrored with rows stored top first, so the slots are
filled as ``(nx, px, py turned half a turn, ny turned half a turn, pz, nz)``; the tests check
every face against :mod:`luciole.reference.cube`. Filtering is seamless across the edges
(``GL_TEXTURE_CUBE_MAP_SEAMLESS``, enabled by the renderer).
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass

import moderngl

from luciole.cube_textures import CubeTexture
from luciole.errors import ValidationError
from luciole.gl.owned_entries import OwnedEntries
from luciole.gl.texture_cache import _FILTERS, GL_SRGB8_ALPHA8
from luciole.render.layouts import cube_faces_in_gl_order

GL_TEXTURE_CUBE_MAP_SEAMLESS = 0x884F


@dataclass
class GpuCubeTexture:
    texture: moderngl.TextureCube
    content: tuple  # (version, colorspace)
    owner: weakref.ref
    has_mipmaps: bool = False
    filter: str | None = None

    def release(self) -> None:
        self.texture.release()


class CubeTextureCache(OwnedEntries):
    """Every cube texture drawn with one context, by :attr:`luciole.CubeTexture.id`."""

    def __init__(self, ctx: moderngl.Context, output_colorspace: str = "linear"):
        self.ctx = ctx
        self.output_colorspace = output_colorspace  # the renderer's: resolves "auto"
        self._entries: dict[int, GpuCubeTexture] = {}
        self.uploads = 0
        self.max_size = int(ctx.info.get("GL_MAX_CUBE_MAP_TEXTURE_SIZE", 2048))

    def use(self, cube: CubeTexture, unit: int) -> GpuCubeTexture:
        """Upload ``cube`` if needed, set its filter and bind it to texture ``unit``."""
        content = (cube.version, cube.effective_colorspace(self.output_colorspace))
        entry = self._entries.get(cube.id)
        if entry is None or entry.content != content or entry.owner() is not cube:
            if entry is not None:
                entry.release()
            self.collect_garbage()
            entry = self._entries[cube.id] = self._upload(cube, content)
        if entry.filter != cube.filter:
            if cube.filter == "mipmap" and not entry.has_mipmaps:
                entry.texture.build_mipmaps()
                entry.has_mipmaps = True
            entry.texture.filter = _FILTERS[cube.filter]
            entry.filter = cube.filter
        entry.texture.use(unit)
        return entry

    def _upload(self, cube: CubeTexture, content: tuple) -> GpuCubeTexture:
        if cube.is_hdr:
            return self._upload_hdr(cube, content)
        if cube.size > self.max_size:
            raise ValidationError(
                f"{cube._label()}: faces of {cube.size} texels are larger than this GPU's "
                f"maximum cube map size {self.max_size}"
            )
        internal = GL_SRGB8_ALPHA8 if content[1] == "srgb" else None
        texture = self.ctx.texture_cube(
            (cube.size, cube.size), 4, cube_faces_in_gl_order(cube), internal_format=internal
        )
        self.uploads += 1
        return GpuCubeTexture(texture, content, weakref.ref(cube))

    def _upload_hdr(self, cube: CubeTexture, content: tuple) -> GpuCubeTexture:
        """Float32 faces (linear radiance, :attr:`CubeTexture.is_hdr`) as an RGBA32F cube."""
        if cube.size > self.max_size:
            raise ValidationError(
                f"{cube._label()}: faces of {cube.size} texels are larger than this GPU's "
                f"maximum cube map size {self.max_size}"
            )
        texture = self.ctx.texture_cube((cube.size, cube.size), 4, cube_faces_in_gl_order(cube),
                                        dtype="f4")  # fmt: skip
        self.uploads += 1
        return GpuCubeTexture(texture, content, weakref.ref(cube))
