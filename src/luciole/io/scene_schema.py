"""The schema of luciole scene files: pydantic v2 models, pure data, no luciole objects built.

Every table of a scene file is validated by a :class:`Spec` (``extra="forbid"``: an unknown key
is an error, with the closest valid key suggested). Values use the small types of
:mod:`luciole.io.scene_values` (``Number``, ``Colour``, ``Rotation``...), which reject wrong
types and NaN with messages that say what was expected.

Tables whose shape depends on a key are dispatched through registries, so other modules add
kinds without editing this one:

* ``NODE_KINDS``: ``[[node]] type = "..."`` -> node model (:func:`register_node_kind`);
* ``MATERIAL_KINDS``: material ``type = "..."`` (default ``"phong"``) -> material model;
* ``SECTIONS``: top-level tables such as ``[[animation]]`` or ``[effects]``
  (:func:`register_section`).

Building luciole objects from the validated models is :mod:`luciole.io.scene_file`'s job;
the format itself is documented there and in ``docs/scene-files.md``.
"""

import functools
import inspect
import typing
from dataclasses import dataclass
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, PlainValidator, ValidationError, model_validator
from pydantic import create_model as _create_model
from pydantic_core import InitErrorDetails, PydanticCustomError

from luciole.io.scene_values import (
    Colour,
    Flag,
    LightRange,
    Matrix4,
    Name,
    Number,
    Rotation,
    Scale,
    Text,
    Vec3,
    describe,
    fail,
    integer,
    parse_size,
    suggest,
)

# Primitive names a mesh's ``geometry = {primitive = "..."}`` may use: functions of
# ``luciole.geometry`` whose keyword parameters become the table's keys.
PRIMITIVES = ("plane", "box", "sphere", "cylinder", "cone", "torus", "monkey")


def _error(loc: tuple, message: str, value: Any) -> InitErrorDetails:
    return InitErrorDetails(type=PydanticCustomError("scene_file", message), loc=loc, input=value)


def raise_at(loc: tuple, message: str, value: Any = None) -> typing.NoReturn:
    """Raise a pydantic ValidationError at ``loc`` (relative to the table being validated)."""
    raise ValidationError.from_exception_data("scene file", [_error(loc, message, value)])


class Spec(BaseModel):
    """Base of every scene-file table: unknown keys are errors, with a suggestion."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    @model_validator(mode="wrap")
    @classmethod
    def _explain_errors(cls, data: Any, handler):
        if not isinstance(data, dict):
            fail(f"expected a table, got {describe(data)}")
        try:
            return handler(data)
        except ValidationError as exc:
            raise ValidationError.from_exception_data(
                exc.title, [_explain(cls, e) for e in exc.errors()]
            ) from None


# Words from other tools that luciole spells differently (checked after difflib).
_SYNONYMS = {"color": "diffuse", "colour": "diffuse", "intensity": "diffuse",
             "position": "translation", "location": "translation", "rotate": "rotation",
             "cutoff": "outer_angle", "angle": "outer_angle", "size": "scale"}  # fmt: skip


def _explain(model: type[Spec], e: dict) -> InitErrorDetails:
    loc, value = e["loc"], e.get("input")
    if e["type"] == "extra_forbidden" and len(loc) == 1:
        valid = list(model.model_fields)
        hint = suggest(loc[0], valid)
        if not hint and _SYNONYMS.get(str(loc[0]).lower()) in valid:
            hint = f"; did you mean {_SYNONYMS[str(loc[0]).lower()]!r}?"
        message = f"unknown key {loc[0]!r}{hint} (valid keys: {', '.join(valid)})"
    elif e["type"] == "missing":
        message = "missing required key"
    elif e["type"] == "literal_error":
        message = f"expected {e['ctx']['expected']}, got {describe(value)}"
        options = [o.strip(" '") for o in e["ctx"]["expected"].replace(" or ", ",").split(",")]
        message += suggest(value, options)
    elif e["type"] == "list_type":
        message = f"expected an array, got {describe(value)}"
    elif e["type"] == "dict_type":
        message = f"expected a table, got {describe(value)}"
    else:
        message = e["msg"].removeprefix("Value error, ")
    return _error(loc, message, value)


def _exclusive(spec: Spec, first: str, others: tuple[str, ...]) -> None:
    if getattr(spec, first) is not None:
        clash = [k for k in others if getattr(spec, k) is not None]
        if clash:
            fail(f"{first!r} cannot be combined with {', '.join(map(repr, clash))}")


# -- registries ---------------------------------------------------------------------------------
NODE_KINDS: dict[str, type[Spec]] = {}
MATERIAL_KINDS: dict[str, type[Spec]] = {}


@dataclass(frozen=True)
class Section:
    """A top-level key of the scene file: ``model`` validates it; ``array`` for ``[[key]]``."""

    key: str
    model: Any
    array: bool = False


SECTIONS: dict[str, Section] = {}


def register_node_kind(type_name: str, model: type[Spec]) -> None:
    """Make ``[[node]] type = type_name`` validate with ``model`` (build it with
    ``luciole.io.scene_file.build_node.register``)."""
    NODE_KINDS[type_name] = model


def register_material_kind(type_name: str, model: type[Spec]) -> None:
    """Make a material table with ``type = type_name`` validate with ``model``."""
    MATERIAL_KINDS[type_name] = model


def register_section(key: str, model: Any, *, array: bool = False) -> None:
    """Add the top-level table ``[key]`` (or array of tables ``[[key]]`` when ``array``).

    Its value (a ``model`` instance, or a list of them) is handed to
    ``luciole.io.scene_file.apply_section`` after the scene graph is built.
    """
    SECTIONS[key] = Section(key, model, array)
    scene_file_model.cache_clear()


def _dispatch(value: Any, registry: dict, default: str | None, what: str):
    if not isinstance(value, dict):
        fail(f"expected a table ({what}), got {describe(value)}")
    kind = value.get("type", default)
    if kind is None:
        raise_at(("type",), f"missing key 'type' (one of: {', '.join(registry)})")
    if kind not in registry:
        hint = suggest(kind, registry)
        message = f"unknown {what} type {describe(kind)}{hint} (expected one of: "
        raise_at(("type",), message + ", ".join(map(repr, registry)) + ")", kind)
    return registry[kind].model_validate(value)


NodeEntry = Annotated[Any, PlainValidator(lambda v: _dispatch(v, NODE_KINDS, None, "node"))]
MaterialTable = Annotated[
    Any, PlainValidator(lambda v: _dispatch(v, MATERIAL_KINDS, "phong", "material"))
]


# -- materials ----------------------------------------------------------------------------------
Side = Literal["front", "back", "both"]  # luciole.materials.SIDES


class PhongMaterialSpec(Spec):
    """``PhongMaterial``: a preset, optionally overridden, or the four values."""

    type: Literal["phong"] = "phong"
    preset: Text | None = None
    ambient: Colour | None = None
    diffuse: Colour | None = None
    specular: Colour | None = None
    shininess: Number | None = None
    side: Side | None = None


def _material_ref(value: Any):
    if isinstance(value, str):
        return value
    if isinstance(value, dict):
        return _dispatch(value, MATERIAL_KINDS, "phong", "material")
    fail(f"expected a material name or an inline material table, got {describe(value)}")


MaterialRef = Annotated[Any, PlainValidator(_material_ref)]


# -- geometry -----------------------------------------------------------------------------------
class FileGeometrySpec(Spec):
    """A mesh file (OBJ, glTF/GLB, PLY, STL), relative to the scene file's folder."""

    file: Text


_PARAMETER_TYPES = {float: Number, int: integer(), bool: Flag}


@functools.cache
def primitive_model(name: str) -> type[Spec]:
    """A model whose keys are the keyword parameters of ``luciole.geometry.<name>``."""
    import luciole.geometry as geometry

    function = getattr(geometry, name, None)
    if function is None:
        fail(f"primitive {name!r} is not available in this version of luciole")
    hints = typing.get_type_hints(function)
    fields: dict[str, Any] = {"primitive": (Literal[name], ...)}
    for parameter in inspect.signature(function).parameters.values():
        kind = _PARAMETER_TYPES.get(hints.get(parameter.name), Any)
        fields[parameter.name] = (kind | None, None)
    return _create_model(f"{name.capitalize()}PrimitiveSpec", __base__=Spec, **fields)


def _geometry(value: Any, *, allow_name: bool = True):
    if isinstance(value, str) and allow_name:
        return value
    if not isinstance(value, dict) or ("primitive" in value) == ("file" in value):
        fail(
            'expected {primitive = "box", ...}, {file = "mesh.obj"}'
            + (" or the name of a [geometries] table" if allow_name else "")
            + f", got {describe(value)}"
        )
    if "file" in value:
        return FileGeometrySpec.model_validate(value)
    name = value["primitive"]
    if name not in PRIMITIVES:
        hint = suggest(name, PRIMITIVES)
        raise_at(
            ("primitive",),
            f"unknown primitive {describe(name)}{hint} (expected one of: {', '.join(PRIMITIVES)})",
            name,
        )
    return primitive_model(name).model_validate(value)


GeometryRef = Annotated[Any, PlainValidator(_geometry)]
GeometryTable = Annotated[Any, PlainValidator(functools.partial(_geometry, allow_name=False))]


# -- nodes --------------------------------------------------------------------------------------
class NodeSpec(Spec):
    """Keys every node has: name, hierarchy and the transform inherited by children."""

    type: str
    name: Name | None = None
    parent: Name | None = None
    visible: Flag = True
    translation: Vec3 | None = None
    rotation: Rotation | None = None
    scale: Scale | None = None
    matrix: Matrix4 | None = None
    children: list[NodeEntry] = []

    @model_validator(mode="after")
    def _one_transform_form(self):
        _exclusive(self, "matrix", ("translation", "rotation", "scale"))
        return self


class GroupNodeSpec(NodeSpec):
    """A plain node that only groups and places its children."""

    type: Literal["group"]


class MeshNodeSpec(NodeSpec):
    """A ``Mesh``: a geometry, a material and a geometry-only transform."""

    type: Literal["mesh"]
    geometry: GeometryRef
    material: MaterialRef | None = None
    object_id: integer(1) | None = None
    cast_shadow: Flag = True
    receive_shadow: Flag = True
    geometry_translation: Vec3 | None = None
    geometry_rotation: Rotation | None = None
    geometry_scale: Scale | None = None
    geometry_matrix: Matrix4 | None = None

    @model_validator(mode="after")
    def _one_geometry_transform_form(self):
        others = ("geometry_translation", "geometry_rotation", "geometry_scale")
        _exclusive(self, "geometry_matrix", others)
        return self


class ShadowSpec(Spec):
    """A light's ``[node.shadow]`` table: a :class:`luciole.Shadow`."""

    map_size: integer(1) | None = None
    bias: Number | None = None
    normal_bias: Number | None = None
    softness: Number | None = None
    filter: Literal["pcf", "pcss"] | None = None
    light_size: Number | None = None
    cascades: integer(1) | None = None
    max_distance: Number | None = None
    samples: integer(1) | None = None


class LightNodeSpec(NodeSpec):
    ambient: Colour | None = None
    diffuse: Colour | None = None
    specular: Colour | None = None
    enabled: Flag = True
    cast_shadow: Flag = False
    shadow: ShadowSpec | None = None


class DirectionalNodeSpec(LightNodeSpec):
    """A ``DirectionalLight``."""

    type: Literal["directional"]
    direction: Vec3 | None = None


class PointNodeSpec(LightNodeSpec):
    """A ``PointLight``; ``position`` is its translation."""

    type: Literal["point"]
    position: Vec3 | None = None
    constant: Number | None = None
    linear: Number | None = None
    quadratic: Number | None = None
    range: LightRange = None  # a distance, inf, or "auto" / omitted (None): automatic

    @model_validator(mode="after")
    def _one_position(self):
        _exclusive(self, "position", ("translation", "matrix"))
        return self


class SpotNodeSpec(PointNodeSpec):
    """A ``SpotLight``: half-angles in degrees."""

    type: Literal["spot"]
    direction: Vec3 | None = None
    inner_angle: Number | None = None
    outer_angle: Number | None = None


class CameraFields(Spec):
    """Camera keys shared by ``[camera]`` and camera nodes."""

    fov: Number | None = None
    height: Number | None = None
    position: Vec3 | None = None
    target: Vec3 | None = None
    up: Vec3 | None = None
    near: Number | None = None
    far: Number | None = None
    aspect: Number | None = None
    exposure: Number | None = None

    def _check_projection(self, projection: str) -> None:
        key, other = ("height", "fov") if projection == "perspective" else ("fov", "height")
        if getattr(self, key) is not None:
            fail(f"{key!r} does not apply to {projection} cameras, which take {other!r}")


class CameraNodeSpec(NodeSpec, CameraFields):
    """A camera in the hierarchy (it follows its parents); ``[camera] node`` selects it."""

    type: Literal["camera"]
    projection: Literal["perspective", "orthographic"] = "perspective"

    @model_validator(mode="after")
    def _camera_keys(self):
        self._check_projection(self.projection)
        _exclusive(self, "position", ("translation", "matrix"))
        _exclusive(self, "target", ("rotation", "matrix"))
        return self


for _kind, _model in (
    ("group", GroupNodeSpec),
    ("mesh", MeshNodeSpec),
    ("directional", DirectionalNodeSpec),
    ("point", PointNodeSpec),
    ("spot", SpotNodeSpec),
    ("camera", CameraNodeSpec),
):
    register_node_kind(_kind, _model)
register_material_kind("phong", PhongMaterialSpec)


# -- top-level tables ---------------------------------------------------------------------------
class SceneSpec(Spec):
    """``[scene]``: background colour (linear RGB) and loop length in seconds."""

    background: Colour | None = None
    duration: Number | None = None


class RenderSpec(Spec):
    """``[render]``: image size (``width``/``height`` or ``size = "WxH"``), MSAA samples,
    the output colorspace (``"linear"``, the default, or ``"srgb"``) and the tone mapping
    (``"aces"``, ``"agx"``, ``"neutral"``; none by default)."""

    width: integer(1) | None = None
    height: integer(1) | None = None
    size: Annotated[tuple[int, int], PlainValidator(parse_size)] | None = None
    samples: integer(0) | None = None
    colorspace: Literal["linear", "srgb"] = "linear"
    tone_mapping: Literal["aces", "agx", "neutral"] | None = None

    @model_validator(mode="after")
    def _one_size_form(self):
        _exclusive(self, "size", ("width", "height"))
        if (self.width is None) != (self.height is None):
            fail("give both 'width' and 'height' (or size = \"WIDTHxHEIGHT\")")
        return self


class CameraSpec(CameraFields):
    """``[camera]``: the camera to render with, or ``node = "name"`` of a camera node."""

    type: Literal["perspective", "orthographic"] = "perspective"
    node: Name | None = None

    @model_validator(mode="after")
    def _camera_keys(self):
        if self.node is not None:
            others = [k for k in self.model_fields_set if k not in ("node", "type")]
            if others:
                fail(f"'node' selects a camera node; remove {', '.join(map(repr, others))}")
        self._check_projection(self.type)
        return self


for _section in (
    Section("scene", SceneSpec),
    Section("render", RenderSpec),
    Section("camera", CameraSpec),
    Section("materials", dict[str, MaterialTable]),
    Section("geometries", dict[str, GeometryTable]),
    Section("node", NodeEntry, array=True),
):
    SECTIONS[_section.key] = _section


@functools.lru_cache(maxsize=1)
def scene_file_model() -> type[Spec]:
    """The model of a whole scene file, from the registered sections."""
    fields = {
        s.key: ((list[s.model], []) if s.array else (s.model | None, None))
        for s in SECTIONS.values()
    }
    return _create_model("SceneFileSpec", __base__=Spec, **fields)
