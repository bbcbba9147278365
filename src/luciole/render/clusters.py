"""Clustered light lists: which ranged lights may reach each cell of the view (NumPy only).

Clustered forward shading after Olsson, Billeter and Assarsson, "Clustered Deferred and
Forward Shading" (HPG 2012), as in Bevy's and Filament's ("froxels"). The view is cut into
screen tiles of ``tile_size`` pixels times depth slices: exponential in view depth for a
perspective camera, linear for an orthographic one, spanning only the depths the lights reach.
Every frame the point and spot lights are sorted, within each kind, into

* *global* lights, which every fragment loops over: an infinite range, or a range sphere
  holding the whole view volume;
* *clustered* lights, listed in each cluster their bounding sphere touches (a spot light
  without ambient is bounded by its cone, otherwise by its range sphere);
* *culled* lights, whose sphere misses the view volume: no visible point is in their range.

Records are reordered as ``[directional][global, clustered points][global, clustered spots]
[culled]``, so the shader's all-lights loop still runs over one range per kind and never
reaches the culled ones (kept in the upload so that the storage, block or texture, depends
on the light count only, not on the camera). A cluster's list holds record indices, its
points first, in record order (so summing over a list adds the same terms in the same order
as the all-lights loop, less lights that add nothing). Lists are conservative: a listed
light may miss a fragment, and the shader still tests ``distance < range``, so clustering
never changes an image.

When the lists would not be clearly shorter than the all-lights loop (estimated per tile
before they are built, from the rectangles each light covers), :func:`plan_lights` returns
no lists and the frame loops over all uncut lights: no shader is recompiled either way.

The grid and the lists are :mod:`luciole.render.cluster_grid`'s, the view volume
:mod:`luciole.render.view_volume`'s; none of the three imports moderngl.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from luciole.render.cluster_grid import ClusterGrid, ClusterLists, Spheres
from luciole.render.light_packing import INFINITE_RANGE, PackedLights, field_slice
from luciole.render.view_volume import holds, misses, view_volume

# The CPU's tests are made with spheres grown by this fraction of (radius + distances), so that
# float32 rounding on the GPU (view depth, slice, interpolated position) cannot put a fragment
# a hair outside the cells that list a light reaching it.
_MARGIN = 1e-4


@dataclass(frozen=True)
class ClusterSettings:
    """How the view is cut, and when the lists are used.

    Parameters
    ----------
    tile_size : int, default 64
        Tile width and height in pixels.
    slices : int, default 32
        Depth slices between the nearest and farthest depth the clustered lights reach.
    max_list_fraction : float, default 0.7
        Use the lists only when the estimated list length per pixel is at most this fraction
        of the number of lights the all-lights loop would run over, when that loop reads the
        uniform block (a listed light, read from the data texture, costs more than a looped
        one). Measured on llvmpipe with 64 lights: lists at 0.65 of them were 13 % faster,
        at 0.89 1.6x slower.
    max_list_fraction_unblocked : float, default 0.95
        The same when the lights do not fit the block: then both ways read the data texture
        and skip out-of-range lights, and shorter lists are faster.
    """

    tile_size: int = 64
    slices: int = 32
    max_list_fraction: float = 0.7
    max_list_fraction_unblocked: float = 0.95


@dataclass
class LightPlan:
    """How one frame reads its lights: the record order, loop counts and cluster lists.

    ``order`` is a permutation of the packed records (culled lights last). The all-lights loop runs
    over ``point_count`` points then ``spot_count`` spots; with ``lists``, fragments loop over
    the first ``global_point_count`` / ``global_spot_count`` of them, then their cluster's.
    ``estimate`` is the expected list length per pixel the decision was made on.
    """

    order: np.ndarray
    point_count: int
    spot_count: int
    global_point_count: int
    global_spot_count: int
    culled_count: int
    lists: ClusterLists | None = None
    estimate: float | None = None


def bounding_spheres(records: np.ndarray, spot: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """World-space bounding spheres (centres (n, 3), radii (n,)) of point/spot records.

    A point light's is its range sphere. A spot light without ambient (which the cone does
    not limit) is bounded by the smallest sphere around its cone of slant length ``range``
    and half-angle ``theta`` (where the cone factor reaches 0): centred on the axis at
    ``range * cos(theta)`` with radius ``range * sin(theta)`` for ``theta >= 45`` degrees, at
    ``range / (2 cos(theta))`` with that radius below.
    """
    records = np.asarray(records, np.float64)
    centre = records[:, field_slice("position")].copy()
    radius = records[:, field_slice("range")][:, 0].copy()
    coned = spot & (np.abs(records[:, field_slice("ambient")]).max(axis=1) == 0.0)
    if coned.any():
        rows = records[coned]
        scale, bias = (
            rows[:, field_slice("cone_scale")][:, 0],
            rows[:, field_slice("cone_bias")][:, 0],
        )
        cos_theta = np.clip(-bias / scale, 0.0, 1.0)  # where the cone factor reaches 0
        sin_theta = np.sqrt(1.0 - cos_theta * cos_theta)
        reach = radius[coned]
        wide = cos_theta <= np.sqrt(0.5)
        along = np.where(wide, reach * cos_theta, reach / (2.0 * np.maximum(cos_theta, 1e-30)))
        bound = np.where(wide, reach * sin_theta, along)
        # spot_axis points back at the light (-direction): the cone opens along -spot_axis.
        centre[coned] -= rows[:, field_slice("spot_axis")] * along[:, None]
        radius[coned] = bound
    return centre, radius


def plan_lights(
    lights: PackedLights,
    view: np.ndarray,
    projection: np.ndarray,
    viewport: tuple[int, int],
    settings: ClusterSettings = ClusterSettings(),  # noqa: B008 - frozen, never mutated
    block_capacity: int | None = None,
) -> LightPlan:
    """Partition the lights for this view and build cluster lists when they pay off.

    ``block_capacity`` is how many records the uniform block holds (None: no limit): past
    it, the all-lights loop would read the data texture too (see :class:`ClusterSettings`).
    """
    first_point = lights.directional_count
    first_spot = first_point + lights.point_count
    volume = view_volume(projection)
    kinds = (slice(first_point, first_spot), slice(first_spot, lights.count))
    if volume is None or lights.count == first_point:
        return LightPlan(np.arange(lights.count), lights.point_count, lights.spot_count, 0, 0, 0)
    spot = np.zeros(lights.count - first_point, bool)
    spot[lights.point_count :] = True
    world_centre, radius = bounding_spheres(lights.records[first_point:], spot)
    view = np.asarray(view, np.float64)
    centre = world_centre @ view[:3, :3].T + view[:3, 3]
    centre[:, 2] *= -1.0  # depth along the view axis
    ranges = lights.records[first_point:, field_slice("range")][:, 0]
    grown = radius + _MARGIN * (
        radius + np.linalg.norm(centre, axis=1) + np.abs(world_centre).max(axis=1)
    )
    culled = (ranges <= 0.0) | misses(volume, centre, grown)
    everywhere = (ranges >= INFINITE_RANGE) | holds(volume, centre, radius)
    group = np.where(culled & ~everywhere, 2, np.where(everywhere, 0, 1))  # 0 global 1 listed 2 cut
    order, counts = [np.arange(first_point)], []
    for kind in kinds:
        local = np.arange(kind.start, kind.stop)
        g = group[kind.start - first_point : kind.stop - first_point]
        for which in (0, 1):
            order.append(local[g == which])
            counts.append(int((g == which).sum()))
    order.append(np.flatnonzero(group == 2) + first_point)
    order = np.concatenate(order)
    plan = LightPlan(
        order,
        point_count=counts[0] + counts[1],
        spot_count=counts[2] + counts[3],
        global_point_count=counts[0],
        global_spot_count=counts[2],
        culled_count=int((group == 2).sum()),
    )
    listed = group == 1
    if not listed.any():
        return plan
    # Positions in the reordered records of the listed lights, in record order (points first).
    new_index = np.empty(lights.count, np.int64)
    new_index[order] = np.arange(len(order))
    members = np.flatnonzero(listed)
    spheres = Spheres(centre[members], grown[members])
    record = new_index[members + first_point]
    is_spot = spot[members]
    grid = ClusterGrid.for_lights(volume, viewport, settings, spheres)
    pairs = grid.slice_rectangles(spheres)
    estimate = grid.estimate_list_length(pairs)
    plan.estimate = estimate
    in_block = block_capacity is None or lights.count <= block_capacity
    fraction = settings.max_list_fraction if in_block else settings.max_list_fraction_unblocked
    if estimate > fraction * len(members):
        return plan
    plan.lists = grid.build(spheres, pairs, record, is_spot)
    return plan
