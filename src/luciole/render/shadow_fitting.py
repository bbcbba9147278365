"""The volumes shadow maps cover: light matrices fitted to cones, cubes and the view (NumPy).

Every function returns :class:`ShadowView` values (world space, OpenGL clip conventions);
nothing here touches GL, so each fit is unit-tested on its own.

* **Spot lights**: one perspective map around the spot axis, the outer cone plus one degree.
* **Point lights** (and spot lights wider than :data:`CUBE_SPOT_ANGLE`): six 90-degree faces,
  widened by a few texels so a filter kernel near a face's edge stays on the face.
* Both store the **distance to the light** over ``far`` (not the projective depth), so a
  bias in world units means the same thing at every distance.
* **Directional lights**: orthographic maps fitted to the camera frustum intersected with
  the scene's bounds (the convex intersection is clipped exactly), split in depth into
  cascades. Each cascade's square is quantized, its side rounded up to a step of a
  geometric series (8 steps per factor of 2) and its centre snapped to an eighth of the side
  (a whole number of texels): a moving camera leaves the fit unchanged, so the map is
  neither redrawn nor shimmering, until the view leaves the margin.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from luciole.math.transforms import orthographic, perspective

#: Spot lights with a wider outer half-angle (degrees) get a cube of six faces.
CUBE_SPOT_ANGLE = 60.0
#: Texels each cube face reaches past 90 degrees on every side (filter kernels at seams).
FACE_MARGIN_TEXELS = 4.0
#: Practical split scheme: this much logarithmic, the rest uniform.
CASCADE_LAMBDA = 0.75
#: The last fraction of each cascade is blended with the next one.
CASCADE_BLEND = 0.1
#: Quantization of a cascade's side: this many steps per factor of two.
SIZE_STEPS = 8
#: A cascade's centre snaps to side / CENTRE_GRID.
CENTRE_GRID = 8

#: The six cube faces: (direction of the face's axis, up) in the order +X -X +Y -Y +Z -Z
#: (the shader picks a face by the major axis of surfel - light in this order).
CUBE_FACES = (
    ((1.0, 0.0, 0.0), (0.0, -1.0, 0.0)),
    ((-1.0, 0.0, 0.0), (0.0, -1.0, 0.0)),
    ((0.0, 1.0, 0.0), (0.0, 0.0, 1.0)),
    ((0.0, -1.0, 0.0), (0.0, 0.0, -1.0)),
    ((0.0, 0.0, 1.0), (0.0, -1.0, 0.0)),
    ((0.0, 0.0, -1.0), (0.0, -1.0, 0.0)),
)


@dataclass(frozen=True)
class ShadowView:
    """One rendered shadow map.

    ``view_projection`` maps world space to the map's clip space. ``depth_scale`` is the
    world distance a stored depth of 1 means (``far`` for distance depth, the orthographic
    depth range otherwise). ``texel_scale``: the world width of one texel, per unit distance
    to the light for perspective maps, absolute for orthographic ones. ``split``: a
    cascade's far view depth (0 for other maps). ``position``: the light (perspective maps).
    """

    view_projection: np.ndarray
    depth_scale: float
    texel_scale: float
    perspective: bool
    position: np.ndarray
    split: float = 0.0

    def key(self) -> bytes:
        """What the map's content depends on besides the casters."""
        return (
            self.view_projection.astype(np.float32).tobytes()
            + np.float32(self.depth_scale).tobytes()
        )


def basis_view(position, forward, up) -> np.ndarray:
    """World-to-view matrix of an eye at ``position`` looking along ``forward``."""
    forward = np.asarray(forward, np.float64)
    forward = forward / np.linalg.norm(forward)
    right = np.cross(forward, up)
    if np.linalg.norm(right) < 1e-6:  # looking along up: any perpendicular
        right = np.cross(forward, (1.0, 0.0, 0.0) if abs(forward[0]) < 0.9 else (0.0, 0.0, 1.0))
    right /= np.linalg.norm(right)
    true_up = np.cross(right, forward)
    view = np.eye(4)
    view[0, :3], view[1, :3], view[2, :3] = right, true_up, -forward
    view[:3, 3] = -view[:3, :3] @ np.asarray(position, np.float64)
    return view


def light_far(position, range_: float, scene_min, scene_max) -> float:
    """The farthest distance a map must reach: the light's range, cut at the scene's
    farthest bounding-box corner (always finite and > 0)."""
    corners = _box_corners(scene_min, scene_max)
    farthest = float(np.linalg.norm(corners - np.asarray(position), axis=1).max()) * 1.01
    far = min(float(range_), farthest)
    return max(far, 1e-3)


def spot_view(position, axis, outer_angle: float, far: float, size: int) -> ShadowView:
    """The perspective map of a spot light: ``axis`` is its direction of travel."""
    half = min(float(outer_angle) + 1.0, CUBE_SPOT_ANGLE + 1.0)
    view = basis_view(position, axis, (0.0, 1.0, 0.0))
    near = far * 1e-4
    projection = perspective(2.0 * half, 1.0, near, far)
    tan_half = math.tan(math.radians(half))
    return ShadowView(
        projection @ view, far, 2.0 * tan_half / size, True, np.asarray(position, float)
    )


def cube_views(position, far: float, size) -> list[ShadowView]:
    """The six faces of an omnidirectional map, in :data:`CUBE_FACES` order; ``size`` is
    one side for every face or a side per face."""
    sizes = [int(size)] * 6 if np.ndim(size) == 0 else [int(s) for s in size]
    position = np.asarray(position, float)
    views = []
    for (forward, up), side in zip(CUBE_FACES, sizes, strict=True):
        tan_half = 1.0 + 2.0 * FACE_MARGIN_TEXELS / side
        fov = 2.0 * math.degrees(math.atan(tan_half))
        projection = perspective(fov, 1.0, far * 1e-4, far)
        views.append(
            ShadowView(
                projection @ basis_view(position, forward, up),
                far,
                2.0 * tan_half / side,
                True,
                position,
            )
        )
    return views


def cascade_count(near: float, far: float) -> int:
    """Automatic cascades: one per factor of 8 in ``far / near``, 1 to 4."""
    if far <= near or near <= 0:
        return 1
    return int(np.clip(math.ceil(math.log(far / near) / math.log(8.0) - 1e-9), 1, 4))


def cascade_splits(near: float, far: float, count: int) -> np.ndarray:
    """``count + 1`` view depths from ``near`` to ``far`` (the practical split scheme:
    :data:`CASCADE_LAMBDA` logarithmic, the rest uniform)."""
    i = np.arange(count + 1) / count
    logarithmic = near * (far / near) ** i
    uniform = near + (far - near) * i
    return CASCADE_LAMBDA * logarithmic + (1.0 - CASCADE_LAMBDA) * uniform


def shadowed_depth_range(view, projection, scene_min, scene_max, max_distance=None):
    """``(near, far)`` view depths of the part of the scene's box the camera sees, or None.

    The convex intersection of the view frustum and the box is clipped exactly.
    """
    points = clip_box(scene_min, scene_max, _planes(projection @ view))
    if len(points) == 0:
        return None
    depths = -(points @ view[2, :3] + view[2, 3])
    near, far = max(float(depths.min()), 1e-6), float(depths.max())
    if max_distance is not None:
        far = min(far, float(max_distance))
    if far <= near:
        return None
    return near, far


def directional_views(
    direction,
    view: np.ndarray,
    projection: np.ndarray,
    scene_min,
    scene_max,
    sizes: list[int],
    depth_range: tuple[float, float],
) -> list[ShadowView]:
    """The cascades of a directional light travelling along ``direction``.

    ``sizes`` has one map side per cascade; ``depth_range`` comes from
    :func:`shadowed_depth_range`. Cascade ``k`` covers view depths ``splits[k]`` to
    ``splits[k+1]``, and also the blended end of cascade ``k - 1``.
    """
    count = len(sizes)
    near, far = depth_range
    splits = cascade_splits(near, far, count)
    light = basis_view((0.0, 0.0, 0.0), direction, (0.0, 1.0, 0.0))
    rotation = light[:3, :3]
    scene = _box_corners(scene_min, scene_max) @ rotation.T
    depth_near = float(-scene[:, 2].max())  # along the direction of travel
    depth_far = float(-scene[:, 2].min())
    pad = max(1e-3, 1e-3 * (depth_far - depth_near))
    depth_near, depth_far = depth_near - pad, depth_far + pad
    frustum = _planes(projection @ view)
    forward_row = view[2]
    views = []
    for k, size in enumerate(sizes):
        start = splits[k]
        if k > 0:
            start -= CASCADE_BLEND * (splits[k] - splits[k - 1])
        slab = np.array(
            [
                [-forward_row[0], -forward_row[1], -forward_row[2], -forward_row[3] - start],
                [forward_row[0], forward_row[1], forward_row[2], forward_row[3] + splits[k + 1]],
            ]
        )  # view depth -(row . p) >= start and <= split
        points = clip_box(scene_min, scene_max, np.vstack([frustum, slab]))
        if len(points) == 0:
            points = _box_corners(scene_min, scene_max)
        local = points @ rotation.T
        low, high = local[:, :2].min(axis=0), local[:, :2].max(axis=0)
        side, centre = _quantized_square(low, high, size)
        half = side / 2.0
        ortho = orthographic(
            centre[0] - half, centre[0] + half, centre[1] - half, centre[1] + half,
            depth_near, depth_far,
        )  # fmt: skip
        views.append(
            ShadowView(
                ortho @ light,
                depth_far - depth_near,
                side / size,
                False,
                np.zeros(3),
                float(splits[k + 1]),
            )
        )
    return views


def _quantized_square(low, high, size: int):
    """A square holding the rectangle ``low``-``high`` whose side is a step of a geometric
    series and whose centre lies on a grid of side / 8 (a whole number of texels)."""
    extent = float(max(high - low)) * (1.0 + 2.0 / CENTRE_GRID) + 1e-9
    side = 2.0 ** (math.ceil(math.log2(extent) * SIZE_STEPS) / SIZE_STEPS)
    grid = side / CENTRE_GRID
    centre = np.round((low + high) / 2.0 / grid) * grid
    return side, centre


_CORNER_BITS = np.array([[i >> k & 1 for k in range(3)] for i in range(8)], bool)


def _box_corners(low, high) -> np.ndarray:
    low, high = np.asarray(low, np.float64), np.asarray(high, np.float64)
    return np.where(_CORNER_BITS, high, low)


def _planes(clip: np.ndarray) -> np.ndarray:
    m = np.asarray(clip, np.float64)
    return np.stack([m[3] + m[0], m[3] - m[0], m[3] + m[1], m[3] - m[1], m[3] + m[2], m[3] - m[2]])


_BOX_FACES = (
    (0, 2, 6, 4), (1, 5, 7, 3), (0, 4, 5, 1), (2, 3, 7, 6), (0, 1, 3, 2), (4, 6, 7, 5),
)  # fmt: skip


def clip_box(low, high, planes: np.ndarray) -> np.ndarray:
    """The vertices of the box ``low``-``high`` cut by the half-spaces ``n . p + d >= 0``
    (rows ``(n, d)`` of ``planes``): (M, 3), empty when nothing is left.

    Each face polygon is clipped by every plane that cuts the box (Sutherland-Hodgman), and
    the points where three planes meet inside the box and every plane are added: together
    they hold every vertex of the convex intersection, which is all bounds need.
    """
    planes = np.asarray(planes, np.float64)
    corners = _box_corners(low, high)
    distances = corners @ planes[:, :3].T + planes[:, 3]
    if np.any(np.all(distances < 0, axis=0)):
        return np.empty((0, 3))  # wholly outside one plane
    cutting = planes[~np.all(distances >= 0, axis=0)]
    if len(cutting) == 0:
        return corners
    kept = []
    for face in _BOX_FACES:
        polygon = corners[list(face)]
        for plane in cutting:
            polygon = _clip_polygon(polygon, plane)
            if len(polygon) == 0:
                break
        if len(polygon):
            kept.append(polygon)
    kept.append(_plane_corners_inside(planes, low, high))
    return np.vstack(kept)


def _clip_polygon(polygon: np.ndarray, plane: np.ndarray) -> np.ndarray:
    distances = polygon @ plane[:3] + plane[3]
    if np.all(distances >= 0):
        return polygon
    if np.all(distances < 0):
        return polygon[:0]
    out = []
    count = len(polygon)
    for i in range(count):
        a, b = polygon[i], polygon[(i + 1) % count]
        da, db = distances[i], distances[(i + 1) % count]
        if da >= 0:
            out.append(a)
        if (da >= 0) != (db >= 0):
            out.append(a + (b - a) * (da / (da - db)))
    return np.array(out)


_TRIPLES: dict[int, np.ndarray] = {}


def _plane_corners_inside(planes: np.ndarray, low, high) -> np.ndarray:
    """Points where three of the planes meet, inside every plane and the box (batched)."""
    count = len(planes)
    triples = _TRIPLES.get(count)
    if triples is None:
        triples = _TRIPLES[count] = np.array(
            [(i, j, k) for i in range(count) for j in range(i + 1, count)
             for k in range(j + 1, count)]
        )  # fmt: skip
    matrices = planes[triples, :3]
    solvable = np.abs(np.linalg.det(matrices)) > 1e-12
    matrices, offsets = matrices[solvable], -planes[triples[solvable], 3]
    points = np.linalg.solve(matrices, offsets[..., None])[..., 0]
    scale = np.linalg.norm(planes[:, :3], axis=1) * (1.0 + np.abs(points).max(axis=1))[:, None]
    inside = np.all(points @ planes[:, :3].T + planes[:, 3] >= -1e-9 * scale, axis=1)
    low, high = np.asarray(low) - 1e-9, np.asarray(high) + 1e-9
    inside &= np.all((points >= low) & (points <= high), axis=1)
    return points[inside]
