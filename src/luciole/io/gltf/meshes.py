"""glTF mesh primitives as luciole geometries (positions, normals, uvs, tangents, indices)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from luciole.errors import ValidationError
from luciole.geometry.geometry import Geometry, vertex_normals
from luciole.io.gltf.accessors import read_accessor
from luciole.io.gltf.document import Document

TRIANGLES, TRIANGLE_STRIP, TRIANGLE_FAN = 4, 5, 6
_MODE_NAMES = {0: "POINTS", 1: "LINES", 2: "LINE_LOOP", 3: "LINE_STRIP"}


@dataclass
class Primitive:
    """One drawable part of a glTF mesh: its geometry (with the file's TANGENT, when it has
    one, as :attr:`Geometry.tangents`) and the index of its material."""

    geometry: Geometry
    material: int | None


def read_mesh(doc: Document, index: int, where: str) -> list[Primitive]:
    """The triangle primitives of ``meshes[index]`` (points and lines are skipped, with a
    :class:`~luciole.io.gltf.document.GltfWarning`)."""
    mesh = doc.item("meshes", index, where)
    label = mesh.name or f"mesh{index}"
    primitives = mesh.primitives or []
    if not primitives:
        raise doc.error(f"meshes[{index}]", "a mesh needs at least one primitive")
    parts = []
    for number, primitive in enumerate(primitives):
        name = label if len(primitives) == 1 else f"{label}.{number}"
        part = _read_primitive(doc, primitive, f"meshes[{index}].primitives[{number}]", name)
        if part is not None:
            parts.append(part)
    return parts


def _read_primitive(doc: Document, primitive, where: str, name: str) -> Primitive | None:
    mode = TRIANGLES if primitive.mode is None else primitive.mode
    if mode in _MODE_NAMES:
        doc.warn(where, f"{_MODE_NAMES[mode]} primitives are not drawn (luciole draws triangles)")
        return None
    if mode not in (TRIANGLES, TRIANGLE_STRIP, TRIANGLE_FAN):
        raise doc.error(f"{where}.mode", f"unknown primitive mode {mode!r}")
    attributes = primitive.attributes
    _warn_unsupported(doc, primitive, attributes, where)
    at = f"{where}.attributes"
    if getattr(attributes, "POSITION", None) is None:
        raise doc.error(at, "a primitive needs a POSITION attribute")
    positions = read_accessor(doc, attributes.POSITION, f"{at}.POSITION", types=("VEC3",))
    count = len(positions)
    triangles = _triangles(doc, primitive, mode, count, where)
    if len(triangles) == 0:
        return None
    normals = _optional(doc, attributes, "NORMAL", ("VEC3",), count, at)
    uvs = _optional(doc, attributes, "TEXCOORD_0", ("VEC2",), count, at)
    uvs1 = _optional(doc, attributes, "TEXCOORD_1", ("VEC2",), count, at)
    tangents = _optional(doc, attributes, "TANGENT", ("VEC4",), count, at)
    colors = _colors(doc, attributes, count, at)
    joints, weights = _skin_attributes(doc, attributes, count, at)
    morph_positions, morph_normals = _targets(doc, primitive, count, where)
    if uvs is not None:
        uvs = np.column_stack([uvs[:, 0], 1.0 - uvs[:, 1]])  # glTF's v runs down the image
    if uvs1 is not None:
        uvs1 = np.column_stack([uvs1[:, 0], 1.0 - uvs1[:, 1]])
    if normals is None:  # the specification asks for flat normals
        corners = triangles.reshape(-1)
        positions, triangles = positions[corners], np.arange(len(corners)).reshape(-1, 3)
        uvs = None if uvs is None else uvs[corners]
        uvs1 = None if uvs1 is None else uvs1[corners]
        tangents = None if tangents is None else tangents[corners]
        colors = None if colors is None else colors[corners]
        joints = None if joints is None else joints[corners]
        weights = None if weights is None else weights[corners]
        if morph_positions is not None:
            morph_positions = morph_positions[:, corners]
            morph_normals = None  # flat normals: the targets' normal deltas do not apply
        normals = np.repeat(_face_normals(positions, triangles), 3, axis=0)
    else:
        normals = _unit_normals(positions, triangles, normals)
    try:
        geometry = Geometry(positions, normals, uvs, triangles, name=name, tangents=tangents,
                            colors=colors, joints=joints, weights=weights,
                            morph_positions=morph_positions,
                            morph_normals=morph_normals, uvs1=uvs1)  # fmt: skip
    except ValidationError as exc:
        raise doc.error(where, f"invalid mesh data ({exc})") from None
    return Primitive(geometry, primitive.material)


def _optional(doc, attributes, name, types, count, at) -> np.ndarray | None:
    index = getattr(attributes, name, None)
    if index is None:
        return None
    values = read_accessor(doc, index, f"{at}.{name}", types=types)
    if len(values) != count:
        raise doc.error(f"{at}.{name}", f"{len(values)} values for {count} vertices")
    return values


def _colors(doc, attributes, count, at) -> np.ndarray | None:
    """``COLOR_0`` as linear RGBA (float, or normalized unsigned bytes or shorts)."""
    index = getattr(attributes, "COLOR_0", None)
    if index is None:
        return None
    here = f"{at}.COLOR_0"
    accessor = doc.item("accessors", index, here)
    if accessor.componentType != 5126 and not accessor.normalized:
        raise doc.error(
            here, "vertex colours must be floats or normalized unsigned bytes or shorts"
        )
    values = _optional(doc, attributes, "COLOR_0", ("VEC3", "VEC4"), count, at)
    if values.size and float(values.min()) < 0.0:
        raise doc.error(here, f"colour components must be >= 0, found {float(values.min())!r}")
    return values


def _skin_attributes(doc, attributes, count, at):
    """``JOINTS_0`` (unsigned bytes or shorts) and ``WEIGHTS_0`` (floats or normalized
    unsigned integers), or ``(None, None)``."""
    joints_index = getattr(attributes, "JOINTS_0", None)
    weights_index = getattr(attributes, "WEIGHTS_0", None)
    if joints_index is None and weights_index is None:
        return None, None
    if joints_index is None or weights_index is None:
        missing = "JOINTS_0" if joints_index is None else "WEIGHTS_0"
        raise doc.error(at, f"JOINTS_0 and WEIGHTS_0 come together; {missing} is missing")
    joints = _optional(doc, attributes, "JOINTS_0", ("VEC4",), count, at)
    if joints.dtype.kind == "f":
        raise doc.error(f"{at}.JOINTS_0", "joint indices must be unsigned bytes or shorts")
    weights = _optional(doc, attributes, "WEIGHTS_0", ("VEC4",), count, at)
    if weights.size and float(weights.min()) < 0.0:
        raise doc.error(f"{at}.WEIGHTS_0", "weights must be >= 0")
    return joints, weights


def _targets(doc, primitive, count, where):
    """Morph targets: (K, N, 3) position deltas and normal deltas (None when absent)."""
    targets = primitive.targets or []
    if not targets:
        return None, None
    positions, normals = [], []
    for number, target in enumerate(targets):
        here = f"{where}.targets[{number}]"
        if not hasattr(target, "keys"):
            raise doc.error(here, "a morph target is an object of attribute accessors")
        for name, rows in (("POSITION", positions), ("NORMAL", normals)):
            index = getattr(target, name)
            if index is None:
                rows.append(np.zeros((count, 3)))
                continue
            values = read_accessor(doc, index, f"{here}.{name}", types=("VEC3",))
            if len(values) != count:
                raise doc.error(f"{here}.{name}", f"{len(values)} values for {count} vertices")
            rows.append(values)
    if any(t.TANGENT is not None for t in targets):
        doc.warn(where, "morph targets' TANGENT deltas are ignored: normal maps of the morphed "
                 "mesh use its stored tangents")  # fmt: skip
    has_normals = any(t.NORMAL is not None for t in targets)
    return np.stack(positions), (np.stack(normals) if has_normals else None)


def _triangles(doc, primitive, mode, count, where) -> np.ndarray:
    if primitive.indices is None:
        indices = np.arange(count, dtype=np.int64)
    else:
        values = read_accessor(doc, primitive.indices, f"{where}.indices", types=("SCALAR",))
        if values.dtype.kind == "f":
            raise doc.error(f"{where}.indices", "indices must be unsigned integers, not floats")
        indices = values[:, 0]
        if len(indices) and (indices.min() < 0 or indices.max() >= count):
            bad = int(indices.max() if indices.max() >= count else indices.min())
            raise doc.error(
                f"{where}.indices",
                f"vertex index {bad} is out of range: the primitive has {count} vertices",
            )
    if mode == TRIANGLES:
        usable = len(indices) - len(indices) % 3
        return indices[:usable].reshape(-1, 3)
    if len(indices) < 3:
        return np.zeros((0, 3), np.int64)
    k = np.arange(len(indices) - 2)
    if mode == TRIANGLE_STRIP:  # glTF: {v_k, v_k+(1+k%2), v_k+(2-k%2)}, all counter-clockwise
        odd = k % 2
        return np.column_stack([indices[k], indices[k + 1 + odd], indices[k + 2 - odd]])
    # a fan: {v_k+1, v_k+2, v_0}, here rotated to start at v_0 (the same triangle)
    return np.column_stack([np.full(len(k), indices[0]), indices[k + 1], indices[k + 2]])


def _face_normals(positions, triangles) -> np.ndarray:
    a, b, c = (positions[triangles[:, i]] for i in range(3))
    normal = np.cross(b - a, c - a)
    length = np.linalg.norm(normal, axis=1, keepdims=True)
    return np.where(length > 0, normal / np.where(length > 0, length, 1.0), (0.0, 0.0, 1.0))


def _unit_normals(positions, triangles, normals) -> np.ndarray:
    length = np.linalg.norm(normals, axis=1, keepdims=True)
    usable = np.isfinite(length) & (length > 1e-12)
    if usable.all():
        return normals / length
    computed = vertex_normals(positions, triangles)
    return np.where(usable, normals / np.where(usable, length, 1.0), computed)


def _warn_unsupported(doc, primitive, attributes, where) -> None:
    names = set(attributes.keys()) if attributes is not None else set()
    present = {n for n in names if getattr(attributes, n) is not None}
    if any(n.startswith("COLOR_") and n != "COLOR_0" for n in present):
        doc.warn(where, "vertex colour sets past COLOR_0 are ignored")
    if any(n.startswith(("JOINTS_", "WEIGHTS_")) and n[-2:] != "_0" for n in present):
        doc.warn(where, "joint sets past JOINTS_0/WEIGHTS_0 are ignored (4 joints per vertex)")
