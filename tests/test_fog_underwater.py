"""The underwater look: validation, the switch at the water level, GPU vs the reference."""

from __future__ import annotations

import numpy as np
import pytest

import luciole as lc
from luciole.errors import ValidationError
from luciole.gl.passes.present import read_texture
from luciole.reference.fog import fog_image, underwater_color
from luciole.render.pass_plan import active_fog


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"absorption": (-0.1, 0.0, 0.0)}, "UnderwaterFog.absorption"),
        ({"absorption": (0.1, 0.2)}, "UnderwaterFog.absorption"),
        ({"scatter_color": (0, -1, 0)}, "UnderwaterFog.scatter_color"),
        ({"density": -0.01}, "UnderwaterFog.density"),
        ({"level": float("nan")}, "UnderwaterFog.level"),
        ({"above": "fog"}, "UnderwaterFog.above"),
    ],
)
def test_underwater_rejects_bad_values_naming_the_parameter(kwargs, name):
    with pytest.raises(ValidationError, match=name):
        lc.UnderwaterFog(**kwargs)


def test_the_equation():
    colour = np.array([[0.8, 0.6, 0.4]])
    d = np.array([3.0])
    absorption, scatter, density = np.array([0.4, 0.1, 0.05]), np.array([0, 0.3, 0.4]), 0.1
    out = underwater_color(colour, d, absorption, scatter, density)
    kept = np.exp(-0.1 * 3.0)
    expected = kept * np.exp(-absorption * 3.0) * colour[0] + (1 - kept) * scatter
    np.testing.assert_allclose(out[0], expected)
    # Red is absorbed first with the default coefficients.
    water = lc.UnderwaterFog(density=0.0)
    far = water.apply(np.ones((1, 3)), np.array([5.0]))[0]
    assert far[0] < far[1] < far[2]


def test_switch_follows_the_camera_height():
    above = lc.Fog("exp", density=0.01)
    water = lc.UnderwaterFog(level=1.0, above=above)
    assert active_fog(water, (0.0, 0.5, 0.0)) is water
    assert active_fog(water, (0.0, 1.5, 0.0)) is above
    assert active_fog(lc.UnderwaterFog(level=1.0), (0.0, 1.5, 0.0)) is None
    assert active_fog(None, (0.0, 0.0, 0.0)) is None
    with pytest.raises(ValidationError, match="Scene.fog"):
        active_fog("murky", (0.0, 0.0, 0.0))


def test_parameters_are_keyframable():
    scene = lc.Scene()
    scene.fog = lc.UnderwaterFog(above=lc.Fog("exp", density=0.0))
    scene.fog.animate("level", [0.0, 1.0], [0.0, 2.0])
    scene.fog.animate("absorption", [0.0, 1.0], [(0.1, 0.0, 0.0), (0.5, 0.1, 0.0)])
    scene.fog.above.animate("density", [0.0, 1.0], [0.0, 0.2])
    lc.evaluate_scene(scene, 0.5)
    assert scene.fog.level == pytest.approx(1.0)
    assert scene.fog.absorption.tolist() == pytest.approx([0.3, 0.05, 0.0])
    assert scene.fog.above.density == pytest.approx(0.1)


def _pool():
    scene = lc.Scene(background=(0.7, 0.8, 0.95))
    sand = lc.PhongMaterial(ambient=(0.8, 0.7, 0.5), diffuse=0.2, specular=0.0)
    scene.add(lc.Mesh(lc.geometry.plane(40, 40), sand, translation=(0, -3, 0)))
    for i, x in enumerate((-2.0, 0.0, 2.0)):
        rock = lc.PhongMaterial(ambient=(0.9, 0.4 + 0.2 * i, 0.3), diffuse=0.2)
        scene.add(lc.Mesh(lc.geometry.sphere(0.8), rock, translation=(x, -2.2, -3.0 * i)))
    scene.add(lc.DirectionalLight(direction=(0, -1, -0.3), ambient=1.0))
    scene.fog = lc.UnderwaterFog(level=0.0, density=0.08)
    return scene


def test_underwater_render_matches_the_reference(make_renderer):
    renderer = make_renderer(96, 72)
    scene = _pool()
    camera = lc.PerspectiveCamera(fov=60, position=(0, -1, 5), target=(0, -2, -4), far=80.0)
    water, scene.fog = scene.fog, None
    plain = renderer.render(scene, camera)
    scene.fog = water
    image = renderer.render(scene, camera)
    assert renderer.stats["effects"] == ("scene", "fog")
    depth = read_texture(renderer.target.depth)
    colour = plain[::-1].astype(np.float64) / 255.0
    expected = fog_image(colour, depth, water, camera.near, camera.far,
                         renderer.last_frame.projection)  # fmt: skip
    expected8 = np.round(np.clip(expected, 0, 1) * 255.0)[::-1]
    assert np.abs(image.astype(np.int64) - expected8).max() <= 1
    # The background takes the scattering colour; the far rocks lose their red.
    background = depth[::-1] >= 1.0
    assert background.any()
    scatter8 = np.round(water.scatter_color * 255)
    np.testing.assert_array_equal(
        image[background], np.broadcast_to(scatter8, (background.sum(), 3))
    )
    covered = ~background
    assert image[covered][:, 0].mean() < 0.6 * plain[covered][:, 0].mean()


def test_dive_switches_on_and_off_with_an_animated_camera(make_renderer):
    renderer = make_renderer(64, 48)
    scene = _pool()
    camera = lc.PerspectiveCamera(position=(0, 2, 6), target=(0, -2, -3))
    camera.add_keyframe(0.0, translation=(0, 2, 6))
    camera.add_keyframe(1.0, translation=(0, -1, 6))
    camera.add_keyframe(2.0, translation=(0, 2, 6))
    scene.camera = camera  # so evaluate_scene animates it
    water = scene.fog
    images = {}
    for time in (0.0, 1.0, 2.0):
        images[time] = renderer.render(scene, camera, time=time)
        assert ("fog" in renderer.stats["effects"]) == (time == 1.0)
    scene.fog = None
    renderer.render(scene, camera, time=0.0)
    np.testing.assert_array_equal(images[0.0], renderer.read())  # above: untouched
    np.testing.assert_array_equal(images[0.0], images[2.0])
    under = images[1.0].reshape(-1, 3).mean(axis=0)
    assert under[0] < under[2]  # blue-green under water
    scene.fog = water
    water.above = lc.Fog("exp", color=(1, 1, 1), density=0.2)
    above = renderer.render(scene, camera, time=0.0)
    assert "fog" in renderer.stats["effects"] and above.mean() > images[0.0].mean()
