"""lc.StandardMaterial as data, and its NumPy reference (luciole.reference.standard)."""

from __future__ import annotations

import numpy as np
import pytest

import luciole as lc
from luciole.reference import standard as ref
from luciole.reference.phong import shade_surface


def test_defaults_validation_and_copy():
    material = lc.StandardMaterial()
    assert tuple(material.base_color) == (1, 1, 1)
    assert (material.metallic, material.roughness, material.opacity) == (0.0, 1.0, 1.0)
    assert repr(material) == "StandardMaterial()"
    with pytest.raises(lc.ValidationError, match=r"StandardMaterial.roughness: .* \[0, 1\]"):
        material.roughness = 1.5
    with pytest.raises(lc.ValidationError, match="metallic"):
        lc.StandardMaterial(metallic=-0.1)
    with pytest.raises(lc.ValidationError, match="colorspace='linear'"):
        lc.StandardMaterial(metallic_roughness_map=lc.Texture(np.zeros((2, 2, 3), np.uint8),
                                                              colorspace="srgb"))  # fmt: skip
    copy = lc.StandardMaterial((1, 0, 0), 1.0, 0.3, name="red").copy(roughness=0.5)
    assert (tuple(copy.base_color), copy.metallic, copy.roughness) == ((1, 0, 0), 1.0, 0.5)
    assert copy.name == "red" and "roughness=0.5" in repr(copy)
    assert not material.uses_tangents


def test_the_terms_are_the_issue_equations():
    alpha = 0.25
    # D peaks at N.H = 1 at 1 / (pi alpha^2)
    assert ref.distribution_ggx(1.0, alpha) == pytest.approx(1 / (np.pi * alpha**2))
    # V at normal incidence: 0.5 / (2 * 1 * 1) whatever alpha
    assert ref.visibility_smith_ggx(1.0, 1.0, alpha) == pytest.approx(0.25)
    f = ref.fresnel_schlick(np.array([0.04, 0.5, 1.0]), 0.0)  # grazing: 1
    np.testing.assert_allclose(f, 1.0)
    np.testing.assert_allclose(ref.specular_color((1, 0.5, 0), 1.0), (1, 0.5, 0))
    np.testing.assert_allclose(ref.specular_color((1, 0.5, 0), 0.0), 0.04)
    np.testing.assert_allclose(ref.diffuse_color((1, 0.5, 0), 1.0), 0.0)


def test_d_integrates_to_one_over_the_projected_hemisphere():
    # integral of D(h) (N.H) over the hemisphere = 1, for every roughness
    theta = np.linspace(0.0, np.pi / 2, 200001)
    for roughness in (0.2, 0.5, 1.0):
        alpha = ref.roughness_alpha(roughness)
        integrand = ref.distribution_ggx(np.cos(theta), alpha) * np.cos(theta) * np.sin(theta)
        assert 2 * np.pi * np.trapezoid(integrand, theta) == pytest.approx(1.0, rel=1e-3)


def _lights():
    return [
        lc.DirectionalLight(direction=(0.3, -0.6, -1), ambient=0.1, diffuse=0.7),
        lc.PointLight(position=(1, 2, 3), diffuse=0.8, linear=0.1),
        lc.SpotLight(
            position=(-2, 1, 3), direction=(2, -1, -3), diffuse=0.6, inner_angle=15, outer_angle=30
        ),  # fmt: skip
    ]


def test_a_white_rough_dielectric_is_about_a_white_phong_diffuse_surface():
    rng = np.random.default_rng(3)
    position = rng.uniform(-1, 1, (500, 3)) * (1, 1, 0)
    normal = np.tile((0.0, 0.0, 1.0), (500, 1))
    camera = (0.0, 0.0, 5.0)
    standard = ref.shade_standard_surface(_lights(), lc.StandardMaterial(), position, normal,
                                          camera, clamp=False)  # fmt: skip
    phong = shade_surface(_lights(), lc.PhongMaterial(1.0, 1.0, 0.0, 1.0), position, normal,
                          camera, clamp=False)  # fmt: skip
    difference = np.abs(standard - phong)
    assert difference.max() < 0.05  # the Fresnel share of a dielectric, a few %
    assert difference.max() > 0.001


def test_metals_reflect_their_colour_and_no_diffuse_light():
    normal = np.array([[0.0, 0.0, 1.0]])
    light = lc.DirectionalLight(direction=(0, 0, -1), ambient=0.5, diffuse=1.0)
    gold = lc.StandardMaterial((1.0, 0.7, 0.2), metallic=1.0, roughness=0.5)
    # mirror geometry: V = L = N, so H = N, F = F0 = base
    color = ref.shade_standard_surface([light], gold, [[0, 0, 0]], normal, (0, 0, 10),
                                       clamp=False)  # fmt: skip
    alpha = ref.roughness_alpha(0.5)
    expected = np.pi * np.array([1.0, 0.7, 0.2]) * ref.distribution_ggx(1.0, alpha) * 0.25
    np.testing.assert_allclose(color[0], expected)  # no ambient: c_diff = 0


def test_each_animated_property_sets_the_uniform_the_table_names():
    from luciole.render.material_uniforms import ANIMATED_UNIFORMS, material_uniforms
    from luciole.render.programs import material_program, standard_variant

    flat = lc.Texture(np.full((2, 2, 3), 128, np.uint8), colorspace="linear")
    material = lc.StandardMaterial((0.5, 0.4, 0.3), 0.5, 0.5, alpha_cutoff=0.5,
                                   emissive=0.2, opacity=0.8, normal_map=flat)  # fmt: skip
    for prop, (uniform, _) in ANIMATED_UNIFORMS["standard"].items():
        current = np.asarray(getattr(material, prop), float)
        setattr(material, prop, current * 0.5 + 0.01)
        np.testing.assert_allclose(material_uniforms(material).values[uniform],
                                   np.asarray(getattr(material, prop)))  # fmt: skip
    assert material_program(lc.StandardMaterial()) is standard_variant(())
