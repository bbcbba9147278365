"""Textured Phong on the GPU against the NumPy sampling and lighting reference.

Planes facing an orthographic camera fill the image; the reference samples the texture at the
uv the GPU interpolated (a debug target) and shades the GPU's own positions and normals.
Tolerance: 99.5 % of channel values within 2/255.
"""

from __future__ import annotations

import gc

import numpy as np
import pytest

import luciole as lc
from conftest import assert_images_close
from stylized_support import expected_image, facing_plane, front_camera, random_image

SIZE = 64
BACKGROUND = (0.1, 0.2, 0.3)
CLOSE = dict(tolerance=2, fraction=0.995, mean=0.5)


def _scene(material, **plane):
    scene = lc.Scene(background=BACKGROUND)
    scene.add(facing_plane(material, **plane))
    scene.add(lc.DirectionalLight(direction=(0.3, -0.2, -1), ambient=0.25, diffuse=0.9,
                                  specular=0.5))  # fmt: skip
    return scene


def _render_and_expect(renderer, scene, camera=None):
    camera = camera or front_camera()
    return renderer.render(scene, camera), expected_image(renderer, scene, camera)


@pytest.mark.parametrize("wrap", ["repeat", "mirrored_repeat", "clamp_to_edge", "clamp_to_border"])
@pytest.mark.parametrize("filter", ["nearest", "linear"])
def test_wrap_and_filter_match_reference(make_renderer, wrap, filter):
    """uv from -1 to 2 over the plane: the 3 x 3 copies show each wrap mode."""
    renderer = make_renderer(SIZE, SIZE)
    tex = lc.Texture(random_image(8, 8, 4, seed=1), wrap=wrap, filter=filter,
                     border_color=(1.0, 0.5, 0.0, 1.0))  # fmt: skip
    material = lc.PhongMaterial(0.4, 0.8, 0.3, 8.0, texture=tex)
    image, expected = _render_and_expect(renderer, _scene(material, uv_scale=3.0, uv_offset=-1.0))
    assert_images_close(f"wrap_{wrap}_{filter}", image, expected, **CLOSE)


def test_wrap_modes_give_different_images(make_renderer):
    renderer = make_renderer(SIZE, SIZE)
    pixels = random_image(8, 8, 4, seed=2)
    images = []
    for wrap in ["repeat", "mirrored_repeat", "clamp_to_edge", "clamp_to_border"]:
        tex = lc.Texture(pixels, wrap=wrap, filter="nearest")
        scene = _scene(lc.PhongMaterial(0.4, 0.8, 0.3, 8.0, texture=tex), uv_scale=3, uv_offset=-1)
        images.append(renderer.render(scene, front_camera()).astype(int))
    centre = slice(SIZE // 3 + 2, 2 * SIZE // 3 - 2)  # the copy at uv in [0, 1]: all agree
    for other in images[1:]:
        np.testing.assert_array_equal(other[centre, centre], images[0][centre, centre])
    for i in range(4):
        for j in range(i + 1, 4):
            assert np.abs(images[i] - images[j]).mean() > 5, (i, j)


def test_image_is_upright(make_renderer):
    """Row 0 of the array is the top of the picture; column 0 its left (v = 0 at the bottom)."""
    renderer = make_renderer(SIZE, SIZE)
    pixels = np.array([[[255, 0, 0], [0, 255, 0]], [[0, 0, 255], [255, 255, 255]]], np.uint8)
    tex = lc.Texture(pixels, filter="nearest")
    scene = lc.Scene(background=0)
    scene.add(facing_plane(lc.PhongMaterial(1.0, 0.0, 0.0, 1.0, texture=tex)))
    scene.add(lc.DirectionalLight(ambient=1.0, diffuse=0.0, specular=0.0))
    image = renderer.render(scene, front_camera())
    q = SIZE // 4
    np.testing.assert_array_equal(image[q, q], [255, 0, 0])
    np.testing.assert_array_equal(image[q, -q], [0, 255, 0])
    np.testing.assert_array_equal(image[-q, q], [0, 0, 255])
    np.testing.assert_array_equal(image[-q, -q], [255, 255, 255])


def test_nearest_and_linear_differ_as_expected(make_renderer):
    renderer = make_renderer(SIZE, SIZE)
    pixels = random_image(4, 4, 3, seed=3)
    results = {}
    for filter in ["nearest", "linear"]:
        tex = lc.Texture(pixels, filter=filter)
        scene = lc.Scene(background=0)
        scene.add(facing_plane(lc.PhongMaterial(1.0, 0.0, 0.0, 1.0, texture=tex)))
        scene.add(lc.DirectionalLight(ambient=1.0, diffuse=0.0, specular=0.0))
        results[filter] = renderer.render(scene, front_camera())
    nearest_colours = {tuple(c) for c in results["nearest"].reshape(-1, 3)}
    assert nearest_colours == {tuple(c) for c in pixels.reshape(-1, 3)}
    assert len({tuple(c) for c in results["linear"].reshape(-1, 3)}) > 100  # gradients


def test_srgb_decoding(make_renderer):
    renderer = make_renderer(SIZE, SIZE)
    pixels = random_image(8, 8, 3, seed=4)
    images = {}
    for space in ["linear", "srgb"]:
        tex = lc.Texture(pixels, filter="linear", colorspace=space)
        scene = _scene(lc.PhongMaterial(0.4, 0.8, 0.3, 8.0, texture=tex))
        images[space], expected = _render_and_expect(renderer, scene)
        assert_images_close(f"colorspace_{space}", images[space], expected, **CLOSE)
    # decoding darkens mid tones: sRGB 0.5 is linear 0.21
    assert images["srgb"].astype(int).mean() < images["linear"].astype(int).mean() - 15


def test_alpha_cutout_shows_the_background(make_renderer):
    renderer = make_renderer(SIZE, SIZE)
    pixels = random_image(8, 8, 4, seed=5)
    pixels[..., 3] = np.where(np.indices((8, 8)).sum(axis=0) % 2 == 0, 40, 230)
    tex = lc.Texture(pixels, filter="nearest")
    material = lc.PhongMaterial(0.4, 0.8, 0.3, 8.0, texture=tex, alpha_cutoff=0.5)
    image, expected = _render_and_expect(renderer, _scene(material))
    assert_images_close("alpha_cutout", image, expected, **CLOSE)
    background = np.round(np.array(BACKGROUND) * 255).astype(np.uint8)
    holes = np.all(image == background, axis=-1)
    assert 0.45 < holes.mean() < 0.55  # every other texel is cut out
    # without a cut-out nothing is discarded
    material.alpha_cutoff = None
    assert not np.all(renderer.render(_scene(material), front_camera()) == background, -1).any()


def test_texture_colour_multiplies_ambient_and_diffuse_not_specular(make_renderer):
    renderer = make_renderer(SIZE, SIZE)
    black = lc.Texture(np.zeros((2, 2, 3), np.uint8))
    scene = lc.Scene(background=0)
    scene.add(facing_plane(lc.PhongMaterial(0.5, 0.8, 1.0, 10.0, texture=black)))
    scene.add(lc.PointLight(position=(0, 0, 1.0), ambient=1.0, diffuse=1.0, specular=1.0))
    image, expected = _render_and_expect(renderer, scene)
    assert_images_close("black_texture_specular", image, expected, **CLOSE)
    assert image[SIZE // 2, SIZE // 2].min() > 200  # the white highlight survives
    assert image[0, 0].max() < 30  # ambient and diffuse are black


def test_mipmaps_average_a_minified_checker(make_renderer):
    renderer = make_renderer(SIZE, SIZE)
    stats = {}
    for filter in ["nearest", "mipmap"]:
        tex = lc.textures.checker(64, 64, colors=((1, 1, 1), (0, 0, 0)), filter=filter)
        scene = lc.Scene(background=0)
        scene.add(facing_plane(lc.PhongMaterial(1.0, 0.0, 0.0, 1.0, texture=tex), size=0.55))
        scene.add(lc.DirectionalLight(ambient=1.0, diffuse=0.0, specular=0.0))
        image = renderer.render(scene, front_camera()).astype(float)[..., 0]
        inner = image[SIZE // 2 - 6 : SIZE // 2 + 6, SIZE // 2 - 6 : SIZE // 2 + 6]
        stats[filter] = (inner.mean(), inner.std())
    mean, std = stats["mipmap"]
    assert abs(mean - 127.5) < 10 and std < 10  # 64 texels on 17.6 pixels: averaged grey
    assert stats["nearest"][1] > 60, stats  # aliased black and white


def test_uploads_once_and_again_after_changes(make_renderer):
    renderer = make_renderer(32, 32)
    tex = lc.Texture(random_image(4, 4, 3))
    scene = _scene(lc.PhongMaterial(texture=tex))
    for _ in range(3):
        renderer.render(scene, front_camera())
    assert renderer.textures.uploads == 1
    tex.filter = "mipmap"
    tex.wrap = "mirrored_repeat"
    renderer.render(scene, front_camera())
    assert renderer.textures.uploads == 1  # sampling state is not content
    tex.set_image(random_image(4, 4, 3, seed=9))
    renderer.render(scene, front_camera())
    assert renderer.textures.uploads == 2
    tex.wrap = "clamp_to_border"  # stored with a border ring
    renderer.render(scene, front_camera())
    assert renderer.textures.uploads == 3
    assert len(renderer.textures) == 1


def test_freed_textures_are_released(make_renderer):
    renderer = make_renderer(32, 32)
    mesh = facing_plane(lc.PhongMaterial(texture=random_image(4, 4, 3)))
    scene = lc.Scene()
    scene.add(mesh)
    renderer.render(scene, front_camera())
    mesh.material = lc.PhongMaterial(texture=random_image(4, 4, 3, seed=1))
    gc.collect()
    renderer.render(scene, front_camera())
    assert len(renderer.textures) == 1


def test_animated_uv_offset(make_renderer):
    renderer = make_renderer(SIZE, SIZE)
    tex = lc.Texture(random_image(8, 8, 3, seed=6), filter="nearest")
    tex.animate("uv_offset", [0, 1], [(0, 0), (0.5, 0.25)])
    scene = _scene(lc.PhongMaterial(0.4, 0.8, 0.3, 8.0, texture=tex))
    first = renderer.render(scene, front_camera(), time=0.0)
    image = renderer.render(scene, front_camera(), time=1.0)
    assert np.abs(first.astype(int) - image).mean() > 5
    assert_images_close(
        "uv_offset", image, expected_image(renderer, scene, front_camera()), **CLOSE
    )
