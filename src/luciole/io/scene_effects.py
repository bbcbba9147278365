"""Scene-file keys for outlines, fog, the underwater look and the post chain (an extension).

Registered through :data:`luciole.io.scene_file.EXTENSIONS`::

    [fog]                           # scene.fog = lc.Fog(...)
    mode = "exp2"                   # "linear" (default), "exp" or "exp2"
    color = [0.7, 0.75, 0.8]
    density = 0.05                  # exp and exp2, per scene unit
    near = 1.0                      # linear: where fog starts ...
    far = 50.0                      # ... and where it is complete
    fog_background = false

    [fog]                           # or scene.fog = lc.UnderwaterFog(...)
    mode = "underwater"
    level = 0.0                     # world height of the water surface
    absorption = [0.35, 0.07, 0.03] # per metre, red first
    scatter_color = [0.05, 0.28, 0.36]
    density = 0.06
    above = { mode = "linear", color = 0.8, near = 10, far = 60 }   # fog above the water

    [effects]                       # scene.effects = lc.PostChain(...)
    outlines = true
    fog = true
    depth_threshold = 0.05
    crease_angle = 40.0

    [[node]]
    type = "mesh"
    geometry = { primitive = "box" }
    outline = { color = [0, 0, 0], width = 3.0, method = "hull" }   # or "screen"

Values are checked by the classes themselves (:class:`luciole.Fog`, :class:`luciole.Outline`...),
so ``density = -1`` or ``far <= near`` are reported at their key path.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import PlainValidator

from luciole.effects import Fog, Outline, PostChain, UnderwaterFog
from luciole.io import scene_schema as schema
from luciole.io.scene_build import BuildContext, apply_section, build_node, given_keys
from luciole.io.scene_values import Colour, Flag, Number, describe, fail


class FogSpec(schema.Spec):
    """``[fog]`` with a classic mode: a :class:`luciole.Fog`."""

    mode: Literal["linear", "exp", "exp2"] = "linear"
    color: Colour | None = None
    near: Number | None = None
    far: Number | None = None
    density: Number | None = None
    fog_background: Flag | None = None


class UnderwaterSpec(schema.Spec):
    """``[fog] mode = "underwater"``: a :class:`luciole.UnderwaterFog`."""

    mode: Literal["underwater"]
    level: Number | None = None
    absorption: Colour | None = None
    scatter_color: Colour | None = None
    density: Number | None = None
    above: FogSpec | None = None


def _fog_table(value: Any):
    if not isinstance(value, dict):
        fail(f"expected a table, got {describe(value)}")
    if value.get("mode") == "underwater":
        return UnderwaterSpec.model_validate(value)
    return FogSpec.model_validate(value)


FogTable = Annotated[Any, PlainValidator(_fog_table)]


class EffectsSpec(schema.Spec):
    """``[effects]``: the post chain's settings (:class:`luciole.PostChain`)."""

    outlines: Flag | None = None
    fog: Flag | None = None
    depth_threshold: Number | None = None
    crease_angle: Number | None = None


class OutlineSpec(schema.Spec):
    """A mesh's ``outline = {...}``: a :class:`luciole.Outline`."""

    color: Colour | None = None
    width: Number | None = None
    method: Literal["hull", "screen"] | None = None
    enabled: Flag | None = None


class OutlinedMeshNodeSpec(schema.MeshNodeSpec):
    """A mesh node, with an optional ``outline`` table."""

    outline: OutlineSpec | None = None


schema.register_section("fog", FogTable)
schema.register_section("effects", EffectsSpec)
schema.register_node_kind("mesh", OutlinedMeshNodeSpec)


# -- builders ------------------------------------------------------------------------------------
def build_fog(spec: FogSpec, ctx: BuildContext, loc: tuple) -> Fog:
    keys = ("color", "near", "far", "density", "fog_background")
    with ctx.api(loc, spec.model_fields_set):
        return Fog(spec.mode, **given_keys(spec, *keys))


@apply_section.register
def _fog(spec: FogSpec, ctx: BuildContext, loc: tuple) -> None:
    ctx.scene.fog = build_fog(spec, ctx, loc)


@apply_section.register
def _underwater(spec: UnderwaterSpec, ctx: BuildContext, loc: tuple) -> None:
    above = None if spec.above is None else build_fog(spec.above, ctx, (*loc, "above"))
    keys = ("level", "absorption", "scatter_color", "density")
    with ctx.api(loc, spec.model_fields_set):
        ctx.scene.fog = UnderwaterFog(**given_keys(spec, *keys), above=above)


@apply_section.register
def _effects(spec: EffectsSpec, ctx: BuildContext, loc: tuple) -> None:
    keys = ("outlines", "fog", "depth_threshold", "crease_angle")
    with ctx.api(loc, spec.model_fields_set):
        ctx.scene.effects = PostChain(**given_keys(spec, *keys))


@build_node.register
def _outlined_mesh(spec: OutlinedMeshNodeSpec, ctx: BuildContext, loc: tuple):
    mesh = build_node.dispatch(schema.MeshNodeSpec)(spec, ctx, loc)
    if spec.outline is not None:
        outline = spec.outline
        with ctx.api((*loc, "outline"), outline.model_fields_set):
            mesh.outline = Outline(**given_keys(outline, "color", "width", "method", "enabled"))
    return mesh
