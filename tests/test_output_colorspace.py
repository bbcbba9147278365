"""The opt-in sRGB output: a float image shaded and post-processed linearly, encoded last."""

from __future__ import annotations

import numpy as np
import pytest

import luciole as lc
from conftest import assert_images_close
from luciole.errors import ValidationError
from luciole.reference.color import linear_to_srgb
from luciole.reference.debug_shading import shade_debug_targets


def _scene():
    scene = lc.Scene(background=(0.02, 0.05, 0.1))
    scene.add(lc.Mesh(lc.geometry.plane(8.0, 8.0), lc.materials.PEARL, translation=(0, -1, 0)))
    scene.add(lc.Mesh(lc.geometry.sphere(1.0), lc.materials.JADE))
    scene.add(lc.PointLight(position=(2, 3, 2), diffuse=0.9, specular=0.8, quadratic=0.05))
    scene.add(lc.SpotLight(position=(-2, 3, 1), direction=(2, -3, -1), diffuse=(0.2, 0.3, 0.9),
                           inner_angle=15, outer_angle=30))  # fmt: skip
    return scene, lc.PerspectiveCamera(position=(0, 2, 6), target=(0, -0.3, 0))


def test_linear_to_srgb_reference_values():
    np.testing.assert_allclose(linear_to_srgb([0.0, 0.0031308, 0.5, 1.0, 2.0]),
                               [0.0, 0.04045, 0.735357, 1.0, 1.0], atol=1e-5)  # fmt: skip


def test_srgb_output_matches_the_reference(make_renderer):
    renderer = make_renderer(96, 72, colorspace="srgb")
    scene, camera = _scene()
    image = renderer.render(scene, camera)
    expected = shade_debug_targets(renderer.render_debug(scene, camera), colorspace="srgb")
    # The float image is not quantized before encoding: no dark banding beyond 8-bit output.
    assert_images_close("srgb_output", image, expected)


def test_linear_output_is_the_default_and_unchanged(make_renderer):
    scene, camera = _scene()
    default = make_renderer(64, 48).render(scene, camera)
    linear = make_renderer(64, 48, colorspace="linear").render(scene, camera)
    srgb = make_renderer(64, 48, colorspace="srgb").render(scene, camera)
    np.testing.assert_array_equal(default, linear)
    assert (srgb.astype(int) >= linear.astype(int) - 1).all() and srgb.mean() > linear.mean() + 20


@pytest.mark.parametrize("samples", [0, 4])
def test_srgb_with_effects_readers_and_multisampling(make_renderer, samples):
    scene, camera = _scene()
    scene.meshes()[1].outline = lc.Outline(width=2.0, method="screen")
    scene.fog = lc.Fog("exp", color=(0.5, 0.5, 0.6), density=0.08)
    renderer = make_renderer(64, 48, samples=samples, colorspace="srgb")
    image = renderer.render(scene, camera)
    assert renderer.read_async().result().tolist() == image.tolist()
    window = renderer.ctx.simple_framebuffer((64, 48))
    renderer.render_to(window, scene, camera)
    copied = np.frombuffer(window.read(components=3, alignment=1), np.uint8)
    np.testing.assert_array_equal(copied.reshape(48, 64, 3)[::-1], image)
    window.release()


def test_output_is_validated(make_renderer):
    with pytest.raises(ValidationError, match="colorspace: expected one of linear, srgb"):
        make_renderer(8, 8, colorspace="gamma")


def test_scene_files_and_the_cli_choose_the_colorspace(tmp_path):
    from typer.testing import CliRunner

    from cli_helpers import run_cli, write_scene
    from luciole.errors import SceneFileError
    from luciole.io.images import read_png
    from luciole.io.scene_file import load_scene, loads_scene

    text = """
        [render]
        size = "32x24"
        colorspace = "srgb"
        [camera]
        position = [0, 0, 4]
        [[node]]
        type = "mesh"
        geometry = { primitive = "sphere" }
        [[node]]
        type = "point"
        position = [2, 2, 3]
    """
    path = write_scene(tmp_path, "s.toml", text)
    loaded = load_scene(path)
    assert loaded.colorspace == "srgb"
    srgb = loaded.render()
    linear = loaded.render(colorspace="linear")
    assert srgb.mean() > linear.mean() + 10
    result = run_cli(CliRunner(), "render", path, "-o", tmp_path / "a.png", "-q")
    assert result.exit_code == 0
    np.testing.assert_array_equal(read_png(tmp_path / "a.png"), srgb)
    result = run_cli(
        CliRunner(), "render", path, "-o", tmp_path / "b.png", "--colorspace", "linear"
    )
    np.testing.assert_array_equal(read_png(tmp_path / "b.png"), linear)
    with pytest.raises(SceneFileError, match="render.colorspace"):
        loads_scene(text.replace('"srgb"', '"gamma"'), path="bad.toml")


def test_srgb_decoding_inverts_encoding():
    from luciole.reference.color import srgb_to_linear

    values = np.linspace(0.0, 1.0, 1001)
    np.testing.assert_allclose(srgb_to_linear(linear_to_srgb(values)), values, atol=1e-6)
