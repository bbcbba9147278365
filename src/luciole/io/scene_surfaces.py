"""Scene-file keys of issue 10's surfaces (an extension of the format, see
:data:`luciole.io.scene_file.EXTENSIONS`)::

    [scene]
    background = { sky = { zenith = [0.1, 0.3, 0.7] }, size = 128 }  # or a colour
    environment = "background"      # reflect the background cube (or a cube table)

    [materials.chrome]
    diffuse = 0.1
    environment = { faces = ["px.png", "nx.png", "py.png", "ny.png", "pz.png", "nz.png"] }
    reflectivity = 0.8
    shading = "blinn"               # or "phong" (the default)
    normal_map = { file = "bumps.png" }      # textures as for `texture` (normals read as stored)
    normal_scale = 0.5
    specular_map = "spec.png"
    emissive = [0.2, 0.1, 0.0]
    emissive_map = "glow.png"
    opacity = 0.5                   # every material kind takes it

Cube tables: six ``faces`` (+X, -X, +Y, -Y, +Z, -Z), or the keys ``px``, ``nx``, ``py``,
``ny``, ``pz``, ``nz``, or one 2:1 ``equirect`` panorama (``size``: the face edge), or a
procedural ``sky`` table (the keys of :func:`luciole.cube_textures.sky`); with
``colorspace`` (default ``"auto"``, as for :class:`luciole.CubeTexture`) and ``filter``.
Paths are relative to the scene file; equal tables in one file share one CubeTexture.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import PlainValidator, model_validator

from luciole import cube_textures
from luciole.io import scene_schema as schema
from luciole.io import scene_stylized as stylized
from luciole.io.scene_build import BuildContext, build_material, build_value, given_keys
from luciole.io.scene_values import Colour, Number, Text, Vec3, describe, fail, integer
from luciole.io.scene_values import _colour as colour_value

_FACE_KEYS = cube_textures.FACE_KEYS


class SkySpec(schema.Spec):
    """:func:`luciole.cube_textures.sky`."""

    zenith: Colour | None = None
    horizon: Colour | None = None
    ground: Colour | None = None
    sun_direction: Vec3 | Literal[False] | None = None
    sun_color: Colour | None = None
    sun_size: Number | None = None
    ground_squares: Number | None = None


def _six_paths(value: Any) -> tuple[str, ...]:
    if not isinstance(value, list) or len(value) != 6 or not all(isinstance(v, str) for v in value):
        fail(f"expected six image paths (+X, -X, +Y, -Y, +Z, -Z), got {describe(value)}")
    return tuple(value)


class CubeTextureSpec(schema.Spec):
    """A :class:`luciole.CubeTexture`: ``faces``, the six ``px``... keys, an ``equirect``
    panorama or a procedural ``sky``."""

    faces: Annotated[tuple, PlainValidator(_six_paths)] | None = None
    px: Text | None = None
    nx: Text | None = None
    py: Text | None = None
    ny: Text | None = None
    pz: Text | None = None
    nz: Text | None = None
    equirect: Text | None = None
    sky: SkySpec | None = None
    size: integer(1) | None = None
    colorspace: Literal["auto", "srgb", "linear"] | None = None
    filter: Literal["nearest", "linear", "mipmap"] | None = None

    @model_validator(mode="after")
    def _one_source(self):
        named = [k for k in _FACE_KEYS if getattr(self, k) is not None]
        sources = [k for k in ("faces", "equirect", "sky") if getattr(self, k) is not None]
        if named:
            sources.append("px ... nz")
            missing = [k for k in _FACE_KEYS if k not in named]
            if missing:
                fail(f"the six faces need px, nx, py, ny, pz and nz; missing {', '.join(missing)}")
        if len(sources) != 1:
            fail("a cube texture needs exactly one of 'faces' (six paths), the keys px, nx, "
                 "py, ny, pz, nz, 'equirect' (a 2:1 panorama) or 'sky' (procedural)"
                 + (f"; got {', '.join(sources)}" if sources else ""))  # fmt: skip
        if self.size is not None and self.equirect is None and self.sky is None:
            fail("'size' is for 'equirect' and 'sky' cube textures")
        if self.sky is not None and self.colorspace is not None:
            fail("a 'sky' is made in linear light and stored as sRGB: 'colorspace' does not apply")
        return self


def _cube_ref(value: Any):
    if not isinstance(value, dict):
        fail(f"expected a cube texture table, got {describe(value)}")
    return CubeTextureSpec.model_validate(value)


def _background(value: Any):
    if isinstance(value, dict):
        return CubeTextureSpec.model_validate(value)
    if isinstance(value, (int, float, list)):
        return colour_value(value)
    fail(
        f"expected a colour (a number or [r, g, b]) or a cube texture table, got {describe(value)}"
    )


def _environment(value: Any):
    if value == "background":
        return value
    if isinstance(value, dict):
        return CubeTextureSpec.model_validate(value)
    fail(f'expected a cube texture table or "background", got {describe(value)}')


CubeRef = Annotated[Any, PlainValidator(_cube_ref)]


class SurfacesSceneSpec(schema.SceneSpec):
    """``[scene]``: the background may be a cube table (a skybox); ``environment`` is the
    reflected cube of the materials that name none (a table, or ``"background"``)."""

    background: Annotated[Any, PlainValidator(_background)] | None = None
    environment: Annotated[Any, PlainValidator(_environment)] | None = None


_SURFACE_KEYS = ("normal_scale", "emissive", "shading", "reflectivity", "opacity")
_TEXTURE_KEYS = ("normal_map", "specular_map", "emissive_map")


class SurfacePhongMaterialSpec(stylized.TexturedPhongMaterialSpec):
    """``phong`` with the normal, specular and emissive maps, shading, environment, opacity."""

    normal_map: stylized.TextureRef | None = None
    normal_scale: Number | None = None
    specular_map: stylized.TextureRef | None = None
    emissive: Colour | None = None
    emissive_map: stylized.TextureRef | None = None
    shading: Literal["phong", "blinn"] | None = None
    environment: CubeRef | None = None
    reflectivity: Number | None = None
    opacity: Number | None = None


class SurfaceCartoonMaterialSpec(stylized.CartoonTextureMaterialSpec):
    opacity: Number | None = None


class SurfaceToonMaterialSpec(stylized.ToonMaterialSpec):
    opacity: Number | None = None


schema.register_material_kind("phong", SurfacePhongMaterialSpec)
schema.register_material_kind("cartoon_texture", SurfaceCartoonMaterialSpec)
schema.register_material_kind("toon", SurfaceToonMaterialSpec)
schema.register_section("scene", SurfacesSceneSpec)


# -- builders ------------------------------------------------------------------------------------
@build_value.register
def build_cube(spec: CubeTextureSpec, ctx: BuildContext, loc: tuple) -> cube_textures.CubeTexture:
    """The CubeTexture of a cube table (paths relative to the scene file); equal tables
    of one file give one object."""
    cache = ctx.__dict__.setdefault("_cube_textures", {})
    key = repr(spec)
    if key in cache:
        return cache[key]
    options = given_keys(spec, "colorspace", "filter")
    with ctx.api(loc, spec.model_fields_set):
        if spec.sky is not None:
            values = given_keys(spec.sky, *type(spec.sky).model_fields)
            if values.get("sun_direction") is False:
                values["sun_direction"] = None
            cube = cube_textures.sky(**given_keys(spec, "size", "filter"), **values)
        elif spec.equirect is not None:
            cube = cube_textures.CubeTexture.from_equirect(
                ctx.base_dir / spec.equirect, spec.size, **options
            )
        else:
            paths = spec.faces or tuple(getattr(spec, k) for k in _FACE_KEYS)
            cube = cube_textures.CubeTexture([ctx.base_dir / p for p in paths], **options)
    cache[key] = ctx.record(cube, loc)
    return cube


@build_value.register
def _environment_value(spec: str, ctx: BuildContext, loc: tuple):
    if loc == ("scene", "environment") and spec == "background":
        background = ctx.raw.get("scene", {}).get("background")
        if not isinstance(background, dict):
            raise ctx.error(loc, '"background" needs a cube texture as [scene] background')
        return build_cube(CubeTextureSpec.model_validate(background), ctx, ("scene",
                          "background"))  # fmt: skip
    return spec


def _apply_surface_keys(material, spec, ctx: BuildContext, loc: tuple):
    for key in _TEXTURE_KEYS:
        value = getattr(spec, key, None)
        if value is not None:
            texture = stylized.build_texture(value, ctx, (*loc, key))
            with ctx.api((*loc, key)):
                setattr(material, key, texture)
    if getattr(spec, "environment", None) is not None:
        environment = build_cube(spec.environment, ctx, (*loc, "environment"))
        with ctx.api((*loc, "environment")):
            material.environment = environment
            if spec.reflectivity is None:
                material.reflectivity = 1.0  # as the constructor does with a cube
    for key, value in given_keys(spec, *[k for k in _SURFACE_KEYS if hasattr(spec, k)]).items():
        with ctx.api(loc, {key}):
            setattr(material, key, value)
    return material


@build_material.register
def _surface_phong(spec: SurfacePhongMaterialSpec, ctx: BuildContext, loc: tuple):
    material = build_material.dispatch(stylized.TexturedPhongMaterialSpec)(spec, ctx, loc)
    return _apply_surface_keys(material, spec, ctx, loc)


@build_material.register
def _surface_cartoon(spec: SurfaceCartoonMaterialSpec, ctx: BuildContext, loc: tuple):
    material = build_material.dispatch(stylized.CartoonTextureMaterialSpec)(spec, ctx, loc)
    return _apply_surface_keys(material, spec, ctx, loc)


@build_material.register
def _surface_toon(spec: SurfaceToonMaterialSpec, ctx: BuildContext, loc: tuple):
    material = build_material.dispatch(stylized.ToonMaterialSpec)(spec, ctx, loc)
    return _apply_surface_keys(material, spec, ctx, loc)
