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
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from luciole.gl.light_packing import INFINITE_RANGE, PackedLights, field_slice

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
    slices : int, default 24
        Depth slices between the nearest and farthest depth the clustered lights reach.
    max_list_fraction : float, default 0.5
        Use the lists only when the estimated mean list length per pixel is at most this
        fraction of the number of lights the all-lights loop would run over (a listed light
        costs an index fetch more than a looped one, and the lookup costs about one light).
    """

    tile_size: int = 64
    slices: int = 24
    max_list_fraction: float = 0.5


@dataclass(frozen=True)
class ViewVolume:
    """The camera's view volume in view space ``(x, y, depth)``, depth along the view axis.

    A pixel column boundary at NDC ``n`` lies at ``x = (n - x_offset) / x_scale`` times the
    depth for a perspective camera, and at that ``x`` for an orthographic one (same for y).
    """

    perspective: bool
    near: float
    far: float
    x_scale: float
    x_offset: float
    y_scale: float
    y_offset: float

    def edges(self, ndc: np.ndarray, axis: int) -> np.ndarray:
        """Slope (perspective) or coordinate (orthographic) of NDC values along x or y."""
        scale, offset = (
            (self.x_scale, self.x_offset) if axis == 0 else (self.y_scale, self.y_offset)
        )
        return (np.asarray(ndc, np.float64) - offset) / scale

    def ndc(self, coordinate: np.ndarray, depth: np.ndarray, axis: int) -> np.ndarray:
        """NDC of view-space ``coordinate`` at ``depth`` along x (0) or y (1)."""
        scale, offset = (
            (self.x_scale, self.x_offset) if axis == 0 else (self.y_scale, self.y_offset)
        )
        return (coordinate / depth if self.perspective else coordinate) * scale + offset

    def corners(self) -> np.ndarray:
        """The 8 corners of the volume, (8, 3) view-space ``(x, y, depth)``."""
        out = []
        for depth in (self.near, self.far):
            for nx in (-1.0, 1.0):
                for ny in (-1.0, 1.0):
                    x, y = self.edges(nx, 0), self.edges(ny, 1)
                    if self.perspective:
                        x, y = x * depth, y * depth
                    out.append((x, y, depth))
        return np.array(out, np.float64)


def view_volume(projection: np.ndarray) -> ViewVolume | None:
    """The view volume of an OpenGL perspective or orthographic matrix; None for others."""
    p = np.asarray(projection, np.float64)
    if np.allclose(p[3], (0, 0, -1, 0)) and p[0, 1] == p[1, 0] == p[0, 3] == p[1, 3] == 0:
        near, far = p[2, 3] / (p[2, 2] - 1.0), p[2, 3] / (p[2, 2] + 1.0)
        # ndc_x = (P00 x + P02 z) / -z with depth = -z: P00 * x / depth - P02
        volume = ViewVolume(True, near, far, p[0, 0], -p[0, 2], p[1, 1], -p[1, 2])
    elif np.allclose(p[3], (0, 0, 0, 1)) and p[0, 1] == p[1, 0] == p[0, 2] == p[1, 2] == 0:
        near, far = (p[2, 3] + 1.0) / p[2, 2], (p[2, 3] - 1.0) / p[2, 2]
        volume = ViewVolume(False, near, far, p[0, 0], p[0, 3], p[1, 1], p[1, 3])
    else:
        return None
    usable = np.isfinite([near, far]).all() and 0.0 < near < far
    return volume if usable and volume.x_scale > 0 and volume.y_scale > 0 else None


@dataclass
class ClusterLists:
    """Per-cluster light lists of one frame, laid out as the shader reads them.

    ``cells`` is (slices * tiles_y, tiles_x, 4) uint32: the first index of the cluster's list
    in ``indices``, its point-light count, its spot-light count, 0. The cluster of tile
    ``(tx, ty)`` (from the bottom-left) and slice ``s`` is ``cells[s * tiles_y + ty, tx]``.
    ``indices`` holds record indices. The slice of view depth ``d`` is
    ``floor(f(d) * depth_scale + depth_bias)``, ``f = log`` for a perspective camera (else the
    identity); slices outside ``[0, slices)`` have no clustered lights.
    """

    tile_size: int
    tiles: tuple[int, int]
    slices: int
    logarithmic: bool
    depth_scale: float
    depth_bias: float
    cells: np.ndarray
    indices: np.ndarray

    @property
    def cluster_count(self) -> int:
        return self.tiles[0] * self.tiles[1] * self.slices

    def counts(self) -> np.ndarray:
        """Lights listed per cluster, (slices, tiles_y, tiles_x)."""
        per_cell = self.cells[..., 1].astype(np.int64) + self.cells[..., 2]
        return per_cell.reshape(self.slices, self.tiles[1], self.tiles[0])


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


@dataclass
class _Spheres:
    """Bounding spheres in view space: centre (n, 3) as (x, y, depth), radius (n,)."""

    centre: np.ndarray
    radius: np.ndarray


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
) -> LightPlan:
    """Partition the lights for this view and build cluster lists when they pay off."""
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
    culled = (ranges <= 0.0) | _misses(volume, centre, grown)
    everywhere = (ranges >= INFINITE_RANGE) | _holds(volume, centre, radius)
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
    spheres = _Spheres(centre[members], grown[members])
    record = new_index[members + first_point]
    is_spot = spot[members]
    grid = _Grid.for_lights(volume, viewport, settings, spheres)
    pairs = grid.slice_rectangles(spheres)
    estimate = grid.estimate_list_length(pairs)
    plan.estimate = estimate
    if estimate > settings.max_list_fraction * len(members):
        return plan
    plan.lists = grid.build(spheres, pairs, record, is_spot)
    return plan


def _misses(volume: ViewVolume, centre: np.ndarray, radius: np.ndarray) -> np.ndarray:
    """Spheres wholly outside the volume (beyond one of its six planes)."""
    x, y, depth = centre.T
    outside = (depth + radius < volume.near) | (depth - radius > volume.far)
    for axis, coordinate in ((0, x), (1, y)):
        low, high = volume.edges(-1.0, axis), volume.edges(1.0, axis)
        if volume.perspective:  # side planes through the eye: coordinate = slope * depth
            outside |= (coordinate - low * depth) / np.hypot(1.0, low) < -radius
            outside |= (high * depth - coordinate) / np.hypot(1.0, high) < -radius
        else:
            outside |= (coordinate + radius < low) | (coordinate - radius > high)
    return outside


def _holds(volume: ViewVolume, centre: np.ndarray, radius: np.ndarray) -> np.ndarray:
    """Spheres that contain the whole volume (all 8 corners of the convex volume)."""
    corners = volume.corners()
    distance = np.linalg.norm(centre[:, None, :] - corners[None], axis=2).max(axis=1)
    return distance < radius


@dataclass
class _Pairs:
    """(light, slice) pairs with the tile rectangle the light may touch in that slice."""

    light: np.ndarray
    slice: np.ndarray
    x0: np.ndarray
    x1: np.ndarray
    y0: np.ndarray
    y1: np.ndarray

    @property
    def areas(self) -> np.ndarray:
        return (self.x1 - self.x0 + 1) * (self.y1 - self.y0 + 1)


@dataclass
class _Grid:
    """The tiles and slices of one frame, with the view-space bounds of their cells."""

    volume: ViewVolume
    viewport: tuple[int, int]
    tile_size: int
    tiles: tuple[int, int]
    slices: int
    bounds: np.ndarray  # slices + 1 depths
    x_edges: np.ndarray  # tiles_x + 1 slopes or coordinates
    y_edges: np.ndarray

    @classmethod
    def for_lights(cls, volume, viewport, settings, spheres: _Spheres) -> _Grid:
        width, height = viewport
        size = int(settings.tile_size)
        tiles = (-(-width // size), -(-height // size))
        depth, radius = spheres.centre[:, 2], spheres.radius
        nearest = max(volume.near, float((depth - radius).min()))
        farthest = min(volume.far, float((depth + radius).max()))
        farthest = max(farthest, nearest * (1.0 + 1e-3), nearest + 1e-6)
        slices = max(1, int(settings.slices))
        steps = np.linspace(0.0, 1.0, slices + 1)
        if volume.perspective:
            bounds = nearest * (farthest / nearest) ** steps
        else:
            bounds = nearest + (farthest - nearest) * steps
        bounds[0], bounds[-1] = nearest, farthest

        def edges(count: int, pixels: int, axis: int) -> np.ndarray:
            at = np.minimum(np.arange(count + 1) * size, pixels)
            return volume.edges(2.0 * at / pixels - 1.0, axis)

        return cls(
            volume,
            (width, height),
            size,
            tiles,
            slices,
            bounds,
            edges(tiles[0], width, 0),
            edges(tiles[1], height, 1),
        )

    @property
    def logarithmic(self) -> bool:
        return self.volume.perspective

    def depth_map(self) -> tuple[float, float]:
        """``(scale, bias)`` with ``slice = floor(f(depth) * scale + bias)``."""
        first, last = self.bounds[0], self.bounds[-1]
        if self.logarithmic:
            scale = self.slices / np.log(last / first)
            return float(scale), float(-np.log(first) * scale)
        scale = self.slices / (last - first)
        return float(scale), float(-first * scale)

    def slice_of(self, depth: np.ndarray) -> np.ndarray:
        scale, bias = self.depth_map()
        mapped = np.log(depth) if self.logarithmic else depth
        return np.clip(np.floor(mapped * scale + bias), 0, self.slices - 1).astype(np.int64)

    def _tile(self, ndc: np.ndarray, axis: int) -> np.ndarray:
        pixels = (ndc + 1.0) * 0.5 * self.viewport[axis]
        return np.floor(pixels / self.tile_size)

    def slice_rectangles(self, spheres: _Spheres) -> _Pairs:
        """Every (light, slice) the light's sphere reaches, with its tile rectangle there.

        In a slice the sphere lies in the box ``centre +- r_s`` (x and y) times the slice's
        depths it spans, ``r_s`` its largest cross-section radius in the slice; the box's
        projection bounds the tiles (for a perspective camera x / depth is extreme at the
        box's corners, as depth > 0).
        """
        x, y, depth = spheres.centre.T
        radius = spheres.radius
        first = self.slice_of(np.maximum(depth - radius, self.bounds[0]))
        last = self.slice_of(np.minimum(depth + radius, self.bounds[-1]))
        span = last - first + 1
        light = np.repeat(np.arange(len(radius)), span)
        slices = first[light] + np.arange(len(light)) - np.repeat(np.cumsum(span) - span, span)
        lo, hi = self.bounds[slices], self.bounds[slices + 1]
        d, r = depth[light], radius[light]
        gap = np.maximum(np.maximum(lo - d, d - hi), 0.0)
        section = np.sqrt(np.maximum(r * r - gap * gap, 0.0))
        near, far = np.maximum(lo, d - r), np.minimum(hi, d + r)
        rect = []
        for axis, coordinate in ((0, x[light]), (1, y[light])):
            low, high = coordinate - section, coordinate + section
            ndc = [self.volume.ndc(c, z, axis) for c in (low, high) for z in (near, far)]
            first_tile = self._tile(np.minimum(ndc[0], ndc[1]), axis)
            last_tile = self._tile(np.maximum(ndc[2], ndc[3]), axis)
            rect.append((first_tile, last_tile))
        (x0, x1), (y0, y1) = rect
        tiles_x, tiles_y = self.tiles
        keep = (x1 >= 0) & (x0 <= tiles_x - 1) & (y1 >= 0) & (y0 <= tiles_y - 1)

        def clip(values, count):
            return np.clip(values[keep], 0, count - 1).astype(np.int64)

        return _Pairs(
            light[keep],
            slices[keep],
            clip(x0, tiles_x),
            clip(x1, tiles_x),
            clip(y0, tiles_y),
            clip(y1, tiles_y),
        )

    def estimate_list_length(self, pairs: _Pairs) -> float:
        """Mean over tiles of the longest list in the tile's column of slices (an upper bound
        of the lights a fragment there loops over), from the rectangles alone."""
        tiles_x, tiles_y = self.tiles
        shape = (self.slices, tiles_y + 1, tiles_x + 1)
        corners = np.zeros(shape, np.int64).reshape(-1)
        for ys, xs, sign in (
            (pairs.y0, pairs.x0, 1),
            (pairs.y0, pairs.x1 + 1, -1),
            (pairs.y1 + 1, pairs.x0, -1),
            (pairs.y1 + 1, pairs.x1 + 1, 1),
        ):
            flat = (pairs.slice * shape[1] + ys) * shape[2] + xs
            corners += sign * np.bincount(flat, minlength=corners.size)
        counts = corners.reshape(shape).cumsum(axis=1).cumsum(axis=2)[:, :tiles_y, :tiles_x]
        return float(counts.max(axis=0).mean())

    def build(self, spheres: _Spheres, pairs: _Pairs, record, is_spot) -> ClusterLists:
        """Expand the rectangles into clusters, keep those whose bounding box the sphere
        meets, and sort them into per-cluster lists (points, then spots, record order)."""
        tiles_x, tiles_y = self.tiles
        width = pairs.x1 - pairs.x0 + 1
        area = pairs.areas
        owner = np.repeat(np.arange(len(area)), area)
        offset = np.arange(len(owner)) - np.repeat(np.cumsum(area) - area, area)
        column = pairs.x0[owner] + offset % width[owner]
        row = pairs.y0[owner] + offset // width[owner]
        slices = pairs.slice[owner]
        light = pairs.light[owner]
        touches = self._sphere_meets_cell(spheres, light, slices, column, row)
        light, cluster = light[touches], ((slices * tiles_y + row) * tiles_x + column)[touches]
        # Stable: within a cluster, lights stay in generation order, which is record order.
        by_cluster = np.argsort(cluster, kind="stable")
        cluster, light = cluster[by_cluster], light[by_cluster]
        total = self.slices * tiles_y * tiles_x
        spots = is_spot[light]
        point_count = np.bincount(cluster[~spots], minlength=total)
        spot_count = np.bincount(cluster[spots], minlength=total)
        first = np.cumsum(point_count + spot_count) - point_count - spot_count
        cells = np.zeros((total, 4), np.uint32)
        cells[:, 0], cells[:, 1], cells[:, 2] = first, point_count, spot_count
        scale, bias = self.depth_map()
        return ClusterLists(
            self.tile_size,
            self.tiles,
            self.slices,
            self.logarithmic,
            scale,
            bias,
            cells.reshape(self.slices * tiles_y, tiles_x, 4),
            record[light].astype(np.uint32),
        )

    def _sphere_meets_cell(self, spheres, light, slices, column, row) -> np.ndarray:
        """Whether each light's sphere meets the view-space bounding box of a cluster."""
        lo, hi = self.bounds[slices], self.bounds[slices + 1]
        centre, radius = spheres.centre[light], spheres.radius[light]
        distance = np.maximum(np.maximum(lo - centre[:, 2], centre[:, 2] - hi), 0.0) ** 2
        for axis, index in ((0, column), (1, row)):
            edges = self.x_edges if axis == 0 else self.y_edges
            a, b = edges[index], edges[index + 1]
            if self.volume.perspective:  # the cell spans slope * depth for depth in [lo, hi]
                low = np.minimum(a * lo, a * hi)
                high = np.maximum(b * lo, b * hi)
            else:
                low, high = a, b
            c = centre[:, axis]
            distance += np.maximum(np.maximum(low - c, c - high), 0.0) ** 2
        return distance <= radius * radius
