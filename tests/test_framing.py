"""Framing a scene's bounds (luciole.scene.framing): every corner in view, the view tight.

Checked in NumPy through the cameras' own view and projection matrices, then once on the GL
path (the framed object touches no image border and fills the limiting dimension).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import luciole as lc
from luciole.math.quaternion import quat_from_axis_angle
from luciole.scene.framing import (
    animation_samples,
    fit_camera,
    frame_scene,
    scene_bounds,
    scene_corners,
)


def ndc(camera, points, aspect):
    """Normalized device coordinates (N, 3) of world ``points`` seen by ``camera``."""
    homogeneous = np.c_[points, np.ones(len(points))]
    clip = homogeneous @ (camera.projection_matrix(aspect) @ camera.view_matrix).T
    assert np.all(clip[:, 3] > 0), "a point is behind the camera"
    return clip[:, :3] / clip[:, 3:]


def scattered_scene(seed: int) -> lc.Scene:
    """Boxes and spheres at random places, rotations and scales, some under a parent."""
    rng = np.random.default_rng(seed)
    scene = lc.Scene()
    group = scene.add(lc.Node(translation=rng.uniform(-3, 3, 3), scale=rng.uniform(0.5, 2)))
    for k in range(5):
        geometry = lc.geometry.box(*rng.uniform(0.2, 3, 3)) if k % 2 else lc.geometry.sphere(0.7)
        parent = group if k >= 3 else scene
        axis = rng.normal(size=3)
        parent.add(lc.Mesh(geometry, translation=rng.uniform(-6, 6, 3),
                           rotation=quat_from_axis_angle(axis, rng.uniform(0, 180))))  # fmt: skip
    return scene


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("aspect", [16 / 9, 1.0, 0.5])
@pytest.mark.parametrize("kind", ["perspective", "orthographic"])
def test_every_corner_in_view_and_the_view_tight(seed, aspect, kind):
    scene = scattered_scene(seed)
    direction = np.random.default_rng(seed + 10).normal(size=3)
    camera = lc.PerspectiveCamera(fov=40.0) if kind == "perspective" else lc.OrthographicCamera()
    corners = scene_corners(scene)
    frame_scene(scene, aspect, camera=camera, direction=direction, margin=1.25)
    projected = ndc(camera, corners, aspect)
    reach = np.abs(projected[:, :2]).max()
    assert reach == pytest.approx(1 / 1.25, abs=1e-6)  # inside, and as large as the margin lets
    assert np.all(np.abs(projected[:, 2]) < 1)  # between the clip planes
    centre = (corners.min(axis=0) + corners.max(axis=0)) / 2
    to_camera = np.asarray(camera.translation) - centre
    cosine = to_camera @ direction / np.linalg.norm(to_camera) / np.linalg.norm(direction)
    assert cosine == pytest.approx(1.0)  # seen from the direction asked for


def test_a_wide_image_is_limited_by_height_and_a_tall_one_by_width():
    scene = lc.Scene()
    scene.add(lc.Mesh(lc.geometry.box(2.0, 2.0, 0.01)))
    for aspect, limiting_axis in ((3.0, 1), (1 / 3, 0)):
        camera = frame_scene(scene, aspect, direction=(0, 0, 1), margin=1.0)
        projected = ndc(camera, scene_corners(scene), aspect)
        assert np.abs(projected[:, limiting_axis]).max() == pytest.approx(1.0, abs=1e-6)
        assert np.abs(projected[:, 1 - limiting_axis]).max() < 0.5


def test_a_square_seen_head_on_is_at_the_exact_distance():
    """A 2 x 2 square (z = 0) in a 90-degree view fills it from distance 1 (tan 45 = 1)."""
    scene = lc.Scene()
    scene.add(lc.Mesh(lc.geometry.plane(2.0, 2.0), rotation=quat_from_axis_angle((1, 0, 0), 90)))
    camera = frame_scene(scene, 1.0, camera=lc.PerspectiveCamera(fov=90.0), direction=(0, 0, 1),
                         margin=1.0)  # fmt: skip
    assert np.allclose(camera.translation, (0, 0, 1), atol=1e-6)
    assert camera.near < 1 < camera.far


def test_animation_samples_frame_the_whole_motion():
    scene = lc.Scene(duration=2.0)
    ball = scene.add(lc.Mesh(lc.geometry.sphere(0.5)))
    ball.add_keyframe(0.0, translation=(-5, 0, 0))
    ball.add_keyframe(1.0, translation=(5, 0, 0))
    times = animation_samples(scene, 8)
    assert times == [0.25 * k for k in range(8)]
    centre, radius = scene_bounds(scene, times)
    assert np.allclose(centre, 0, atol=1e-9) and radius > 5
    assert scene_bounds(scene, [0.0])[0][0] == pytest.approx(-5)  # at t = 0 alone: the left end
    assert animation_samples(lc.Scene()) is None


def test_an_empty_scene_frames_a_unit_sphere_at_the_origin():
    camera = frame_scene(lc.Scene(), 16 / 9)
    assert np.linalg.norm(camera.translation) > 1
    assert scene_bounds(lc.Scene()) == (pytest.approx(np.zeros(3)), 1.0)
    forward = -camera.world_matrix[:3, 2]
    to_origin = -np.asarray(camera.translation) / np.linalg.norm(camera.translation)
    assert forward @ to_origin == pytest.approx(1.0)


def test_hidden_meshes_do_not_count():
    scene = lc.Scene()
    scene.add(lc.Mesh(lc.geometry.box(1, 1, 1)))
    scene.add(lc.Mesh(lc.geometry.box(1, 1, 1), translation=(100, 0, 0), visible=False))
    assert scene_bounds(scene)[1] == pytest.approx(math.sqrt(3) / 2)


def test_refusals_name_the_problem():
    scene = lc.Scene()
    child = scene.add(lc.Node()).add(lc.PerspectiveCamera())
    with pytest.raises(lc.ValidationError, match="parent"):
        fit_camera(child, np.zeros((1, 3)), 1.0)
    with pytest.raises(lc.ValidationError, match="parallel"):
        frame_scene(scene, 1.0, direction=(0, 2, 0))
    with pytest.raises(lc.ValidationError, match="margin"):
        frame_scene(scene, 1.0, margin=0.5)
    with pytest.raises(lc.ValidationError, match="aspect"):
        frame_scene(scene, -1.0)


def test_the_framed_render_shows_the_whole_object(make_renderer):
    """On the GL path: a white box on black covers exactly the pixels its projected corners
    span (a box's silhouette is its corners' hull), touching no border."""
    scene = lc.Scene(background=0.0)
    white = lc.PhongMaterial(ambient=1.0, diffuse=0.0, specular=0.0)
    turned = quat_from_axis_angle((0, 1, 0), 30)
    scene.add(lc.Mesh(lc.geometry.box(3.0, 1.0, 2.0), white, rotation=turned))
    scene.add(lc.DirectionalLight(ambient=1.0))
    width, height = 160, 64
    camera = frame_scene(scene, width / height, margin=1.25)
    image = make_renderer(width, height).render(scene, camera)
    rows, cols = np.nonzero(image[..., 0] > 128)
    projected = ndc(camera, scene_corners(scene), width / height)
    expected_cols = (projected[:, 0].min() + 1) / 2 * width, (projected[:, 0].max() + 1) / 2 * width
    expected_rows = (
        (1 - projected[:, 1].max()) / 2 * height,
        (1 - projected[:, 1].min()) / 2 * height,
    )
    assert cols.min() == pytest.approx(expected_cols[0], abs=1.0)
    assert cols.max() + 1 == pytest.approx(expected_cols[1], abs=1.0)
    assert rows.min() == pytest.approx(expected_rows[0], abs=1.0)
    assert rows.max() + 1 == pytest.approx(expected_rows[1], abs=1.0)
    assert rows.min() > 0 and cols.min() > 0 and rows.max() < height - 1 and cols.max() < width - 1
