"""The PhongMaterial fields of normal, specular and emissive maps, shading, environment and
opacity (on every material): defaults, validation, copies and animation."""

from __future__ import annotations

import numpy as np
import pytest

import luciole as lc


def _cube(size=4):
    return lc.CubeTexture([np.full((size, size, 3), 40 * k, np.uint8) for k in range(6)])


def _flat_normal_map(colorspace="linear"):
    return lc.Texture(np.full((2, 2, 3), (128, 128, 255), np.uint8), colorspace=colorspace)


def test_defaults_change_nothing():
    m = lc.PhongMaterial()
    assert m.normal_map is None and m.specular_map is None and m.emissive_map is None
    assert m.normal_scale == 1.0 and m.shading == "phong" and m.environment is None
    np.testing.assert_array_equal(m.emissive, [0, 0, 0])
    assert m.reflectivity == 0.0 and m.opacity == 1.0 and not m.uses_tangents
    assert repr(m) == repr(lc.PhongMaterial())  # no new key shown at its default
    assert "opacity" not in repr(m)


def test_every_material_has_an_opacity():
    for material in (lc.PhongMaterial(), lc.ToonMaterial(),
                     lc.CartoonTextureMaterial(texture=np.zeros((2, 2, 3), np.uint8))):  # fmt: skip
        assert material.opacity == 1.0
        material.opacity = 0.25
        assert material.copy().opacity == 0.25
    with pytest.raises(lc.ValidationError, match=r"ToonMaterial.opacity: expected a number in"):
        lc.ToonMaterial(opacity=1.5)


def test_values_are_kept_by_copy():
    cube = _cube()
    m = lc.PhongMaterial(normal_map=_flat_normal_map(), normal_scale=0.5, specular_map=
                         _flat_normal_map(), emissive=(1, 0.5, 0), shading="Blinn",
                         environment=cube, opacity=0.5)  # fmt: skip
    assert m.shading == "blinn" and m.reflectivity == 1.0  # a mirror when given a cube
    c = m.copy(normal_scale=2.0)
    assert c.normal_map is m.normal_map and c.environment is cube and c.normal_scale == 2.0
    assert c.opacity == 0.5 and c.reflectivity == 1.0 and c.uses_tangents
    assert "shading='blinn'" in repr(m) and "emissive=(1.0, 0.5, 0.0)" in repr(m)
    cartoon = lc.CartoonTextureMaterial(texture=np.zeros((2, 2, 3), np.uint8), emissive=0.2)
    assert cartoon.copy().emissive[0] == pytest.approx(0.2)


def test_an_srgb_normal_map_is_refused_saying_why():
    with pytest.raises(lc.ValidationError, match=r"PhongMaterial.normal_map: .*colorspace='srgb'"
                       r".*vectors, not colours.*colorspace='linear'"):  # fmt: skip
        lc.PhongMaterial(normal_map=_flat_normal_map("srgb"))


@pytest.mark.parametrize(
    "key, value, message",
    [
        ("shading", "gouraud", r"PhongMaterial.shading: expected one of 'phong', 'blinn'"),
        ("normal_scale", -1.0, r"PhongMaterial.normal_scale: expected >= 0"),
        ("reflectivity", 2.0, r"PhongMaterial.reflectivity: expected a number in \[0, 1\]"),
        ("opacity", -0.1, r"PhongMaterial.opacity: expected a number in \[0, 1\]"),
        ("emissive", (1, -1, 0), r"PhongMaterial.emissive: expected non-negative"),
        ("environment", "sky.png", r"PhongMaterial.environment: expected a luciole CubeTexture"),
        ("specular_map", 3, r"PhongMaterial.specular_map: expected a luciole Texture"),
    ],
)
def test_bad_values_name_the_field(key, value, message):
    with pytest.raises(lc.ValidationError, match=message):
        lc.PhongMaterial(**{key: value})


def test_new_fields_are_animatable():
    m = lc.PhongMaterial(environment=_cube())
    m.animate("reflectivity", [0, 1], [0.0, 1.0])
    m.animate("emissive", [0, 1], [(0, 0, 0), (1, 1, 1)])
    m.animate("opacity", [0, 1], [1.0, 0.0])
    m.animate("normal_scale", [0, 1], [0.0, 2.0])
    m.evaluate_animation(0.25)
    assert m.reflectivity == pytest.approx(0.25) and m.opacity == pytest.approx(0.75)
    assert m.normal_scale == pytest.approx(0.5)
    np.testing.assert_allclose(m.emissive, 0.25)


def test_scene_background_and_environment_take_a_cube():
    cube = _cube()
    scene = lc.Scene(background=cube, environment=cube)
    assert scene.background is cube and scene.environment is cube
    scene.background = (0.1, 0.2, 0.3)
    np.testing.assert_allclose(scene.background, (0.1, 0.2, 0.3))
    with pytest.raises(lc.ValidationError, match="Scene.environment: expected a luciole Cube"):
        scene.environment = (1, 1, 1)
    with pytest.raises(lc.ValidationError, match="Scene.background"):
        scene.background = "sky"
