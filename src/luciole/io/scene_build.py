"""Building luciole objects from validated scene-file models (see :mod:`luciole.io.scene_file`).

:class:`BuildContext` holds what one file's build shares: named nodes, materials and
geometries (equal geometry references share one :class:`~luciole.geometry.Geometry`, so one
GPU upload). The builders are ``functools.singledispatch`` functions keyed by model class, so
another module adds a node kind, a material kind or a top-level section with
``build_node.register``, ``build_material.register`` or ``apply_section.register``.

Values the luciole API rejects (its :class:`~luciole.errors.ValidationError`) and unreadable
mesh files (:class:`~luciole.errors.ResourceError`) become :class:`~luciole.errors.SceneFileError`
naming the file and the key.
"""

from __future__ import annotations

import contextlib
import functools
import re
import warnings
from pathlib import Path
from typing import Any

import numpy as np

import luciole.geometry as geometry_module
from luciole import materials
from luciole.errors import LucioleWarning, ResourceError, SceneFileError, ValidationError
from luciole.io import scene_schema as schema
from luciole.io.scene_values import suggest
from luciole.scene import Camera, Mesh, Node, OrthographicCamera, PerspectiveCamera, Scene
from luciole.scene.lights import DirectionalLight, PointLight, SpotLight
from luciole.scene.shadow import Shadow

_MAX_LISTED_ERRORS = 20


# -- errors -------------------------------------------------------------------------------------
def key_path(loc: tuple) -> str:
    """``("node", 2, "inner_angle")`` -> ``"node[2].inner_angle"``."""
    text = ""
    for part in loc:
        if isinstance(part, int):
            text += f"[{part}]"
        else:
            part = part if re.fullmatch(r"[A-Za-z0-9_-]+", part) else f'"{part}"'
            text += f".{part}" if text else part
    return text or "(top level)"


def _node_label(raw: Any, loc: tuple) -> str:
    """`` (node "head")`` when the innermost node on ``loc`` has a name in the raw TOML data."""
    node, value, in_nodes = None, raw, False
    for part in loc:
        try:
            value = value[part]
        except (KeyError, IndexError, TypeError):
            break
        if isinstance(part, str):
            in_nodes = part in ("node", "children")
        elif in_nodes:
            node = value
    name = node.get("name") if isinstance(node, dict) else None
    return f' (node "{name}")' if isinstance(name, str) else ""


def scene_file_error(name: str, raw: Any, errors: list[tuple[tuple, str]]) -> SceneFileError:
    """One SceneFileError for ``errors`` (``(loc, message)`` pairs) found in file ``name``.

    The error has ``file`` (the name) and ``errors`` (``(key path, message)`` pairs).
    """
    lines = [f"{key_path(loc)}{_node_label(raw, loc)}: {message}" for loc, message in errors]
    if len(lines) == 1:
        text = f"{name}: {lines[0]}"
    else:
        shown = lines[:_MAX_LISTED_ERRORS]
        more = len(lines) - len(shown)
        text = f"{name}: {len(lines)} errors:\n  " + "\n  ".join(shown)
        text += f"\n  ... and {more} more" if more else ""
    error = SceneFileError(text)
    error.file = name
    error.errors = [(key_path(loc), message) for loc, message in errors]
    return error


# "SpotLight.inner_angle: expected ..." or "width: expected ...": the attribute it names.
_API_KEY = re.compile(r"^(?:[A-Za-z_]\w*\.)?([A-Za-z_]\w*)[^:\n]*?:\s+(.*)$", re.DOTALL)


# The API's name of a value -> the scene-file key that sets it, where they differ.
_FILE_KEYS = {"translation": "position"}


def _locate(loc: tuple, message: str, keys) -> tuple[tuple, str]:
    """``(loc, message)`` with the key the API's message names appended to ``loc``."""
    match = _API_KEY.match(message)
    if keys and match:
        key = match[1] if match[1] in keys else _FILE_KEYS.get(match[1])
        if key in keys:
            return (*loc, key), match[2]
    if keys:  # a rule on several keys: point at the first the file sets
        named = [k for k in re.findall(r"[a-z_]+", message) if k in keys and k != "type"]
        return ((*loc, named[0]) if named else loc), message
    return loc, message


# -- building -----------------------------------------------------------------------------------
class BuildContext:
    """State shared while building one file: named nodes, materials and geometries."""

    def __init__(self, name: str, base_dir: Path, raw: dict):
        self.name, self.base_dir, self.raw = name, base_dir, raw
        self.scene: Scene | None = None
        self.nodes: dict[str, Node] = {}
        self.materials: dict[str, materials.Material] = {}
        self.geometries: dict[str, geometry_module.Geometry] = {}
        self._geometry_cache: dict[Any, geometry_module.Geometry] = {}
        # id(object) -> (object, key path) of what the file built, for errors found later
        self.origins: dict[int, tuple[Any, tuple]] = {}

    def record(self, obj, loc: tuple):
        """Remember that ``obj`` comes from the key at ``loc``; returns ``obj``."""
        self.origins[id(obj)] = (obj, loc)
        return obj

    def error(self, loc: tuple, message: str) -> SceneFileError:
        """A SceneFileError for the key at ``loc``."""
        return scene_file_error(self.name, self.raw, [(loc, message)])

    @contextlib.contextmanager
    def api(self, loc: tuple, keys=None):
        """Turn the API's ValidationError/ResourceError into a SceneFileError at ``loc``.

        When the API's message names one of ``keys`` (``"SpotLight.outer_angle: ..."``), the
        key is appended to ``loc``.
        """
        try:
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always", LucioleWarning)
                yield
        except (ValidationError, ResourceError) as exc:
            raise self.error(*_locate(loc, str(exc), keys)) from None
        for warning in caught:  # again, naming the file and the key
            message = str(warning.message)
            if issubclass(warning.category, LucioleWarning):
                where, message = _locate(loc, message, keys)
                message = f"{self.name}: {key_path(where)}: {message}"
            warnings.warn(message, warning.category, stacklevel=3)

    def build(self, spec) -> Scene:
        """The scene of a validated file, with ``scene.camera`` set."""
        scene_spec = spec.scene or schema.SceneSpec()
        values = given_keys(scene_spec, *type(scene_spec).model_fields)
        values = {k: build_value(v, self, ("scene", k)) for k, v in values.items()}
        with self.api(("scene",), scene_spec.model_fields_set):
            self.scene = Scene(**values)
        for name, material_spec in (spec.materials or {}).items():
            material = build_material(material_spec, self, ("materials", name))
            material.name = name
            self.materials[name] = material
        for name, geometry_spec in (spec.geometries or {}).items():
            self.geometries[name] = self.geometry(geometry_spec, ("geometries", name))
        roots = [(s, self.tree(s, ("node", i)), ("node", i)) for i, s in enumerate(spec.node)]
        for node_spec, node, loc in roots:
            parent = self.scene if node_spec.parent is None else self.named(node_spec.parent, loc)
            if node in _ancestors(parent):
                message = f"{node_spec.parent!r} is this node or one of its descendants (a cycle)"
                raise self.error((*loc, "parent"), message)
            parent.add(node)
        self.scene.camera = self.camera(spec.camera)
        for section in schema.SECTIONS.values():
            value = getattr(spec, section.key)
            if section.key in _CORE_SECTIONS or value is None:
                continue
            items = enumerate(value) if section.array else [(None, value)]
            for i, item in items:
                apply_section(item, self, (section.key,) if i is None else (section.key, i))
        return self.scene

    def tree(self, spec, loc: tuple) -> Node:
        """Build a node and its nested children (any depth: an explicit stack, no recursion);
        record their names."""
        root = None
        stack = [(spec, loc, None)]
        while stack:
            spec, loc, parent = stack.pop()
            node = build_node(spec, self, loc)
            if spec.name is not None:
                if spec.name in self.nodes:
                    raise self.error((*loc, "name"), f"duplicate node name {spec.name!r}")
                self.nodes[spec.name] = node
            if parent is None:
                root = node
            else:
                parent.add(node)
            children = []
            for i, child_spec in enumerate(spec.children):
                child_loc = (*loc, "children", i)
                if child_spec.parent is not None:
                    raise self.error((*child_loc, "parent"), "'parent' is for top-level "
                                     "[[node]] tables; this node is already nested in its "
                                     "parent")  # fmt: skip
                children.append((child_spec, child_loc, node))
            stack.extend(reversed(children))
        return root

    def named(self, name: str, loc: tuple) -> Node:
        if name not in self.nodes:
            hint = suggest(name, self.nodes)
            raise self.error((*loc, "parent"), f"no node is named {name!r}{hint}")
        return self.nodes[name]

    def material(self, ref, loc: tuple) -> materials.Material:
        if ref is None:
            return materials.PhongMaterial()
        if not isinstance(ref, str):
            return build_material(ref, self, loc)
        if ref in self.materials:
            return self.materials[ref]
        if ref.lower() in materials.MATERIAL_TABLE:
            return materials.preset(ref)
        known = list(self.materials) + sorted(materials.MATERIAL_TABLE)
        raise self.error(loc, f"no [materials.{ref}] table and no preset called {ref!r}"
                         f"{suggest(ref, known)} (known: {', '.join(known)})")  # fmt: skip

    def geometry(self, ref, loc: tuple) -> geometry_module.Geometry:
        """The geometry a mesh names; equal references share one Geometry (one GPU upload)."""
        if isinstance(ref, str):
            if ref not in self.geometries:
                hint = suggest(ref, self.geometries)
                if not hint and ref in schema.PRIMITIVES:
                    hint = f'; for the primitive write {{primitive = "{ref}"}}'
                raise self.error(loc, f"no [geometries.{ref}] table{hint}")
            return self.geometries[ref]
        if isinstance(ref, schema.FileGeometrySpec):
            file = (self.base_dir / ref.file).resolve()
            key: Any = ("file", file)
            if key not in self._geometry_cache:
                with self.api((*loc, "file")):
                    self._geometry_cache[key] = geometry_module.load(file)
            return self._geometry_cache[key]
        params = ref.model_dump(exclude_unset=True, exclude={"primitive"})
        key = (ref.primitive, tuple(sorted(params.items())))
        if key not in self._geometry_cache:
            with self.api(loc, params):
                self._geometry_cache[key] = getattr(geometry_module, ref.primitive)(**params)
        return self._geometry_cache[key]

    def camera(self, spec) -> Camera:
        if spec is not None and spec.node is not None:
            node = self.nodes.get(spec.node)
            if not isinstance(node, Camera):
                cameras = [n for n, v in self.nodes.items() if isinstance(v, Camera)]
                kind = _KIND_NAMES.get(type(node), type(node).__name__)
                found = "no node" if node is None else f"a {kind} node"
                message = f"expected the name of a camera node, {spec.node!r} is {found}"
                message += suggest(spec.node, cameras) or f" (camera nodes: {cameras or 'none'})"
                raise self.error(("camera", "node"), message)
            return node
        if spec is not None:
            return _camera(spec, spec.type, {}, self, ("camera",))
        cameras = self.scene.cameras()
        return cameras[0] if cameras else PerspectiveCamera()


_KIND_NAMES = {Node: "group", Mesh: "mesh", DirectionalLight: "directional light",
               PointLight: "point light", SpotLight: "spot light"}  # fmt: skip


def _ancestors(node: Node):
    while node is not None:
        yield node
        node = node.parent


_CORE_SECTIONS = ("scene", "render", "camera", "materials", "geometries", "node")


def given_keys(spec, *keys: str) -> dict[str, Any]:
    """The ``keys`` the file sets (the API's defaults apply to the rest)."""
    return {k: getattr(spec, k) for k in keys if getattr(spec, k) is not None}


def _node_kwargs(spec) -> dict[str, Any]:
    kwargs = given_keys(spec, "name", "translation", "rotation", "scale", "matrix")
    if spec.matrix is not None:
        kwargs["matrix"] = np.array(spec.matrix)
    return kwargs | {"visible": spec.visible}


@functools.singledispatch
def build_node(spec, ctx: BuildContext, loc: tuple) -> Node:
    """Build the luciole node of a node spec (children are added by the caller)."""
    raise TypeError(f"no builder registered for {type(spec).__name__}")


@build_node.register
def _group(spec: schema.GroupNodeSpec, ctx: BuildContext, loc: tuple) -> Node:
    with ctx.api(loc, spec.model_fields_set):
        return Node(**_node_kwargs(spec))


@build_node.register
def _mesh(spec: schema.MeshNodeSpec, ctx: BuildContext, loc: tuple) -> Node:
    geometry = ctx.geometry(spec.geometry, (*loc, "geometry"))
    material = ctx.material(spec.material, (*loc, "material"))
    with ctx.api(loc, spec.model_fields_set):
        mesh = Mesh(geometry, material, object_id=spec.object_id, **_node_kwargs(spec))
    mesh.cast_shadow = spec.cast_shadow
    mesh.receive_shadow = spec.receive_shadow
    for key in ("geometry_translation", "geometry_rotation", "geometry_scale", "geometry_matrix"):
        value = getattr(spec, key)
        if value is not None:
            with ctx.api((*loc, key)):
                setattr(mesh, key, np.array(value))
    return mesh


def _light(cls, spec, ctx: BuildContext, loc: tuple, *keys: str):
    kwargs = _node_kwargs(spec) | given_keys(spec, "ambient", "diffuse", "specular", *keys)
    with ctx.api(loc, spec.model_fields_set):
        light = cls(**kwargs)
    light.enabled = spec.enabled
    light.cast_shadow = spec.cast_shadow
    if spec.shadow is not None:
        shadow = spec.shadow
        with ctx.api((*loc, "shadow"), shadow.model_fields_set):
            light.shadow = Shadow(**given_keys(shadow, *type(shadow).model_fields))
    return light


@build_node.register
def _directional(spec: schema.DirectionalNodeSpec, ctx: BuildContext, loc: tuple) -> Node:
    return _light(DirectionalLight, spec, ctx, loc, "direction")


@build_node.register
def _point(spec: schema.PointNodeSpec, ctx: BuildContext, loc: tuple) -> Node:
    keys = ("position", "constant", "linear", "quadratic", "range")
    return _light(PointLight, spec, ctx, loc, *keys)


@build_node.register
def _spot(spec: schema.SpotNodeSpec, ctx: BuildContext, loc: tuple) -> Node:
    keys = ("position", "direction", "constant", "linear", "quadratic", "range")
    return _light(SpotLight, spec, ctx, loc, *keys, "inner_angle", "outer_angle")


def _camera(spec, projection: str, node_kwargs: dict, ctx: BuildContext, loc: tuple) -> Camera:
    cls = PerspectiveCamera if projection == "perspective" else OrthographicCamera
    kwargs = node_kwargs | given_keys(
        spec, "position", "target", "up", "near", "far", "aspect", "exposure"
    )
    kwargs |= given_keys(spec, "fov" if cls is PerspectiveCamera else "height")
    if spec.target is None and {"rotation", "matrix"} & spec.model_fields_set:
        kwargs["target"] = None  # the node's rotation orients the camera
    with ctx.api(loc, spec.model_fields_set):
        return cls(**kwargs)


@build_node.register
def _camera_node(spec: schema.CameraNodeSpec, ctx: BuildContext, loc: tuple) -> Node:
    return _camera(spec, spec.projection, _node_kwargs(spec), ctx, loc)


@functools.singledispatch
def build_material(spec, ctx: BuildContext, loc: tuple) -> materials.Material:
    """Build the material of a material spec."""
    raise TypeError(f"no builder registered for {type(spec).__name__}")


@build_material.register
def _phong(spec: schema.PhongMaterialSpec, ctx: BuildContext, loc: tuple) -> materials.Material:
    values = given_keys(spec, "ambient", "diffuse", "specular", "shininess", "side")
    if spec.preset is None:  # one construction, not a default material and its copy
        with ctx.api(loc, spec.model_fields_set):
            return materials.PhongMaterial(**values)
    if spec.preset.lower() not in materials.MATERIAL_TABLE:
        known = sorted(materials.MATERIAL_TABLE)
        hint = suggest(spec.preset.lower(), known)
        message = f"unknown preset {spec.preset!r}{hint} (known: {', '.join(known)})"
        raise ctx.error((*loc, "preset"), message)
    base = materials.preset(spec.preset)
    with ctx.api(loc, spec.model_fields_set):
        return base.copy(**values)


@functools.singledispatch
def build_value(spec, ctx: BuildContext, loc: tuple):
    """The API value of a validated key: the value itself, or for a table model (a cube
    texture...) the object an extension builds (``build_value.register``)."""
    return spec


@functools.singledispatch
def apply_section(spec, ctx: BuildContext, loc: tuple) -> None:
    """Apply a registered top-level section (``[[animation]]``, ``[effects]``...) to
    ``ctx.scene``; called once per table, after the scene graph and camera are built."""
    raise TypeError(f"no builder registered for section {type(spec).__name__}")
