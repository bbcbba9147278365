"""The cluster grid of one frame and the per-cluster light lists (NumPy only).

Tiles of ``tile_size`` pixels (from the bottom-left, as ``gl_FragCoord``) times depth slices,
exponential in view depth for a perspective camera and linear for an orthographic one, between
the nearest and farthest depths the listed lights reach. A light is listed in a cluster when
its bounding sphere meets the cluster's view-space bounding box; the candidates come from the
tile rectangle the sphere covers in each slice it crosses (:meth:`ClusterGrid.slice_rectangles`),
which also gives the cheap per-pixel estimate the clustering decision is made on.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from luciole.render.view_volume import ViewVolume


@dataclass
class Spheres:
    """Bounding spheres in view space: centre (n, 3) as (x, y, depth), radius (n,)."""

    centre: np.ndarray
    radius: np.ndarray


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
class SlicePairs:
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
class ClusterGrid:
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
    def for_lights(cls, volume, viewport, settings, spheres: Spheres) -> ClusterGrid:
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

    def slice_rectangles(self, spheres: Spheres) -> SlicePairs:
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

        return SlicePairs(
            light[keep],
            slices[keep],
            clip(x0, tiles_x),
            clip(x1, tiles_x),
            clip(y0, tiles_y),
            clip(y1, tiles_y),
        )

    def estimate_list_length(self, pairs: SlicePairs) -> float:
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

    def build(self, spheres: Spheres, pairs: SlicePairs, record, is_spot) -> ClusterLists:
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
        total = self.slices * tiles_y * tiles_x
        # NumPy's stable sort is a radix sort for 16-bit keys: ten times faster here.
        key = cluster.astype(np.uint16) if total <= np.iinfo(np.uint16).max + 1 else cluster
        by_cluster = np.argsort(key, kind="stable")
        cluster, light = cluster[by_cluster], light[by_cluster]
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

    def _cell_bounds(self, axis: int) -> tuple[np.ndarray, np.ndarray]:
        """Per (slice, column or row): the low and high view-space bound of the cells."""
        edges = self.x_edges if axis == 0 else self.y_edges
        a, b = edges[None, :-1], edges[None, 1:]
        if not self.volume.perspective:
            shape = (self.slices, len(edges) - 1)
            return np.broadcast_to(a, shape), np.broadcast_to(b, shape)
        lo, hi = self.bounds[:-1, None], self.bounds[1:, None]
        # the cell spans slope * depth for depth in [lo, hi]
        return np.minimum(a * lo, a * hi), np.maximum(b * lo, b * hi)

    def _sphere_meets_cell(self, spheres, light, slices, column, row) -> np.ndarray:
        """Whether each light's sphere meets the view-space bounding box of a cluster."""
        centre = spheres.centre[light]
        depth = centre[:, 2]
        gap = np.maximum(
            np.maximum(self.bounds[slices] - depth, depth - self.bounds[slices + 1]), 0.0
        )
        distance = gap * gap
        for axis, index in ((0, column), (1, row)):
            low, high = self._cell_bounds(axis)
            flat = slices * low.shape[1] + index
            c = centre[:, axis]
            gap = np.maximum(np.maximum(low.reshape(-1)[flat] - c, c - high.reshape(-1)[flat]), 0.0)
            distance += gap * gap
        radius = spheres.radius[light]
        return distance <= radius * radius
