"""Property overrides of a render job: ``{"node[lamp].diffuse": (1, 0.5, 0)}``.

A path names one property of one object of the scene being rendered::

    path  = root ("." name)+
    root  = "node[" NODE "]"     the node called NODE (mesh, light, camera or group) anywhere
                                 in the scene tree; exactly one node may have that name
          | "camera"             the camera the job renders with
          | "scene"              the scene itself (background, duration, fog, effects)
    name  = a Python identifier  an attribute; every name but the last must hold an object
                                 (a mesh's ``material``, the scene's ``fog``, a material's
                                 ``texture``...), the last is the property set

Examples: ``node[lamp].diffuse``, ``node[lamp].position`` (a light's or camera's
``position`` is its node ``translation``, as in ``[[animation]]`` tables),
``node[head].material.shininess``, ``node[floor].visible``, ``camera.fov``,
``scene.background``, ``scene.fog.density``.

The value goes through the property's own setter, so it is validated exactly as the Python
API validates it (a colour of three numbers or one, a direction that is not zero...); the
properties that are checked together (a spot light's ``inner_angle``/``outer_angle``, the
attenuation, a camera's ``near``/``far``) are set together when a job overrides several
of them. Overrides are applied after the job's animation time is evaluated, so they win over
keyframe tracks, and they are undone after the frame: the next job on the same worker sees
the scene as loaded. A material shared by several meshes is one object: overriding it
through one mesh changes all of them, as it would in the Python API.

Every problem raises :class:`~luciole.errors.ValidationError` naming the path: a malformed
path when the job is made, an unknown node or property or a rejected value when it renders.
"""

from __future__ import annotations

import contextlib
import re
from collections.abc import Iterator, Mapping
from dataclasses import dataclass

import numpy as np

from luciole.animation.properties import canonical_property, write_values
from luciole.errors import LucioleError, ValidationError
from luciole.io.scene_values import suggest

ROOTS = ("node[NAME]", "camera", "scene")
_ROOT = re.compile(r"node\[(?P<node>[^\]]+)\]|(?P<word>camera|scene)")
_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_]*")


@dataclass(frozen=True)
class OverridePath:
    """A parsed override path: the root (``"node"``, ``"camera"`` or ``"scene"``), the node
    name for ``node[...]``, and the attribute names after it."""

    text: str
    root: str
    node: str | None
    names: tuple[str, ...]


def parse_path(text) -> OverridePath:
    """Parse an override path (the syntax is in the module docstring).

    Raises
    ------
    ValidationError
        Naming the path and what is wrong with it.
    """
    if not isinstance(text, str):
        raise ValidationError(
            f"overrides: a key must be a property path such as 'node[lamp].diffuse', got "
            f"{text!r} ({type(text).__name__})"
        )
    match = _ROOT.match(text)
    if match is None:
        raise ValidationError(
            f"overrides[{text!r}]: a path starts with {', '.join(ROOTS)}, e.g. "
            "'node[lamp].diffuse', 'camera.fov' or 'scene.background'"
        )
    rest = text[match.end() :]
    if not rest.startswith(".") or rest == ".":
        raise ValidationError(
            f"overrides[{text!r}]: expected '.PROPERTY' after {text[: match.end()]!r}, e.g. "
            f"{text[: match.end()]}.diffuse"
        )
    names = tuple(rest[1:].split("."))
    for name in names:
        if not _NAME.fullmatch(name):
            raise ValidationError(
                f"overrides[{text!r}]: {name!r} is not a property name (letters, digits and "
                "underscores, not starting with an underscore or a digit)"
            )
    root = "node" if match["node"] is not None else match["word"]
    return OverridePath(text, root, match["node"], names)


def check_overrides(overrides) -> dict:
    """``overrides`` as a plain dict, every key parsed (:func:`parse_path`)."""
    if overrides is None:
        return {}
    if not isinstance(overrides, Mapping):
        raise ValidationError(
            f"overrides: expected a dict of property paths to values, got "
            f"{type(overrides).__name__}"
        )
    for key in overrides:
        parse_path(key)
    return dict(overrides)


def nodes_by_name(scene) -> dict[str, list]:
    """Every named node of ``scene`` (the scene included), by name."""
    index: dict[str, list] = {}
    for node in scene.traverse():
        if isinstance(node.name, str) and node.name:
            index.setdefault(node.name, []).append(node)
    return index


def resolve(path: OverridePath, scene, camera, index: dict[str, list] | None = None):
    """The object that holds the property of ``path`` and the property's name.

    ``index`` is :func:`nodes_by_name` of ``scene`` (computed here when not given).
    """
    where = f"overrides[{path.text!r}]"
    if path.root == "scene":
        target, label = scene, "the scene"
    elif path.root == "camera":
        if camera is None:
            raise ValidationError(f"{where}: the job renders with no camera")
        target, label = camera, "the camera"
    else:
        index = nodes_by_name(scene) if index is None else index
        found = index.get(path.node, [])
        if not found:
            known = ", ".join(sorted(index)) or "none"
            raise ValidationError(
                f"{where}: no node is named {path.node!r}{suggest(path.node, index)} "
                f"(named nodes: {known})"
            )
        if len(found) > 1:
            raise ValidationError(
                f"{where}: {len(found)} nodes are named {path.node!r}; give them unique names"
            )
        target, label = found[0], f"node {path.node!r}"
    for name in path.names[:-1]:
        value = _attribute(target, name, label, where)
        if value is None or isinstance(value, (bool, int, float, str, np.ndarray, tuple)):
            raise ValidationError(
                f"{where}: {label}.{name} is {value!r}, not an object with properties"
            )
        target, label = value, f"{label}.{name}"
    name = canonical_property(target, path.names[-1])
    _check_settable(target, name, f"{label}.{path.names[-1]}", where)
    return target, name


def _attribute(target, name: str, label: str, where: str):
    if not hasattr(target, name) or callable(getattr(type(target), name, None)):
        raise ValidationError(f"{where}: {label} ({type(target).__name__}) has no {name!r}")
    return getattr(target, name)


def _check_settable(target, name: str, label: str, where: str) -> None:
    attribute = getattr(type(target), name, None)
    if isinstance(attribute, property):
        if attribute.fset is None:
            raise ValidationError(f"{where}: {label} is read-only")
        return
    if callable(attribute) or (attribute is None and name not in vars(target)):
        names = sorted(
            n for n in dir(type(target))
            if not n.startswith("_") and isinstance(getattr(type(target), n), property)
            and getattr(type(target), n).fset is not None
        )  # fmt: skip
        raise ValidationError(
            f"{where}: {label}: {type(target).__name__} has no property "
            f"{name!r}{suggest(name, names)}"
        )


@contextlib.contextmanager
def applied(overrides: dict, scene, camera, index: dict[str, list] | None = None) -> Iterator:
    """Set ``overrides`` on ``scene`` (and ``camera``) for the ``with`` block, then put the
    previous values back, whatever happens in the block.

    Raises
    ------
    ValidationError
        Naming the path, for an unknown node or property or a value its setter rejects (the
        properties set before it are put back).
    """
    if not overrides:
        yield
        return
    index = nodes_by_name(scene) if index is None and any(
        k.startswith("node[") for k in overrides
    ) else index  # fmt: skip
    groups: dict[int, tuple[object, dict, dict]] = {}  # id(target) -> (target, values, paths)
    for text, value in overrides.items():
        target, name = resolve(parse_path(text), scene, camera, index)
        _, values, paths = groups.setdefault(id(target), (target, {}, {}))
        values[name], paths[name] = value, text
    done: list[tuple[object, dict]] = []
    try:
        for target, values, paths in groups.values():
            previous = {name: _copy(getattr(target, name)) for name in values}
            try:
                write_values(target, values)
            except (LucioleError, TypeError, ValueError) as exc:
                with contextlib.suppress(LucioleError, TypeError, ValueError):
                    write_values(target, previous)
                keys = ", ".join(repr(p) for p in paths.values())
                raise ValidationError(f"overrides[{keys}]: {exc}") from None
            done.append((target, previous))
        yield
    finally:
        for target, previous in reversed(done):
            write_values(target, previous)


def _copy(value):
    return value.copy() if isinstance(value, np.ndarray) else value
