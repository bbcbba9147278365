"""glTF materials as StandardMaterials (the default), every core texture, and the viewer
set-up of files without lights (room environment, key light, neutral tone mapping)."""

from __future__ import annotations

import numpy as np
import pytest

import luciole as lc
from gltf_builder import GltfBuilder, cube, quad
from luciole.io.scene_file import load_scene
from stylized_support import random_image


def _textured_file(tmp_path):
    builder = GltfBuilder()
    positions, normals, uvs, tangents, indices = quad()
    textures = [builder.texture(random_image(4, 4, 4, seed=k)) for k in range(5)]
    transform = {"KHR_texture_transform": {"offset": [0.5, 0.0], "rotation": 0.3}}
    material = builder.material(
        name="every map",
        pbrMetallicRoughness={
            "baseColorFactor": [0.8, 0.6, 0.4, 1.0],
            "metallicFactor": 0.25,
            "roughnessFactor": 0.75,
            "baseColorTexture": {"index": textures[0], "extensions": transform},
            "metallicRoughnessTexture": {"index": textures[1]},
        },
        normalTexture={"index": textures[2], "scale": 0.5},
        occlusionTexture={"index": textures[3], "strength": 0.7, "texCoord": 1},
        emissiveTexture={"index": textures[4]},
        emissiveFactor=[1.0, 0.5, 0.25],
        extensions={"KHR_materials_emissive_strength": {"emissiveStrength": 4.0}},
        doubleSided=True,
    )
    builder.gltf.extensionsUsed += ["KHR_texture_transform", "KHR_materials_emissive_strength"]
    mesh = builder.mesh(positions, indices, normals, uvs, tangents, material=material)
    builder.gltf.meshes[mesh].primitives[0].attributes.TEXCOORD_1 = builder.accessor(uvs)
    builder.node(mesh=mesh)
    builder.node(mesh=builder.mesh(*cube()[:1], indices=cube()[2]))  # no material
    return builder.save_glb(tmp_path / "maps.glb")


def test_every_core_texture_becomes_its_map(tmp_path):
    model = lc.load_gltf(_textured_file(tmp_path))
    m = model.nodes[0].material
    assert isinstance(m, lc.StandardMaterial) and m.side == "both"
    np.testing.assert_allclose(m.base_color, (0.8, 0.6, 0.4))
    assert (m.metallic, m.roughness) == (0.25, 0.75)
    assert m.base_color_map.colorspace == "srgb" and m.base_color_map.uv_rotation == 0.3
    assert m.metallic_roughness_map.colorspace == "linear"
    assert m.normal_map.colorspace == "linear" and m.normal_scale == 0.5
    assert m.occlusion_map.uv_set == 1 and m.occlusion_strength == pytest.approx(0.7)
    assert m.emissive_map.colorspace == "srgb"
    np.testing.assert_allclose(m.emissive, (4.0, 2.0, 1.0))  # times emissive_strength
    default = model.nodes[1].material  # the specification's default material
    assert isinstance(default, lc.StandardMaterial)
    assert (default.metallic, default.roughness) == (1.0, 1.0)
    np.testing.assert_allclose(default.base_color, 1.0)


def test_phong_keeps_the_approximation(tmp_path):
    with pytest.warns(lc.io.gltf.GltfWarning, match="occlusionTexture is ignored"):
        model = lc.load_gltf(_textured_file(tmp_path), materials="phong")
    assert type(model.nodes[0].material) is lc.PhongMaterial
    assert model.tone_mapping is None and model.scene.environment is None
    with pytest.raises(lc.ValidationError, match=r"materials must be 'standard' or 'phong'"):
        lc.load_gltf(_textured_file(tmp_path), materials="lambert")


def _red_box(tmp_path, lights=False):
    """Khronos's Box: a red material that leaves metallicFactor out (glTF's default 1)."""
    builder = GltfBuilder()
    positions, normals, indices = cube()
    red = builder.material(pbrMetallicRoughness={"baseColorFactor": [0.8, 0.0, 0.0, 1.0]})
    builder.node(mesh=builder.mesh(positions, indices, normals, material=red),
                 rotation=[0.2, 0.3, 0.0, 0.93])  # fmt: skip
    if lights:
        builder.lights({"type": "directional", "intensity": 3.0})
        builder.node(extensions={"KHR_lights_punctual": {"light": 0}})
    return builder.save_glb(tmp_path / "box.glb")


def test_files_without_lights_get_the_viewer_set_up(tmp_path):
    model = lc.load_gltf(_red_box(tmp_path))
    assert isinstance(model.scene.environment, lc.CubeTexture)
    assert model.tone_mapping == "neutral"
    assert [type(c).__name__ for c in model.camera.children] == ["DirectionalLight"]
    loaded = load_scene(_red_box(tmp_path))
    assert loaded.tone_mapping == "neutral" and loaded.colorspace == "srgb"
    lit = lc.load_gltf(_red_box(tmp_path, lights=True))
    assert lit.scene.environment is None and lit.tone_mapping is None
    bare = lc.load_gltf(_red_box(tmp_path), default_lights=False)
    assert bare.scene.environment is None and bare.tone_mapping is None


def test_a_metallic_red_box_is_red_not_black(tmp_path):
    """The issue's first complaint: Box (metallic by default) rendered nearly black with the
    Phong approximation; with StandardMaterial and the room environment it shows its red."""
    path = _red_box(tmp_path)
    images = {}
    for kind in ("phong", "standard"):
        loaded = load_scene(path, materials=kind)
        images[kind] = loaded.render(96, 72)
    covered = np.abs(images["standard"].astype(int) - images["standard"][0, 0]).sum(-1) > 0
    standard = images["standard"][covered].astype(float).mean(axis=0)
    phong = images["phong"][covered].astype(float).mean(axis=0)
    assert covered.mean() > 0.1
    assert standard[0] > 90 and standard[0] > 2 * max(standard[1], standard[2])  # red
    assert standard[0] > 2 * phong[0]  # the Phong approximation is much darker
