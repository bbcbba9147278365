"""The NumPy ray caster (luciole.reference.raycast) against closed forms, and its camera
against the GL renderer's (same pixel centres, same projection)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import luciole as lc
from luciole.math.quaternion import quat_from_axis_angle, quat_to_matrix
from luciole.reference.raycast import Box, Plane, Sphere, nearest_hits, pixel_hits
from luciole.reference.raycast_shading import (
    area_visibility,
    raycast_image,
    shade_hits,
    shadowed,
)
from shadow_reference_helpers import edge_band

N = 160
SPAN = 8.0  # a top view of the floor: 160 x 160 pixels over 8 x 8 units
CENTRES = -SPAN / 2 + (np.arange(N) + 0.5) * SPAN / N
X, Z = np.meshgrid(CENTRES, CENTRES)  # pixel (row, col) sees the floor at (X, 0, Z)


def top_camera(height=10.0):
    return lc.OrthographicCamera(
        height=SPAN, position=(0, height, 0), target=(0, 0, 0), up=(0, 0, -1), far=50.0
    )


def view_ray_directions(fov, width, height):
    """Unnormalized view-space directions through the pixel centres (z = -1), from the fov."""
    tan = math.tan(math.radians(fov) / 2)
    cols, rows = np.meshgrid(np.arange(width) + 0.5, np.arange(height) + 0.5)
    x = (2 * cols / width - 1) * tan * width / height
    y = (1 - 2 * rows / height) * tan
    return np.stack([x, y, -np.ones_like(x)], axis=-1)


def test_orthographic_sphere_depth_is_the_height_of_the_cap():
    r, centre = 1.5, np.array([0.4, 1.0, -0.7])
    hits = pixel_hits([Sphere(r, translation=centre)], top_camera(), N, N)
    rho2 = (X - centre[0]) ** 2 + (Z - centre[2]) ** 2
    inside = rho2 < r * r
    np.testing.assert_array_equal(hits.mask, inside)
    expected = 10.0 - centre[1] - np.sqrt(r * r - rho2[inside])
    np.testing.assert_allclose(hits.depth[inside], expected, rtol=1e-12, atol=1e-9)
    assert np.isinf(hits.depth[~inside]).all() and (hits.index[~inside] == -1).all()
    normal = (hits.position[inside] - centre) / r
    np.testing.assert_allclose(hits.normal[inside], normal, atol=1e-9)


@pytest.mark.parametrize("width, height", [(121, 81), (64, 96)])
def test_perspective_sphere_depth_along_the_view_axis(width, height):
    fov, distance, r = 50.0, 6.0, 1.3
    camera = lc.PerspectiveCamera(fov, position=(1, 2, 3), target=(1, 2, 3 - distance))
    hits = pixel_hits([Sphere(r, translation=(1, 2, 3 - distance))], camera, width, height)
    # In view space the sphere is at (0, 0, -D) and the ray is s * (x, y, -1): its depth is s.
    d = view_ray_directions(fov, width, height)
    a, b, c = np.sum(d * d, -1), distance, distance**2 - r * r
    disc = b * b - a * c
    inside = disc > 0
    np.testing.assert_array_equal(hits.mask, inside)
    expected = (b - np.sqrt(disc[inside])) / a[inside]
    np.testing.assert_allclose(hits.depth[inside], expected, rtol=1e-10)
    if width % 2 and height % 2:  # the centre pixel looks straight at the sphere
        assert hits.depth[height // 2, width // 2] == pytest.approx(distance - r, rel=1e-12)


def test_infinite_and_finite_planes_hit_where_the_rays_meet_them():
    fov, width, height = 60.0, 96, 64
    camera = lc.PerspectiveCamera(fov, position=(0, 2, 0), target=(0, 2, -1), far=1000.0)
    ground = Plane(math.inf, math.inf)  # y = 0
    hits = pixel_hits([ground], camera, width, height)
    d = view_ray_directions(fov, width, height)  # the camera is unrotated: view = world axes
    below = d[..., 1] < 0
    s = -2.0 / d[..., 1]
    meets = below & (s < 1000.0)  # the far plane cuts off the horizon
    np.testing.assert_array_equal(hits.mask, meets)
    expected = np.array([0, 2, 0]) + s[meets][:, None] * d[meets]
    np.testing.assert_allclose(hits.position[meets], expected, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(hits.depth[meets], s[meets], rtol=1e-9)
    np.testing.assert_array_equal(hits.normal[meets], np.tile([0.0, 1.0, 0.0], (meets.sum(), 1)))

    # A 2 x 3 rectangle at (1, 0, -0.5) from the top: exactly the pixels whose centres it covers.
    rectangle = Plane(2.0, 3.0, translation=(1.0, 0.0, -0.5))
    hits = pixel_hits([rectangle], top_camera(), N, N)
    covered = (np.abs(X - 1.0) <= 1.0) & (np.abs(Z + 0.5) <= 1.5)
    np.testing.assert_array_equal(hits.mask, covered)
    # Seen from below, the plane's lit side is its lower one.
    below = lc.OrthographicCamera(height=SPAN, position=(0, -5, 0), target=(0, 0, 0), up=(0, 0, 1))
    hits = pixel_hits([rectangle], below, N, N)
    np.testing.assert_array_equal(np.unique(hits.normal[hits.mask], axis=0), [[0.0, -1.0, 0.0]])


def test_a_rotated_box_has_its_rotated_face_normals_on_its_faces():
    q = quat_from_axis_angle((1, 2, 0.5), 35.0)
    rotation, half = quat_to_matrix(q), np.array([0.8, 0.5, 0.3])
    box = Box(*(2 * half), translation=(0.2, 0.1, 0.0), rotation=q)
    camera = lc.PerspectiveCamera(40.0, position=(2, 3, 4), target=(0, 0, 0))
    hits = pixel_hits([box], camera, 120, 90)
    assert hits.mask.sum() > 1000
    local_normal = hits.normal[hits.mask] @ rotation  # back into the box's axes
    axis = np.argmax(np.abs(local_normal), axis=-1)
    np.testing.assert_allclose(np.abs(local_normal).max(axis=-1), 1.0, atol=1e-12)
    local_point = (hits.position[hits.mask] - [0.2, 0.1, 0.0]) @ rotation
    on_face = np.take_along_axis(local_point, axis[:, None], -1)[:, 0]
    sign = np.take_along_axis(local_normal, axis[:, None], -1)[:, 0]
    np.testing.assert_allclose(on_face, sign * half[axis], atol=1e-12)
    assert len(np.unique(axis * 2 + (sign > 0))) >= 2  # an edge or a corner in view
    assert (np.abs(local_point) <= half + 1e-12).all()


def test_an_axis_aligned_box_from_inside_and_outside():
    box = Box(2.0, 4.0, 6.0)
    origins = np.array([[0.0, 0.0, 0.0], [5.0, 0.5, 0.5], [0.0, 9.0, 0.0], [0.0, 0.0, 0.0]])
    directions = np.array([[0, 0, 1.0], [-2.0, 0, 0], [0, -1.0, 0], [1.0, 1.0, 0]])
    hits = nearest_hits([box], origins, directions)
    np.testing.assert_allclose(hits.t, [3.0, 2.0, 7.0, 1.0])
    np.testing.assert_allclose(hits.position, [[0, 0, 3], [1, 0.5, 0.5], [0, 2, 0], [1, 1, 0]])
    # Facing the ray's origin: from inside, the normal points inward.
    np.testing.assert_allclose(hits.normal[:3], [[0, 0, -1], [1, 0, 0], [0, 1, 0]])
    # A ray in the plane of a face, parallel to it, still finds the box.
    assert nearest_hits([box], [[1.0, 0.0, -9.0]], [[0, 0, 1.0]]).t[0] == pytest.approx(6.0)


def shadow_area(shapes, light):
    """The area of the shadow on the floor ``shapes[0]``, seen from the top without the
    casters (which would hide some of it)."""
    hits = pixel_hits(shapes[:1], top_camera(), N, N)
    return float(shadowed(shapes, light, hits).sum()) * (SPAN / N) ** 2


@pytest.mark.parametrize("tilt", [0.0, 35.0, 60.0])
def test_a_sphere_shadow_under_a_directional_light_is_its_projected_ellipse(tilt):
    # The shadow of a sphere along a direction at `tilt` from the vertical is an ellipse of
    # semi-axes r and r / cos(tilt): area pi r^2 / cos(tilt).
    r, a = 0.9, math.radians(tilt)
    light = lc.DirectionalLight(direction=(math.sin(a), -math.cos(a), 0.0))
    shapes = [Plane(SPAN, SPAN), Sphere(r, translation=(-1.0, 1.5, 0.3))]
    assert shadow_area(shapes, light) == pytest.approx(math.pi * r * r / math.cos(a), rel=0.01)


@pytest.mark.parametrize("kind", ["point", "spot"])
def test_a_sphere_shadow_under_a_light_above_it_is_its_tangent_cone_disk(kind):
    # The cone from the light tangent to the sphere has sin(alpha) = r / (H - h): on the floor
    # it draws a disk of radius H tan(alpha).
    r, h, height = 0.8, 1.2, 3.5
    alpha = math.asin(r / (height - h))
    position = (0.5, height, -0.5)
    light = (
        lc.PointLight(position=position)
        if kind == "point"
        else lc.SpotLight(position=position, direction=(0, -1, 0), outer_angle=60)
    )
    shapes = [Plane(SPAN, SPAN), Sphere(r, translation=(0.5, h, -0.5))]
    expected = math.pi * (height * math.tan(alpha)) ** 2
    assert shadow_area(shapes, light) == pytest.approx(expected, rel=0.01)


def test_a_shadow_keeps_the_ambient_term_and_loses_the_rest():
    floor = lc.PhongMaterial(ambient=0.5, diffuse=0.8, specular=0.0)
    light = lc.DirectionalLight(direction=(0, -1, 0), ambient=0.2, diffuse=0.7)
    lit, dark = 0.2 * 0.5 + 0.7 * 0.8, 0.2 * 0.5
    # The floor's hits as the top camera sees them, shaded with a box hovering over it (a box
    # that the camera would see instead of its shadow).
    hits = pixel_hits([Plane(SPAN, SPAN, floor)], top_camera(), N, N)
    under = (np.abs(X) < 0.5) & (np.abs(Z) < 0.5)

    def shade(floor_flags=None, box_flags=None, shadows=True):
        shapes = [Plane(SPAN, SPAN, floor, **(floor_flags or {})),
                  Box(1.0, 1.0, 1.0, translation=(0, 2, 0), **(box_flags or {}))]  # fmt: skip
        return shade_hits(shapes, [light], hits, (0, 10, 0), shadows=shadows)

    color = shade()
    np.testing.assert_allclose(color[under], dark)
    np.testing.assert_allclose(color[~under], lit)
    np.testing.assert_allclose(shade(shadows=False), lit)
    np.testing.assert_allclose(shade(floor_flags={"receive_shadow": False}), lit)
    np.testing.assert_allclose(shade(box_flags={"cast_shadow": False}), lit)
    # shadows=None follows the light's cast_shadow (absent or False: no shadow).
    np.testing.assert_allclose(shade(shadows=None), lit)


def test_a_point_light_shadows_only_along_the_segment_to_it():
    # An occluder beyond the light (the light between it and the floor) casts nothing.
    shapes = [Plane(SPAN, SPAN), Sphere(0.5, translation=(0, 3.0, 0))]
    assert shadow_area(shapes, lc.PointLight(position=(0, 2.0, 0))) == 0.0
    assert shadow_area(shapes, lc.PointLight(position=(0, 4.0, 0))) > 0.5


def test_no_self_shadowing_on_the_lit_side_and_full_shadow_on_the_dark_side():
    light = lc.DirectionalLight(direction=(1, -2, 0.5))
    shapes = [Sphere(1.0, translation=(0, 1, 0))]
    hits = pixel_hits(shapes, top_camera(), N, N)
    blocked = shadowed(shapes, light, hits)
    facing = np.sum(hits.normal * -light.world_direction, axis=-1)
    assert not blocked[hits.mask & (facing > 1e-6)].any()
    assert blocked[hits.mask & (facing < -1e-6)].all()


def test_an_extended_light_half_hidden_by_an_edge_is_a_circular_segment():
    """A sun of angular diameter 10 degrees straight above, a wide slab covering x < 0 at
    height H: from the floor point x the slab hides the directions whose offset, at the
    slab, falls at x < 0, a segment of the sun's disk: visible (acos(a) - a sqrt(1 - a^2)) / pi
    with a = -x / (H tan 5 deg)."""
    height, half = 2.0, math.radians(5.0)
    slab = Box(20.0, 0.002, 20.0, translation=(-10.0, height, 0.0))
    sun = lc.DirectionalLight(direction=(0, -1, 0))
    x = np.linspace(-0.3, 0.3, 13)
    points = np.stack([x, np.zeros_like(x), np.zeros_like(x)], axis=-1)
    normals = np.tile([0.0, 1.0, 0.0], (len(x), 1))
    seen = area_visibility([slab], sun, points, normals, 10.0, samples=1024)
    a = np.clip(-x / (height * math.tan(half)), -1.0, 1.0)
    expected = (np.arccos(a) - a * np.sqrt(1.0 - a * a)) / math.pi
    np.testing.assert_allclose(seen, expected, atol=0.01)
    assert seen[0] == 0.0 and seen[-1] == 1.0 and seen[6] == pytest.approx(0.5, abs=0.01)
    # A lamp of diameter D at height L behind the same edge: half hidden right below it.
    lamp = lc.PointLight(position=(0.0, 4.0, 0.0))
    assert area_visibility([slab], lamp, points[6:7], normals[:1], 0.5, 1024)[0] == (
        pytest.approx(0.5, abs=0.01)
    )


@pytest.mark.parametrize(
    "camera",
    [
        lc.PerspectiveCamera(45, position=(0.3, 3, 5), target=(0, 0.5, 0)),
        lc.OrthographicCamera(5, position=(1, 4, 5), target=(0, 0.5, 0), aspect=1.6),
    ],
    ids=["perspective", "orthographic"],
)
def test_the_unshadowed_reference_matches_the_renderer(make_renderer, camera):
    """Same projection, same pixel centres, same texture coordinates: with fine spheres the GL
    image and the reference agree within 2/255 at every pixel but a few on silhouettes and
    texel edges (measured: one pixel whose centre is 1e-4 of the radius off the ellipsoid,
    which float32 rasterization puts inside; one texel edge near the sphere's pole; mean
    0.01/255)."""
    material = lc.PhongMaterial((0.2, 0.2, 0.3), (0.9, 0.8, 0.7), 0.5, 24.0)
    checker = np.zeros((8, 8, 3), np.uint8)
    checker[::2, ::2] = checker[1::2, 1::2] = 255
    checker[..., 1] = np.arange(8)[:, None] * 30  # rows tell v apart
    texture = lc.Texture(checker, filter="nearest")
    textured = lc.PhongMaterial(0.3, 0.7, 0.2, 8.0, texture=texture)
    q = quat_from_axis_angle((0, 1, 0), 45.0)
    shapes = [
        Sphere(0.8, textured, translation=(0, 1, 0)),
        Plane(6, 6, lc.PhongMaterial(0.2, 0.7, 0.2, texture=texture)),
        Box(0.6, 0.4, 0.8, textured, translation=(1.5, 0.2, 0.5), rotation=q),
        Sphere(0.3, material, translation=(-1.2, 0.3, 1.0), scale=(1.0, 0.6, 1.5)),
    ]
    lights = [
        lc.DirectionalLight(direction=(-1, -2, -1), ambient=0.1, diffuse=0.7),
        lc.PointLight(position=(2, 3, 2), diffuse=0.5, linear=0.1),
        lc.SpotLight(position=(-2, 3, 1), direction=(2, -3, -1), diffuse=0.6, outer_angle=25),
    ]
    scene = lc.Scene(background=0.1)
    for item in shapes + lights:
        scene.add(item.mesh() if hasattr(item, "mesh") else item)
    gpu = make_renderer(128, 96).render(scene, camera).astype(int)
    expected = raycast_image(shapes, lights, camera, 128, 96, background=0.1).astype(int)
    diff = np.abs(gpu - expected).max(axis=-1)
    hits = pixel_hits(shapes, camera, 128, 96)
    # Silhouettes and texel edges (the sphere's uv are interpolated per triangle on the GPU).
    texel = np.nan_to_num(np.floor(hits.uv * 8), nan=-1).astype(int)
    edges = edge_band(hits.index * 100 + texel[..., 0] * 10 + texel[..., 1], 1)
    assert diff[~edges].max() <= 2 and diff.mean() < 0.1, (diff.max(), diff.mean())
    assert (diff[edges] > 2).sum() <= 3


def test_shapes_build_their_meshes_with_placement_and_flags():
    q = quat_from_axis_angle((0, 0, 1), 30.0)
    box = Box(1.0, 2.0, 3.0, translation=(1, 2, 3), rotation=q, scale=(1, 2, 1),
              cast_shadow=False, receive_shadow=False)  # fmt: skip
    mesh = box.mesh()
    np.testing.assert_allclose(mesh.matrix, box.matrix, atol=1e-12)
    assert (mesh.cast_shadow, mesh.receive_shadow) == (False, False)
    np.testing.assert_allclose(np.ptp(mesh.geometry.positions, axis=0), [1, 2, 3])
    assert Sphere(0.5).mesh(segments=16, rings=8).geometry.triangle_count == 2 * 16 * 7
    with pytest.raises(ValueError, match="infinite Plane has no mesh"):
        Plane(math.inf, math.inf).mesh()
