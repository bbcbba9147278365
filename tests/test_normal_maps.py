"""Tangent-space normal maps on the GPU against luciole.reference.surface.

A plane faces the camera (u to the right, v up, N = +Z) under an orthographic camera that
it fills. A constant map tilted along u, then along v, must shade like the reference with the
tilted normal: a swapped or flipped axis gives another image (checked). A procedural bump
map must shade like its analytic normals. Tolerance: 99.5 % of values within 2/255.
"""

from __future__ import annotations

import numpy as np
import pytest

import luciole as lc
from conftest import assert_images_close
from luciole.reference import to_unorm8
from luciole.reference.stylized import sample_texture
from luciole.reference.surface import encode_normal, perturbed_normal, shade_phong_material
from stylized_support import facing_plane, front_camera

SIZE = 64
CLOSE = dict(tolerance=2, fraction=0.995, mean=0.5)
T, B, N = np.eye(3)  # the facing plane's dP/du, dP/dv and normal


def _lights():
    return [lc.PointLight(position=(1.5, 1.0, 1.5), diffuse=0.9, specular=0.8, linear=0.1),
            lc.DirectionalLight(direction=(0.3, 0.4, -1), ambient=0.1, diffuse=0.4)]  # fmt: skip


def _constant_map(normal):
    texel = encode_normal(np.asarray(normal) / np.linalg.norm(normal))
    return lc.Texture(np.broadcast_to(texel, (4, 4, 3)).copy(), colorspace="linear"), texel


def _render_plane(renderer, material, mirrored=False):
    scene = lc.Scene(background=(0, 0, 0))
    scale = (-1.0, 1.0, 1.0) if mirrored else 1.0
    scene.add(facing_plane(material, scale=scale))
    for light in _lights():
        scene.add(light)
    return renderer.render(scene, front_camera()), renderer.render_debug(scene, front_camera())


def _expected(material, debug, normal):
    mask = debug.item == 0
    assert mask.all()  # the plane fills the image
    position = debug.position[mask].astype(np.float64)
    normal = np.broadcast_to(normal, (mask.sum(), 3))
    frame = debug.frame
    color, _, _ = shade_phong_material(frame.light_objects, material, position, normal,
                                       frame.camera_position, debug.uv[mask])  # fmt: skip
    return to_unorm8(color).reshape(debug.item.shape + (3,))


TILT = np.radians(35.0)


@pytest.mark.parametrize(
    "name, tangent_normal",
    [
        ("along_u", (np.sin(TILT), 0.0, np.cos(TILT))),
        ("against_u", (-np.sin(TILT), 0.0, np.cos(TILT))),
        ("along_v", (0.0, np.sin(TILT), np.cos(TILT))),
        ("against_v", (0.0, -np.sin(TILT), np.cos(TILT))),
    ],
)
@pytest.mark.parametrize("scale", [1.0, 0.5])
def test_constant_tilted_map_shades_like_the_tilted_normal(make_renderer, name, tangent_normal,
                                                           scale):  # fmt: skip
    texture, texel = _constant_map(tangent_normal)
    material = lc.PhongMaterial(0.2, (0.9, 0.7, 0.5), 0.6, 20.0, normal_map=texture,
                                normal_scale=scale)  # fmt: skip
    renderer = make_renderer(SIZE, SIZE)
    image, debug = _render_plane(renderer, material)
    normal = perturbed_normal(T, B, N, texel / 255.0, scale)
    expected = _expected(material, debug, normal)
    assert_images_close(f"normal_map_{name}_{scale}", image, expected, **CLOSE)
    # The same map read with the axes swapped, or one flipped, is visibly another image.
    n = texel / 255.0 * 2 - 1
    for wrong in ((n[1], n[0], n[2]), (-n[0], -n[1], n[2])):
        wrong_normal = perturbed_normal(T, B, N, (np.array(wrong) + 1) / 2, scale)
        other = _expected(material, debug, wrong_normal)
        assert np.abs(other.astype(int) - expected).max() > 10


def test_a_mirrored_plane_keeps_the_map_on_its_surface(make_renderer):
    """Scale -1 along x: dP/du now points along -X (T and B follow the model matrix)."""
    tangent_normal = (np.sin(TILT), np.sin(TILT) / 2, np.cos(TILT))
    texture, texel = _constant_map(tangent_normal)
    material = lc.PhongMaterial(0.2, 0.8, 0.6, 20.0, normal_map=texture)
    image, debug = _render_plane(make_renderer(SIZE, SIZE), material, mirrored=True)
    normal = perturbed_normal(-T, B, N, texel / 255.0)
    assert_images_close("normal_map_mirrored", image, _expected(material, debug, normal), **CLOSE)


def test_flat_map_changes_nothing_but_the_texel_rounding(make_renderer):
    texture, _ = _constant_map((0.0, 0.0, 1.0))
    renderer = make_renderer(SIZE, SIZE)
    bumped, _ = _render_plane(renderer, lc.PhongMaterial(normal_map=texture))
    plain, _ = _render_plane(renderer, lc.PhongMaterial())
    diff = np.abs(bumped.astype(int) - plain)  # 128/255 encodes 0.004, not 0: a faint tilt
    assert diff.max() <= 6


def _heights(size=128):
    """h = 0.02 sin(2 pi 2 u) cos(2 pi v) at the texel centres (row 0 at v = 1)."""
    u = (np.arange(size) + 0.5) / size
    v = 1.0 - (np.arange(size) + 0.5) / size
    return 0.02 * np.sin(2 * np.pi * 2 * u)[None, :] * np.cos(2 * np.pi * v)[:, None]


def _analytic_normal(uv):
    u, v = uv[..., 0], uv[..., 1]
    dh_du = 0.02 * 2 * np.pi * 2 * np.cos(2 * np.pi * 2 * u) * np.cos(2 * np.pi * v)
    dh_dv = -0.02 * 2 * np.pi * np.sin(2 * np.pi * 2 * u) * np.sin(2 * np.pi * v)
    n = np.stack([-dh_du, -dh_dv, np.ones_like(u)], axis=-1)
    return n / np.linalg.norm(n, axis=-1, keepdims=True)


def test_normal_map_from_heights_matches_the_analytic_slopes():
    texture = lc.textures.normal_map_from_heights(_heights())
    assert texture.colorspace == "linear"
    centres = (np.arange(128) + 0.5) / 128
    uv = np.stack(np.meshgrid(centres, 1 - centres), axis=-1)  # row 0 at v = 1
    decoded = texture.image[..., :3] / 255.0 * 2 - 1
    error = np.degrees(np.arccos(np.clip(np.sum(
        decoded / np.linalg.norm(decoded, axis=-1, keepdims=True) * _analytic_normal(uv),
        axis=-1), -1, 1)))  # fmt: skip
    assert error.max() < 0.9  # 8-bit texels and central differences
    with pytest.raises(lc.ValidationError, match="expected an \\(H, W\\) array"):
        lc.textures.normal_map_from_heights(np.zeros((4, 4, 3)))


@pytest.mark.parametrize("shininess", [8.0, 40.0])
def test_procedural_bump_map_shades_like_its_analytic_normals(make_renderer, shininess):
    """Read with nearest filtering, the GPU's picture is the reference's of the same texels
    within 2/255; read bilinearly it is that of the analytic normals within the 8-bit texels
    (0.2 degrees apart) and llvmpipe's 8-bit filter weights, which a narrow highlight turns
    into a few levels: 3/255 at shininess 8, 6/255 at 40, on 99 % of the values."""
    heights = _heights()
    renderer = make_renderer(96, 96)
    nearest = lc.textures.normal_map_from_heights(heights, filter="nearest")
    material = lc.PhongMaterial(0.2, (0.6, 0.8, 0.9), 0.7, shininess, normal_map=nearest)
    image, debug = _render_plane(renderer, material)
    uv = debug.uv.astype(np.float64).reshape(-1, 2)
    sampled = perturbed_normal(T, B, N, sample_texture(nearest, uv))
    assert_images_close("bump_map_texels", image, _expected(material, debug, sampled), **CLOSE)

    material.normal_map = lc.textures.normal_map_from_heights(heights)  # bilinear
    image, debug = _render_plane(renderer, material)
    expected = _expected(material, debug, _analytic_normal(uv))  # T, B, N = X, Y, Z
    tolerance, mean = (3, 0.7) if shininess < 10 else (6, 0.8)
    assert_images_close("bump_map", image, expected, tolerance=tolerance, fraction=0.99,
                        mean=mean)  # fmt: skip
    flat, _ = _render_plane(renderer, lc.PhongMaterial(0.2, (0.6, 0.8, 0.9), 0.7, shininess))
    assert np.abs(flat.astype(int) - image).max() > 20  # the relief shows


def test_a_mesh_without_uvs_given_a_normal_map_is_refused(make_renderer):
    g = lc.geometry.sphere(1.0, 8, 4)
    bare = lc.geometry.Geometry(g.positions, g.normals, None, g.indices, name="bare")
    texture, _ = _constant_map((0, 0, 1))
    scene = lc.Scene()
    scene.add(lc.Mesh(bare, lc.PhongMaterial(normal_map=texture), name="ball"))
    message = r"mesh 'ball': its material has a normal_map but its geometry <Geometry 'bare'"
    with pytest.raises(lc.ValidationError, match=message + ".*has no texture coordinates"):
        make_renderer(16, 16).render(scene, lc.PerspectiveCamera())


def test_normal_mapped_sphere_uses_computed_tangents(make_renderer):
    """A bumped sphere renders (tangent buffer uploaded once) and differs from a plain one."""
    texture = lc.textures.normal_map_from_heights(_heights(64), scale=3.0)
    renderer = make_renderer(48, 48, samples=4)
    scene = lc.Scene()
    mesh = scene.add(lc.Mesh(lc.geometry.sphere(), lc.PhongMaterial(normal_map=texture)))
    scene.add(lc.DirectionalLight(direction=(-1, -1, -1)))
    camera = lc.PerspectiveCamera(position=(0, 0, 4))
    bumped = renderer.render(scene, camera)
    uploads = renderer.geometries.uploads
    renderer.render(scene, camera)
    assert renderer.geometries.uploads == uploads
    mesh.material = lc.PhongMaterial()
    assert np.abs(renderer.render(scene, camera).astype(int) - bumped).max() > 20
