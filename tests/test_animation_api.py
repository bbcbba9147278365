"""The Animatable API on nodes, lights, cameras, materials and scenes; scene-wide evaluation."""

from __future__ import annotations

import numpy as np
import pytest

import luciole as lc
from luciole.animation import Animatable, animatables, animation_duration, evaluate_scene
from luciole.errors import AnimationError
from luciole.math import quat_from_axis_angle
from luciole.reference.interpolation import same_rotation


def triangle():
    return lc.geometry.Geometry([(0, 0, 0), (1, 0, 0), (0, 1, 0)])


class Haze(Animatable):
    """Stands in for effects that land later (fog, outline): any Animatable attribute."""

    def __init__(self):
        self.density = 0.1


# -- transform keys --------------------------------------------------------------------------
def test_add_keyframe_gives_each_component_its_own_track():
    node = lc.Node("head")
    node.add_keyframe(2.0, translation=(2, 0, 0))
    node.add_keyframe(0.0, translation=(0, 0, 0), scale=1.0)  # out of order: sorted
    node.add_keyframe(1.0, rotation=quat_from_axis_angle((0, 1, 0), 90))
    names = [t.name for t in node.tracks]
    assert names == ["head.translation", "head.scale", "head.rotation"]
    assert node.track("translation").times.tolist() == [0.0, 2.0]
    assert node.track("scale").values.tolist() == [[1.0, 1.0, 1.0]]
    node.evaluate_animation(1.0)
    assert node.translation.tolist() == [1.0, 0.0, 0.0]
    assert same_rotation(node.rotation, quat_from_axis_angle((0, 1, 0), 90))


def test_duplicate_keyframe_is_an_error_and_adds_nothing():
    node = lc.Node("head")
    node.add_keyframe(1.0, rotation=(0, 0, 0, 1))
    with pytest.raises(AnimationError, match=r"track 'head.rotation': a key already exists at t=1"):
        node.add_keyframe(1.0, translation=(5, 0, 0), rotation=(0, 1, 0, 0))
    assert node.track("translation") is None or len(node.track("translation")) == 0
    assert len(node.track("rotation")) == 1


def test_add_keyframe_needs_a_component_and_a_transform():
    with pytest.raises(AnimationError, match="needs a translation, rotation or scale"):
        lc.Node("head").add_keyframe(0.0)
    with pytest.raises(AnimationError, match="PhongMaterial has no property 'translation'"):
        lc.PhongMaterial().add_keyframe(0.0, translation=(0, 0, 0))


def test_add_keyframe_matrix_decomposes_in_either_argument_order():
    node = lc.Node("arm")
    m0 = lc.translation(1, 2, 3) @ lc.rotation(90, (0, 0, 1)) @ lc.scaling(2)
    node.add_keyframe_matrix(0.0, m0)
    node.add_keyframe_matrix(lc.translation(3, 2, 3), 1.0)  # the report's (matrix, time)
    node.evaluate_animation(0.0)
    np.testing.assert_allclose(node.matrix, m0, atol=1e-12)
    node.evaluate_animation(1.0)
    np.testing.assert_allclose(node.matrix, lc.translation(3, 2, 3), atol=1e-12)
    node.evaluate_animation(0.5)
    np.testing.assert_allclose(node.translation, (2, 2, 3))
    np.testing.assert_allclose(node.scale, (1.5, 1.5, 1.5))
    assert same_rotation(node.rotation, quat_from_axis_angle((0, 0, 1), 45))


def test_add_keyframe_matrix_with_shear_names_object_and_time():
    shear = np.eye(4)
    shear[0, 1] = 0.5
    with pytest.raises(AnimationError, match=r"arm: keyframe at t=2.0: .*shear"):
        lc.Node("arm").add_keyframe_matrix(2.0, shear)


def test_geometry_keyframes_move_only_the_geometry():
    parent = lc.Mesh(triangle(), name="body")
    child = parent.add(lc.Node("hand", translation=(1, 0, 0)))
    parent.add_geometry_keyframe(0.0, scale=1.0)
    parent.add_geometry_keyframe_matrix(1.0, lc.scaling(3) @ lc.rotation(30, (1, 0, 0)))
    parent.evaluate_animation(1.0)
    np.testing.assert_allclose(parent.geometry_scale, (3, 3, 3))
    assert same_rotation(parent.geometry_rotation, quat_from_axis_angle((1, 0, 0), 30))
    np.testing.assert_allclose(child.world_matrix, lc.translation(1, 0, 0))
    assert {t.property for t in parent.tracks} == {"geometry_scale", "geometry_rotation",
                                                   "geometry_translation"}  # fmt: skip


# -- any numeric property --------------------------------------------------------------------
def test_animate_any_numeric_property():
    light = lc.PointLight(name="lamp")
    light.animate("diffuse", [0, 2], [(1, 0, 0), (0, 0, 1)])
    light.animate("linear", [0, 1], [0.0, 1.0])
    spot = lc.SpotLight()
    spot.animate("outer_angle", [0, 1], [30.0, 40.0])
    material = lc.PhongMaterial()
    track = material.animate("shininess", [0, 1], [1.0, 101.0], "step")
    camera = lc.PerspectiveCamera()
    camera.animate("fov", [0, 1], [30.0, 90.0])
    scene = lc.Scene()
    scene.animate("background", [0, 1], [0.0, 1.0])  # a number broadcasts to grey
    for obj in (light, spot, material, camera, scene):
        obj.evaluate_animation(0.5)
    assert light.diffuse.tolist() == [0.75, 0.0, 0.25] and light.linear == 0.5
    assert spot.outer_angle == 35.0 and material.shininess == 1.0 and camera.fov == 60.0
    assert scene.background.tolist() == [0.5, 0.5, 0.5]
    assert isinstance(track, lc.animation.Track) and material.tracks == (track,)


def test_position_is_the_translation_and_animate_replaces_a_track():
    light = lc.PointLight(name="lamp")
    light.add_keyframe(0.0, translation=(1, 1, 1))
    track = light.animate("position", [0, 1], [(0, 0, 0), (4, 0, 0)])
    assert track.property == "translation" and light.tracks == (track,)
    light.evaluate_animation(0.25)
    assert light.position.tolist() == [1.0, 0.0, 0.0] == light.translation.tolist()
    assert light.track("position") is track


def test_tracks_is_read_only_and_clear_animation():
    node = lc.Node()
    node.animate("translation", [0, 1], [(0, 0, 0), (1, 1, 1)])
    assert isinstance(node.tracks, tuple)
    with pytest.raises(AttributeError):
        node.tracks = ()
    node.clear_animation()
    assert node.tracks == ()
    node.translation = (7, 7, 7)
    node.evaluate_animation(1.0)
    assert node.translation.tolist() == [7, 7, 7]


def test_add_track_checks_the_target():
    a, b = lc.Node("a"), lc.Node("b")
    track = lc.animation.Track(a, "translation", [0], [(1, 2, 3)])
    with pytest.raises(AnimationError, match="track 'a.translation' animates a, not b"):
        b.add_track(track)
    assert a.add_track(track) is track


def test_spot_cone_angles_are_applied_together():
    """Written one at a time, inner 50 > old outer 30 would be rejected mid-way."""
    spot = lc.SpotLight(inner_angle=20, outer_angle=30)
    spot.animate("inner_angle", [0, 1], [20.0, 50.0])
    spot.animate("outer_angle", [0, 1], [30.0, 60.0])
    spot.evaluate_animation(1.0)
    assert (spot.inner_angle, spot.outer_angle) == (50.0, 60.0)
    spot.evaluate_animation(0.0)  # and back: outer 30 < old inner 50 the other way
    assert (spot.inner_angle, spot.outer_angle) == (20.0, 30.0)


def test_attenuation_and_clip_groups_are_applied_together():
    light = lc.PointLight(constant=1.0, linear=0.0, quadratic=0.0)
    light.animate("constant", [0, 1], [1.0, 0.0])
    light.animate("linear", [0, 1], [0.0, 1.0])  # constant 0 alone (with linear 0) is invalid
    light.evaluate_animation(1.0)
    assert (light.constant, light.linear) == (0.0, 1.0)
    camera = lc.PerspectiveCamera(near=0.1, far=10.0)
    camera.animate("near", [0, 1], [0.1, 20.0])
    camera.animate("far", [0, 1], [10.0, 50.0])
    camera.evaluate_animation(1.0)
    assert (camera.near, camera.far) == (20.0, 50.0)


def test_rejected_interpolated_value_names_tracks_and_time():
    light = lc.PointLight(name="lamp")
    # Catmull-Rom overshoots below zero between the second and third keys.
    light.animate("diffuse", [0, 1, 2, 3], [0.0, 1.0, 0.0, 0.0], "smooth")
    with pytest.raises(AnimationError, match=r"lamp: animated values at t=2.5 .*'lamp.diffuse'"):
        light.evaluate_animation(2.5)
    spot = lc.SpotLight(name="spot", inner_angle=20, outer_angle=30)
    spot.animate("inner_angle", [0, 1], [20.0, 40.0])
    with pytest.raises(AnimationError, match=r"spot: .*t=1.*'spot.inner_angle'.*must not exceed"):
        spot.evaluate_animation(1.0)


# -- scene-wide ------------------------------------------------------------------------------
def build_scene():
    scene = lc.Scene(duration=4.0)
    shared = lc.PhongMaterial()
    shared.animate("shininess", [0, 4], [0.0, 40.0])
    a = scene.add(lc.Mesh(triangle(), shared, name="a"))
    b = a.add(lc.Mesh(triangle(), shared, name="b"))
    b.add_keyframe(0, rotation=(0, 0, 0, 1))
    b.add_keyframe(2, rotation=quat_from_axis_angle((0, 1, 0), 170), scale=2)
    a.add_keyframe(0, translation=(0, 0, 0))
    a.add_keyframe(3, translation=(3, 0, 0))
    a.track("translation").interpolation = "smooth"
    a.outline = Haze()
    a.outline.animate("density", [0, 1], [0.0, 1.0], loop="pingpong")
    scene.fog = Haze()
    scene.fog.animate("density", [1, 2], [0.5, 0.25])
    scene.animate("background", [0, 2], [(1, 1, 1), (0, 0, 0)])
    scene.camera = lc.PerspectiveCamera()  # not in the hierarchy, still animated
    scene.camera.animate("fov", [0, 4], [40.0, 80.0])
    return scene


def snapshot(scene):
    a = scene.find("a")
    b = scene.find("b")
    return np.concatenate([
        a.translation, b.rotation, b.scale, [a.material.shininess, a.outline.density,
        scene.fog.density, scene.camera.fov], scene.background,
    ])  # fmt: skip


def test_evaluate_scene_reaches_every_animatable():
    scene = build_scene()
    found = animatables(scene)
    assert len(found) == 7  # scene, a, b, shared material once, outline, fog, camera
    assert evaluate_scene(scene, 1.5) == 1.5
    assert scene.find("a").material.shininess == 15.0
    assert scene.find("a").outline.density == 0.5
    assert scene.fog.density == 0.375
    assert scene.camera.fov == 55.0
    assert scene.background.tolist() == [0.25, 0.25, 0.25]


def test_scene_duration_loops_the_clock():
    scene = build_scene()
    assert evaluate_scene(scene, 9.5) == 1.5
    looped = snapshot(scene)
    evaluate_scene(scene, 1.5)
    np.testing.assert_array_equal(snapshot(scene), looped)


def test_evaluate_scene_is_deterministic():
    times = np.linspace(0.0, 11.0, 23)
    fresh = []
    for t in times:
        scene = build_scene()
        evaluate_scene(scene, t)
        fresh.append(snapshot(scene))
    scene = build_scene()
    for i in np.random.default_rng(1).permutation(len(times)):
        evaluate_scene(scene, times[i])
        np.testing.assert_array_equal(snapshot(scene), fresh[i])


def test_evaluate_scene_rejects_nan():
    with pytest.raises(AnimationError, match="animation time must be finite"):
        evaluate_scene(build_scene(), float("nan"))


def test_animation_duration():
    scene = build_scene()
    assert animation_duration(scene) == 4.0
    scene.duration = None
    assert animation_duration(scene) == 4.0  # the material's and camera's last key
    scene.camera.clear_animation()
    scene.find("a").material.clear_animation()
    assert animation_duration(scene) == 3.0
    assert animation_duration(lc.Scene()) == 0.0


def test_exercise_5_light():
    """The report's exercise 5: a white point light sweeping x = 5, -5, 5, -5."""
    scene = lc.Scene(background=0.8)
    light = scene.add(lc.PointLight(diffuse=2.0, specular=2.0, constant=1.0, linear=0.5,
                                    quadratic=0.0))  # fmt: skip
    light.add_keyframe_matrix(lc.translation(5, 0, 2), 0.0)
    light.add_keyframe_matrix(lc.translation(-5, 0, 2), 1.0)
    light.add_keyframe_matrix(lc.translation(5, 0, 2), 2.0)
    light.add_keyframe_matrix(lc.translation(-5, 0, 2), 3.0)
    expected = {0.0: 5.0, 0.5: 0.0, 1.0: -5.0, 1.25: -2.5, 2.0: 5.0, 3.0: -5.0, 3.5: -5.0, 60: -5.0}
    for t, x in expected.items():
        evaluate_scene(scene, t)
        assert light.position == pytest.approx((x, 0.0, 2.0), abs=1e-12)
        assert light.world_position == pytest.approx((x, 0.0, 2.0), abs=1e-12)
    assert animation_duration(scene) == 3.0
    assert (light.constant, light.linear, light.quadratic) == (1.0, 0.5, 0.0)
