"""Fog: validation, keyframes, the NumPy reference, and GPU renders against it."""

from __future__ import annotations

import numpy as np
import pytest

import luciole as lc
from luciole.errors import AnimationError, ValidationError
from luciole.gl.passes.present import read_texture
from luciole.math.transforms import orthographic, perspective
from luciole.reference.fog import fog_factor, fog_image, linearize_depth


# -- pure data -------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"density": -0.1}, "Fog.density"),
        ({"near": 5.0, "far": 5.0}, "Fog.far"),
        ({"near": 6.0, "far": 5.0}, "Fog.far"),
        ({"near": -1.0}, "Fog.near"),
        ({"mode": "exp3"}, "Fog.mode"),
        ({"mode": "LINEAR"}, "Fog.mode"),
        ({"color": (1, 1, -1)}, "Fog.color"),
        ({"color": "grey"}, "Fog.color"),
        ({"density": float("inf")}, "Fog.density"),
        ({"fog_background": "yes"}, "Fog.fog_background"),
    ],
)
def test_fog_rejects_bad_values_naming_the_parameter(kwargs, name):
    with pytest.raises(ValidationError, match=name):
        lc.Fog(**kwargs)


def test_fog_setters_validate_after_construction():
    fog = lc.Fog("linear", near=1.0, far=10.0)
    with pytest.raises(ValidationError, match="Fog.far"):
        fog.far = 0.5
    with pytest.raises(ValidationError, match="Fog.density"):
        fog.density = -1
    assert fog.near == 1.0 and fog.far == 10.0
    fog.mode = "exp2"
    assert fog.mode == "exp2"


def test_fog_parameters_are_keyframable_and_evaluated_with_the_scene():
    scene = lc.Scene()
    scene.fog = lc.Fog("linear", near=1.0, far=10.0, density=0.0)
    scene.fog.animate("density", [0.0, 2.0], [0.0, 0.4])
    scene.fog.animate("color", [0.0, 2.0], [(0, 0, 0), (1, 1, 1)])
    # near and far are written together, so a track may move both past each other's values
    scene.fog.animate("near", [0.0, 2.0], [1.0, 20.0])
    scene.fog.animate("far", [0.0, 2.0], [10.0, 40.0])
    lc.evaluate_scene(scene, 2.0)
    assert scene.fog.density == pytest.approx(0.4)
    assert (scene.fog.near, scene.fog.far) == (20.0, 40.0)
    assert scene.fog.color.tolist() == [1.0, 1.0, 1.0]
    with pytest.raises(AnimationError, match="density"):
        scene.fog.animate("density", [0.0, 1.0], [0.1, -0.1])


def test_fog_factor_equations():
    z = np.array([0.0, 2.0, 5.0, 10.0, 20.0])
    np.testing.assert_allclose(fog_factor(z, "linear", 2.0, 10.0, 0.0), [1, 1, 0.625, 0, 0])
    np.testing.assert_allclose(fog_factor(z, "exp", 0, 1, 0.1), np.exp(-0.1 * z))
    np.testing.assert_allclose(fog_factor(z, "exp2", 0, 1, 0.1), np.exp(-((0.1 * z) ** 2)))
    assert lc.Fog("exp", density=0.1).factor(10.0) == pytest.approx(np.exp(-1.0))


@pytest.mark.parametrize("is_perspective", [True, False])
def test_linearize_depth_inverts_the_projection(is_perspective):
    near, far = 0.5, 40.0
    if is_perspective:
        projection = perspective(60.0, 1.5, near, far)
    else:
        projection = orthographic(-2, 2, -1, 1, near, far)
    z = np.linspace(near, far, 50)
    clip = projection @ np.stack([np.zeros_like(z), np.zeros_like(z), -z, np.ones_like(z)])
    depth = (clip[2] / clip[3] + 1.0) / 2.0
    np.testing.assert_allclose(linearize_depth(depth, near, far, is_perspective), z, rtol=1e-9)


# -- rendered --------------------------------------------------------------------------------
def _depth_scene():
    """A long floor and a sphere seen at a glancing angle: depths from near to far."""
    scene = lc.Scene(background=(0.1, 0.2, 0.6))
    floor = lc.PhongMaterial(ambient=(0.7, 0.5, 0.3), diffuse=0.2, specular=0.0)
    scene.add(lc.Mesh(lc.geometry.plane(60, 60), floor, translation=(0, -1, 0)))
    scene.add(lc.Mesh(lc.geometry.sphere(1.0), lc.PhongMaterial(ambient=(0.2, 0.8, 0.3))))
    scene.add(lc.DirectionalLight(direction=(0.3, -1, -0.5), ambient=1.0))
    return scene


CAMERAS = {
    "perspective": lambda: lc.PerspectiveCamera(
        position=(0, 1, 6), target=(0, 0, -5), near=0.5, far=60.0
    ),  # fmt: skip
    "orthographic": lambda: lc.OrthographicCamera(
        height=6.0, position=(0, 2, 8), target=(0, 0, 0), near=1.0, far=30.0
    ),  # fmt: skip
}

FOGS = {
    "linear": lambda: lc.Fog("linear", color=(0.9, 0.9, 0.85), near=3.0, far=25.0),
    "exp": lambda: lc.Fog("exp", color=(0.6, 0.6, 0.7), density=0.12),
    "exp2": lambda: lc.Fog("exp2", color=(0.8, 0.7, 0.6), density=0.09, fog_background=True),
}


@pytest.mark.parametrize("camera_kind", sorted(CAMERAS))
@pytest.mark.parametrize("mode", sorted(FOGS))
def test_fog_from_read_back_depth_matches_the_reference(make_renderer, mode, camera_kind):
    renderer = make_renderer(96, 72)
    scene, camera = _depth_scene(), CAMERAS[camera_kind]()
    plain = renderer.render(scene, camera)
    scene.fog = FOGS[mode]()
    image = renderer.render(scene, camera)
    assert renderer.stats["effects"] == ("scene", "fog")
    depth = read_texture(renderer.target.depth)  # GL order, row 0 at the bottom
    covered = depth < 1.0
    assert covered.mean() > 0.3 and np.ptp(depth[covered]) > 0.01
    colour = plain[::-1].astype(np.float64) / 255.0
    expected = fog_image(colour, depth, scene.fog, camera.near, camera.far,
                         renderer.last_frame.projection)  # fmt: skip
    expected8 = np.round(np.clip(expected, 0, 1) * 255.0)[::-1]
    # Tolerance: one 8-bit level (float32 on the GPU, float64 here).
    assert np.abs(image.astype(np.int64) - expected8).max() <= 1
    assert np.abs(image.astype(np.int64) - plain).max() > 40  # the fog did something


def test_background_is_not_fogged_unless_asked(make_renderer):
    renderer = make_renderer(64, 48)
    scene, camera = _depth_scene(), CAMERAS["perspective"]()
    plain = renderer.render(scene, camera)
    scene.fog = lc.Fog("exp", color=(1, 1, 1), density=0.5)
    image = renderer.render(scene, camera)
    np.testing.assert_array_equal(image[0, 0], plain[0, 0])  # top-left corner is sky
    scene.fog.fog_background = True
    assert renderer.render(scene, camera)[0, 0].tolist() == [255, 255, 255]


def test_zero_density_exponential_fog_changes_nothing(make_renderer):
    renderer = make_renderer(64, 48)
    scene, camera = _depth_scene(), CAMERAS["perspective"]()
    plain = renderer.render(scene, camera)
    scene.fog = lc.Fog("exp2", color=(1, 0, 0), density=0.0)
    np.testing.assert_array_equal(renderer.render(scene, camera), plain)


def test_animated_density_changes_the_image(make_renderer):
    renderer = make_renderer(64, 48)
    scene, camera = _depth_scene(), CAMERAS["perspective"]()
    scene.fog = lc.Fog("exp", color=(1, 1, 1), density=0.0)
    scene.fog.animate("density", [0.0, 1.0], [0.0, 0.3])
    clear = renderer.render(scene, camera, time=0.0)
    foggy = renderer.render(scene, camera, time=1.0)
    assert scene.fog.density == pytest.approx(0.3)
    assert foggy.astype(np.int64).mean() > clear.astype(np.int64).mean() + 20
