"""Lighting checked against closed-form values, independently of the reference module.

A top-down orthographic camera over a plane maps pixel (row, col) to the world point
x = -5 + (col + 0.5) / 10, z = -5 + (row + 0.5) / 10 (100 x 100 pixels over 10 x 10 units),
so every pixel's expected colour can be written straight from the report's equations.
"""

from __future__ import annotations

import numpy as np
import pytest

import luciole as lc

N = 100
CENTRES = -5.0 + (np.arange(N) + 0.5) / 10.0
X, Z = np.meshgrid(CENTRES, CENTRES)  # X[row, col], Z[row, col]


def _top_view(make_renderer, lights, material, background=0.0):
    scene = lc.Scene(background=background)
    scene.add(lc.Mesh(lc.geometry.plane(10.0, 10.0), material))
    for light in lights:
        scene.add(light)
    camera = lc.OrthographicCamera(
        height=10.0, position=(0, 10, 0), target=(0, 0, 0), up=(0, 0, -1)
    )
    return make_renderer(N, N).render(scene, camera).astype(np.float64) / 255.0


def _close(actual, expected, tol=1.5 / 255):
    np.testing.assert_allclose(actual, expected, atol=tol, rtol=0)


@pytest.mark.parametrize("attenuation", [(1.0, 0.0, 0.0), (1.0, 0.5, 0.0), (0.5, 0.2, 0.1)])
def test_point_light_straight_above_plane(make_renderer, attenuation):
    h = 2.0
    c, lin, q = attenuation
    light = lc.PointLight(
        position=(0, h, 0),
        ambient=0.1,
        diffuse=0.9,
        specular=0.0,
        constant=c,
        linear=lin,
        quadratic=q,
    )
    material = lc.PhongMaterial(ambient=1.0, diffuse=1.0, specular=0.0, shininess=1.0)
    image = _top_view(make_renderer, [light], material)
    d = np.sqrt(X**2 + Z**2 + h**2)
    expected = (0.1 + 0.9 * h / d) / (c + lin * d + q * d * d)
    _close(image[..., 0], np.clip(expected, 0, 1))
    # Straight below the light: N.L = 1 and d = h.
    assert image[49:51, 49:51, 0] == pytest.approx(
        (0.1 + 0.9) / (c + lin * h + q * h * h), abs=2 / 255
    )


def test_specular_peak_directly_below_light_and_camera(make_renderer):
    light = lc.PointLight(position=(0, 10, 0), diffuse=0.0, specular=1.0)
    material = lc.PhongMaterial(ambient=0.0, diffuse=0.0, specular=1.0, shininess=8.0)
    image = _top_view(make_renderer, [light], material)
    # Camera and light both at (0, 10, 0): V = L, reflect(-L, N) . V = 2 (N.L)^2 - 1.
    cos_l = 10.0 / np.sqrt(X**2 + Z**2 + 100.0)
    expected = np.clip(2 * cos_l**2 - 1, 0, 1) ** 8.0
    _close(image[..., 1], expected)


def test_soft_spot_cone_edges(make_renderer):
    h, inner, outer = 3.0, 20.0, 35.0
    spot = lc.SpotLight(
        position=(0, h, 0),
        direction=(0, -1, 0),
        diffuse=1.0,
        specular=0.0,
        inner_angle=inner,
        outer_angle=outer,
    )
    material = lc.PhongMaterial(ambient=0.0, diffuse=1.0, specular=0.0)
    image = _top_view(make_renderer, [spot], material)[..., 0]
    r = np.sqrt(X**2 + Z**2)
    cos_theta = h / np.sqrt(r**2 + h**2)
    factor = np.clip(
        (cos_theta - np.cos(np.radians(outer)))
        / (np.cos(np.radians(inner)) - np.cos(np.radians(outer))),
        0,
        1,
    )
    _close(image, factor * cos_theta)
    assert image[r < h * np.tan(np.radians(inner)) - 0.1].min() > 0.9
    assert image[r > h * np.tan(np.radians(outer)) + 0.1].max() == 0.0


def test_hard_spot_cutoff(make_renderer):
    h, angle = 3.0, 25.0
    spot = lc.SpotLight(
        position=(0, h, 0),
        direction=(0, -1, 0),
        diffuse=1.0,
        specular=0.0,
        inner_angle=angle,
        outer_angle=angle,
    )
    image = _top_view(make_renderer, [spot], lc.PhongMaterial(0.0, 1.0, 0.0))[..., 0]
    r = np.sqrt(X**2 + Z**2)
    edge = h * np.tan(np.radians(angle))
    inside, outside = r < edge - 0.08, r > edge + 0.08
    _close(image[inside], h / np.sqrt(r[inside] ** 2 + h**2))
    assert image[outside].max() == 0.0


@pytest.mark.parametrize("angle_from_normal", [0.0, 60.0, 85.0, 89.0, 90.0, 120.0])
def test_grazing_and_behind_directional_light(make_renderer, angle_from_normal):
    a = np.radians(angle_from_normal)
    light = lc.DirectionalLight(
        direction=(np.sin(a), -np.cos(a), 0.0), ambient=0.05, diffuse=1.0, specular=0.0
    )
    image = _top_view(make_renderer, [light], lc.PhongMaterial(1.0, 1.0, 0.0))
    expected = 0.05 + max(np.cos(a), 0.0)
    _close(image[..., 2], np.full((N, N), min(expected, 1.0)))


def test_point_light_behind_surface_gives_attenuated_ambient_only(make_renderer):
    light = lc.PointLight(position=(0, -1.0, 0), ambient=0.5, diffuse=1.0, specular=1.0, linear=1.0)
    material = lc.PhongMaterial(ambient=1.0, diffuse=1.0, specular=1.0, shininess=4.0)
    image = _top_view(make_renderer, [light], material)
    d = np.sqrt(X**2 + Z**2 + 1.0)
    _close(image[..., 0], 0.5 / (1.0 + d))


def test_more_lights_than_the_reports_limit_add_up(make_renderer):
    # 12 directional + 15 point + 11 spot lights: every one counts (the report capped at 10).
    lights = [
        lc.DirectionalLight(direction=(0, -1, 0), diffuse=0.01, specular=0.0) for _ in range(12)
    ]
    lights += [
        lc.PointLight(position=(0, 1e3, 0), ambient=0.01, diffuse=0.0, specular=0.0)
        for _ in range(15)
    ]
    lights += [
        lc.SpotLight(
            position=(0, 5, 0),
            direction=(0, -1, 0),
            diffuse=0.02,
            specular=0.0,
            inner_angle=89,
            outer_angle=90,
        )
        for _ in range(11)
    ]
    image = _top_view(make_renderer, lights, lc.PhongMaterial(1.0, 1.0, 0.0))
    centre = image[50, 50, 0]
    assert centre == pytest.approx(12 * 0.01 + 15 * 0.01 + 11 * 0.02, abs=2 / 255)


def test_output_clamps_to_one(make_renderer):
    light = lc.DirectionalLight(direction=(0, -1, 0), diffuse=5.0, specular=0.0)
    image = _top_view(make_renderer, [light], lc.PhongMaterial(0.0, 1.0, 0.0))
    assert image.max() == 1.0 and image.min() == 1.0


def test_sphere_matches_a_ray_traced_reference(make_renderer):
    """A perspective view of a sphere under every kind of light against per-pixel ray
    casting of the exact sphere (no GPU data involved): only tessellation separates them."""
    from luciole.reference import shade_surface

    width, height, centre, radius = 120, 90, np.array([0.3, 0.2, -0.5]), 1.2
    lights = [
        lc.DirectionalLight(direction=(-1, -2, -1), ambient=0.05, diffuse=(0.4, 0.3, 0.2)),
        lc.PointLight(position=(2, 2, 3), diffuse=(0.2, 0.6, 0.3), specular=0.8, linear=0.2),
        lc.SpotLight(
            position=(-2, 3, 2),
            direction=(2, -3, -2.5),
            diffuse=(0.5, 0.2, 0.8),
            specular=0.6,
            quadratic=0.02,
            inner_angle=8,
            outer_angle=16,
        ),  # fmt: skip
    ]
    material = lc.PhongMaterial(ambient=(0.2, 0.2, 0.3), diffuse=(0.9, 0.8, 0.7),
                                specular=(0.6, 0.6, 0.6), shininess=24.0)  # fmt: skip
    scene = lc.Scene(background=0.0)
    scene.add(lc.Mesh(lc.geometry.sphere(radius), material, translation=centre))
    for light in lights:
        scene.add(light)
    camera = lc.PerspectiveCamera(fov=40.0, position=(0.5, 1.0, 4.5), target=(0.2, 0.1, -0.4))
    image = make_renderer(width, height).render(scene, camera).astype(np.float64) / 255.0

    # Rays through the pixel centres, from the inverse of the camera's view-projection.
    inverse = np.linalg.inv(camera.projection_matrix(width / height) @ camera.view_matrix)
    cols, rows = np.meshgrid(np.arange(width) + 0.5, np.arange(height) + 0.5)
    ndc = np.stack(
        [cols / width * 2 - 1, 1 - rows / height * 2, np.ones_like(cols), np.ones_like(cols)], -1
    )
    far = ndc @ inverse.T
    eye = camera.world_position
    direction = far[..., :3] / far[..., 3:] - eye
    direction /= np.linalg.norm(direction, axis=-1, keepdims=True)
    oc = eye - centre
    b = np.sum(direction * oc, axis=-1)
    disc = b * b - (oc @ oc - radius * radius)
    hit = disc > 0
    t = -b - np.sqrt(np.where(hit, disc, 0.0))
    points = eye + t[..., None] * direction
    expected = shade_surface(lights, material, points[hit], (points[hit] - centre) / radius, eye)

    # Compare away from the silhouette (the polygon's edge differs from the circle's).
    inner = hit & (disc > 0.05 * radius * radius)
    diff = np.abs(image[hit] - expected)[inner[hit]]
    assert inner.sum() > 2000
    # Measured on llvmpipe: 99th percentile 0.9/255, mean 0.3/255, max 1.6/255; a 16 x 8
    # sphere fails with a mean of 2.3/255.
    assert diff.max() <= 3 / 255 and diff.mean() < 0.5 / 255
