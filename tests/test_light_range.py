"""Light ranges: validation, the automatic range formula, the reference and the packing."""

from __future__ import annotations

import math

import numpy as np
import pytest

import luciole as lc
from luciole.reference import range_factor, shade_point_light, shade_spot_light
from luciole.render.light_packing import INFINITE_RANGE, field_slice, pack_lights
from luciole.scene.lights import AUTOMATIC_RANGE_THRESHOLD, automatic_range, automatic_ranges

MATERIAL = lc.PhongMaterial(ambient=1.0, diffuse=1.0, specular=1.0, shininess=8.0)


@pytest.mark.parametrize("cls", [lc.PointLight, lc.SpotLight])
def test_range_accepts_none_numbers_zero_and_infinity(cls):
    light = cls()
    assert light.range is None
    for value, stored in ((2.5, 2.5), (3, 3.0), (0, 0.0), (math.inf, math.inf), (None, None)):
        light.range = value
        assert light.range == stored
    assert cls(range=4.0).effective_range == 4.0


@pytest.mark.parametrize("value", [-1.0, math.nan, -math.inf, "auto", "inf", True, [1.0]])
def test_range_rejects_negative_nan_and_non_numbers(value):
    light = lc.SpotLight()
    with pytest.raises(lc.ValidationError) as caught:
        light.range = value
    message = str(caught.value)
    assert message.startswith("SpotLight.range: expected a distance >= 0, math.inf")
    assert "None (automatic)" in message
    assert light.range is None  # unchanged


def test_automatic_range_is_where_the_strongest_colour_falls_to_half_a_step():
    light = lc.PointLight(diffuse=(0.2, 0.7, 0.1), specular=0.4, ambient=0.05, linear=0.3)
    light.quadratic = 0.2
    reach = automatic_range(light)
    assert light.effective_range == reach

    def brightest(d):
        return 0.7 / (1.0 + 0.3 * d + 0.2 * d * d)

    assert brightest(reach) == pytest.approx(AUTOMATIC_RANGE_THRESHOLD, rel=1e-12)
    assert brightest(reach * (1 - 1e-9)) > AUTOMATIC_RANGE_THRESHOLD
    assert AUTOMATIC_RANGE_THRESHOLD == 1 / 510


def test_automatic_range_cases():
    assert lc.PointLight(linear=0.5).effective_range == pytest.approx(1018.0)  # (510 - 1) / 0.5
    quadratic = lc.PointLight(diffuse=0.5, specular=0.0, quadratic=4.0)
    assert quadratic.effective_range == pytest.approx(math.sqrt((255 - 1) / 4.0))
    assert lc.PointLight().effective_range == math.inf  # constant attenuation, bright enough
    assert lc.PointLight(diffuse=0.001, specular=0.001).effective_range == 0.0  # dim at d = 0
    assert lc.PointLight(diffuse=0, specular=0, linear=1.0).effective_range == 0.0
    assert lc.PointLight(constant=0.0, linear=1.0).effective_range == pytest.approx(510.0)


def test_automatic_range_follows_the_colours_and_attenuation():
    light = lc.PointLight(diffuse=1.0, linear=1.0)
    assert light.effective_range == pytest.approx(510 - 1)
    light.diffuse = 2.0
    light.specular = 0.0
    assert light.effective_range == pytest.approx(2 * 510 - 1)
    light.linear = 2.0
    assert light.effective_range == pytest.approx((2 * 510 - 1) / 2)
    light.range = 3.0
    assert light.effective_range == 3.0


def test_automatic_ranges_vectorized_matches_one_at_a_time():
    rng = np.random.default_rng(0)
    lights = [
        lc.PointLight(
            diffuse=rng.uniform(0, 1, 3),
            specular=rng.uniform(0, 0.1),
            constant=rng.choice([0.5, 1.0, 600.0]),
            linear=rng.choice([0.0, 0.3]),
            quadratic=rng.choice([0.0, 2.0]) if k % 5 else 1.0,
        )
        for k in range(200)
    ]
    strongest = [max(light.diffuse.max(), light.specular.max()) for light in lights]
    coefficients = [[light.constant, light.linear, light.quadratic] for light in lights]
    vector = automatic_ranges(strongest, *np.array(coefficients).T)
    np.testing.assert_array_equal(vector, [automatic_range(light) for light in lights])


def test_range_is_animatable():
    scene = lc.Scene()
    lamp = scene.add(lc.PointLight(range=1.0))
    lamp.animate("range", [0.0, 1.0], [1.0, 3.0])
    from luciole.animation import evaluate_frame

    evaluate_frame(scene, None, 0.5)
    assert lamp.range == pytest.approx(2.0)


def test_reference_adds_nothing_from_the_range_on():
    light = lc.PointLight(position=(0, 0, 0), ambient=0.3, diffuse=1.0, range=2.0)
    points = np.array([[0, 1.0, 0], [0, 1.999, 0], [0, 2.0, 0], [0, 5.0, 0]])
    normals = np.tile([0.0, -1.0, 0.0], (4, 1))  # facing the light
    colour = shade_point_light(light, MATERIAL, points, normals, np.tile([0, 0, 1.0], (4, 1)))
    assert np.all(colour[:2] > 0) and np.all(colour[2:] == 0)  # ambient cut too
    unranged = lc.PointLight(position=(0, 0, 0), ambient=0.3, diffuse=1.0, range=math.inf)
    inside = shade_point_light(
        unranged, MATERIAL, points[:2], normals[:2], np.tile([0, 0, 1.0], (2, 1))
    )
    np.testing.assert_array_equal(colour[:2], inside)  # unchanged inside the range
    np.testing.assert_array_equal(range_factor([1.0, 2.0, 3.0], 2.0), [1.0, 0.0, 0.0])


def test_reference_spot_light_range():
    spot = lc.SpotLight(position=(0, 3, 0), ambient=0.2, outer_angle=60, range=3.5)
    below = np.array([[0.0, 0.0, 0.0], [2.0, 0.0, 0.0]])  # distances 3 and 3.6
    normals = np.tile([0.0, 1.0, 0.0], (2, 1))
    colour = shade_spot_light(spot, MATERIAL, below, normals, np.tile([0.0, 1.0, 0.0], (2, 1)))
    assert np.all(colour[0] > 0) and np.all(colour[1] == 0)


def test_records_hold_the_effective_range():
    lights = [
        lc.DirectionalLight(),
        lc.PointLight(range=2.0),
        lc.PointLight(linear=0.5),
        lc.PointLight(range=math.inf),
        lc.SpotLight(range=1e60),
    ]
    packed = pack_lights(lights)
    ranges = packed.records[:, field_slice("range")][:, 0]
    np.testing.assert_allclose(
        ranges, [INFINITE_RANGE, 2.0, 1018.0, INFINITE_RANGE, INFINITE_RANGE]
    )
    assert packed.records.dtype == np.float32 and np.isfinite(packed.records).all()
