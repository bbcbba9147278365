"""Cube textures on the GPU: the skybox and mirror reflections against luciole.reference.cube.

The skybox is checked face by face (a 90 degree camera along each axis sees that face,
upright and unmirrored, texel for texel) and along oblique views across the seams (nearest
filtering: each pixel must read the texel the reference names, except pixels within 1/1000
of a texel boundary, where float rounding may pick the neighbour). Reflections are checked
on a sphere against the reference mirror direction at the GPU's own positions and normals.
"""

from __future__ import annotations

import numpy as np
import pytest

import luciole as lc
from conftest import assert_images_close
from luciole.reference import cube as ref
from luciole.reference import shade_surface, to_unorm8
from luciole.reference.surface import cube_faces_linear, shade_phong_material

SIZE = 32
AXES = [((1, 0, 0), (0, 1, 0)), ((-1, 0, 0), (0, 1, 0)), ((0, 1, 0), (0, 0, 1)),
        ((0, -1, 0), (0, 0, -1)), ((0, 0, 1), (0, 1, 0)), ((0, 0, -1), (0, 1, 0))]  # fmt: skip


def _random_faces(size=SIZE, seed=0):
    rng = np.random.default_rng(seed)
    return [rng.integers(0, 256, (size, size, 3), dtype=np.uint8) for _ in range(6)]


def _pixel_directions(camera, width, height):
    """World directions of the view rays through the pixel centres, row 0 on top (float64)."""
    inverse = np.linalg.inv(camera.projection_matrix(width / height) @ camera.view_matrix)
    x = (np.arange(width) + 0.5) / width * 2 - 1
    y = 1 - (np.arange(height) + 0.5) / height * 2
    ndc = np.stack(np.broadcast_arrays(x[None, :], y[:, None]), axis=-1)

    def unproject(z):
        column = np.ones(ndc.shape[:2] + (1,))
        clip = np.concatenate([ndc, z * column, column], axis=-1)
        world = clip @ inverse.T
        return world[..., :3] / world[..., 3:]

    return unproject(1.0) - unproject(-1.0)


@pytest.mark.parametrize("face", range(6))
def test_looking_along_an_axis_shows_that_face_upright(make_renderer, face):
    faces = _random_faces()
    scene = lc.Scene(background=lc.CubeTexture(faces, colorspace="linear", filter="nearest"))
    forward, up = AXES[face]
    camera = lc.PerspectiveCamera(fov=90.0, position=(0, 0, 0), target=forward, up=up)
    image = make_renderer(SIZE, SIZE).render(scene, camera)
    np.testing.assert_array_equal(image, faces[face])


def test_a_named_face_mapping_and_a_wrong_orientation_fail(make_renderer):
    """The test above can fail: a face seen mirrored or from another axis differs."""
    faces = _random_faces(seed=1)
    scene = lc.Scene(background=lc.CubeTexture(faces, colorspace="linear", filter="nearest"))
    camera = lc.PerspectiveCamera(fov=90.0, position=(0, 0, 0), target=(1, 0, 0))
    image = make_renderer(SIZE, SIZE).render(scene, camera)
    assert not np.array_equal(image, faces[0][:, ::-1])
    assert not np.array_equal(image, faces[1])


@pytest.mark.parametrize("target", [(1, 0.8, 0.9), (-0.7, -0.9, 0.6), (0.2, 1, -0.9)])
def test_oblique_views_across_the_seams_read_the_reference_texels(make_renderer, target):
    faces = _random_faces(8, seed=2)
    scene = lc.Scene(background=lc.CubeTexture(faces, colorspace="linear", filter="nearest"))
    camera = lc.PerspectiveCamera(fov=100.0, position=(0, 0, 0), target=target)
    image = make_renderer(48, 40).render(scene, camera)
    directions = _pixel_directions(camera, 48, 40)
    expected = ref.sample_cube_nearest(faces, directions).astype(np.uint8)
    face, a, b = ref.cube_face_coordinates(directions)
    texel = np.stack([(a + 1) / 2 * 8, (1 - b) / 2 * 8], axis=-1)
    boundary = np.abs(texel - np.round(texel)).min(axis=-1) < 1e-3
    ratios = np.sort(np.abs(directions), axis=-1)
    seam = ratios[..., 2] - ratios[..., 1] < 1e-3 * ratios[..., 2]
    clear = ~(boundary | seam)
    assert len(np.unique(face[clear])) >= 3  # the view spans several faces and their edges
    np.testing.assert_array_equal(image[clear], expected[clear])


def test_skybox_shows_as_painted_and_stays_behind_meshes(make_renderer):
    faces = [np.full((4, 4, 3), 128, np.uint8) for _ in range(6)]
    scene = lc.Scene(background=lc.CubeTexture(faces))  # "auto" by default: as painted
    scene.add(lc.Mesh(lc.geometry.plane(0.5, 0.5), lc.PhongMaterial(0, 0, 0, emissive=1),
                      rotation=lc.math.quat_from_axis_angle((1, 0, 0), 90)))  # fmt: skip
    camera = lc.PerspectiveCamera(fov=60.0, position=(0, 0, 3), target=(0, 0, 0))
    renderer = make_renderer(32, 32, samples=4)
    image = renderer.render(scene, camera)
    assert image[0, 0].tolist() == [128] * 3  # the default linear output: as stored
    assert image[16, 16].tolist() == [255, 255, 255]  # the emissive plane in front
    srgb = make_renderer(32, 32, colorspace="srgb").render(scene, camera)
    assert abs(int(srgb[0, 0, 0]) - 128) <= 1  # decoded, then encoded back for the screen
    scene.background.colorspace = "srgb"  # explicit: decoded whatever the output
    linear = to_unorm8(((128 / 255 + 0.055) / 1.055) ** 2.4)
    assert renderer.render(scene, camera)[0, 0].tolist() == [int(linear)] * 3  # 55


@pytest.mark.parametrize("orthographic", [False, True])
def test_mirror_sphere_reflects_the_reference_direction(make_renderer, orthographic):
    """reflectivity 1: the pure reflection, at the GPU's own surface positions and normals."""
    faces = [np.kron(f, np.ones((4, 4, 1), np.uint8)) for f in _random_faces(4, seed=3)]
    cube = lc.CubeTexture(faces, colorspace="linear", filter="nearest")
    material = lc.PhongMaterial(environment=cube)
    assert material.reflectivity == 1.0
    scene = lc.Scene(background=(0.2, 0.2, 0.2))
    scene.add(lc.Mesh(lc.geometry.sphere(1.0, 96, 48), material))
    scene.add(lc.DirectionalLight(direction=(0, -1, -1)))
    if orthographic:
        camera = lc.OrthographicCamera(height=2.2, position=(0.5, 0.8, 4), target=(0, 0, 0))
    else:
        camera = lc.PerspectiveCamera(fov=40.0, position=(0.5, 0.8, 4), target=(0, 0, 0))
    renderer = make_renderer(64, 64)
    image = renderer.render(scene, camera)
    expected = _reference(renderer, scene, camera)
    # Nearest texels: a pixel whose direction is within rounding of a texel edge may read the
    # neighbour, so 2 % of values may differ (a wrong mapping differs almost everywhere).
    assert_images_close("mirror_sphere", image, expected, tolerance=2, fraction=0.98, mean=3)


def test_reflectivity_mixes_phong_and_the_scene_environment(make_renderer):
    cube = lc.CubeTexture([np.kron(f, np.ones((8, 8, 1), np.uint8)) for f in _random_faces(2, 4)],
                          colorspace="linear")  # fmt: skip
    scene = lc.Scene(background=(0.1, 0.1, 0.1), environment=cube)
    material = lc.PhongMaterial(0.1, (0.8, 0.3, 0.2), 0.5, 16.0, reflectivity=0.4)
    scene.add(lc.Mesh(lc.geometry.sphere(1.0, 96, 48), material))
    scene.add(
        lc.Mesh(lc.geometry.box(0.6, 0.6, 0.6), lc.PhongMaterial(), translation=(1.3, 0.9, 0))
    )  # fmt: skip  (reflectivity 0: not a mirror)
    scene.add(lc.PointLight(position=(2, 3, 4), linear=0.1))
    camera = lc.PerspectiveCamera(fov=50.0, position=(0, 0.5, 4), target=(0, 0, 0))
    renderer = make_renderer(64, 64)
    image = renderer.render(scene, camera)
    expected = _reference(renderer, scene, camera, nearest=False)
    assert_images_close("reflectivity_mix", image, expected, tolerance=3, fraction=0.97, mean=2)
    material.reflectivity = 0.0
    plain = renderer.render(scene, camera)
    assert np.abs(plain.astype(int) - image).max() > 40  # the mix shows


def _reference(renderer, scene, camera, nearest=True):
    """Shade the debug targets with luciole.reference.surface (environment: nearest, or
    bilinear within each face)."""
    debug = renderer.render_debug(scene, camera)
    frame = debug.frame
    image = np.empty(debug.item.shape + (3,))
    image[:] = np.clip(frame.background, 0, 1)
    for index, item in enumerate(frame.draw_items):
        mask = debug.item == index
        material = item.mesh.material
        position = debug.position[mask].astype(np.float64)
        normal = debug.normal[mask].astype(np.float64)
        cube = material.environment or scene.environment
        if nearest or cube is None or material.reflectivity == 0:
            color, _, _ = shade_phong_material(frame.light_objects, material, position, normal,
                                               frame.camera_position, debug.uv[mask],
                                               scene.environment)  # fmt: skip
        else:
            unclamped = shade_surface(frame.light_objects, material, position, normal,
                                      frame.camera_position, clamp=False)  # fmt: skip
            direction = ref.mirror_direction(position, normal, frame.camera_position)
            env = ref.sample_cube_linear(cube_faces_linear(cube), direction)
            color = np.clip(ref.environment_mix(unclamped, env, material.reflectivity), 0, 1)
        image[mask] = color
    return to_unorm8(image)
