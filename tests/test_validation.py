"""Bad input through the Python API: each case names what is wrong and what is expected."""

from __future__ import annotations

import math

import pytest

import luciole as lc
from luciole.errors import ValidationError

NAN = math.nan


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda: lc.DirectionalLight(direction=(0, 0, 0)), "non-zero direction"),
        (lambda: lc.SpotLight(direction=(0, 0, 0)), "non-zero direction"),
        (lambda: lc.PointLight(constant=0, linear=0, quadratic=0), "must not all be zero"),
        (lambda: lc.PointLight(linear=-1), "linear: expected >= 0"),
        (lambda: lc.SpotLight(quadratic=-0.1), "quadratic: expected >= 0"),
        (lambda: lc.PhongMaterial(shininess=-1), "shininess: expected >= 0"),
        (lambda: lc.SpotLight(inner_angle=40, outer_angle=20), "must not exceed outer_angle"),
        (
            lambda: lc.SpotLight(inner_angle=0, outer_angle=20),
            r"inner_angle: expected a half-angle in \(0, 90\]",
        ),
        (
            lambda: lc.SpotLight(inner_angle=10, outer_angle=91),
            r"outer_angle: expected a half-angle in \(0, 90\]",
        ),
        (lambda: lc.PointLight(position=(NAN, 0, 0)), "finite"),
        (lambda: lc.PointLight(diffuse=(1, NAN, 0)), "finite"),
        (lambda: lc.PhongMaterial(diffuse=(NAN, 0, 0)), "finite"),
        (lambda: lc.PhongMaterial(shininess=NAN), "finite"),
        (lambda: lc.SpotLight(inner_angle=NAN), "finite"),
        (lambda: lc.PointLight(diffuse=(-1, 0, 0)), "non-negative"),
        (lambda: lc.PointLight(diffuse=(1, 0)), "expected 3 numbers"),
        (lambda: lc.Node(rotation=(0, 0, 0, 0)), "non-zero quaternion"),
        (lambda: lc.Node(scale=0), "non-zero"),
        (lambda: lc.Scene(background=(NAN, 0, 0)), "finite"),
        (lambda: lc.PerspectiveCamera(fov=NAN), "finite"),
    ],
)
def test_bad_values_raise_clear_errors(make, message):
    with pytest.raises(ValidationError, match=message):
        make()


def test_setters_validate_too():
    spot = lc.SpotLight(inner_angle=20, outer_angle=40)
    with pytest.raises(ValidationError, match="must not exceed"):
        spot.inner_angle = 50
    assert spot.inner_angle == 20  # the failed assignment left the light unchanged
    spot.set_cone(50, 60)
    assert (spot.inner_angle, spot.outer_angle) == (50, 60)
    point = lc.PointLight(constant=1)
    with pytest.raises(ValidationError, match="must not all be zero"):
        point.constant = 0
    point.linear = 0.5
    point.constant = 0
    assert point.constant == 0


def test_short_forms_have_sensible_defaults():
    light = lc.PointLight(position=(0, 2, 0))
    assert tuple(light.ambient) == (0, 0, 0) and tuple(light.diffuse) == (1, 1, 1)
    assert (light.constant, light.linear, light.quadratic) == (1, 0, 0)
    assert tuple(lc.DirectionalLight(diffuse=0.5).diffuse) == (0.5, 0.5, 0.5)


def test_presets_have_the_reports_values():
    pearl, emerald, bronze = lc.materials.PEARL, lc.materials.EMERALD, lc.materials.BRONZE
    assert tuple(pearl.ambient) == (0.25, 0.20725, 0.20725) and pearl.shininess == 11.264
    assert tuple(emerald.diffuse) == (0.07568, 0.61424, 0.07568) and emerald.shininess == 76.8
    assert tuple(bronze.specular) == (0.393548, 0.271906, 0.166721) and bronze.shininess == 25.6
    for name in ("GOLD", "SILVER", "COPPER", "JADE", "RUBY", "CHROME", "OBSIDIAN", "BRASS"):
        assert isinstance(getattr(lc.materials, name), lc.PhongMaterial)
    with pytest.raises(ValidationError, match="known presets"):
        lc.materials.preset("unobtainium")
