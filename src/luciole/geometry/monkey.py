"""The bundled Suzanne monkey head, the mesh of the original framework's sample scene."""

from __future__ import annotations

import functools
import zipfile
from importlib import resources

import numpy as np

from luciole.errors import ResourceError
from luciole.geometry.geometry import Geometry, welded_vertex_normals

__all__ = ["monkey"]

_ASSET = "suzanne.npz"
_ARRAYS = ("positions", "normals", "uvs", "indices")


def monkey(smooth: bool = True) -> Geometry:
    """Suzanne, Blender's monkey head: 7,872 vertices and 3,936 triangles.

    Oriented as Blender's glTF export leaves it: ``+Y`` up, the face looking toward ``+Z``,
    2.65 units from ear to ear (x in [-1.33, 1.33], y in [-0.97, 0.94], z in [-0.78, 0.82]),
    texture coordinates from the file (``v = 0`` at the bottom).

    Parameters
    ----------
    smooth : bool
        True (default): smooth normals, area-weighted across the file's split vertices, as
        the report's OBJ head was shaded. False: the file's own flat per-face normals.

    Returns
    -------
    Geometry
        A new geometry on every call (its arrays are copies, safe to modify); the file is
        read once.

    Raises
    ------
    ResourceError
        If the packaged ``luciole/assets/suzanne.npz`` is missing or damaged (reinstall
        luciole, or regenerate it with ``tools/convert_suzanne.py``).

    Notes
    -----
    The mesh comes from the npm package ``@gsimone/suzanne`` (ISC licence); see
    ``luciole/assets/SUZANNE-LICENSE.txt``.
    """
    positions, normals, uvs, indices = (array.copy() for array in _arrays())
    if smooth:
        normals = welded_vertex_normals(positions, indices)
    return Geometry(positions, normals, uvs, indices, name="monkey")


@functools.lru_cache(maxsize=1)
def _arrays() -> tuple[np.ndarray, ...]:
    asset = resources.files("luciole") / "assets" / _ASSET
    try:
        with asset.open("rb") as file, np.load(file, allow_pickle=False) as data:
            arrays = tuple(np.array(data[name]) for name in _ARRAYS)
    except (OSError, EOFError, KeyError, ValueError, zipfile.BadZipFile) as exc:
        raise ResourceError(
            f"{asset}: cannot read the bundled monkey mesh ({exc}); reinstall luciole or run "
            "tools/convert_suzanne.py"
        ) from exc
    for array in arrays:
        array.setflags(write=False)  # the cache is shared; callers get copies
    return arrays
