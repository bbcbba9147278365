"""Scene-file keys of textures, textured Phong, cartoon_texture and toon materials."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

import luciole as lc
from luciole.errors import SceneFileError
from luciole.io.scene_file import load_scene, loads_scene

NODES = """
[[node]]
type = "mesh"
geometry = { primitive = "plane" }
material = "m"

[[node]]
type = "directional"
direction = [0, -1, 0]
"""


def _material(table: str, path=None):
    loaded = loads_scene(f"[materials.m]\n{table}\n{NODES}", path=path)
    return loaded.scene.meshes()[0].material, loaded


def test_phong_texture_relative_to_the_scene_file(tmp_path):
    pixels = np.random.default_rng(0).integers(0, 256, (4, 6, 4), dtype=np.uint8)
    Image.fromarray(pixels, "RGBA").save(tmp_path / "wood.png")
    scene_path = tmp_path / "scene.toml"
    scene_path.write_text(
        '[materials.m]\npreset = "pearl"\nalpha_cutoff = 0.5\n'
        'texture = { file = "wood.png", wrap = "mirrored_repeat", filter = "nearest", '
        "uv_scale = 2, border_color = [1, 0, 0] }\n" + NODES
    )
    material = load_scene(scene_path).scene.meshes()[0].material
    assert type(material) is lc.PhongMaterial and material.alpha_cutoff == 0.5
    np.testing.assert_array_equal(material.texture.image, pixels)
    assert material.texture.wrap == "mirrored_repeat" and material.texture.filter == "nearest"
    np.testing.assert_array_equal(material.texture.uv_scale, [2, 2])
    np.testing.assert_allclose(material.ambient, lc.materials.PEARL.ambient)


def test_plain_phong_still_works():
    material, _ = _material("diffuse = [1, 0, 0]")
    assert type(material) is lc.PhongMaterial and material.texture is None


def test_cartoon_texture_with_a_checker():
    material, loaded = _material(
        'type = "cartoon_texture"\nshininess = 12\nsteps = 4\n'
        "texture = { checker = 4, colors = [[1, 1, 1], 0.2] }"
    )
    assert isinstance(material, lc.CartoonTextureMaterial)
    assert material.steps == 4 and material.alpha_cutoff == 0.8 and material.shininess == 12
    assert material.texture.size == (64, 64)
    image = loaded.render(32, 32)
    assert image.shape == (32, 32, 3)


def test_toon_with_a_colour_ramp():
    material, _ = _material(
        'type = "toon"\ncolor = [1, 0.5, 0.2]\nramp = [0.1, 0.5, [1, 1, 0.9]]\nrim = true\n'
        "thresholds = [0.5, 0.1]\nlevels = [1.0, 0.4]"
    )
    assert isinstance(material, lc.ToonMaterial) and material.rim
    assert material.ramp.size == (3, 1)
    np.testing.assert_array_equal(material.levels, [1.0, 0.4])


@pytest.mark.parametrize(
    ("table", "where", "what"),
    [
        ('texture = "missing.png"', "materials.m.texture", "missing.png"),
        ('texture = { file = "a.png", wrap = "mirror" }', "materials.m.texture.wrap", "repeat"),
        ('texture = { file = "a.png", checker = 2 }', "materials.m.texture", "exactly one"),
        ("texture = 3", "materials.m.texture", "image path"),
        ('type = "cartoon_texture"', "materials.m.texture", "missing"),
        (
            'type = "cartoon_texture"\ntexture = { checker = 2 }\nsteps = 0',
            "materials.m.steps",
            ">= 1",
        ),
        ('type = "toon"\nthresholds = [0.1, 0.5, 0.0]', "materials.m.thresholds", "decreasing"),
        ('type = "toon"\nrim_threshold = 3', "materials.m.rim_threshold", "[0, 1]"),
        ('type = "toon"\ncolour = 1', "materials.m.colour", "unknown key"),
        ("alpha_cutoff = 2", "materials.m.alpha_cutoff", "[0, 1]"),
    ],
)
def test_errors_name_the_key(tmp_path, table, where, what):
    with pytest.raises(SceneFileError) as info:
        _material(table, path=tmp_path / "scene.toml")
    message = str(info.value)
    assert where in message and what in message, message
