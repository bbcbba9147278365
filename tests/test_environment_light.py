"""Image-based light: the split-sum reference, HDR panoramas, and StandardMaterial lit by
scene.environment on the GPU against the reference (tolerances stated per test)."""

from __future__ import annotations

import numpy as np
import pytest

import luciole as lc
from conftest import assert_images_close
from luciole.io.radiance_hdr import read_hdr, write_hdr
from luciole.reference import environment as env
from luciole.reference import to_unorm8
from luciole.reference.standard import shade_standard_material
from luciole.reference.surface import cube_faces_linear


def _uniform(value=1.0, size=8):
    return [np.full((size, size, 3), value)] * 6


def test_a_white_furnace():
    faces = _uniform()
    n = np.array([[0.0, 0.0, 1.0], [0.6, 0.0, 0.8]])
    np.testing.assert_allclose(env.irradiance(faces, n), 1.0, atol=0.01)  # 8 x 8 texels
    np.testing.assert_allclose(env.sh_irradiance(env.irradiance_sh(faces), n), 1.0, atol=0.005)
    np.testing.assert_allclose(env.prefiltered_radiance(faces, n, 0.7), 1.0)
    scale, bias = env.brdf_lut(np.array([1.0, 0.3]), 0.0).T  # a mirror loses nothing
    np.testing.assert_allclose(scale + bias, 1.0, atol=1e-3)
    rough = env.brdf_lut(0.5, 1.0)
    assert 0.4 < rough.sum() < 0.6  # single scattering loses energy when rough (brute force: 0.451)


def test_sh_irradiance_follows_the_exact_integral_of_the_room():
    faces = cube_faces_linear(lc.cube_textures.room(16))
    rng = np.random.default_rng(0)
    n = rng.normal(size=(200, 3))
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    exact = env.irradiance(faces, n)
    sh = env.sh_irradiance(env.irradiance_sh(faces), n)
    assert np.abs(sh - exact).max() < 0.08 * exact.max()  # 9 coefficients: smooth only


def test_prefiltering_blurs_more_with_roughness():
    faces = cube_faces_linear(lc.cube_textures.room(16))
    up = np.array([[0.0, 1.0, 0.0]])
    sharp, soft = (env.prefiltered_radiance(faces, up, r)[0, 0] for r in (0.1, 1.0))
    assert sharp == pytest.approx(2.5, rel=0.05)  # the ceiling panel, straight up
    assert 0.6 < soft < 1.5


def test_hdr_files_round_trip_and_make_hdr_cubes(tmp_path):
    rng = np.random.default_rng(1)
    panorama = (rng.random((16, 32, 3)) ** 3 * 40.0).astype(np.float32)
    panorama[:, :10] = 3.0  # runs, for the run-length coding
    path = tmp_path / "studio.hdr"
    write_hdr(path, panorama)
    back = read_hdr(path)
    assert back.shape == (16, 32, 3) and back.dtype == np.float32
    peak = panorama.max(axis=-1, keepdims=True)
    assert np.all(np.abs(back - panorama) <= peak / 128)  # 8-bit mantissas, shared exponent
    cube = lc.CubeTexture.from_equirect(path, 8)
    assert cube.is_hdr and cube.faces[0].dtype == np.float32
    assert cube.faces[0].max() > 1.0
    from_array = lc.CubeTexture.from_equirect(back, 8)
    np.testing.assert_array_equal(from_array.faces[3], cube.faces[3])
    with pytest.raises(lc.ValidationError, match="some faces are 8-bit and some float"):
        lc.CubeTexture([*cube.faces[:5], np.zeros((8, 8, 3), np.uint8)])
    (tmp_path / "bad.hdr").write_bytes(b"#?RADIANCE\nFORMAT=32-bit_rle_xyze\n\n")
    with pytest.raises(lc.ResourceError, match="bad.hdr: not a readable Radiance"):
        lc.CubeTexture.from_equirect(tmp_path / "bad.hdr")


def _expected(renderer, scene, camera):
    """The reference of ``renderer.render(scene, camera)`` on the GPU's debug targets."""
    debug = renderer.render_debug(scene, camera)
    frame = debug.frame
    image = np.empty(debug.item.shape + (3,), np.float64)
    image[:] = np.clip(frame.background, 0.0, 1.0)
    for index, item in enumerate(frame.draw_items):
        mask = debug.item == index
        if mask.any():
            color, _, _ = shade_standard_material(
                frame.light_objects, item.mesh.material, debug.position[mask].astype(float),
                debug.normal[mask].astype(float), frame.camera_position, None,
                environment=scene.environment, environment_intensity=scene.environment_intensity,
            )  # fmt: skip
            image[mask] = color
    return to_unorm8(image)


def _spheres(materials, environment):
    scene = lc.Scene(background=(0.0, 0.0, 0.0), environment=environment)
    for k, material in enumerate(materials):
        x = (k - (len(materials) - 1) / 2) * 1.1
        scene.add(lc.Mesh(lc.geometry.sphere(0.5, 64, 32), material, translation=(x, 0, 0)))
    return scene


CAMERA = dict(fov=30.0, position=(0.0, 0.4, 5.0), target=(0, 0, 0))


@pytest.mark.parametrize("metallic", [0.0, 1.0])
def test_spheres_in_the_room_match_the_split_sum_reference(make_renderer, metallic):
    # room(16): a 16-texel prefiltered cube of 5 levels, roughness 0, 0.25, ..., 1
    materials = [lc.StandardMaterial((0.9, 0.7, 0.4), metallic, r) for r in (0.25, 0.5, 1.0)]
    scene = _spheres(materials, lc.cube_textures.room(16))
    scene.environment_intensity = 0.6
    camera = lc.PerspectiveCamera(**CAMERA)
    renderer = make_renderer(72, 24)
    image = renderer.render(scene, camera)
    expected = _expected(renderer, scene, camera)
    # the GPU estimates the prefiltered lobe with 128 samples and filtered mipmaps, reads a
    # 32 x 32 BRDF table and a half-float cube: 97 % within 6/255
    assert_images_close(f"ibl_metallic{metallic}", image, expected, tolerance=6,
                        fraction=0.97, mean=1.5)  # fmt: skip
    assert image.max() > 100


def test_prefiltered_once_per_cube_and_again_after_a_change(make_renderer):
    room = lc.cube_textures.room(8)
    scene = _spheres([lc.StandardMaterial(1.0, 1.0, 0.3)], room)
    camera = lc.PerspectiveCamera(**CAMERA)
    renderer = make_renderer(24, 24)
    first = renderer.render(scene, camera)
    renderer.render(scene, camera)
    assert renderer.environment_maps.prefilters == 1
    room.set_faces([face[..., :3] * 0.5 for face in room.faces])
    darker = renderer.render(scene, camera)
    assert renderer.environment_maps.prefilters == 2
    assert darker.astype(int).sum() < first.astype(int).sum() * 0.7


def test_intensity_zero_is_no_environment_and_phong_ignores_it(make_renderer):
    material = lc.StandardMaterial((0.8, 0.2, 0.2), 0.0, 0.5)
    scene = _spheres([material, lc.PhongMaterial()], lc.cube_textures.room(8))
    scene.add(lc.PointLight(position=(1, 2, 3)))
    camera = lc.PerspectiveCamera(**CAMERA)
    renderer = make_renderer(48, 24)
    lit = renderer.render(scene, camera)
    scene.environment_intensity = 0.0
    dark = renderer.render(scene, camera)
    scene.environment = None
    plain = renderer.render(scene, camera)
    assert np.array_equal(dark, plain)
    assert np.array_equal(lit[:, 24:], plain[:, 24:])  # the Phong sphere: reflectivity 0
    assert lit[:, :24].astype(int).sum() > plain[:, :24].astype(int).sum() + 1000
