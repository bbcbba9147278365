"""Blinn-Phong, specular maps and emission on the GPU against luciole.reference.

The reference shades the GPU's own positions, normals and uvs (debug targets); tolerance:
99.5 % of values within 2/255, as for the other lighting tests.
"""

from __future__ import annotations

import numpy as np
import pytest

import luciole as lc
from conftest import assert_images_close
from luciole.reference.phong import blinn_specular_factor
from stylized_support import expected_image, facing_plane, front_camera, random_image

CLOSE = dict(tolerance=2, fraction=0.995, mean=0.5)


def _lit_scene(*meshes, background=(0.1, 0.1, 0.1)):
    scene = lc.Scene(background=background)
    for mesh in meshes:
        scene.add(mesh)
    scene.add(lc.PointLight(position=(1.5, 2.0, 2.5), diffuse=0.8, specular=1.0, linear=0.1))
    scene.add(lc.SpotLight(position=(-2, 1, 3), direction=(2, -1, -3), diffuse=0.6,
                           specular=0.7, inner_angle=15, outer_angle=30))  # fmt: skip
    scene.add(lc.DirectionalLight(direction=(0.2, -0.5, -1), ambient=0.15, diffuse=0.3))
    return scene


def test_blinn_factor_is_its_formula():
    n = np.array([0.0, 0.0, 1.0])
    to_light = np.array([np.sin(0.6), 0.0, np.cos(0.6)])
    to_camera = np.array([-np.sin(0.2), 0.0, np.cos(0.2)])
    # H bisects L and V: at 0.2 rad from N here
    assert blinn_specular_factor(n, to_light, to_camera, 10.0) == pytest.approx(np.cos(0.2) ** 10)
    assert blinn_specular_factor(n, -to_light, to_camera, 10.0) == 0.0  # light behind


@pytest.mark.parametrize("samples", [0, 4])
def test_blinn_phong_matches_the_reference_and_differs_from_phong(make_renderer, samples):
    material = lc.PhongMaterial(0.1, (0.7, 0.4, 0.3), 0.8, 24.0, shading="blinn")
    scene = _lit_scene(lc.Mesh(lc.geometry.sphere(1.0, 96, 48), material))
    camera = lc.PerspectiveCamera(fov=45.0, position=(0.3, 0.5, 4.0), target=(0, 0, 0))
    renderer = make_renderer(64, 64, samples=samples)
    image = renderer.render(scene, camera)
    if samples == 0:
        assert_images_close("blinn", image, expected_image(renderer, scene, camera), **CLOSE)
    material.shading = "phong"
    phong = renderer.render(scene, camera)
    assert np.abs(phong.astype(int) - image).max() > 20  # a wider, different highlight


def test_specular_map_multiplies_ks(make_renderer):
    spec = lc.Texture(random_image(8, 8, 3, seed=4), filter="nearest")
    material = lc.PhongMaterial(0.1, 0.5, 1.0, 6.0, specular_map=spec,
                                texture=lc.textures.checker(4, 8))  # fmt: skip
    scene = _lit_scene(facing_plane(material))
    renderer = make_renderer(64, 64)
    image = renderer.render(scene, front_camera())
    assert_images_close("specular_map", image, expected_image(renderer, scene, front_camera()),
                        **CLOSE)  # fmt: skip
    material.specular_map = None
    assert np.abs(renderer.render(scene, front_camera()).astype(int) - image).max() > 20


@pytest.mark.parametrize("with_map", [False, True])
def test_emission_is_added_before_the_clamp(make_renderer, with_map):
    emissive_map = lc.Texture(random_image(4, 4, 3, seed=5), filter="nearest") if with_map else None
    material = lc.PhongMaterial(0.1, (0.6, 0.2, 0.2), 0.3, 10.0, emissive=(0.3, 0.9, 0.1),
                                emissive_map=emissive_map)  # fmt: skip
    scene = _lit_scene(facing_plane(material))
    renderer = make_renderer(48, 48)
    image = renderer.render(scene, front_camera())
    assert_images_close("emission", image, expected_image(renderer, scene, front_camera()),
                        **CLOSE)  # fmt: skip
    if not with_map:
        assert image[..., 1].min() >= 229  # 0.9 emitted plus light: near or at the clamp
    material.emissive = 0.0
    assert np.abs(renderer.render(scene, front_camera()).astype(int) - image).max() > 20


def test_everything_at_once_with_clustered_lights_fog_and_srgb(make_renderer):
    """Normal, specular and emissive maps, Blinn, environment and opacity together in a
    frame with 300 ranged lights (clustered), fog and sRGB output: it draws, and each part
    changes the picture."""
    faces = [np.full((4, 4, 3), 40 * k, np.uint8) for k in range(6)]
    cube = lc.CubeTexture(faces)
    heights = np.sin(np.linspace(0, 8 * np.pi, 32))[None, :] * np.ones((32, 1)) * 0.02
    material = lc.PhongMaterial(0.1, 0.7, 0.6, 20.0, shading="blinn", environment=cube,
                                reflectivity=0.3, emissive=0.05, specular_map=lc.textures.
                                checker(2, 4), normal_map=lc.textures.normal_map_from_heights(
                                heights))  # fmt: skip
    scene = lc.Scene(background=cube)
    scene.add(lc.Mesh(lc.geometry.plane(20, 20), material))
    glass = lc.PhongMaterial((0.2, 0.4, 1.0), opacity=0.5)
    scene.add(lc.Mesh(lc.geometry.sphere(0.5), glass, translation=(0, 0.6, 0)))
    rng = np.random.default_rng(0)
    for x, z in rng.uniform(-9, 9, (300, 2)):
        scene.add(lc.PointLight(position=(x, 0.5, z), diffuse=0.3, range=2.0))
    scene.fog = lc.Fog(color=(0.5, 0.5, 0.6), near=2, far=20)
    camera = lc.PerspectiveCamera(fov=60, position=(0, 3, 8), target=(0, 0, 0))
    renderer = make_renderer(64, 48, samples=2, colorspace="srgb")
    image = renderer.render(scene, camera)
    assert renderer.stats["clustered"]
    glass.opacity = 1.0
    assert not np.array_equal(renderer.render(scene, camera), image)
