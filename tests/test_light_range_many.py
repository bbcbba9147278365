"""Automatic ranges bound the whole image's error: the cuts of all the lights with an
automatic range add up to at most half an 8-bit step, however many lights there are."""

from __future__ import annotations

import numpy as np
import pytest

import luciole as lc
from luciole.render.light_packing import field_slice, pack_lights
from luciole.scene.lights import AUTOMATIC_RANGE_THRESHOLD, automatic_count, automatic_range

COUNT = 5000
SIZE = (48, 48)


def _sphere_under(lights):
    scene = lc.Scene(background=0.0)
    material = lc.PhongMaterial(ambient=0.0, diffuse=1.0, specular=0.0, shininess=1.0)
    scene.add(lc.Mesh(lc.geometry.sphere(radius=1.0), material))
    for light in lights:
        scene.add(light)
    return scene, lc.PerspectiveCamera(fov=40.0, position=(0, 0, 4.5), target=(0, 0, 0))


def _lamp(brightness):
    return lc.PointLight(position=(2.0, 2.0, 3.0), diffuse=brightness, specular=0.0, linear=0.5)


def test_thousands_of_dim_lights_light_like_one_bright_one(make_renderer):
    # 5000 lights of 1/5000 at one place are one light of 1. Each alone falls below 1/510
    # everywhere (it used to be cut at range 0: a black sphere, 255 levels off, silently).
    dim_scene, camera = _sphere_under([_lamp(1.0 / COUNT) for _ in range(COUNT)])
    bright_scene, _ = _sphere_under([_lamp(1.0)])
    renderer = make_renderer(*SIZE)
    dim = renderer.render(dim_scene, camera).astype(int)
    bright = renderer.render(bright_scene, camera).astype(int)
    assert bright.max() > 80  # the sphere is lit (attenuation 1 / (1 + 0.5 d), d about 3)
    # float32 sums of 5000 terms against one: rounding, at most one level
    assert np.abs(dim - bright).max() <= 1
    assert np.mean(dim != bright) < 0.05


def test_the_automatic_threshold_is_shared_by_the_automatic_lights():
    lights = [_lamp(1.0 / COUNT) for _ in range(COUNT)] + [_lamp(0.5)]
    lights[0].range = 3.0  # explicit ranges stay the user's and do not count
    scene, _ = _sphere_under(lights)
    assert automatic_count(scene.lights()) == COUNT
    # m / (1 + 0.5 d) = T / n at the range: d = 2 (m n / T - 1)
    expected = 2.0 * (1.0 / COUNT * COUNT / AUTOMATIC_RANGE_THRESHOLD - 1.0)
    assert lights[1].effective_range == pytest.approx(expected, rel=1e-12)
    assert lights[0].effective_range == 3.0
    assert automatic_range(lights[1]) == 0.0  # alone (count 1): below 1/510 everywhere
    packed = pack_lights(scene.lights())
    ranges = packed.records[:, field_slice("range")][:, 0]
    assert ranges[0] == 3.0
    np.testing.assert_allclose(ranges[1:COUNT], expected, rtol=1e-6)


def test_the_sum_of_the_cuts_stays_under_half_a_step():
    # At any point, each automatic light beyond its range adds less than T / n: n of them
    # together less than T, half an 8-bit step.
    rng = np.random.default_rng(5)
    lights = [
        lc.PointLight(diffuse=rng.uniform(0, 0.01), linear=rng.uniform(0.1, 1.0),
                      quadratic=rng.uniform(0, 0.5))
        for _ in range(300)
    ]  # fmt: skip
    scene, _ = _sphere_under(lights)
    total = 0.0
    for light in lights:
        d = light.effective_range  # the light is cut from here on; it adds this much here
        strongest = light.diffuse.max()
        total += strongest / (light.constant + light.linear * d + light.quadratic * d * d)
    assert total <= AUTOMATIC_RANGE_THRESHOLD * (1 + 1e-9)
