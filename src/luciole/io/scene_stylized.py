"""Scene-file keys for textures and the stylized materials (an extension of the format).

Registered through :data:`luciole.io.scene_file.EXTENSIONS`. A texture is a path (relative to
the scene file) or a table; ``phong`` materials gain ``texture`` and ``alpha_cutoff``, and two
material kinds are added::

    [materials.title]
    type = "cartoon_texture"        # the report's cartoon texture shader
    preset = "pearl"                # or ambient/diffuse/specular/shininess, as for "phong"
    texture = { file = "title.png", wrap = "clamp_to_edge", filter = "mipmap" }
    steps = 8                       # posterize levels (>= 1)
    alpha_cutoff = 0.8

    [materials.floor]
    type = "phong"
    diffuse = 0.9
    texture = { checker = 8, colors = [[1, 1, 1], [0.2, 0.2, 0.2]], uv_scale = 4 }

    [materials.cel]
    type = "toon"
    color = [1.0, 0.5, 0.2]
    thresholds = [0.8, 0.4, 0.0]    # with levels: the bands (or ramp = [[r, g, b], ...])
    levels = [1.0, 0.8, 0.3]
    rim = true

Texture tables: ``file`` (an image) or ``checker`` (squares per side, with ``size`` texels and
two ``colors``); ``wrap``, ``filter``, ``colorspace``, ``border_color`` (RGB or RGBA),
``uv_scale`` and ``uv_offset`` (a number or two) as for :class:`luciole.Texture`. A toon
``ramp`` is a texture or an array of colours (see :func:`luciole.textures.ramp`).
"""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal

from pydantic import PlainValidator, model_validator

from luciole import textures
from luciole.io import scene_schema as schema
from luciole.io.scene_build import BuildContext, build_material, given_keys
from luciole.io.scene_values import Colour, Flag, Number, Text, describe, fail, integer
from luciole.materials_stylized import CartoonTextureMaterial, ToonMaterial


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def _numbers(value: Any, sizes: tuple[int, ...], what: str, *, broadcast: int = 0) -> tuple:
    if broadcast and _is_number(value):
        return (float(value),) * broadcast
    if not isinstance(value, list) or len(value) not in sizes or not all(map(_is_number, value)):
        fail(f"expected {what}, got {describe(value)}")
    return tuple(float(v) for v in value)


Vec2 = Annotated[tuple, PlainValidator(lambda v: _numbers(v, (2,), "one number or 2", broadcast=2))]
Rgba = Annotated[tuple, PlainValidator(lambda v: _numbers(v, (3, 4), "3 or 4 numbers in [0, 1]"))]
Numbers = Annotated[
    tuple, PlainValidator(lambda v: _numbers(v, tuple(range(1, 9)), "an array of 1 to 8 numbers"))
]


def _colours(value: Any) -> tuple:
    if not isinstance(value, list) or not value:
        fail(f"expected an array of colours, got {describe(value)}")
    return tuple(
        (float(c),) * 3 if _is_number(c) else _numbers(c, (3, 4), "a colour [r, g, b]")
        for c in value
    )


Colours = Annotated[tuple, PlainValidator(_colours)]


class TextureSpec(schema.Spec):
    """A :class:`luciole.Texture`: an image ``file`` or a generated ``checker``."""

    file: Text | None = None
    checker: integer(1) | None = None
    size: integer(1) | None = None
    colors: Colours | None = None
    wrap: Literal["repeat", "mirrored_repeat", "clamp_to_edge", "clamp_to_border"] | None = None
    filter: Literal["nearest", "linear", "mipmap"] | None = None
    colorspace: Literal["auto", "linear", "srgb"] | None = None
    border_color: Rgba | None = None
    uv_scale: Vec2 | None = None
    uv_offset: Vec2 | None = None

    @model_validator(mode="after")
    def _one_source(self):
        if (self.file is None) == (self.checker is None):
            fail("a texture needs exactly one of 'file' (an image) or 'checker' (squares)")
        if self.file is not None and (self.size is not None or self.colors is not None):
            fail("'size' and 'colors' are for 'checker' textures")
        return self


def _texture_ref(value: Any):
    if isinstance(value, str):
        return TextureSpec(file=value)
    if isinstance(value, dict):
        return TextureSpec.model_validate(value)
    fail(f"expected an image path or a texture table, got {describe(value)}")


TextureRef = Annotated[Any, PlainValidator(_texture_ref)]


def _ramp_ref(value: Any):
    return _colours(value) if isinstance(value, list) else _texture_ref(value)


RampRef = Annotated[Any, PlainValidator(_ramp_ref)]


class TexturedPhongMaterialSpec(schema.PhongMaterialSpec):
    """``phong`` with an optional diffuse map and cut-out threshold."""

    texture: TextureRef | None = None
    alpha_cutoff: Number | None = None


class CartoonTextureMaterialSpec(schema.PhongMaterialSpec):
    """:class:`luciole.CartoonTextureMaterial`: Phong values plus the texture (required)."""

    type: Literal["cartoon_texture"] = "cartoon_texture"
    texture: TextureRef
    steps: Number | None = None
    alpha_cutoff: Number | None = None


class ToonMaterialSpec(schema.Spec):
    """:class:`luciole.ToonMaterial`."""

    type: Literal["toon"] = "toon"
    color: Colour | None = None
    ambient: Colour | None = None
    thresholds: Numbers | None = None
    levels: Numbers | None = None
    shadow_level: Number | None = None
    ramp: RampRef | None = None
    specular: Colour | None = None
    shininess: Number | None = None
    specular_threshold: Number | None = None
    rim: Flag | None = None
    rim_threshold: Number | None = None
    rim_color: Colour | None = None
    texture: TextureRef | None = None
    alpha_cutoff: Number | None = None
    side: schema.Side | None = None


schema.register_material_kind("phong", TexturedPhongMaterialSpec)
schema.register_material_kind("cartoon_texture", CartoonTextureMaterialSpec)
schema.register_material_kind("toon", ToonMaterialSpec)


# -- builders ------------------------------------------------------------------------------------
def build_texture(spec: TextureSpec, ctx: BuildContext, loc: tuple) -> textures.Texture:
    """The Texture of a texture table; image paths are relative to the scene file."""
    options = given_keys(spec, "wrap", "filter", "colorspace", "border_color", "uv_scale",
                         "uv_offset")  # fmt: skip
    with ctx.api(loc, spec.model_fields_set):
        if spec.file is not None:
            return ctx.record(textures.Texture((ctx.base_dir / spec.file), **options), loc)
        checker = given_keys(spec, "size", "colors")
        checker.setdefault("size", max(64, spec.checker))
        return ctx.record(textures.checker(spec.checker, **checker, **options), loc)


def _phong_values(spec, ctx: BuildContext, loc: tuple):
    """The PhongMaterial the plain ``phong`` keys (preset, four values) describe."""
    keys = set(schema.PhongMaterialSpec.model_fields) - {"type"}
    plain = schema.PhongMaterialSpec.model_construct(
        _fields_set=spec.model_fields_set & keys, **{k: getattr(spec, k) for k in keys}
    )
    return build_material.dispatch(schema.PhongMaterialSpec)(plain, ctx, loc)


@build_material.register
def _textured_phong(spec: TexturedPhongMaterialSpec, ctx: BuildContext, loc: tuple):
    material = _phong_values(spec, ctx, loc)
    if spec.texture is not None:
        material.texture = build_texture(spec.texture, ctx, (*loc, "texture"))
    with ctx.api(loc, spec.model_fields_set):
        material.alpha_cutoff = spec.alpha_cutoff
    return material


@build_material.register
def _cartoon(spec: CartoonTextureMaterialSpec, ctx: BuildContext, loc: tuple):
    phong = _phong_values(spec, ctx, loc)
    texture = build_texture(spec.texture, ctx, (*loc, "texture"))
    with ctx.api(loc, spec.model_fields_set):
        options = given_keys(spec, "steps", "alpha_cutoff", "side")
        return CartoonTextureMaterial(phong.ambient, phong.diffuse, phong.specular,
                                      phong.shininess, texture, **options)  # fmt: skip


@build_material.register
def _toon(spec: ToonMaterialSpec, ctx: BuildContext, loc: tuple):
    values = given_keys(spec, "color", "ambient", "thresholds", "levels", "shadow_level",
                        "specular", "shininess", "specular_threshold", "rim",
                        "rim_threshold", "rim_color", "alpha_cutoff", "side")  # fmt: skip
    if spec.texture is not None:
        values["texture"] = build_texture(spec.texture, ctx, (*loc, "texture"))
    if isinstance(spec.ramp, TextureSpec):
        values["ramp"] = build_texture(spec.ramp, ctx, (*loc, "ramp"))
    elif spec.ramp is not None:
        with ctx.api((*loc, "ramp")):
            values["ramp"] = textures.ramp(spec.ramp)
    with ctx.api(loc, spec.model_fields_set):
        return ToonMaterial(**values)
