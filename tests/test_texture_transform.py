"""Texture rotation (KHR_texture_transform's rotation) and a wrap mode per axis (glTF's wrapS
and wrapT): the GPU against luciole.reference.stylized.sample_texture, and glTF's transform
against its formula."""

from __future__ import annotations

import math

import numpy as np
import pytest

import luciole as lc
from conftest import assert_images_close
from gltf_builder import GltfBuilder, quad
from luciole.reference.phong import to_unorm8
from luciole.reference.stylized import shade_material_surface
from luciole.reference.vertex_colors import barycentric_weights
from stylized_support import expected_image, facing_plane, front_camera, random_image

CLOSE = dict(tolerance=2, fraction=0.995, mean=0.5)


def _lit(mesh) -> lc.Scene:
    scene = lc.Scene(background=(0.1, 0.1, 0.1))
    scene.add(mesh)
    scene.add(lc.DirectionalLight(direction=(0, 0, -1), ambient=0.3, diffuse=0.7))
    return scene


@pytest.mark.parametrize(
    "wrap, rotation",
    [
        (("repeat", "clamp_to_edge"), 0.0),
        (("mirrored_repeat", "repeat"), 0.6),
        ("mirrored_repeat", -1.1),
        (("clamp_to_edge", "mirrored_repeat"), 2.0),
    ],
)
def test_rotated_and_per_axis_wrapped_textures_match_the_reference(make_renderer, wrap, rotation):
    pixels = random_image(5, 7, 4, seed=9)
    texture = lc.Texture(pixels, wrap=wrap, filter="nearest", uv_scale=(2.5, 1.7),
                         uv_offset=(-0.3, 0.4), uv_rotation=rotation)  # fmt: skip
    material = lc.PhongMaterial(0.3, 0.7, 0.0, 1.0, texture=texture)
    scene = _lit(facing_plane(material))
    renderer = make_renderer(48, 48)
    image = renderer.render(scene, front_camera())
    name = f"texture_{wrap}_{rotation:g}".replace("'", "").replace(" ", "")
    assert_images_close(name, image, expected_image(renderer, scene, front_camera()), **CLOSE)


def test_wrap_reads_back_as_given():
    texture = lc.Texture(np.zeros((2, 2, 3), np.uint8), wrap=("repeat", "clamp_to_edge"))
    assert texture.wrap == ("repeat", "clamp_to_edge")
    assert (texture.wrap_s, texture.wrap_t) == ("repeat", "clamp_to_edge")
    texture.wrap = ("mirrored_repeat", "mirrored_repeat")
    assert texture.wrap == "mirrored_repeat"
    with pytest.raises(lc.ValidationError, match=r"clamp_to_border applies to both axes"):
        texture.wrap = ("clamp_to_border", "repeat")
    with pytest.raises(lc.ValidationError, match=r"uv_rotation: expected a number"):
        texture.uv_rotation = "half a turn"


def test_an_unrotated_texture_keeps_its_pixels(make_renderer):
    """uv_rotation 0 takes the shader's old path: the image equals a texture made without it."""
    pixels = random_image(6, 6, 4, seed=3)
    renderer = make_renderer(32, 32)
    images = []
    for extra in ({}, {"uv_rotation": 0.0}, {"uv_rotation": 1e-3}):
        texture = lc.Texture(pixels, uv_scale=1.3, **extra)
        scene = _lit(facing_plane(lc.PhongMaterial(0.3, 0.7, 0.0, 1.0, texture=texture)))
        images.append(renderer.render(scene, front_camera()))
    np.testing.assert_array_equal(images[0], images[1])
    assert np.abs(images[0].astype(int) - images[2]).max() > 0  # the rotation does something


def test_gltf_rotation_and_wraps_follow_the_specification(tmp_path):
    """KHR_texture_transform: st_g = T(offset) R(rotation) S(scale) uv_g, glTF's v down; the
    loaded texture's st, in luciole's v-up coordinates, is the same point of the image."""
    builder = GltfBuilder()
    positions, normals, uvs, _, indices = quad()
    sampler = {"wrapS": 33648, "wrapT": 33071}  # mirrored repeat, clamp to edge
    texture = builder.texture(random_image(4, 4, 4), sampler)
    scale, offset, rotation = [2.0, 0.5], [0.25, -0.5], 0.7
    info = {"index": texture, "extensions": {"KHR_texture_transform": {
        "scale": scale, "offset": offset, "rotation": rotation}}}  # fmt: skip
    material = builder.material(pbrMetallicRoughness={"baseColorTexture": info})
    builder.node(mesh=builder.mesh(positions, indices, normals, uvs, material=material))
    loaded = lc.load_gltf(builder.save_glb(tmp_path / "transform.glb")).nodes[0].material.texture
    assert loaded.wrap == ("mirrored_repeat", "clamp_to_edge")
    c, s = math.cos(rotation), math.sin(rotation)
    matrix = (
        np.array([[1, 0, offset[0]], [0, 1, offset[1]], [0, 0, 1]])
        @ np.array([[c, s, 0], [-s, c, 0], [0, 0, 1]])
        @ np.diag([scale[0], scale[1], 1.0])
    )
    for u, v in [(0.1, 0.2), (0.7, 0.9), (0.5, 0.5), (1.3, -0.4)]:
        s_g, t_g, _ = matrix @ (u, 1.0 - v, 1.0)  # glTF reads (u, v_g) = (u, 1 - v)
        scaled = np.array([u, v]) * loaded.uv_scale
        a = loaded.uv_rotation
        ours = (
            np.array(
                [
                    math.cos(a) * scaled[0] - math.sin(a) * scaled[1],
                    math.sin(a) * scaled[0] + math.cos(a) * scaled[1],
                ]
            )
            + loaded.uv_offset
        )
        np.testing.assert_allclose(ours, (s_g, 1.0 - t_g), atol=1e-12)  # fmt: skip


CORNERS = np.array([[-0.9, -0.9, 0.0], [0.9, -0.8, 0.0], [-0.2, 0.9, 0.0]])
UVS1 = np.array([[0.1, 0.9], [2.3, 0.2], [-0.4, -1.2]])


def test_a_texture_on_the_second_uv_set_matches_the_reference(make_renderer):
    """uv_set 1 reads Geometry.uvs1 (interpolated at the GPU's own positions here); the
    other map of the same material still reads uvs."""
    uvs = (CORNERS[:, :2] + 1.0) / 2.0
    geometry = lc.geometry.Geometry(CORNERS, np.tile([0, 0, 1.0], (3, 1)), uvs, [[0, 1, 2]],
                                    uvs1=UVS1)  # fmt: skip
    second = lc.Texture(random_image(5, 6, 4, seed=4), filter="nearest", uv_set=1)
    emission = lc.Texture(random_image(3, 3, 4, seed=5), filter="nearest")
    material = lc.PhongMaterial(0.3, 0.7, 0.0, 1.0, texture=second, emissive=0.3,
                                emissive_map=emission)  # fmt: skip
    scene = _lit(lc.Mesh(geometry, material))
    renderer = make_renderer(48, 48)
    image = renderer.render(scene, front_camera())
    debug = renderer.render_debug(scene, front_camera())
    mask = debug.item == 0
    position = debug.position[mask].astype(np.float64)
    uv1 = barycentric_weights(position, *CORNERS) @ UVS1
    frame = debug.frame
    color, _ = shade_material_surface(material, frame.light_objects, position,
                                      debug.normal[mask].astype(np.float64), frame.camera_position,
                                      (debug.uv[mask].astype(np.float64), uv1))  # fmt: skip
    expected = np.empty(mask.shape + (3,))
    expected[:] = frame.background
    expected[mask] = color
    assert_images_close("texture_uv1", image, to_unorm8(expected), **CLOSE)
    plain = lc.Texture(second.image, filter="nearest")  # the same image on the first set
    other = renderer.render(_lit(lc.Mesh(geometry, material.copy(texture=plain))), front_camera())
    assert np.abs(other.astype(int) - image).max() > 60


def test_gltf_texcoord_1(tmp_path):
    builder = GltfBuilder()
    positions, normals, uvs, _, indices = quad()
    texture = builder.texture(random_image(4, 4, 4))
    info = {"index": texture, "texCoord": 1}
    material = builder.material(pbrMetallicRoughness={"baseColorTexture": info})
    mesh = builder.mesh(positions, indices, normals, uvs, material=material)
    builder.gltf.meshes[mesh].primitives[0].attributes.TEXCOORD_1 = builder.accessor(uvs * 2.0)
    builder.node(mesh=mesh)
    model = lc.load_gltf(builder.save_glb(tmp_path / "uv1.glb"))
    geometry = model.nodes[0].geometry
    np.testing.assert_allclose(geometry.uvs1, np.column_stack([uvs[:, 0] * 2, 1 - uvs[:, 1] * 2]))
    assert model.nodes[0].material.texture.uv_set == 1
