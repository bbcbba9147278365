"""Casters a shadow map can leave out: flat and convex shapes that shadow nothing there
(no GL).

A floor is drawn into every map of every light above it, and on a CPU driver it is most of
each map's texels, yet it shadows nothing: no receiver lies beyond it from the light. Two
facts make that decidable from planes alone:

* a ray from the light reaches a surfel *behind* a convex caster only by leaving it
  through a face turned away from the light, so the surfel lies beyond that face's plane
  (a plane's, on the far side from the light): a receiver whose box reaches beyond no
  such plane takes no shadow from it (:func:`shadows_others`);
* a caster shadows itself only where a ray leaves it before reaching the surfel. A planar
  caster (every face in one plane) never does; a closed convex one does exactly on its
  faces turned away from the light, which from outside the solid the camera sees only from
  in front of their plane (:func:`shadows_itself`).

:func:`caster_shape` finds the planes of a geometry once per version: only geometry of at
most :data:`MAX_TRIANGLES` triangles (boxes, planes, low prisms) is examined.
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass

import numpy as np

from luciole.render.surface_variants import is_deformed
from luciole.scene.instanced_mesh import InstancedMesh

#: Larger geometry is never left out (its planes would cost more than its draw saves).
MAX_TRIANGLES = 256
#: A directional light within this cosine of a face's plane is taken as grazing it.
ANGLE_TOLERANCE = 1e-6


@dataclass(frozen=True)
class CasterShape:
    """A flat-faced convex or planar geometry: its distinct face planes (k, 4), outward unit
    normals ``n`` and offsets ``d`` (``n . x <= d`` inside), in object space."""

    planes: np.ndarray
    planar: bool  # every face in one plane (one plane, either side)
    closed: bool  # a closed convex solid


_SHAPES: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def caster_shape(geometry) -> CasterShape | None:
    """The geometry's :class:`CasterShape`, or None (neither closed and convex nor planar,
    too many triangles, or degenerate); kept while its version stays."""
    entry = _SHAPES.get(geometry)
    if entry is None or entry[0] != geometry.version:
        entry = _SHAPES[geometry] = (geometry.version, _find_shape(geometry))
    return entry[1]


def _find_shape(geometry) -> CasterShape | None:
    indices = np.asarray(geometry.indices).reshape(-1, 3)
    if not 0 < len(indices) <= MAX_TRIANGLES:
        return None
    positions = np.asarray(geometry.positions, np.float64).reshape(-1, 3)
    corners = positions[indices]
    normals = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    lengths = np.linalg.norm(normals, axis=1)
    size = float(np.ptp(positions, axis=0).max())
    if size <= 0.0:
        return None
    solid = lengths > 1e-12 * size * size
    if not solid.any():
        return None
    normals = normals[solid] / lengths[solid, None]
    offsets = np.einsum("ij,ij->i", normals, corners[solid, 0])
    planes = _distinct(np.column_stack([normals, offsets]), size)
    tolerance = 1e-6 * size
    heights = positions @ planes[:, :3].T - planes[:, 3]  # (vertices, planes)
    used = np.unique(indices)
    heights = heights[used]
    flat = np.all(np.abs(heights[:, 0]) <= tolerance)
    one_plane = len(planes) == 1 or (
        len(planes) == 2 and np.allclose(planes[1, :3], -planes[0, :3], atol=1e-6)
    )
    if flat and one_plane:  # both sides: a ray crosses the plane from either
        return CasterShape(np.vstack([planes[:1], -planes[:1]]), planar=True, closed=False)
    if geometry.closed and np.all(heights <= tolerance):
        return CasterShape(planes, planar=False, closed=True)
    return None


def _distinct(planes: np.ndarray, size: float) -> np.ndarray:
    """The planes without repeats (the two triangles of a box face share theirs)."""
    keys = np.round(np.column_stack([planes[:, :3] * 1e6, planes[:, 3] / size * 1e6]))
    _, first = np.unique(keys, axis=0, return_index=True)
    return planes[np.sort(first)]


def world_planes(shape: CasterShape, model: np.ndarray) -> np.ndarray:
    """The shape's planes moved by ``model`` (4, 4): (k, 4), unit normals, ``n . x <= d``
    inside (a mirroring matrix keeps each half-space: the inverse transpose moves planes)."""
    model = np.asarray(model, np.float64)
    inverse_transpose = np.linalg.inv(model[:3, :3]).T
    normals = shape.planes[:, :3] @ inverse_transpose.T
    offsets = shape.planes[:, 3] + normals @ model[:3, 3]
    lengths = np.linalg.norm(normals, axis=1)
    return np.column_stack([normals / lengths[:, None], offsets / lengths])


def light_sides(planes: np.ndarray, light_position=None, light_direction=None) -> np.ndarray:
    """Each plane's signed distance to a point light (``light_position``), or, for a
    directional light travelling along ``light_direction``, the sign of its side (positive:
    the light shines on the plane's front, outside)."""
    if light_position is not None:
        return planes[:, :3] @ np.asarray(light_position, np.float64) - planes[:, 3]
    return -(planes[:, :3] @ np.asarray(light_direction, np.float64))


def shadows_others(planes: np.ndarray, sides: np.ndarray, lows: np.ndarray,
                   highs: np.ndarray, tolerance: float,
                   side_tolerance: float | None = None) -> np.ndarray:  # fmt: skip
    """Mask of the receiver boxes (``lows``, ``highs`` (m, 3)) that reach beyond a face
    plane the light's rays leave the shape through (the light behind it, ``sides``:
    :func:`light_sides`): the only ones a ray from the light can reach through the caster,
    which it leaves through such a face. A plane the light lies in (within ``tolerance``),
    or is parallel to, counts for the boxes touching it. ``tolerance`` is a length;
    ``side_tolerance`` the sides' (a length for a point light, the default; a cosine for a
    directional one)."""
    if not len(lows):
        return np.zeros(0, bool)
    normals, offsets = planes[:, :3], planes[:, 3]
    centres, halves = (lows + highs) / 2.0, (highs - lows) / 2.0
    middle = centres @ normals.T - offsets  # (m, k)
    spread = halves @ np.abs(normals).T
    nearest, farthest = middle - spread, middle + spread  # the box's range of heights
    side_tolerance = tolerance if side_tolerance is None else side_tolerance
    front = sides > side_tolerance
    back = sides < -side_tolerance  # a face the light's rays leave through: what is beyond it
    crossing = back & (farthest > tolerance)  # resting on the plane is not beyond it
    # A light in the plane (or parallel to it) sends no ray across it: only a box touching
    # the plane can be reached along it.
    touching = (nearest <= tolerance) & (farthest >= -tolerance)
    crossing |= ~(front | back) & touching
    return crossing.any(axis=1)


def shadows_itself(shape: CasterShape, planes: np.ndarray, sides: np.ndarray, eye: np.ndarray,
                   near_reach: float, orthographic_forward=None) -> bool:  # fmt: skip
    """Whether the camera (``eye``; ``orthographic_forward``: its view direction, for an
    orthographic camera) may see a surfel of the caster in the caster's own shadow: on a
    closed convex solid, a face turned away from the light seen from in front of its plane,
    or any face from inside the solid (within ``near_reach`` of the eye)."""
    if shape.planar:
        return False
    away = sides <= 0.0  # faces the light leaves the solid through (or grazes)
    heights = planes[:, :3] @ np.asarray(eye, np.float64) - planes[:, 3]
    if not np.any(heights > near_reach):  # the near rectangle may be inside the solid
        return True
    if orthographic_forward is not None:
        facing = -(planes[:, :3] @ np.asarray(orthographic_forward, np.float64)) >= 0.0
    else:
        facing = heights > -near_reach
    return bool(np.any(away & facing))


#: At most this many shaped casters per map are examined, the largest first by their box's
#: surface (floors and walls: where the texels are); the others are drawn.
MAX_EXAMINED = 16


def mesh_shapes(meshes) -> list[CasterShape | None]:
    """Each mesh's :class:`CasterShape`, or None where it has none or is instanced,
    skinned or morphed (their boxes are spheres', and instances are many shapes)."""
    return [None if isinstance(mesh, InstancedMesh) or is_deformed(mesh)
            else caster_shape(mesh.geometry) for mesh in meshes]  # fmt: skip


def needless_casters(members: np.ndarray, receivers: np.ndarray, shapes, models,
                     boxes: tuple[np.ndarray, np.ndarray], light_position=None,
                     light_direction=None, camera=None) -> np.ndarray:  # fmt: skip
    """Mask of the casters among ``members`` (a mask of the map's casters) that shadow
    nothing the map serves: meshes with a shape (``shapes``: :func:`mesh_shapes`) whose
    planes hold no receiver (``receivers``: the mask of the meshes in the map's volume that
    take shadows) beyond them, and that cannot shadow themselves where the camera
    (``camera``: ``(eye, near_reach, orthographic_forward or None)``) sees them."""
    needless = np.zeros(len(members), bool)
    lows, highs = boxes
    candidates = []
    for index in np.flatnonzero(members).tolist():
        shape = shapes[index]
        if shape is not None:
            extent = highs[index] - lows[index]  # ranked by the box's area: a plane's has none
            area = float(extent[0] * extent[1] + extent[1] * extent[2] + extent[2] * extent[0])
            candidates.append((area, index, shape))
    candidates.sort(key=lambda c: -c[0])
    for _, index, shape in candidates[:MAX_EXAMINED]:
        planes = world_planes(shape, models[index])
        sides = light_sides(planes, light_position, light_direction)
        extent = float(np.max(highs[index] - lows[index]))
        tolerance = 1e-6 * max(extent, 1.0)
        others = receivers.copy()
        others[index] = False
        rows = np.flatnonzero(others)
        side_tolerance = tolerance if light_position is not None else ANGLE_TOLERANCE
        if len(rows) and shadows_others(planes, sides, lows[rows], highs[rows], tolerance,
                                        side_tolerance).any():  # fmt: skip
            continue
        if receivers[index] and (camera is None or shadows_itself(shape, planes, sides, *camera)):
            continue
        needless[index] = True
    return needless
