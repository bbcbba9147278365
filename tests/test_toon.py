"""Toon shading on the GPU against the NumPy reference (bands, ramp, highlight, rim, lights).

The reference shades the GPU's own positions and normals (debug targets). Bands are hard
edges, so a pixel exactly on a boundary may flip: tolerance 99.5 % of channel values within
2/255.
"""

from __future__ import annotations

import numpy as np
import pytest

import luciole as lc
from conftest import assert_images_close
from stylized_support import expected_image, facing_plane, front_camera, random_image

CLOSE = dict(tolerance=2, fraction=0.995, mean=0.75)
CAMERA = dict(fov=40.0, position=(0, 0.5, 5), target=(0, 0, 0))


def _scene(material, *lights, background=(0.8, 0.8, 0.8)):
    scene = lc.Scene(background=background)
    scene.add(lc.Mesh(lc.geometry.sphere(1.0, 48, 24), material))
    scene.add(lc.Mesh(lc.geometry.torus(0.5, 0.15), material, translation=(1.4, -0.6, 0.6)))
    for light in lights or [lc.DirectionalLight(direction=(-1, -0.5, -0.8))]:
        scene.add(light)
    return scene


def _check(renderer, name, scene, camera=None):
    camera = camera or lc.PerspectiveCamera(**CAMERA)
    image = renderer.render(scene, camera)
    assert_images_close(name, image, expected_image(renderer, scene, camera), **CLOSE)
    return image


def test_default_bands_match_reference(make_renderer):
    renderer = make_renderer(96, 72)
    image = _check(renderer, "toon_default", _scene(lc.ToonMaterial(color=(1.0, 0.5, 0.2))))
    colours = {tuple(c) for c in image.reshape(-1, 3)}
    # the course's levels 1.0, 0.8, 0.3 and 0 times the colour, plus the background
    expected = {tuple(np.round(np.array([1.0, 0.5, 0.2]) * lv * 255).astype(int))
                for lv in (1.0, 0.8, 0.3, 0.0)} | {(204, 204, 204)}  # fmt: skip
    counts = {c: np.all(image == c, axis=-1).sum() for c in expected}
    assert all(n > 20 for n in counts.values()), counts
    assert sum(counts.values()) > 0.97 * image.shape[0] * image.shape[1]
    assert len(colours) < 40  # flat bands, only a few anti-aliasing-free edge values


def test_custom_bands_and_shadow_level(make_renderer):
    renderer = make_renderer(96, 72)
    toon = lc.ToonMaterial(color=(0.3, 0.8, 1.0), ambient=0.2, thresholds=(0.9, 0.6, 0.3, 0.1),
                           levels=(1.2, 0.7, 0.5, 0.25), shadow_level=0.1)  # fmt: skip
    light = lc.DirectionalLight(direction=(1, -1, -1), ambient=0.3, diffuse=0.9)
    _check(renderer, "toon_custom", _scene(toon, light))


def test_ramp_texture(make_renderer):
    renderer = make_renderer(96, 72)
    ramp = lc.textures.ramp([(0.1, 0.0, 0.3), (0.5, 0.2, 0.6), (0.9, 0.6, 0.5), (1, 1, 0.9)])
    image = _check(renderer, "toon_ramp", _scene(lc.ToonMaterial(color=1.0, ramp=ramp)))
    for colour in ramp.image[0, :, :3]:  # every ramp entry shows up
        assert np.all(np.abs(image.astype(int) - colour) <= 1, axis=-1).sum() > 20, colour
    smooth = lc.textures.ramp([0.0, 0.5, 1.0], filter="linear")
    _check(renderer, "toon_ramp_linear", _scene(lc.ToonMaterial(color=(1, 0.8, 0.6), ramp=smooth)))


def test_banded_highlight_and_rim(make_renderer):
    renderer = make_renderer(96, 72)
    toon = lc.ToonMaterial(color=(0.2, 0.4, 1.0), specular=1.0, shininess=20.0,
                           specular_threshold=0.5, rim=True, rim_color=(0.05, 0, 0.1))  # fmt: skip
    light = lc.DirectionalLight(direction=(-0.5, -0.5, -1), specular=1.0)
    image = _check(renderer, "toon_rim_highlight", _scene(toon, light))
    assert np.all(image == (255, 255, 255), axis=-1).sum() > 10  # the highlight
    rim = np.all(image == (13, 0, 26), axis=-1)
    assert rim.sum() > 100
    toon.rim = False
    plain = renderer.render(_scene(toon, light), lc.PerspectiveCamera(**CAMERA))
    assert not np.all(plain == (13, 0, 26), axis=-1).any()


def test_point_and_spot_lights(make_renderer):
    renderer = make_renderer(96, 72)
    toon = lc.ToonMaterial(color=(0.9, 0.9, 0.9), ambient=0.3, specular=0.7, shininess=30.0)
    lights = [
        lc.PointLight(position=(-3, 2, 3), ambient=0.1, diffuse=(1, 0.2, 0.2), linear=0.3),
        lc.PointLight(position=(3, 1, 2), diffuse=(0.2, 0.3, 1), specular=(0, 0, 1), quadratic=0.1),
        lc.SpotLight(
            position=(0, 4, 1),
            direction=(0, -1, -0.2),
            diffuse=(0.3, 1, 0.3),
            inner_angle=12,
            outer_angle=22,
        ),  # fmt: skip
        lc.DirectionalLight(direction=(0, 0, -1), diffuse=0.2, specular=0.0),
    ]
    _check(renderer, "toon_all_lights", _scene(toon, *lights))


def test_textured_toon_with_cutout(make_renderer):
    renderer = make_renderer(64, 64)
    pixels = random_image(8, 8, 4, seed=11)
    pixels[..., 3] = np.where(np.arange(8)[None, :] % 3 == 0, 30, 255)
    toon = lc.ToonMaterial(color=1.0, ambient=0.3, texture=lc.Texture(pixels, filter="nearest"),
                           alpha_cutoff=0.5)  # fmt: skip
    scene = lc.Scene(background=(0.1, 0.2, 0.3))
    scene.add(facing_plane(toon))
    scene.add(lc.PointLight(position=(0.5, 0.5, 1.5), ambient=0.2))
    _check(renderer, "toon_textured", scene, front_camera())


@pytest.mark.parametrize("time", [0.0, 0.6])
def test_animated_thresholds(make_renderer, time):
    renderer = make_renderer(96, 72)
    toon = lc.ToonMaterial(color=(1.0, 0.7, 0.3))
    toon.animate("thresholds", [0, 1], [(0.8, 0.4, 0.0), (0.5, 0.2, 0.05)])
    scene = _scene(toon)
    image = renderer.render(scene, lc.PerspectiveCamera(**CAMERA), time=time)
    expected = expected_image(renderer, scene, lc.PerspectiveCamera(**CAMERA))
    assert_images_close(f"toon_animated_{time}", image, expected, **CLOSE)
