"""Mesh files (OBJ, glTF/GLB, PLY, STL) read through trimesh into :class:`Geometry`.

trimesh is imported on first use, so ``import luciole`` stays light. Every failure, trimesh's
own exceptions included, surfaces as :class:`~luciole.errors.ResourceError` naming the file.
"""

from __future__ import annotations

import io
import json
import os
import re
import struct
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from luciole.errors import ResourceError, ValidationError
from luciole.geometry.geometry import Geometry, welded_vertex_normals

__all__ = ["SUPPORTED_FORMATS", "load", "load_all"]

#: File extensions :func:`load` understands, mapped to trimesh's file type.
SUPPORTED_FORMATS = {".obj": "obj", ".gltf": "gltf", ".glb": "glb", ".ply": "ply", ".stl": "stl"}


@dataclass
class _Shape:
    """One triangle mesh of a file, already in the file's scene (world) space."""

    name: str
    positions: np.ndarray  # (N, 3) float64
    normals: np.ndarray  # (N, 3) float64, unit
    uvs: np.ndarray | None  # (N, 2) or None when the file has none
    indices: np.ndarray  # (M, 3) int64, counter-clockwise
    colors: np.ndarray | None = None  # (N, 4) RGBA in [0, 1], or None when the file has none


def load(path: str | os.PathLike) -> Geometry:
    """Read a mesh file and merge all its shapes into one :class:`Geometry`.

    Parameters
    ----------
    path : str or path-like
        An ``.obj``, ``.gltf``, ``.glb``, ``.ply`` or ``.stl`` file (extension case-insensitive).

    Returns
    -------
    Geometry
        Every triangle of every shape (OBJ objects, glTF nodes), with each shape's indices offset
        by the vertices before it. glTF node transforms are applied (positions by the node's
        world matrix, normals by its inverse transpose; a mirroring matrix also flips the
        winding so front faces stay counter-clockwise). Normals come from the file when it has
        them, otherwise they are smooth (area-weighted over vertices at the same position).
        Texture coordinates come from the file (``v = 0`` at the bottom), else they are 0.
        Vertex colours (a PLY file's, an OBJ file's ``v x y z r g b``, glTF's ``COLOR_0``,
        as trimesh reads them: 8 bits a channel) become :attr:`Geometry.colors`, the 8-bit
        values divided by 255 and used as stored (like a texture's default ``"linear"``
        colorspace); shapes without colours are white where others have them.
        The geometry is named after the file's stem.

    Raises
    ------
    ResourceError
        If the file is missing, has an unsupported extension, cannot be parsed, or holds no
        triangles; the message names the path and the reason.

    Notes
    -----
    trimesh drops ``TEXCOORD_0`` of glTF primitives that have no material, so such files load
    with zero uvs. Points and lines in a file are ignored.
    """
    path, shapes = _read(path)
    offset, indices = 0, []
    for shape in shapes:
        indices.append(shape.indices + offset)
        offset += len(shape.positions)
    has_uvs = any(shape.uvs is not None for shape in shapes)
    uvs = [_uvs_or_zeros(shape) for shape in shapes] if has_uvs else None
    has_colors = any(shape.colors is not None for shape in shapes)
    colors = [_colors_or_white(shape) for shape in shapes] if has_colors else None
    return _geometry(
        path,
        np.concatenate([shape.positions for shape in shapes]),
        np.concatenate([shape.normals for shape in shapes]),
        None if uvs is None else np.concatenate(uvs),
        np.concatenate(indices),
        path.stem,
        None if colors is None else np.concatenate(colors),
    )


def load_all(path: str | os.PathLike) -> dict[str, Geometry]:
    """Read a mesh file and return each named shape as its own :class:`Geometry`.

    Parameters
    ----------
    path : str or path-like
        As for :func:`load`.

    Returns
    -------
    dict of str to Geometry
        One entry per shape: an OBJ object (``o name``; shapes of one object with different
        materials come apart too), a glTF node (its world transform applied), or the single
        mesh of a PLY or STL file (named after the file). Names are unique.

    Raises
    ------
    ResourceError
        As for :func:`load`.
    """
    path, shapes = _read(path)
    return {
        shape.name: _geometry(
            path,
            shape.positions,
            shape.normals,
            shape.uvs,
            shape.indices,
            shape.name,
            shape.colors,
        )
        for shape in shapes
    }


def _read(path) -> tuple[Path, list[_Shape]]:
    try:
        path = Path(os.fspath(path))
    except TypeError:
        raise ResourceError(f"mesh path: expected a file path, got {path!r}") from None
    file_type = SUPPORTED_FORMATS.get(path.suffix.lower())
    if file_type is None:
        raise ResourceError(
            f"{path}: unsupported mesh format {path.suffix or '(no extension)'!r}; "
            f"supported: {', '.join(SUPPORTED_FORMATS)}"
        )
    if not path.exists():
        raise ResourceError(f"{path}: mesh file not found")
    if not path.is_file():
        raise ResourceError(f"{path}: not a file")
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise ResourceError(f"{path}: cannot read the file ({exc.strerror or exc})") from exc
    data = _check_text(path, file_type, data)
    try:
        import trimesh
        from trimesh.resolvers import FilePathResolver

        # split_objects keeps OBJ objects apart (with their own normals and uvs); process=False
        # keeps the file's vertex order, normals and uvs instead of welding vertices. The
        # resolver finds .mtl, .bin and texture files next to the file.
        scene = trimesh.load_scene(
            io.BytesIO(data),
            file_type=file_type,
            resolver=FilePathResolver(str(path)),
            process=False,
            split_objects=True,
        )
        shapes = list(_shapes(scene, trimesh))
    except Exception as exc:  # trimesh raises many kinds; none may escape raw
        reason = f"{type(exc).__name__}: {exc}" if str(exc) else type(exc).__name__
        raise ResourceError(f"{path}: cannot read {file_type.upper()} file ({reason})") from exc
    if not shapes:
        raise ResourceError(f"{path}: the file holds no triangles")
    for shape in shapes:
        # single-mesh formats carry no names; trimesh invents one or uses the file name
        if file_type in ("ply", "stl") or shape.name == path.name:
            shape.name = path.stem
    return path, shapes


def _check_text(path: Path, file_type: str, data: bytes) -> bytes:
    """Catch text-format problems that trimesh reports obscurely (or needs extra packages for)."""
    if file_type == "obj":
        zero = _OBJ_ZERO_INDEX.search(data)
        if zero is not None:
            line = data.count(b"\n", 0, zero.start()) + 1
            text = zero[0].decode("latin-1").strip()
            raise ResourceError(
                f"{path}:{line}: face {text!r} uses index 0; OBJ counts vertices from 1 "
                "(and from -1 backwards)"
            )
        try:
            data.decode("utf-8")
        except UnicodeDecodeError:
            # numbers and keywords are ASCII; only names and comments can be in another
            # encoding, and Latin-1 decodes any byte
            data = data.decode("latin-1").encode("utf-8")
    elif file_type == "stl":
        _check_stl(path, data)
    elif file_type == "gltf":
        try:
            json.loads(data)
        except (UnicodeDecodeError, json.JSONDecodeError) as exc:
            raise ResourceError(f"{path}: cannot read GLTF file (not valid JSON: {exc})") from None
    return data


# A face (or line/point) element with a vertex, uv or normal index of 0 (or -0).
_OBJ_ZERO_INDEX = re.compile(
    rb"(?m)^[ \t]*[fpl][ \t][^\n#]*?(?<=[ \t/])-?0+(?=[ \t/\r\n#]|$)[^\n]*"
)


def _check_stl(path: Path, data: bytes) -> None:
    """A binary STL has 84 + 50 n bytes; an ASCII one starts with ``solid`` and is text."""
    if len(data) >= 84:
        (count,) = struct.unpack_from("<I", data, 80)
        if len(data) == 84 + 50 * count:
            return
    head = data[:1024].lstrip()
    if head[:5].lower() == b"solid":
        try:
            data.decode("ascii")
            return
        except UnicodeDecodeError:
            pass
    size = len(data)
    stated = (
        f"; its header announces {count} triangles ({84 + 50 * count} bytes)" if size >= 84 else ""
    )
    raise ResourceError(
        f"{path}: not an STL file: neither binary STL (84 + 50 bytes per triangle, the file "
        f"has {size} bytes{stated}) nor ASCII STL (text starting with 'solid')"
    )


def _shapes(scene, trimesh):
    """Yield every triangle mesh instance of a trimesh scene, in scene space."""
    for node in scene.graph.nodes_geometry:
        matrix, geometry_name = scene.graph[node]
        mesh = scene.geometry.get(geometry_name)
        if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
            continue
        positions = np.asarray(mesh.vertices, np.float64)
        indices = np.asarray(mesh.faces, np.int64).reshape(-1, 3)
        normals = _file_normals(mesh)
        uvs = getattr(mesh.visual, "uv", None)
        if uvs is not None:
            uvs = np.asarray(uvs, np.float64)
            if uvs.shape != (len(positions), 2):
                uvs = None
        matrix = np.asarray(matrix, np.float64)
        if not np.allclose(matrix, np.eye(4)):
            linear = matrix[:3, :3]
            positions = positions @ linear.T + matrix[:3, 3]
            if normals is not None:
                normals = normals @ np.linalg.inv(linear)  # inverse transpose, row vectors
            if np.linalg.det(linear) < 0:
                indices = indices[:, [0, 2, 1]]
        normals = _complete_normals(positions, indices, normals)
        yield _Shape(str(node), positions, normals, uvs, indices, _vertex_colors(mesh))


def _vertex_colors(mesh) -> np.ndarray | None:
    """The file's per-vertex colours as (N, 4) floats in [0, 1], or None.

    Only colour visuals of kind ``"vertex"`` hold colours the file gave; asking another
    visual for ``vertex_colors`` makes trimesh invent a uniform grey.
    """
    visual = mesh.visual
    if getattr(visual, "kind", None) != "vertex":
        return None
    colors = np.asarray(visual.vertex_colors)
    if colors.shape != (len(mesh.vertices), 4):
        return None
    return colors.astype(np.float64) / 255.0


def _file_normals(mesh) -> np.ndarray | None:
    """The vertex normals stored in the file, or None (never trimesh's computed ones)."""
    cached = getattr(getattr(mesh, "_cache", None), "cache", {}).get("vertex_normals")
    if cached is None:
        return None
    normals = np.asarray(cached, np.float64)
    return normals if normals.shape == mesh.vertices.shape else None


def _complete_normals(positions, indices, normals) -> np.ndarray:
    """Unit normals: the file's where usable, smooth ones elsewhere.

    Smooth normals are area-weighted over all vertices at the same position, so a file that
    repeats vertices per face (STL always does) still gets smooth shading.
    """
    smooth = welded_vertex_normals(positions, indices)
    if normals is None:
        return smooth
    length = np.linalg.norm(normals, axis=1, keepdims=True)
    usable = np.isfinite(length) & (length > 1e-12)
    return np.where(usable, normals / np.where(usable, length, 1.0), smooth)


def _uvs_or_zeros(shape: _Shape) -> np.ndarray:
    return shape.uvs if shape.uvs is not None else np.zeros((len(shape.positions), 2))


def _colors_or_white(shape: _Shape) -> np.ndarray:
    return shape.colors if shape.colors is not None else np.ones((len(shape.positions), 4))


def _geometry(path: Path, positions, normals, uvs, indices, name: str, colors=None) -> Geometry:
    try:
        return Geometry(positions, normals, uvs, indices, name=name, colors=colors)
    except ValidationError as exc:
        raise ResourceError(f"{path}: invalid mesh data ({exc})") from exc
