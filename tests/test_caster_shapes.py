"""Work a shadow map leaves out without changing a pixel: flat casters that shadow nothing
(render/caster_shapes.py) and the filter taps outside a map's casters
(render/shadow_coverage.py)."""

from __future__ import annotations

import numpy as np
import pytest

import luciole as lc
from luciole.render.caster_shapes import (
    caster_shape,
    light_sides,
    shadows_itself,
    shadows_others,
    world_planes,
)
from luciole.render.shadow_coverage import EMPTY_RECT, caster_rect
from luciole.render.shadow_fitting import spot_view


def test_boxes_and_planes_have_shapes_the_rest_none():
    box = caster_shape(lc.geometry.box(2.0, 0.2, 2.0))
    assert box.closed and not box.planar and len(box.planes) == 6
    plane = caster_shape(lc.geometry.plane(4.0, 4.0))
    assert plane.planar and len(plane.planes) == 2  # both sides
    assert caster_shape(lc.geometry.monkey()) is None  # neither convex nor flat
    assert caster_shape(lc.geometry.sphere(1.0)) is None  # over MAX_TRIANGLES


def test_a_floor_shadows_what_lies_beneath_it_only():
    shape = caster_shape(lc.geometry.box(20.0, 0.2, 20.0))
    model = np.eye(4)
    model[:3, 3] = (0.0, -1.2, 0.0)
    planes = world_planes(shape, model)
    sides = light_sides(planes, light_position=(0.0, 3.0, 0.0))
    above = (np.array([[-1.0, -1.1, -1.0]]), np.array([[1.0, 1.0, 1.0]]))  # resting on it
    below = (np.array([[-1.0, -3.0, -1.0]]), np.array([[1.0, -2.0, 1.0]]))
    assert not shadows_others(planes, sides, *above, 1e-6)[0]
    assert shadows_others(planes, sides, *below, 1e-6)[0]
    # The sun along a side face's plane sends no ray through it.
    sideways = light_sides(planes, light_direction=(1.0, -1.0, 0.0) / np.sqrt(2.0))
    assert not shadows_others(planes, sideways, *above, 1e-6)[0]


def test_a_solid_shadows_itself_only_where_the_camera_sees_a_face_turned_from_the_light():
    shape = caster_shape(lc.geometry.box(2.0, 2.0, 2.0))
    planes = world_planes(shape, np.eye(4))
    sides = light_sides(planes, light_position=(0.0, 5.0, 0.0))
    assert not shadows_itself(shape, planes, sides, np.array([0.0, 6.0, 0.5]), 0.1)  # above
    assert shadows_itself(shape, planes, sides, np.array([4.0, 0.0, 0.0]), 0.1)  # a side
    assert shadows_itself(shape, planes, sides, np.array([0.0, 0.0, 0.0]), 0.1)  # inside


def _room(floor_geometry, *, under=False):
    scene = lc.Scene(background=0.1)
    floor = scene.add(lc.Mesh(floor_geometry, lc.materials.PEARL, translation=(0, -0.1, 0)))
    scene.add(lc.Mesh(lc.geometry.monkey(), lc.materials.BRONZE, translation=(-0.8, 0.8, 0)))
    scene.add(lc.Mesh(lc.geometry.box(0.5, 0.5, 0.5), lc.materials.RUBY,
                      translation=(0.9, -0.9 if under else 0.25, 0.3)))  # fmt: skip
    scene.add(lc.PointLight(position=(0.5, 2.5, 1.0), linear=0.2, cast_shadow=True,
                            shadow=lc.Shadow(map_size=256)))  # fmt: skip
    scene.add(lc.DirectionalLight(direction=(-0.3, -1, -0.4), diffuse=0.4, cast_shadow=True,
                                  shadow=lc.Shadow(map_size=256)))  # fmt: skip
    scene.add(lc.SpotLight(position=(-1.0, 3.0, 1.5), direction=(0.3, -1, -0.4),
                           outer_angle=35, inner_angle=25, cast_shadow=True,
                           shadow=lc.Shadow(map_size=256)))  # fmt: skip
    return scene, floor


def _camera():
    return lc.PerspectiveCamera(fov=55.0, position=(0.5, 3.5, 4.5), target=(0.0, 0.0, 0.0))


@pytest.mark.parametrize("geometry", ["box", "plane"])
def test_a_floor_left_out_renders_as_a_floor_that_casts_nothing(make_renderer, geometry):
    """Left out of every map, the floor's frame is bit for bit the frame of the same floor
    with ``cast_shadow = False``; and the shadows on the floor are there."""
    floor_geometry = {"box": lc.geometry.box(6.0, 0.2, 6.0),
                      "plane": lc.geometry.plane(6.0, 6.0)}[geometry]  # fmt: skip
    scene, floor = _room(floor_geometry)
    left_out = make_renderer(96, 72).render(scene, _camera())
    floor.cast_shadow = False
    not_casting = make_renderer(96, 72).render(scene, _camera())
    np.testing.assert_array_equal(left_out, not_casting)
    for light in scene.lights():
        light.cast_shadow = False
    unshadowed = make_renderer(96, 72).render(scene, _camera())
    assert (np.abs(left_out.astype(int) - unshadowed).max(axis=-1) > 20).mean() > 0.03


def test_a_floor_with_something_beneath_it_stays_in_the_maps(make_renderer):
    scene, floor = _room(lc.geometry.box(6.0, 0.2, 6.0), under=True)
    camera = lc.PerspectiveCamera(fov=55.0, position=(3.0, -2.0, 3.0), target=(0.5, -0.9, 0.0))
    renderer = make_renderer(96, 72)
    kept = renderer.render(scene, camera)
    renderer.shadows.leave_out_flat = False
    np.testing.assert_array_equal(kept, make_renderer(96, 72).render(scene, camera))
    floor.cast_shadow = False  # now the box beneath is lit through the floor
    assert np.abs(kept.astype(int) - renderer.render(scene, camera)).max() > 20


@pytest.mark.parametrize("filter_name", ["pcf", "pcss"])
def test_lookups_outside_the_casters_rect_change_no_pixel(make_renderer, filter_name):
    scene, _ = _room(lc.geometry.box(6.0, 0.2, 6.0))
    for light in scene.lights():
        light.shadow = lc.Shadow(
            map_size=256,
            filter=filter_name,
            softness=2.0,
            light_size=2.0 if isinstance(light, lc.DirectionalLight) else 0.3,
        )
    gated = make_renderer(96, 72)
    plain = make_renderer(96, 72)
    plain.shadows.gate_lookups = False
    np.testing.assert_array_equal(gated.render(scene, _camera()), plain.render(scene, _camera()))


def test_the_casters_rect_bounds_their_projection_and_widens_by_the_filter():
    view = spot_view(np.array([0.0, 4.0, 0.0]), np.array([0.0, -1.0, 0.0]), 40.0, 10.0, 256)
    lows, highs = np.array([[-0.5, 0.0, -0.5]]), np.array([[0.5, 1.0, 0.5]])
    narrow = caster_rect(view, lows, highs, 0.0, 256)
    wide = caster_rect(view, lows, highs, 8.0, 256)
    assert narrow[0] < 0.5 < narrow[2] and narrow[1] < 0.5 < narrow[3]
    assert wide[0] == pytest.approx(narrow[0] - 8.0 / 256) and wide[2] > narrow[2]
    assert caster_rect(view, lows[:0], highs[:0], 1.0, 256) == EMPTY_RECT
    behind = caster_rect(view, lows + (0, 5, 0), highs + (0, 5, 0), 1.0, 256)
    assert behind is None  # reaches behind the eye: no rect
