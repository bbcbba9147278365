"""Shadow atlas allocation and the fitted light volumes: pure NumPy, no GL."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from luciole.math.transforms import look_at_view, perspective
from luciole.render.shadow_atlas import allocate_atlas
from luciole.render.shadow_fitting import (
    CUBE_FACES,
    cascade_count,
    cascade_splits,
    clip_box,
    cube_views,
    directional_views,
    shadowed_depth_range,
    spot_view,
)


def _overlap(a, b) -> bool:
    (ax, ay, asz), (bx, by, bsz) = a, b
    return ax < bx + bsz and bx < ax + asz and ay < by + bsz and by < ay + asz


@settings(max_examples=60, deadline=None)
@given(st.lists(st.sampled_from([64, 128, 256, 512, 1024, 2048]), min_size=1, max_size=20))
def test_atlas_squares_never_overlap_and_fit(sizes):
    allocation = allocate_atlas(sizes)
    assert len(allocation.rects) == len(sizes)
    for (x, y, side), size in zip(allocation.rects, sizes, strict=True):
        assert side == size // allocation.scale
        assert x >= 0 and x + side <= allocation.width and y >= 0 and y + side <= allocation.height
    for a, b in itertools.combinations(allocation.rects, 2):
        assert not _overlap(a, b)
    # the smallest atlas of the two shapes: half of it could not hold the maps
    area = sum((s // allocation.scale) ** 2 for s in sizes)
    assert allocation.texels < 4 * area or allocation.width == max(sizes)


def test_atlas_examples():
    assert (allocate_atlas([2048]).width, allocate_atlas([2048]).height) == (2048, 2048)
    cube = allocate_atlas([1024] * 6)  # a point light's faces: 4096 x 2048, not 4096 square
    assert (cube.width, cube.height) == (4096, 2048)
    crowded = allocate_atlas([8192] * 3, max_side=8192)
    assert crowded.scale == 2 and crowded.width <= 8192


def test_spot_view_centres_the_axis_and_holds_the_cone():
    position, axis = np.array([1.0, 4.0, -2.0]), np.array([0.3, -1.0, 0.2])
    view = spot_view(position, axis, 40.0, 20.0, 1024)
    unit = axis / np.linalg.norm(axis)
    clip = view.view_projection @ np.append(position + 5.0 * unit, 1.0)
    np.testing.assert_allclose(clip[:2] / clip[3], 0.0, atol=1e-9)
    side = np.cross(unit, [0.0, 0.0, 1.0])
    side /= np.linalg.norm(side)
    edge = np.cos(np.radians(40)) * unit + np.sin(np.radians(40)) * side
    clip = view.view_projection @ np.append(position + 5.0 * edge, 1.0)
    assert np.abs(clip[:2] / clip[3]).max() < 1.0
    assert view.depth_scale == 20.0 and view.perspective


def test_cube_faces_hold_their_directions():
    views = cube_views(np.zeros(3), 10.0, 512)
    rng = np.random.default_rng(3)
    for direction in rng.normal(size=(200, 3)):
        axis = int(np.argmax(np.abs(direction)))
        face = 2 * axis + (0 if direction[axis] > 0 else 1)
        assert np.allclose(CUBE_FACES[face][0][axis], np.sign(direction[axis]))
        clip = views[face].view_projection @ np.append(direction, 1.0)
        assert clip[3] > 0 and np.abs(clip[:2] / clip[3]).max() <= 1.0


def test_clip_box_is_the_intersection():
    view = look_at_view((0, 0, 10), (0, 0, 0))
    planes = _planes(perspective(60.0, 1.0, 0.1, 100.0) @ view)
    inside = clip_box((-1, -1, -1), (1, 1, 1), planes)
    assert len(inside) >= 8 and np.abs(inside).max() <= 1 + 1e-9
    assert len(clip_box((50, 50, 50), (51, 51, 51), planes)) == 0
    big = clip_box((-100, -100, -100), (100, 100, 100), planes)  # the frustum's own corners
    depths = -(big @ view[2, :3] + view[2, 3])
    assert depths.min() == pytest.approx(0.1) and depths.max() == pytest.approx(100.0)


def _planes(m):
    return np.stack([m[3] + m[0], m[3] - m[0], m[3] + m[1], m[3] - m[1], m[3] + m[2], m[3] - m[2]])


def _cascades(eye, target=(0, 0, 0), count=3, size=512):
    view = look_at_view(eye, target)
    projection = perspective(50.0, 1.5, 0.1, 500.0)
    low, high = np.array([-100.0, -0.2, -100.0]), np.array([100.0, 2.0, 100.0])
    depth_range = shadowed_depth_range(view, projection, low, high)
    views = directional_views((0.3, -1.0, 0.2), view, projection, low, high, [size] * count,
                              depth_range)  # fmt: skip
    return views, view, projection, depth_range


def test_cascades_cover_their_slices_and_grow():
    views, view, projection, (near, far) = _cascades((0.0, 2.0, 6.0))
    splits = cascade_splits(near, far, 3)
    assert np.all(np.diff(splits) > 0) and splits[-1] == pytest.approx(far)
    widths = [v.texel_scale for v in views]
    assert widths == sorted(widths) and widths[0] < widths[-1] / 4  # the near one is crisp
    # every visible point of the scene box in a cascade's slice lies inside that cascade
    planes = _planes(projection @ view)
    points = clip_box((-100, -0.2, -100), (100, 2.0, 100), planes)
    rng = np.random.default_rng(0)
    samples = points[rng.integers(0, len(points), (400, 4))]
    weights = rng.dirichlet(np.ones(4), 400)
    inside = np.einsum("nk,nkj->nj", weights, samples)  # convex combinations: in the volume
    depths = -(inside @ view[2, :3] + view[2, 3])
    for k, cascade in enumerate(views):
        start = splits[k]
        chosen = inside[(depths >= start) & (depths <= splits[k + 1])]
        clip = np.c_[chosen, np.ones(len(chosen))] @ cascade.view_projection.T
        assert np.abs(clip[:, :3]).max() <= 1.0 + 1e-9


def test_cascade_fit_is_quantized_against_shimmer():
    first, *_ = _cascades((0.0, 2.0, 6.0))
    nudged, *_ = _cascades((0.01, 2.0, 6.0), target=(0.01, 0.0, 0.0))
    for a, b in zip(first, nudged, strict=True):
        assert a.key() == b.key()  # a small move changes nothing: no redraw, no shimmer
    moved, *_ = _cascades((7.0, 2.0, 6.0), target=(7.0, 0.0, 0.0))
    for a, b in zip(first, moved, strict=True):
        assert a.texel_scale == b.texel_scale
        # the map's origin moves by a whole number of texels
        shift = (b.view_projection[:2, 3] - a.view_projection[:2, 3]) / 2.0 * 512
        np.testing.assert_allclose(shift, np.round(shift), atol=1e-6)


def test_cascade_count_grows_with_the_depth_ratio():
    assert cascade_count(1.0, 5.0) == 1
    assert cascade_count(0.5, 30.0) == 2
    assert cascade_count(0.1, 200.0) == 4
    assert cascade_count(0.1, 1e6) == 4
