"""GPU copies of :class:`luciole.Texture` images, uploaded lazily, and their sampling state.

Images are uploaded as RGBA8 (``GL_SRGB8_ALPHA8`` when they read as sRGB, so the GL decodes
sRGB to linear before filtering: ``colorspace="srgb"``, or ``"auto"`` with sRGB output, see
:func:`luciole.textures.effective_colorspace`), rows flipped so ``v = 0`` is the image's
bottom row. A texture is uploaded again only when its :attr:`~luciole.Texture.version`,
colour space or border changes; wrap and filter are texture parameters set on bind (no
sampler objects, so nothing is left bound for later passes).

Wrap modes: ``repeat`` and ``clamp_to_edge`` are GL wrap parameters. ``mirrored_repeat`` is
folded in GLSL (``texture_sampling.glsl``) over a clamp-to-edge texture, because moderngl's
wrap flags only express repeat and clamp-to-edge; the fold reads exactly the texels
``GL_MIRRORED_REPEAT`` reads. ``clamp_to_border`` textures are stored with a one-texel ring
of the border colour and sampled clamp-to-edge through a coordinate transform: exact at the
base level for nearest and linear filtering, the border colour blending into the smallest
mipmap levels' edge texels.
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass

import moderngl
import numpy as np

from luciole.errors import ValidationError
from luciole.gl.owned_entries import OwnedEntries
from luciole.gl.uniforms import set_uniform
from luciole.render.layouts import stored_texels, texture_mapping
from luciole.textures import Texture

GL_SRGB8_ALPHA8 = 0x8C43

_FILTERS = {
    "nearest": (moderngl.NEAREST, moderngl.NEAREST),
    "linear": (moderngl.LINEAR, moderngl.LINEAR),
    "mipmap": (moderngl.LINEAR_MIPMAP_LINEAR, moderngl.LINEAR),
}


@dataclass
class GpuTexture:
    """One uploaded image: the GL texture, what it was built from, its sampling state."""

    texture: moderngl.Texture
    content: tuple  # (version, colorspace, border ring or None)
    owner: weakref.ref
    padded: bool
    has_mipmaps: bool = False
    state: tuple | None = None  # (filter, repeat) last set on the GL texture

    def release(self) -> None:
        self.texture.release()


class TextureCache(OwnedEntries):
    """Every texture drawn with one context, by :attr:`luciole.Texture.id`."""

    def __init__(self, ctx: moderngl.Context, output_colorspace: str = "linear"):
        self.ctx = ctx
        self.output_colorspace = output_colorspace  # the renderer's: resolves "auto"
        self._entries: dict[int, GpuTexture] = {}
        self.uploads = 0  # how many images were sent to the GPU (for tests and stats)
        self.max_size = int(ctx.info.get("GL_MAX_TEXTURE_SIZE", 4096))

    def __len__(self) -> int:
        return len(self._entries)

    def use(self, texture: Texture, unit: int, data: bool = False) -> GpuTexture:
        """Upload ``texture`` if needed, set its wrap and filter, bind it to ``unit`` (>= 1);
        ``data`` (a normal map): an ``"auto"`` colour space reads the values as stored."""
        if unit < 1:
            raise ValueError("texture unit 0 holds the light records; use units >= 1")
        entry = self._entry(texture, data)
        self._apply_state(entry, texture)
        entry.texture.use(unit)
        return entry

    def bind(self, program: moderngl.Program, name: str, texture: Texture, unit: int,
             data: bool = False) -> None:  # fmt: skip
        """Bind ``texture`` to ``unit`` and set ``name`` (a ``sampler2D``) and its mapping.

        The mapping is the ``TextureMapping`` uniform ``<name>_mapping`` of
        ``texture_sampling.glsl`` when ``name`` ends in ``_map`` (``u_diffuse_map`` ->
        ``u_diffuse_mapping``), else ``<name>_mapping``.
        """
        self.use(texture, unit, data)
        set_uniform(program, name, unit)
        mapping = (name[: -len("_map")] if name.endswith("_map") else name) + "_mapping"
        for field, value in texture_mapping(texture).items():
            set_uniform(program, f"{mapping}.{field}", value)

    # -- uploads ---------------------------------------------------------------------------
    def _entry(self, texture: Texture, data: bool = False) -> GpuTexture:
        padded = texture.wrap == "clamp_to_border"
        border = tuple(texture.border_color.tolist()) if padded else None
        content = (texture.version, texture.effective_colorspace(self.output_colorspace, data),
                   border)  # fmt: skip
        entry = self._entries.get(texture.id)
        if entry is None or entry.content != content or entry.owner() is not texture:
            if entry is not None:
                entry.release()
            self.collect_garbage()
            entry = self._entries[texture.id] = self._upload(texture, content, padded)
        return entry

    def _upload(self, texture: Texture, content: tuple, padded: bool) -> GpuTexture:
        width, height = texture.size
        if max(width, height) + (2 if padded else 0) > self.max_size:
            raise ValidationError(
                f"{texture._label()}: {width} x {height} texels is larger than this GPU's "
                f"maximum texture size {self.max_size}"
            )
        pixels = stored_texels(texture, content[1])  # row 0 at v = 0 (the bottom), as GL expects
        h, w = pixels.shape[:2]
        internal = GL_SRGB8_ALPHA8 if content[1] == "srgb" else None
        gl_texture = self.ctx.texture(
            (w, h), 4, np.ascontiguousarray(pixels).tobytes(), internal_format=internal
        )
        self.uploads += 1
        return GpuTexture(gl_texture, content, weakref.ref(texture), padded)

    def _apply_state(self, entry: GpuTexture, texture: Texture) -> None:
        repeat = (texture.wrap_s == "repeat", texture.wrap_t == "repeat")
        state = (texture.filter, repeat)
        if entry.state == state:
            return
        if texture.filter == "mipmap" and not entry.has_mipmaps:
            entry.texture.build_mipmaps()
            entry.has_mipmaps = True
        entry.texture.filter = _FILTERS[texture.filter]
        entry.texture.repeat_x, entry.texture.repeat_y = repeat
        entry.state = state
