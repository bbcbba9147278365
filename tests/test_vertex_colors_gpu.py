"""Vertex colours on the GPU against luciole.reference.vertex_colors, for every material kind.

One triangle with red, green and blue corners faces an orthographic camera; the reference
interpolates the corner colours at the GPU's own world positions (debug targets) with
barycentric weights and shades them with the material's equations. Tolerance: 99.5 % of
values within 2/255, as for the other lighting tests.
"""

from __future__ import annotations

import numpy as np
import pytest

import luciole as lc
from conftest import assert_images_close
from luciole.reference.phong import to_unorm8
from luciole.reference.stylized import shade_material_surface
from luciole.reference.vertex_colors import barycentric_weights, interpolate_vertex_colors
from stylized_support import front_camera, random_image

CLOSE = dict(tolerance=2, fraction=0.995, mean=0.5)
CORNERS = np.array([[-0.9, -0.9, 0.0], [0.9, -0.8, 0.0], [-0.2, 0.9, 0.0]])
COLORS = np.array([[1.0, 0.1, 0.1, 1.0], [0.1, 1.0, 0.2, 1.0], [0.2, 0.3, 1.0, 1.0]])


def colored_triangle(material, colors=COLORS) -> lc.Mesh:
    uvs = (CORNERS[:, :2] + 1.0) / 2.0
    geometry = lc.geometry.Geometry(CORNERS, np.tile([0, 0, 1.0], (3, 1)), uvs, [[0, 1, 2]],
                                    colors=colors)  # fmt: skip
    return lc.Mesh(geometry, material)


def lit_scene(mesh) -> lc.Scene:
    scene = lc.Scene(background=(0.05, 0.05, 0.05))
    scene.add(mesh)
    scene.add(lc.PointLight(position=(0.5, 0.8, 2.0), diffuse=0.9, specular=0.8, linear=0.1))
    scene.add(lc.DirectionalLight(direction=(0.3, -0.2, -1), ambient=0.2, diffuse=0.4))
    return scene


def expected(renderer, scene, camera, colors=COLORS) -> np.ndarray:
    """The reference image: each covered pixel's colour interpolated, then shaded."""
    debug = renderer.render_debug(scene, camera)
    frame = debug.frame
    image = np.empty(debug.item.shape + (3,), np.float64)
    image[:] = frame.background
    mask = debug.item == 0
    position = debug.position[mask].astype(np.float64)
    weights = barycentric_weights(position, *CORNERS)
    vertex_color = interpolate_vertex_colors(colors, weights)
    color, kept = shade_material_surface(
        frame.draw_items[0].mesh.material, frame.light_objects, position,
        debug.normal[mask].astype(np.float64), frame.camera_position,
        debug.uv[mask].astype(np.float64), vertex_color=vertex_color,
    )  # fmt: skip
    pixels = image[mask]
    pixels[kept] = color[kept]
    image[mask] = pixels
    return to_unorm8(image)


MATERIALS = {
    "phong": lambda: lc.PhongMaterial(0.3, 0.8, 0.5, 20.0),
    "phong_textured": lambda: lc.PhongMaterial(
        0.3, 0.8, 0.3, 10.0, texture=lc.Texture(random_image(4, 4, seed=2), filter="nearest")
    ),
    "toon": lambda: lc.ToonMaterial(color=(0.9, 0.8, 0.7)),
    "standard": lambda: lc.StandardMaterial((0.9, 0.8, 0.7), 0.3, 0.5),
    "cartoon": lambda: lc.CartoonTextureMaterial(
        texture=lc.Texture(random_image(4, 4, seed=3), filter="nearest")
    ),
}


@pytest.mark.parametrize("kind", sorted(MATERIALS))
def test_vertex_colors_match_the_reference(make_renderer, kind):
    scene = lit_scene(colored_triangle(MATERIALS[kind]()))
    renderer = make_renderer(48, 48)
    image = renderer.render(scene, front_camera())
    assert_images_close(f"vertex_colors_{kind}", image, expected(renderer, scene, front_camera()),
                        **CLOSE)  # fmt: skip
    # and the colours did something: the plain geometry renders differently
    plain = colored_triangle(MATERIALS[kind](), colors=None)
    without = renderer.render(lit_scene(plain), front_camera())
    assert np.abs(without.astype(int) - image).max() > 60


def test_white_vertex_colors_change_nothing(make_renderer):
    """Colour 1 is the identity: the vertex-colour program draws the plain image exactly."""
    renderer = make_renderer(48, 48)
    material = lc.PhongMaterial(0.3, 0.8, 0.5, 20.0)
    white = renderer.render(lit_scene(colored_triangle(material, np.ones((3, 3)))), front_camera())
    plain = renderer.render(lit_scene(colored_triangle(material, None)), front_camera())
    np.testing.assert_array_equal(white, plain)


def test_colors_replaced_are_uploaded_again(make_renderer):
    renderer = make_renderer(32, 32)
    mesh = colored_triangle(lc.PhongMaterial(0.3, 0.8, 0.0, 1.0))
    scene = lit_scene(mesh)
    first = renderer.render(scene, front_camera())
    mesh.geometry.colors = COLORS[::-1]
    second = renderer.render(scene, front_camera())
    assert np.abs(first.astype(int) - second).max() > 60
    reference = expected(renderer, scene, front_camera(), COLORS[::-1])
    assert_images_close("vertex_colors_replaced", second, reference, **CLOSE)


def test_blended_vertex_alpha_multiplies_opacity(make_renderer):
    """Alpha 0.5 at every corner with opacity 0.5: a quarter of the colour over the background."""
    renderer = make_renderer(32, 32)
    colors = np.column_stack([np.ones((3, 3)), np.full(3, 0.5)])
    material = lc.PhongMaterial(1.0, 0.0, 0.0, 1.0, opacity=0.5)
    scene = lc.Scene(background=(0.0, 0.0, 0.0))
    scene.add(colored_triangle(material, colors))
    scene.add(lc.DirectionalLight(direction=(0, 0, -1), ambient=0.8, diffuse=0.0, specular=0.0))
    image = renderer.render(scene, front_camera())
    centre = image[16, 14]  # inside the triangle
    np.testing.assert_allclose(centre, round(0.8 * 0.25 * 255), atol=1)
