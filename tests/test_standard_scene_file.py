"""``type = "standard"`` materials and the room environment in scene files: every key of
StandardMaterial, errors naming the file, the key and what was expected, and a material
written out as TOML that loads back to the same values and the same image."""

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
geometry = { primitive = "sphere" }
material = "m"
"""


def _toml_value(value) -> str:
    if isinstance(value, str):
        return f'"{value}"'
    if isinstance(value, (list, tuple, np.ndarray)):
        return "[" + ", ".join(_toml_value(float(v)) for v in value) + "]"
    return repr(float(value))


def test_every_key_reaches_the_material(tmp_path):
    Image.fromarray(np.full((4, 4, 3), 200, np.uint8)).save(tmp_path / "albedo.png")
    (tmp_path / "s.toml").write_text(
        "[scene]\nenvironment = { room = 16 }\nenvironment_intensity = 0.5\n"
        '[materials.m]\ntype = "standard"\nbase_color = [1.0, 0.78, 0.34]\nmetallic = 1\n'
        'roughness = 0.3\nbase_color_map = "albedo.png"\n'
        'metallic_roughness_map = { file = "albedo.png", filter = "nearest" }\n'
        'normal_map = "albedo.png"\nnormal_scale = 0.5\nocclusion_map = "albedo.png"\n'
        'occlusion_strength = 0.7\nemissive = 0.1\nemissive_map = "albedo.png"\n'
        'opacity = 0.8\nalpha_cutoff = 0.25\nside = "both"\n' + NODES
    )
    scene = load_scene(tmp_path / "s.toml").scene
    material = scene.meshes()[0].material
    assert isinstance(material, lc.StandardMaterial) and material.name == "m"
    np.testing.assert_allclose(material.base_color, (1.0, 0.78, 0.34))
    assert (material.metallic, material.roughness) == (1.0, 0.3)
    assert material.normal_scale == 0.5 and material.occlusion_strength == 0.7
    np.testing.assert_allclose(material.emissive, 0.1)
    assert (material.opacity, material.alpha_cutoff, material.side) == (0.8, 0.25, "both")
    for key in ("base_color_map", "metallic_roughness_map", "normal_map", "occlusion_map",
                "emissive_map"):  # fmt: skip
        assert isinstance(getattr(material, key), lc.Texture), key
    assert material.metallic_roughness_map.filter == "nearest"
    assert scene.environment.name == "room" and scene.environment.size == 16
    assert scene.environment_intensity == 0.5


def test_room_and_cube_environments():
    scene = loads_scene('[scene]\nenvironment = "room"\n').scene
    assert scene.environment.name == "room" and scene.environment.size == 64
    loaded = loads_scene(
        '[materials.m]\ntype = "standard"\nenvironment = { sky = {}, size = 8 }\n' + NODES
    )
    assert loaded.scene.meshes()[0].material.environment.size == 8


@pytest.mark.parametrize(
    ("line", "message"),
    [
        ('roughness = "x"', r"s\.toml: materials\.m\.roughness: expected a number, got \"x\""),
        ("roughness = 3", r"s\.toml: materials\.m\.roughness: expected a number in \[0, 1\]"),
        ("metallic = -1", r"s\.toml: materials\.m\.metallic: .*\[0, 1\]"),
        ("base_color = [1, 2]", r"s\.toml: materials\.m\.base_color: expected"),
        ("rougness = 0.5", r"s\.toml: materials\.m\.rougness: unknown key .*'roughness'"),
        ('side = "up"', r"s\.toml: materials\.m\.side: .*'front'"),
        ("base_color_map = 3", r"s\.toml: materials\.m\.base_color_map: expected an image path"),
        ('environment = "roof"', r"s\.toml: materials\.m\.environment: expected a cube texture"),
    ],
)
def test_errors_name_the_file_the_key_and_what_was_expected(tmp_path, line, message):
    path = tmp_path / "s.toml"
    path.write_text(f'[materials.m]\ntype = "standard"\n{line}\n' + NODES)
    with pytest.raises(SceneFileError, match=message):
        load_scene(path)


def test_unknown_material_type_lists_standard(tmp_path):
    path = tmp_path / "s.toml"
    path.write_text('[materials.m]\ntype = "standart"\n' + NODES)
    with pytest.raises(SceneFileError, match=r"materials\.m\.type: .*'standard'"):
        load_scene(path)


def test_a_material_written_as_toml_loads_back_and_renders_the_same():
    made = lc.StandardMaterial((0.9, 0.2, 0.1), metallic=0.25, roughness=0.6, emissive=0.05,
                               occlusion_strength=0.5, opacity=1.0, side="front")  # fmt: skip
    keys = {"base_color": made.base_color, "metallic": made.metallic,
            "roughness": made.roughness, "emissive": made.emissive,
            "occlusion_strength": made.occlusion_strength, "opacity": made.opacity,
            "side": made.side}  # fmt: skip
    table = "".join(f"{k} = {_toml_value(v)}\n" for k, v in keys.items())
    text = (
        '[scene]\nenvironment = { room = 16 }\n[render]\ntone_mapping = "neutral"\n'
        "[camera]\nposition = [0, 0, 3]\ntarget = [0, 0, 0]\n"
        '[[node]]\ntype = "directional"\ndirection = [-0.4, -0.6, -1]\n'
        f'[materials.m]\ntype = "standard"\n{table}' + NODES
    )
    loaded = loads_scene(text)
    material = loaded.scene.meshes()[0].material
    for key, value in keys.items():
        if isinstance(value, str):
            assert getattr(material, key) == value
        else:
            np.testing.assert_allclose(getattr(material, key), value, err_msg=key)
    scene = lc.Scene(environment=lc.cube_textures.room(16))
    scene.add(lc.Mesh(lc.geometry.sphere(), made))
    scene.add(lc.DirectionalLight(direction=(-0.4, -0.6, -1)))
    camera = lc.PerspectiveCamera(position=(0, 0, 3), target=(0, 0, 0))
    by_hand = lc.render(scene, camera, 64, 48, tone_mapping="neutral")
    np.testing.assert_array_equal(loaded.render(64, 48), by_hand)
