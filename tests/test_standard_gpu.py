"""StandardMaterial on the GPU against luciole.reference.standard (debug targets shaded in
NumPy), tolerance as for the other lighting tests (99.5 % of values within 2/255)."""

from __future__ import annotations

import numpy as np
import pytest

import luciole as lc
from conftest import assert_images_close
from stylized_support import expected_image, facing_plane, front_camera, random_image

CLOSE = dict(tolerance=2, fraction=0.995, mean=0.5)


def _scene(material, kind="all", *, sphere=True):
    scene = lc.Scene(background=(0.1, 0.1, 0.1))
    geometry = lc.geometry.sphere(1.0, 96, 48) if sphere else None
    scene.add(lc.Mesh(geometry, material) if sphere else facing_plane(material))
    if kind in ("all", "point"):
        scene.add(lc.PointLight(position=(1.5, 2.0, 2.5), diffuse=0.9, ambient=0.05,
                                linear=0.1))  # fmt: skip
    if kind in ("all", "spot"):
        scene.add(lc.SpotLight(position=(-2, 1, 3), direction=(2, -1, -3), diffuse=0.8,
                               inner_angle=12, outer_angle=25))  # fmt: skip
    if kind in ("all", "directional"):
        scene.add(lc.DirectionalLight(direction=(0.4, -0.5, -1), ambient=0.1, diffuse=0.6))
    return scene


CAMERA = dict(fov=45.0, position=(0.3, 0.5, 4.0), target=(0, 0, 0))


@pytest.mark.parametrize("roughness", [0.05, 0.3, 0.6, 1.0])
@pytest.mark.parametrize("metallic", [0.0, 0.5, 1.0])
def test_spheres_match_the_reference(make_renderer, roughness, metallic):
    material = lc.StandardMaterial((0.9, 0.6, 0.3), metallic, roughness)
    scene = _scene(material)
    camera = lc.PerspectiveCamera(**CAMERA)
    renderer = make_renderer(48, 48)
    image = renderer.render(scene, camera)
    name = f"standard_m{metallic}_r{roughness}"
    assert_images_close(name, image, expected_image(renderer, scene, camera), **CLOSE)


@pytest.mark.parametrize("kind", ["directional", "point", "spot"])
def test_every_light_kind_matches_the_reference(make_renderer, kind):
    scene = _scene(lc.StandardMaterial((0.8, 0.8, 0.9), 0.3, 0.4), kind)
    camera = lc.PerspectiveCamera(**CAMERA)
    renderer = make_renderer(48, 48)
    image = renderer.render(scene, camera)
    assert image.max() > 60
    assert_images_close(f"standard_{kind}", image, expected_image(renderer, scene, camera),
                        **CLOSE)  # fmt: skip


def test_a_white_rough_dielectric_looks_like_white_phong_diffuse(make_renderer):
    camera = lc.PerspectiveCamera(**CAMERA)
    renderer = make_renderer(48, 48)
    standard = renderer.render(_scene(lc.StandardMaterial()), camera).astype(int)
    phong = renderer.render(_scene(lc.PhongMaterial(1.0, 1.0, 0.0, 1.0)), camera).astype(int)
    difference = np.abs(standard - phong)
    assert difference.max() <= 14  # the dielectric's Fresnel share, a few % of the light
    assert difference.mean() < 3


def test_maps_opacity_and_cutoff_match_the_reference(make_renderer):
    base = lc.Texture(random_image(8, 8, 4, seed=1), filter="nearest", colorspace="srgb")
    packed = lc.Texture(random_image(8, 8, 3, seed=2), filter="nearest", colorspace="linear")
    occlusion = lc.Texture(random_image(8, 8, 3, seed=3), filter="nearest", colorspace="linear")
    emissive = lc.Texture(random_image(8, 8, 3, seed=4), filter="nearest", colorspace="linear")
    material = lc.StandardMaterial((0.9, 0.8, 0.7), 0.8, 0.7, base_color_map=base,
                                   metallic_roughness_map=packed, occlusion_map=occlusion,
                                   occlusion_strength=0.7, emissive=(0.2, 0.1, 0.0),
                                   emissive_map=emissive, alpha_cutoff=0.3)  # fmt: skip
    scene = _scene(material, sphere=False)
    renderer = make_renderer(64, 64)
    image = renderer.render(scene, front_camera())
    expected = expected_image(renderer, scene, front_camera())
    assert_images_close("standard_maps", image, expected, **CLOSE)
    assert (image == 26).all(axis=-1).sum() > 64  # cut-out texels show the background


def test_blending_over_the_background(make_renderer):
    material = lc.StandardMaterial((0.2, 0.9, 0.3), 0.0, 0.5, opacity=0.4)
    scene = _scene(material, sphere=False)
    renderer = make_renderer(32, 32)
    image = renderer.render(scene, front_camera()).astype(float)
    material.opacity = 1.0
    opaque = renderer.render(scene, front_camera()).astype(float)
    # "over": 0.4 * colour + 0.6 * background (0.1), per 8-bit value
    assert np.abs(image - (0.4 * opaque + 0.6 * 25.5)).max() <= 1.5


def test_adding_lights_never_recompiles(make_renderer):
    scene = _scene(lc.StandardMaterial((0.5, 0.5, 0.9), 0.5, 0.5))
    camera = lc.PerspectiveCamera(**CAMERA)
    renderer = make_renderer(32, 32)
    renderer.render(scene, camera)
    programs = dict(renderer.programs._programs)
    extra = [scene.add(lc.PointLight(position=(x * 0.1, 2, 1), diffuse=0.01, range=1.5))
             for x in range(-20, 20)]  # fmt: skip
    extra += [
        scene.add(lc.SpotLight(position=(0, 3, x * 0.1), diffuse=0.01)) for x in range(700)
    ]  # fmt: skip: past the uniform block, into the texture
    renderer.render(scene, camera)
    for light in extra:
        scene.remove(light)
    renderer.render(scene, camera)
    assert renderer.programs._programs == programs


def test_shadows_darken_the_direct_light_only(make_renderer):
    material = lc.StandardMaterial((0.8, 0.8, 0.8), 0.0, 0.6)
    scene = lc.Scene(background=(0, 0, 0))
    floor = scene.add(lc.Mesh(lc.geometry.plane(6, 6), material))
    box = scene.add(lc.Mesh(lc.geometry.box(1, 1, 1), material, translation=(0, 1.5, 0)))
    box.cast_shadow = True
    light = scene.add(lc.DirectionalLight(direction=(1, -1, 0), ambient=0.2, diffuse=0.8))
    light.cast_shadow = True
    floor.receive_shadow = True
    camera = lc.PerspectiveCamera(fov=40, position=(0, 6, 0), target=(0, 0, 0), up=(0, 0, -1))
    renderer = make_renderer(48, 48)
    image = renderer.render(scene, camera).astype(int)
    shadowed = image[24, 43]  # the floor at x = 1.8, in the box's shadow
    # in the shadow only the ambient term La * c_diff is left: 0.2 * 0.8
    np.testing.assert_allclose(shadowed, round(0.2 * 0.8 * 255), atol=1)
    light.cast_shadow = False
    assert renderer.render(scene, camera)[24, 43, 0] > shadowed[0] + 60


def test_data_outputs_and_outlines_treat_it_as_any_surface(make_renderer):
    camera = lc.PerspectiveCamera(**CAMERA)
    renderer = make_renderer(32, 32)
    standard_scene = _scene(lc.StandardMaterial((0.3, 0.6, 0.9), 0.2, 0.5))
    phong_scene = _scene(lc.PhongMaterial())
    names = ("depth", "normal")
    standard = renderer.render(standard_scene, camera, outputs=names)
    phong = renderer.render(phong_scene, camera, outputs=names)
    for name in names:
        np.testing.assert_array_equal(standard[name], phong[name])
    plain = renderer.render(standard_scene, camera)
    standard_scene.children[0].outline = lc.Outline(width=2.0, color=(1.0, 0.0, 1.0))
    outlined = renderer.render(standard_scene, camera)
    magenta = (outlined[..., 0] > 200) & (outlined[..., 1] < 40) & (outlined[..., 2] > 200)
    assert magenta.sum() > 20 and not ((plain[..., 0] > 200) & (plain[..., 1] < 40)).any()


def test_data_maps_are_read_as_stored_whatever_the_output(make_renderer):
    # an "auto" texture shows colours as painted (decoded for sRGB output); maps that hold
    # numbers must read as stored in both outputs, as an explicitly linear one does
    texels = random_image(8, 8, 3, seed=6)
    for colorspace in ("linear", "srgb"):
        renderer = make_renderer(32, 32, colorspace=colorspace)
        images = []
        for space in ("auto", "linear"):
            data = lc.Texture(texels, filter="nearest", colorspace=space)
            material = lc.StandardMaterial((0.8, 0.7, 0.6), 1.0, 1.0, occlusion_map=data,
                                           metallic_roughness_map=data)  # fmt: skip
            images.append(renderer.render(_scene(material, sphere=False), front_camera()))
        np.testing.assert_array_equal(images[0], images[1])
