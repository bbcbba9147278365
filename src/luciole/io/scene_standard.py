"""Scene-file keys of :class:`luciole.StandardMaterial` and its image-based light (an extension
of the format, see :data:`luciole.io.scene_file.EXTENSIONS`)::

    [scene]
    environment = "room"            # lc.cube_textures.room(): a neutral studio
    # environment = { room = 128 }  # the same, 128 texels a face (or any cube table)
    environment_intensity = 0.8

    [render]
    tone_mapping = "neutral"

    [materials.gold]
    type = "standard"
    base_color = [1.0, 0.78, 0.34]  # linear RGB (a number: grey)
    metallic = 1.0                  # 0 (dielectric) .. 1 (metal)
    roughness = 0.3                 # 0 (mirror) .. 1
    base_color_map = "albedo.png"   # textures as for `texture` (a path or a table)
    metallic_roughness_map = "orm.png"   # green: roughness, blue: metallic (read as stored)
    normal_map = "normals.png"
    normal_scale = 1.0
    occlusion_map = "orm.png"       # red: ambient occlusion
    occlusion_strength = 1.0
    emissive = [0.0, 0.0, 0.0]
    emissive_map = "glow.png"
    opacity = 1.0
    alpha_cutoff = 0.5
    side = "both"
    environment = { sky = {} }      # this material's own image-based light (a cube table)

Every key is optional; the values and their ranges are :class:`luciole.StandardMaterial`'s, and
a value it refuses is reported naming the file and the key, as for every material kind.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import PlainValidator

from luciole import cube_textures
from luciole.io import scene_schema as schema
from luciole.io import scene_stylized as stylized
from luciole.io import scene_surfaces as surfaces
from luciole.io.scene_build import BuildContext, build_material, build_value, given_keys
from luciole.io.scene_values import Colour, Number, describe, fail, integer
from luciole.materials_standard import StandardMaterial


class RoomSpec(schema.Spec):
    """:func:`luciole.cube_textures.room`: ``"room"`` or ``{ room = SIZE }``."""

    room: integer(1) = 64


def _environment(value: Any):
    if value == "room":
        return RoomSpec()
    if isinstance(value, dict) and "room" in value:
        return RoomSpec.model_validate(value)
    if value == "background" or isinstance(value, dict):
        return surfaces._environment(value)
    fail(f'expected a cube texture table, "room" or "background", got {describe(value)}')


class StandardSceneSpec(surfaces.SurfacesSceneSpec):
    """``[scene]`` with the room environment and ``environment_intensity``."""

    environment: Annotated[Any, PlainValidator(_environment)] | None = None
    environment_intensity: Number | None = None


def _material_environment(value: Any):
    if value == "room" or (isinstance(value, dict) and "room" in value):
        return _environment(value)
    return surfaces._cube_ref(value)


class StandardMaterialSpec(schema.Spec):
    """:class:`luciole.StandardMaterial` (glTF 2.0 metallic-roughness)."""

    type: Literal["standard"] = "standard"
    base_color: Colour | None = None
    metallic: Number | None = None
    roughness: Number | None = None
    base_color_map: stylized.TextureRef | None = None
    metallic_roughness_map: stylized.TextureRef | None = None
    normal_map: stylized.TextureRef | None = None
    normal_scale: Number | None = None
    occlusion_map: stylized.TextureRef | None = None
    occlusion_strength: Number | None = None
    emissive: Colour | None = None
    emissive_map: stylized.TextureRef | None = None
    opacity: Number | None = None
    alpha_cutoff: Number | None = None
    side: schema.Side | None = None
    environment: Annotated[Any, PlainValidator(_material_environment)] | None = None


#: StandardMaterial's keys that hold plain values, and those that hold textures.
VALUE_KEYS = ("base_color", "metallic", "roughness", "normal_scale", "occlusion_strength",
              "emissive", "opacity", "alpha_cutoff", "side")  # fmt: skip
TEXTURE_KEYS = ("base_color_map", "metallic_roughness_map", "normal_map", "occlusion_map",
                "emissive_map")  # fmt: skip

schema.register_material_kind("standard", StandardMaterialSpec)
schema.register_section("scene", StandardSceneSpec)


@build_value.register
def _room(spec: RoomSpec, ctx: BuildContext, loc: tuple) -> cube_textures.CubeTexture:
    cache = ctx.__dict__.setdefault("_rooms", {})
    if spec.room not in cache:
        with ctx.api(loc):
            cache[spec.room] = ctx.record(cube_textures.room(spec.room), loc)
    return cache[spec.room]


@build_material.register
def _standard(spec: StandardMaterialSpec, ctx: BuildContext, loc: tuple) -> StandardMaterial:
    values = given_keys(spec, *VALUE_KEYS)
    for key in TEXTURE_KEYS:
        value = getattr(spec, key)
        if value is not None:
            values[key] = stylized.build_texture(value, ctx, (*loc, key))
    if spec.environment is not None:
        values["environment"] = build_value(spec.environment, ctx, (*loc, "environment"))
    with ctx.api(loc, spec.model_fields_set):
        return StandardMaterial(**values)
