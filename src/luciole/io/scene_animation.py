"""Scene-file keyframe tracks: ``[[animation]]`` tables (an extension of the format).

Registered through :data:`luciole.io.scene_file.EXTENSIONS`. Each table animates one object,
either one numeric property by ``times`` and ``values`` (:meth:`Animatable.animate
<luciole.animation.Animatable.animate>`) or a node's transform by ``keys``
(:meth:`~luciole.animation.Animatable.add_keyframe`, ``add_keyframe_matrix``)::

    [[animation]]                   # a property: light.animate("translation", times, values)
    node = "white"
    property = "translation"        # or "diffuse", "linear", "outer_angle", "fov", "rotation"...
    times = [0, 1, 2, 3]            # seconds, strictly increasing
    values = [[5, 0, 2], [-5, 0, 2], [5, 0, 2], [-5, 0, 2]]
    interpolation = "linear"        # "linear" (default), "step", "smooth" or "cubic"
    loop = "hold"                   # "hold" (default), "repeat" or "pingpong"

    [[animation]]                   # transform keys: node.add_keyframe(time, ...)
    node = "head"
    keys = [
        { time = 0, translation = [0, 0, 0], rotation = { angle = 0, axis = [0, 1, 0] } },
        { time = 2, translation = [0, 1, 0], rotation = { angle = 180, axis = [0, 1, 0] } },
        { time = 4, matrix = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]] },
    ]
    geometry = false                # true: key the mesh's geometry-only transform instead

What a table animates (its *target*):

* ``node = "NAME"``: the named node (mesh, light, camera, group); with ``target =
  "material"`` the mesh's material, with ``target = "outline"`` its outline;
* ``material = "NAME"``: the ``[materials.NAME]`` material (every mesh using it); with
  ``target = "texture"`` its texture;
* ``target = "scene"`` (background), ``"camera"`` (the ``[camera]`` camera), ``"fog"``
  (``[fog]``) or ``"effects"`` (``[effects]``).

Values have the property's shape (one number broadcasts to a colour or vector); rotation
values also take the node ``rotation`` forms (``{angle, axis}``, ``{euler, order}``). The
loop length of the whole scene is ``[scene] duration``. Every mistake is a
:class:`~luciole.errors.SceneFileError` at its key path (``animation[0].values[2]``), the
animation API's :class:`~luciole.errors.AnimationError` included.
"""

from __future__ import annotations

import contextlib
import re
import weakref
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import PlainValidator, TypeAdapter, model_validator
from pydantic import ValidationError as PydanticValidationError

from luciole.animation import INTERPOLATIONS, LOOPS
from luciole.animation.properties import (
    ROTATION_PROPERTIES,
    canonical_property,
    grouped_properties,
    resolve_property,
    write_values,
)
from luciole.animation.track import Track
from luciole.errors import AnimationError
from luciole.io import scene_schema as schema
from luciole.io.scene_build import BuildContext, apply_section
from luciole.io.scene_values import (
    Flag,
    Matrix4,
    Name,
    Number,
    Rotation,
    Scale,
    Text,
    Vec3,
    describe,
    fail,
    suggest,
    toml_repr,
)
from luciole.scene import Mesh, Node
from luciole.scene.lights import Light

#: ``target`` values of a table without ``node`` or ``material``: scene-level objects
SCENE_TARGETS = ("scene", "camera", "fog", "effects")
#: ``target`` values with ``node = "NAME"``: parts of a mesh, or a light's shadow settings
NODE_PARTS = ("material", "outline", "shadow")
#: ``target`` values with ``material = "NAME"``: parts of a material
MATERIAL_PARTS = ("texture",)

_TRANSFORM_KEYS = ("translation", "rotation", "scale")


# -- schema -------------------------------------------------------------------------------------
def _all_numbers(value: list) -> bool:
    return all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value)


def _key_value(value: Any):
    """A number, an array of numbers, or a table (a rotation, parsed once the property is
    known to be one)."""
    if isinstance(value, dict):
        return value
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        items, single = [value], True
    elif isinstance(value, list) and value and _all_numbers(value):
        items, single = value, False
    else:
        fail(f"expected a number or an array of numbers, got {describe(value)}")
    if not all(np.isfinite(items)):
        fail(f"expected finite numbers, got {toml_repr(value)}")
    return float(value) if single else tuple(float(v) for v in items)


KeyValue = Annotated[Any, PlainValidator(_key_value)]
_ROTATION = TypeAdapter(Rotation)


def _rotation_value(value: dict) -> tuple[tuple | None, str]:
    """A rotation table's quaternion and ``""``, or None and what is wrong with it."""
    try:
        return _ROTATION.validate_python(value), ""
    except PydanticValidationError as exc:
        return None, exc.errors()[0]["msg"]


def _strictly_increasing(times: list[float], loc) -> None:
    for i in range(1, len(times)):
        if times[i] <= times[i - 1]:
            problem = "repeats" if times[i] == times[i - 1] else "comes before"
            schema.raise_at(
                loc(i),
                f"{times[i]:g} {problem} the previous key's time {times[i - 1]:g}; "
                "key times must be strictly increasing",
                times[i],
            )


class TransformKeySpec(schema.Spec):
    """One transform key: ``time`` and translation/rotation/scale, or a 4x4 ``matrix``."""

    time: Number
    translation: Vec3 | None = None
    rotation: Rotation | None = None
    scale: Scale | None = None
    matrix: Matrix4 | None = None

    @model_validator(mode="after")
    def _components(self):
        clash = [k for k in _TRANSFORM_KEYS if getattr(self, k) is not None]
        if self.matrix is not None and clash:
            fail(f"'matrix' cannot be combined with {', '.join(map(repr, clash))}")
        if all(getattr(self, k) is None for k in (*_TRANSFORM_KEYS, "matrix")):
            fail("a key needs 'translation', 'rotation', 'scale' or 'matrix' besides 'time'")
        return self


class AnimationSpec(schema.Spec):
    """``[[animation]]``: the keys of one property (or the transform) of one object."""

    node: Name | None = None
    material: Name | None = None
    target: Text | None = None
    property: Text | None = None
    times: list[Number] | None = None
    values: list[KeyValue] | None = None
    keys: list[TransformKeySpec] | None = None
    geometry: Flag = False
    interpolation: Literal[INTERPOLATIONS] = "linear"
    loop: Literal[LOOPS] = "hold"

    @model_validator(mode="after")
    def _check(self):
        self._check_target()
        if self.keys is not None:
            self._check_keys_form()
        else:
            self._check_property_form()
        return self

    def _check_target(self) -> None:
        if self.node is not None and self.material is not None:
            fail("give 'node' or 'material', not both (a mesh's material: target = \"material\")")
        if self.node is not None:
            base, parts = f'node "{self.node}"', NODE_PARTS
        elif self.material is not None:
            base, parts = f"[materials.{self.material}]", MATERIAL_PARTS
        elif self.target is None:
            fail(
                'missing the animated object: node = "NAME", material = "NAME" or target = '
                + " / ".join(f'"{t}"' for t in SCENE_TARGETS)
            )
        else:
            base, parts = None, SCENE_TARGETS
        if self.target is not None and self.target not in parts:
            which = "of " + base if base else "without 'node' or 'material'"
            message = f"unknown target {describe(self.target)}{suggest(self.target, parts)} "
            schema.raise_at(("target",), message + f"(expected {which}: {', '.join(parts)})")

    def _check_keys_form(self) -> None:
        clash = [k for k in ("property", "times", "values") if getattr(self, k) is not None]
        if clash:
            fail(f"'keys' (transform keys) cannot be combined with {', '.join(map(repr, clash))}")
        if not self.keys:
            schema.raise_at(("keys",), "expected at least one key {time = ..., ...}", [])
        _strictly_increasing([k.time for k in self.keys], lambda i: ("keys", i, "time"))

    def _check_property_form(self) -> None:
        if self.geometry:
            fail("'geometry' applies to transform 'keys'; for property tracks name the "
                 'property: property = "geometry_translation" (or _rotation, _scale)')  # fmt: skip
        missing = [k for k in ("property", "times", "values") if getattr(self, k) is None]
        if missing:
            fail(f"missing {', '.join(map(repr, missing))}: give property, times and values, "
                 "or transform keys = [{time = ..., translation = ...}, ...]")  # fmt: skip
        if not self.times:
            schema.raise_at(("times",), "expected at least one key time", [])
        if len(self.values) != len(self.times):
            message = f"expected one value per key time: {len(self.times)} times, "
            schema.raise_at(("values",), message + f"{len(self.values)} values", self.values)
        _strictly_increasing(self.times, lambda i: ("times", i))
        rotation = self.property in ROTATION_PROPERTIES
        for i, value in enumerate(self.values):
            if isinstance(value, dict) and not rotation:
                schema.raise_at(
                    ("values", i),
                    f'a table is a rotation value, for property = "rotation"; {self.property!r}'
                    f" takes a number or an array of numbers, got {describe(value)}",
                    value,
                )


schema.register_section("animation", AnimationSpec, array=True)


# -- targets ------------------------------------------------------------------------------------
def _target(spec: AnimationSpec, ctx: BuildContext, loc: tuple) -> tuple[Any, str]:
    """The animated object and its name in messages."""
    scene = ctx.scene
    if spec.node is not None:
        if spec.node not in ctx.nodes:
            known = ", ".join(ctx.nodes) or "none"
            raise ctx.error((*loc, "node"), f"no node is named {spec.node!r}"
                            f"{suggest(spec.node, ctx.nodes)} (named nodes: {known})")  # fmt: skip
        obj, label = ctx.nodes[spec.node], f'node "{spec.node}"'
        if spec.target is None:
            return obj, label
        if spec.target == "shadow":
            if not isinstance(obj, Light):
                kind = type(obj).__name__
                raise ctx.error((*loc, "target"), f"{label} is a {kind}, not a light; "
                                'target = "shadow" needs a light')  # fmt: skip
            return obj.shadow, f"the shadow of {label}"
        if not isinstance(obj, Mesh):
            kind = type(obj).__name__
            raise ctx.error((*loc, "target"), f"{label} is a {kind}, not a mesh; target = "
                            f"{spec.target!r} needs a mesh")  # fmt: skip
        part = getattr(obj, spec.target, None)
        if part is None:
            raise ctx.error((*loc, "target"), f"{label} has no {spec.target}; give the mesh "
                            f"{spec.target} = {{...}}")  # fmt: skip
        return part, f"the {spec.target} of {label}"
    if spec.material is not None:
        if spec.material not in ctx.materials:
            known = ", ".join(ctx.materials) or "none"
            message = f"no [materials.{spec.material}] table{suggest(spec.material, ctx.materials)}"
            raise ctx.error((*loc, "material"), f"{message} (named materials: {known}); "
                            "a preset named by a mesh is its own copy: animate it with "
                            'node = "MESH" and target = "material"')  # fmt: skip
        obj, label = ctx.materials[spec.material], f"[materials.{spec.material}]"
        if spec.target is None:
            return obj, label
        part = getattr(obj, spec.target, None)
        if part is None:
            raise ctx.error((*loc, "target"), f"{label} has no {spec.target}")
        return part, f"the {spec.target} of {label}"
    if spec.target == "scene":
        return scene, "the scene"
    if spec.target == "camera":
        return scene.camera, "the camera"
    part = getattr(scene, spec.target, None)
    if part is None:
        raise ctx.error((*loc, "target"), f"the scene has no {spec.target}; add "
                        f"{_SECTION_ARTICLE[spec.target]} [{spec.target}] table")  # fmt: skip
    return part, f"the {spec.target}"


_SECTION_ARTICLE = {"fog": "a", "effects": "an"}


def animatable_properties(obj) -> list[str]:
    """Names of the properties of ``obj`` a scene file can animate, sorted: the validated
    properties (with a setter) that hold a number or a vector. Plain attributes, which the
    Python API also animates, are left out: on luciole's classes they are bookkeeping
    (a texture's ``version``), not parameters."""
    names = sorted(n for n in dir(type(obj)) if isinstance(getattr(type(obj), n), property))
    found = []
    for name in names:
        try:
            resolve_property(obj, canonical_property(obj, name))
        except AnimationError:
            continue
        found.append(name)
    return found


# -- building -----------------------------------------------------------------------------------
# "track 'white.translation': key 0 (t=0): " and similar prefixes: the key path says it.
_TRACK_PREFIX = re.compile(r"^track '[^']*': (?:key \d+ \(t=[^)]*\): )?")
_TRACK_COMPONENT = re.compile(r"^track '[^']*?\.(?:geometry_)?(translation|rotation|scale)'")


@contextlib.contextmanager
def _animation_api(ctx: BuildContext, loc: tuple, components: tuple[str, ...] = ()):
    """Turn the animation API's AnimationError into a SceneFileError at ``loc``; when the
    message names a track of one of ``components``, the key path ends with it."""
    try:
        yield
    except AnimationError as exc:
        message = str(exc)
        named = _TRACK_COMPONENT.match(message)
        if named and named[1] in components:
            loc = (*loc, named[1])
        raise ctx.error(loc, _TRACK_PREFIX.sub("", message)) from None


def _already_animated(ctx: BuildContext, loc: tuple, obj, label: str, name: str) -> None:
    if obj.track(name) is not None:
        raise ctx.error(loc, f"{label}'s {name} is already animated by an earlier "
                        "[[animation]] table; give each property one table")  # fmt: skip


def _stored_value(ctx: BuildContext, loc: tuple, kind: str, size: int, value, where: str):
    """``value`` (a number, a tuple or a rotation table) as the track stores it, or an error
    saying what ``where`` (the property) takes."""
    if kind == "rotation" and isinstance(value, dict):
        quaternion, problem = _rotation_value(value)
        if quaternion is None:
            raise ctx.error(loc, problem)
        return np.asarray(quaternion)
    if kind == "scalar":
        ok, expected = isinstance(value, float), "a number"
    elif kind == "rotation":
        ok, expected = isinstance(value, tuple) and len(value) == 4, _ROTATION_FORMS
    else:
        ok, expected = isinstance(value, float) or len(value) == size, f"{size} numbers"
        expected = f"one number or {expected}"
    if not ok:
        got = toml_repr(list(value) if isinstance(value, tuple) else value)
        raise ctx.error(loc, f"expected {expected} for {where}, got {got}")
    return np.asarray(value, dtype=np.float64)


_ROTATION_FORMS = "a rotation: a quaternion [x, y, z, w], {angle, axis} or {euler, order}"


def _unknown_property(spec: AnimationSpec, label: str, valid: list[str]) -> str:
    if spec.property == "duration" and spec.target == "scene":
        return "the scene's loop length is [scene] duration; it cannot itself be animated"
    if spec.property in ("matrix", "geometry_matrix"):
        flag = ", geometry = true" if spec.property == "geometry_matrix" else ""
        return f"a matrix is keyed by transform keys: keys = [{{time = 0, matrix = [...]}}]{flag}"
    return (f"{label} has no animatable property {spec.property!r}"
            f"{suggest(spec.property, valid)} (animatable: {', '.join(valid)})")  # fmt: skip


_KEY_INDEX = re.compile(r"\bkey (\d+) \(t=")


def _add_property_track(spec: AnimationSpec, ctx: BuildContext, loc: tuple, obj, label: str):
    valid = animatable_properties(obj)
    if spec.property not in valid:
        raise ctx.error((*loc, "property"), _unknown_property(spec, label, valid))
    name = canonical_property(obj, spec.property)
    _already_animated(ctx, loc, obj, label, name)
    with _animation_api(ctx, (*loc, "property")):
        Track(obj, spec.property, interpolation=spec.interpolation, loop=spec.loop)
    shape, where = resolve_property(obj, name), f"{label}'s {spec.property}"
    stored = [
        _stored_value(ctx, (*loc, "values", i), shape.kind, shape.size, value, where)
        for i, value in enumerate(spec.values)
    ]
    try:  # all keys at once: one pass, whatever their number
        track = Track(obj, spec.property, spec.times, stored, interpolation=spec.interpolation,
                      loop=spec.loop)  # fmt: skip
    except AnimationError as exc:
        key = _KEY_INDEX.search(str(exc))
        key_loc = (*loc, "times" if "strictly increasing" in str(exc) else "values")
        with _animation_api(ctx, (*key_loc, int(key[1])) if key else loc):
            raise
    obj.add_track(track)
    _record(ctx, obj, {name}, {t: (*loc, "values", i) for i, t in enumerate(spec.times)})


def _add_transform_keys(spec: AnimationSpec, ctx: BuildContext, loc: tuple, obj, label: str):
    if not isinstance(obj, Node):
        raise ctx.error((*loc, "keys"), f"transform keys need a node; {label} has no "
                        "transform (use property, times and values)")  # fmt: skip
    prefix = "geometry_" if spec.geometry else ""
    keyed = {k for key in spec.keys for k in _key_components(key)}
    for component in _TRANSFORM_KEYS:
        if component in keyed:
            _already_animated(ctx, loc, obj, label, prefix + component)
    add = obj.add_geometry_keyframe if spec.geometry else obj.add_keyframe
    add_matrix = obj.add_geometry_keyframe_matrix if spec.geometry else obj.add_keyframe_matrix
    for i, key in enumerate(spec.keys):
        key_loc = (*loc, "keys", i)
        if key.matrix is not None:
            with _animation_api(ctx, (*key_loc, "matrix")):
                add_matrix(key.time, np.array(key.matrix))
        else:
            given = _key_components(key)
            with _animation_api(ctx, key_loc, given):
                add(key.time, **{k: getattr(key, k) for k in given})
    for component in keyed:
        track = obj.track(prefix + component)
        track.interpolation, track.loop = spec.interpolation, spec.loop
    key_locs = {key.time: (*loc, "keys", i) for i, key in enumerate(spec.keys)}
    _record(ctx, obj, {prefix + c for c in keyed}, key_locs)


def _key_components(key: TransformKeySpec) -> tuple[str, ...]:
    """The transform components a key sets (all three for a matrix)."""
    if key.matrix is not None:
        return _TRANSFORM_KEYS
    return tuple(k for k in _TRANSFORM_KEYS if getattr(key, k) is not None)


# -- values checked together --------------------------------------------------------------------
# Properties set through one combined setter (a light's attenuation, a spot light's cone, a
# camera's clip planes) are valid only together, so they are checked after the file's last
# table, with every track in place: at each key time, as the renderer will write them.
_RECORDED: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def _record(ctx: BuildContext, obj, properties: set[str], key_locs: dict[float, tuple]) -> None:
    """Note which table keyed ``properties`` of ``obj`` (its key path at each key time)."""
    _RECORDED.setdefault(ctx, []).append((obj, properties, key_locs))


def _check_grouped_values(ctx: BuildContext) -> None:
    objects: dict[int, tuple[Any, dict[float, tuple]]] = {}
    for obj, properties, key_locs in _RECORDED.pop(ctx, []):
        if properties & grouped_properties(obj):
            locs = objects.setdefault(id(obj), (obj, {}))[1]
            for time, key_loc in key_locs.items():
                locs.setdefault(time, key_loc)
    for obj, locs in objects.values():
        originals = {t.property: np.copy(getattr(obj, t.property)) for t in obj.tracks}
        try:
            for time in sorted({t for track in obj.tracks for t in track.times} & set(locs)):
                with _animation_api(ctx, locs[time]):
                    obj.evaluate_animation(time)
        finally:
            write_values(obj, originals)


@apply_section.register
def _animation(spec: AnimationSpec, ctx: BuildContext, loc: tuple) -> None:
    obj, label = _target(spec, ctx, loc)
    if spec.keys is not None:
        _add_transform_keys(spec, ctx, loc, obj, label)
    else:
        _add_property_track(spec, ctx, loc, obj, label)
    if loc[-1] == len(ctx.raw.get("animation", ())) - 1:  # the file's last table
        _check_grouped_values(ctx)
