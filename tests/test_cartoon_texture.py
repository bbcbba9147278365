"""The report's cartoon texture shader on the GPU against the NumPy reference.

Tolerance: 99.5 % of channel values within 2/255 (posterize steps are flat, so a pixel on a
level boundary may flip; those are rare on these random textures).
"""

from __future__ import annotations

import numpy as np
import pytest

import luciole as lc
from conftest import assert_images_close
from stylized_support import expected_image, facing_plane, front_camera, random_image

SIZE = 64
BACKGROUND = (0.8, 0.8, 0.8)
CLOSE = dict(tolerance=2, fraction=0.995, mean=0.5)


def _lights():
    """Every kind of light, as in the report's scene (scaled to a 2 x 2 plane at z = 0)."""
    return [
        lc.DirectionalLight(
            direction=(0, -1, -1), diffuse=(0.3, 0.3, 0.1), specular=(0.3, 0.3, 0.1)
        ),
        lc.PointLight(position=(-2, 1, 2), diffuse=(1, 0, 0), specular=(1, 0, 0), linear=0.5),
        lc.PointLight(position=(2, 1, 2), diffuse=(0, 0, 1), specular=(0, 0, 1), linear=0.5),
        lc.SpotLight(
            position=(0, 0, 3),
            direction=(0, 0, -1),
            ambient=0.1,
            diffuse=0.6,
            specular=0.5,
            inner_angle=10,
            outer_angle=20,
        ),  # fmt: skip
    ]


def _scene(material):
    scene = lc.Scene(background=BACKGROUND)
    scene.add(facing_plane(material))
    for light in _lights():
        scene.add(light)
    return scene


def _texture(seed=0, alphas=(150, 255)):
    pixels = random_image(16, 16, 4, seed=seed)
    pixels[..., 3] = np.random.default_rng(seed + 1).choice(alphas, (16, 16))
    return lc.Texture(pixels, filter="nearest")


def _material(texture, **kwargs):
    return lc.CartoonTextureMaterial((0.2, 0.2, 0.2), (0.9, 0.9, 0.9), (0.6, 0.6, 0.6), 12.0,
                                     texture, **kwargs)  # fmt: skip


@pytest.mark.parametrize("steps", [1, 3, 8])
def test_matches_reference_over_all_light_kinds(make_renderer, steps):
    renderer = make_renderer(SIZE, SIZE)
    scene = _scene(_material(_texture(), steps=steps))
    image = renderer.render(scene, front_camera())
    assert_images_close(
        f"cartoon_steps_{steps}", image, expected_image(renderer, scene, front_camera()), **CLOSE
    )


def test_steps_change_the_image(make_renderer):
    renderer = make_renderer(SIZE, SIZE)
    texture = _texture(alphas=(255,))
    images = [renderer.render(_scene(_material(texture, steps=s)), front_camera()).astype(int)
              for s in (2, 8)]  # fmt: skip
    assert np.abs(images[0] - images[1]).mean() > 3


def test_default_cutoff_discards_alpha_below_0_8(make_renderer):
    renderer = make_renderer(SIZE, SIZE)
    texture = _texture(alphas=(200, 210))  # 0.784 (discarded) and 0.824 (kept)
    material = _material(texture)
    assert material.alpha_cutoff == 0.8
    scene = _scene(material)
    image = renderer.render(scene, front_camera())
    assert_images_close("cartoon_cutoff", image, expected_image(renderer, scene, front_camera()),
                        **CLOSE)  # fmt: skip
    holes = np.all(image == 204, axis=-1)
    discarded = np.kron(texture.image[..., 3] == 200, np.ones((4, 4), bool))
    assert np.mean(holes == discarded) > 0.99


def test_length_includes_alpha(make_renderer):
    """posterize(sqrt(length(tex))) uses the RGBA vector, as the report's shader does."""
    renderer = make_renderer(32, 32)
    pixels = np.full((2, 2, 4), 150, np.uint8)
    colours = []
    for alpha in (220, 255):
        pixels[..., 3] = alpha
        scene = _scene(_material(lc.Texture(pixels), steps=16, alpha_cutoff=0.5))
        colours.append(renderer.render(scene, front_camera())[16, 16].astype(int))
    assert np.abs(colours[0] - colours[1]).max() >= 5


def test_texture_multiplies_the_whole_lit_colour(make_renderer):
    renderer = make_renderer(32, 32)
    black = lc.Texture(np.zeros((2, 2, 3), np.uint8))
    image = renderer.render(_scene(_material(black, alpha_cutoff=0.0)), front_camera())
    assert image.max() == 0  # specular included, unlike the textured Phong


def test_animated_steps_match_reference(make_renderer):
    renderer = make_renderer(SIZE, SIZE)
    material = _material(_texture(seed=3))
    material.animate("steps", [0, 2], [8, 2])
    scene = _scene(material)
    image = renderer.render(scene, front_camera(), time=1.0)
    assert material.steps == 5
    assert_images_close(
        "cartoon_animated", image, expected_image(renderer, scene, front_camera()), **CLOSE
    )


def test_figure5_example_renders(make_renderer, tmp_path):
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "examples" / "figure5_cartoon.py"
    spec = importlib.util.spec_from_file_location("figure5_cartoon", path)
    example = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(example)
    scene, camera = example.build_scene()
    renderer = make_renderer(160, 90)
    frames = [renderer.render(scene, camera, time=t).astype(int) for t in (0.5, 2.5)]
    background = np.round(np.array(scene.background) * 255)
    covered = np.abs(frames[0] - background).sum(axis=-1) > 12
    assert 0.3 < covered.mean() < 0.95  # title, heads and floor; sky above
    title = (slice(15, 40), slice(40, 120))
    assert np.abs(frames[0][title] - frames[1][title]).mean() > 2  # animated: steps, red light
    output = example.main([str(tmp_path / "f5.png"), "--size", "64", "36"])
    assert output.is_file()
