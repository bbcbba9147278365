"""Cluster lists on the CPU (no GL): conservative against brute force, in every camera case."""

from __future__ import annotations

import math

import numpy as np
import pytest

import luciole as lc
from luciole.reference.phong import spot_factor
from luciole.render.clusters import ClusterSettings, bounding_spheres, plan_lights
from luciole.render.light_packing import field_slice, pack_lights
from luciole.render.view_volume import view_volume

VIEWPORT = (320, 180)
SETTINGS = ClusterSettings(tile_size=32, slices=12, max_list_fraction=1.0)


def _perspective(position=(0, 6, 12), target=(0, 0, 0), **kw):
    return lc.PerspectiveCamera(fov=50.0, position=position, target=target, far=60.0, **kw)


def _orthographic():
    return lc.OrthographicCamera(height=16.0, position=(0, 10, 10), target=(0, 0, 0), far=40.0)


def _random_lights(rng, count, spread=10.0, spots=True):
    lights = []
    for k in range(count):
        position = rng.uniform(-spread, spread, 3)
        reach = float(rng.uniform(0.5, 4.0))
        if spots and k % 3 == 0:
            lights.append(
                lc.SpotLight(
                    position=position,
                    direction=rng.normal(size=3),
                    ambient=0.0 if k % 2 else 0.1,
                    inner_angle=10.0,
                    outer_angle=float(rng.uniform(15, 90)),
                    range=reach,
                )
            )
        else:
            lights.append(lc.PointLight(position=position, range=reach))
    return lights


def _sample_points(camera, count, rng):
    """Random visible points: a pixel centre and a view depth in [near, far], in world space,
    with the pixel they fall in (from the bottom-left, as gl_FragCoord)."""
    width, height = VIEWPORT
    px = rng.integers(0, width, count)
    py = rng.integers(0, height, count)
    ndc = np.stack([(px + 0.5) / width * 2 - 1, (py + 0.5) / height * 2 - 1], axis=1)
    projection = camera.projection_matrix(width / height)
    depth = np.exp(rng.uniform(np.log(camera.near), np.log(camera.far), count))
    if projection[3, 3] == 0:  # perspective: x = ndc / P00 * depth
        xy = ndc / np.array([projection[0, 0], projection[1, 1]]) * depth[:, None]
    else:
        xy = (ndc - projection[:2, 3]) / np.array([projection[0, 0], projection[1, 1]])
    view_points = np.column_stack([xy, -depth, np.ones(count)])
    world = (np.linalg.inv(camera.view_matrix) @ view_points.T).T[:, :3]
    return world, depth, px, py


def _reaches(light, points):
    """Whether the light adds anything at the points (the reference's own rule)."""
    distance = np.linalg.norm(points - light.world_position, axis=1)
    inside = distance < light.effective_range
    if isinstance(light, lc.SpotLight) and not np.any(light.ambient):
        to_light = (light.world_position - points) / distance[:, None]
        cos_theta = to_light @ -light.world_direction
        cone = spot_factor(
            cos_theta,
            math.cos(math.radians(light.inner_angle)),
            math.cos(math.radians(light.outer_angle)),
        )
        inside &= cone > 0
    return inside


def _listed(plan, px, py, depth):
    """The record indices listed in the cluster of each sample, as the shader finds it."""
    lists = plan.lists
    tx = np.minimum(px // lists.tile_size, lists.tiles[0] - 1)
    ty = np.minimum(py // lists.tile_size, lists.tiles[1] - 1)
    mapped = np.log(depth) if lists.logarithmic else depth
    s = np.floor(mapped * lists.depth_scale + lists.depth_bias).astype(int)
    out = []
    for x, y, k in zip(tx, ty, s, strict=True):
        if not 0 <= k < lists.slices:
            out.append(set())
            continue
        first, points, spots, _ = lists.cells[k * lists.tiles[1] + y, x]
        out.append(set(lists.indices[first : first + points + spots].tolist()))
    return out


def _check_conservative(lights, camera, seed=0, samples=4000):
    packed = pack_lights(lights)
    projection = camera.projection_matrix(VIEWPORT[0] / VIEWPORT[1])
    plan = plan_lights(packed, camera.view_matrix, projection, VIEWPORT, SETTINGS)
    assert plan.lists is not None
    ordered = sorted(lights, key=lambda light: isinstance(light, lc.SpotLight))  # record order
    rng = np.random.default_rng(seed)
    points, depth, px, py = _sample_points(camera, samples, rng)
    listed = _listed(plan, px, py, depth)
    position_of = {int(original): new for new, original in enumerate(plan.order)}
    first_listed = {
        "point": plan.global_point_count,
        "spot": plan.point_count + plan.global_spot_count,
    }
    missed = 0
    for original, light in enumerate(ordered):
        reach = _reaches(light, points)
        if not reach.any():
            continue
        new = position_of[original]
        looped = plan.point_count + plan.spot_count  # the culled ones come after
        assert new < looped, f"light {original} reaches a visible point but was culled"
        kind = "spot" if isinstance(light, lc.SpotLight) else "point"
        global_end = (
            plan.global_point_count
            if kind == "point"
            else plan.point_count + plan.global_spot_count
        )
        start = 0 if kind == "point" else plan.point_count
        if start <= new < global_end:
            continue  # looped by every fragment
        assert new >= first_listed[kind]
        missed += sum(1 for i in np.flatnonzero(reach) if new not in listed[i])
    assert missed == 0
    return plan


@pytest.mark.parametrize("camera", [_perspective(), _orthographic()], ids=["perspective", "ortho"])
def test_lists_hold_every_light_that_reaches_a_sample(camera):
    lights = _random_lights(np.random.default_rng(3), 120)
    plan = _check_conservative(lights, camera)
    counts = plan.lists.counts()
    assert 0 < counts.mean() < 0.5 * len(lights)  # and the lists are much shorter than all


def test_lights_behind_the_camera_and_across_the_near_plane():
    camera = _perspective(position=(0, 1, 0), target=(0, 1, -10))  # looking along -z
    lights = [
        lc.PointLight(position=(0, 1, 5), range=3.0),  # wholly behind: culled
        lc.PointLight(position=(0, 1, 0.5), range=2.0),  # around the eye, across the near plane
        lc.PointLight(position=(3, 1, 1.0), range=3.5),  # behind, reaching forward past near
        lc.PointLight(position=(0, 1, -20), range=4.0),
        lc.PointLight(position=(50, 1, -5), range=2.0),  # far off to the side: culled
        lc.SpotLight(position=(0, 3, 2), direction=(0, -1, -1), outer_angle=30, range=6.0),
    ]
    plan = _check_conservative(lights, camera, samples=6000)
    assert plan.culled_count == 2


def test_a_light_holding_the_view_is_global_and_infinite_lights_too():
    camera = _perspective()
    lights = [
        lc.PointLight(position=(0, 0, 0), range=500.0),
        lc.PointLight(position=(1, 0, 0), range=math.inf),
        lc.PointLight(position=(2, 0, 0), range=2.0),
        lc.SpotLight(position=(0, 5, 0), range=math.inf),
        lc.SpotLight(position=(0, 5, 0), range=1.5),
    ]
    plan = _check_conservative(lights, camera)
    assert (plan.global_point_count, plan.point_count) == (2, 3)
    assert (plan.global_spot_count, plan.spot_count) == (1, 2)
    # The global lights come first in each kind; directional lights are untouched.
    np.testing.assert_array_equal(plan.order, [0, 1, 2, 3, 4])


def test_record_order_puts_global_before_listed_and_culled_last():
    camera = _perspective(position=(0, 1, 0), target=(0, 1, -10))
    lights = [
        lc.DirectionalLight(),
        lc.PointLight(position=(0, 1, -5), range=2.0),  # listed
        lc.PointLight(position=(0, 1, 40), range=2.0),  # culled
        lc.PointLight(position=(0, 1, -5), range=math.inf),  # global
    ]
    packed = pack_lights(lights)
    plan = plan_lights(packed, camera.view_matrix, camera.projection_matrix(16 / 9), VIEWPORT)
    np.testing.assert_array_equal(plan.order, [0, 3, 1, 2])
    assert (plan.point_count, plan.global_point_count, plan.culled_count) == (2, 1, 1)


def test_range_zero_lights_are_culled():
    camera = _perspective()
    packed = pack_lights([lc.PointLight(range=0.0), lc.PointLight(range=1.0)])
    plan = plan_lights(packed, camera.view_matrix, camera.projection_matrix(16 / 9), VIEWPORT)
    assert plan.culled_count == 1 and plan.point_count == 1


def test_lists_are_skipped_when_they_would_not_be_shorter():
    """Lights that each reach most of what is seen: the all-lights loop is cheaper."""
    camera = _perspective()
    lights = [lc.PointLight(position=(x, 0, 0), range=25.0) for x in np.linspace(-2, 2, 16)]
    packed = pack_lights(lights)
    plan = plan_lights(packed, camera.view_matrix, camera.projection_matrix(16 / 9), VIEWPORT)
    assert plan.lists is None and plan.estimate > 8
    assert plan.point_count == 16


def test_lists_match_a_brute_force_test_of_every_cluster():
    """Per cluster: every light whose range sphere holds a point of a dense grid over the cell
    is listed, and every listed light's sphere meets the cell's bounding box."""
    camera = _perspective()
    lights = _random_lights(np.random.default_rng(5), 40, spots=False)
    packed = pack_lights(lights)
    projection = camera.projection_matrix(VIEWPORT[0] / VIEWPORT[1])
    plan = plan_lights(packed, camera.view_matrix, projection, VIEWPORT, SETTINGS)
    lists, volume = plan.lists, view_volume(projection)
    centres, radii = bounding_spheres(packed.records[plan.order], np.zeros(len(plan.order), bool))
    view = camera.view_matrix
    centres = centres @ view[:3, :3].T + view[:3, 3]
    centres[:, 2] *= -1  # (x, y, depth)
    ranged = np.arange(plan.global_point_count, plan.point_count)
    bounds = np.exp((np.arange(lists.slices + 1) - lists.depth_bias) / lists.depth_scale)
    size, (tiles_x, tiles_y) = lists.tile_size, lists.tiles
    width, height = VIEWPORT
    steps = np.linspace(0.0, 1.0, 6)
    for s in range(lists.slices):
        depth = bounds[s] + (bounds[s + 1] - bounds[s]) * steps
        for ty in range(tiles_y):
            ny = np.array([ty * size, min((ty + 1) * size, height)]) / height * 2 - 1
            sy = volume.edges(ny, 1)
            for tx in range(tiles_x):
                first, points, spots, _ = lists.cells[s * tiles_y + ty, tx]
                listed = set(lists.indices[first : first + points].tolist())
                assert spots == 0
                nx = np.array([tx * size, min((tx + 1) * size, width)]) / width * 2 - 1
                sx = volume.edges(nx, 0)
                gx, gy, gd = np.meshgrid(
                    sx[0] + (sx[1] - sx[0]) * steps, sy[0] + (sy[1] - sy[0]) * steps, depth
                )
                samples = np.column_stack([(gx * gd).ravel(), (gy * gd).ravel(), gd.ravel()])
                gap = np.linalg.norm(samples[None] - centres[ranged, None], axis=2).min(axis=1)
                assert set(ranged[gap < radii[ranged]].tolist()) <= listed, (s, ty, tx)
                box_lo = [min(sx[0] * depth[0], sx[0] * depth[-1]),
                          min(sy[0] * depth[0], sy[0] * depth[-1]), depth[0]]  # fmt: skip
                box_hi = [max(sx[1] * depth[0], sx[1] * depth[-1]),
                          max(sy[1] * depth[0], sy[1] * depth[-1]), depth[-1]]  # fmt: skip
                for index in listed:
                    outside = np.maximum(np.subtract(box_lo, centres[index]), 0)
                    outside = np.maximum(outside, np.subtract(centres[index], box_hi))
                    assert np.linalg.norm(outside) <= radii[index] * 1.01 + 1e-3


def test_spot_bounding_sphere_holds_its_cone():
    rng = np.random.default_rng(2)
    for outer in (5.0, 30.0, 44.0, 46.0, 60.0, 90.0):
        spot = lc.SpotLight(
            position=(1, 2, 3),
            direction=(1, -1, 0.5),
            inner_angle=outer,
            outer_angle=outer,
            range=4,
        )
        packed = pack_lights([spot])
        (centre,), (radius,) = bounding_spheres(packed.records, np.array([True]))
        directions = rng.normal(size=(20000, 3))
        directions /= np.linalg.norm(directions, axis=1, keepdims=True)
        points = spot.world_position + directions * rng.uniform(0, 4, (20000, 1))
        lit = _reaches(spot, points)
        assert lit.any()
        assert np.linalg.norm(points[lit] - centre, axis=1).max() <= radius * (1 + 1e-9)
        assert radius <= 4.0 * (1 + 1e-9)
    range_field = pack_lights([spot]).records[0, field_slice("range")]
    assert range_field == pytest.approx(4.0)


def test_listed_lights_are_copies_of_their_records_after_the_records():
    from luciole.gl.cluster_textures import cluster_records

    camera = _perspective()
    packed = pack_lights(_random_lights(np.random.default_rng(8), 50))
    projection = camera.projection_matrix(VIEWPORT[0] / VIEWPORT[1])
    plan = plan_lights(packed, camera.view_matrix, projection, VIEWPORT, SETTINGS)
    records = packed.records[plan.order]
    stored, cells = cluster_records(records, plan.lists)
    np.testing.assert_array_equal(stored[: len(records)], records)
    flat, original = cells.reshape(-1, 4), plan.lists.cells.reshape(-1, 4)
    for cell, before in zip(flat, original, strict=True):
        first, points, spots, _ = (int(v) for v in cell)
        assert first == before[0] + len(records)
        listed = plan.lists.indices[before[0] : before[0] + points + spots]
        np.testing.assert_array_equal(stored[first : first + points + spots], records[listed])
