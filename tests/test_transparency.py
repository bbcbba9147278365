"""Blending: opacity below 1 on every material, "over" premultiplied, back to front.

Three overlapping planes of constant colour (ambient only) at different depths must give the
same image in every scene order, equal to the reference composite (each blend rounded to
8 bits, as the RGBA8 target stores it) within 1/255.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest

import luciole as lc
from luciole.reference import to_unorm8
from luciole.reference.surface import blend_over
from stylized_support import FACING_CAMERA, front_camera

PLANES = [  # (colour, opacity, z, x offset)
    ((1.0, 0.0, 0.0), 0.5, -1.0, -0.4),
    ((0.0, 1.0, 0.0), 0.4, 0.0, 0.0),
    ((0.0, 0.0, 1.0), 0.7, 1.0, 0.4),
]
BACKGROUND = (0.2, 0.2, 0.2)


def _constant(colour, opacity, kind="phong"):
    if kind == "toon":
        return lc.ToonMaterial((0, 0, 0), ambient=colour, opacity=opacity)
    return lc.PhongMaterial(colour, 0.0, 0.0, opacity=opacity)


def _scene(order, kind="phong"):
    scene = lc.Scene(background=BACKGROUND)
    scene.add(lc.DirectionalLight(direction=(0, 0, -1), ambient=1.0, diffuse=0.0, specular=0.0))
    for index in order:
        colour, opacity, z, x = PLANES[index]
        scene.add(lc.Mesh(lc.geometry.plane(1.0, 1.0), _constant(colour, opacity, kind),
                          translation=(x, 0, z), rotation=FACING_CAMERA))  # fmt: skip
    return scene


def _expected(size):
    """Composite per pixel: far plane first, each blend stored as 8 bits."""
    image = np.empty((size, size, 3))
    image[:] = BACKGROUND
    image = to_unorm8(image).astype(np.float64) / 255
    centres = (np.arange(size) + 0.5) / size * 2 - 1  # the camera shows x, y in [-1, 1]
    x, y = np.meshgrid(centres, -centres)
    for colour, opacity, _, offset in sorted(PLANES, key=lambda p: p[2]):  # far (low z) first
        inside = (np.abs(x - offset) < 0.5) & (np.abs(y) < 0.5)
        blended = to_unorm8(blend_over(image, np.array(colour), opacity)) / 255.0
        image = np.where(inside[..., None], blended, image)
    return to_unorm8(image)


@pytest.mark.parametrize("kind", ["phong", "toon"])
def test_three_transparent_planes_in_any_order_give_the_reference_image(make_renderer, kind):
    renderer = make_renderer(40, 40, samples=0)
    images = [renderer.render(_scene(order, kind), front_camera())
              for order in itertools.permutations(range(3))]  # fmt: skip
    for image in images[1:]:
        np.testing.assert_array_equal(image, images[0])
    diff = np.abs(images[0].astype(int) - _expected(40))
    assert diff.max() <= 1, diff.max()


def test_unsorted_drawing_would_differ(make_renderer):
    """The order matters (the test above can fail): scene order, nearest plane first."""
    renderer = make_renderer(40, 40)
    renderer.sort_objects = False
    near_first = renderer.render(_scene((2, 1, 0)), front_camera())
    assert np.abs(near_first.astype(int) - _expected(40)).max() > 30


def test_transparent_mesh_does_not_hide_what_is_behind_it_and_msaa_works(make_renderer):
    scene = _scene((0, 1, 2))
    opaque = lc.Mesh(lc.geometry.plane(0.4, 0.4), lc.PhongMaterial((1, 1, 0), 0, 0),
                     translation=(0.4, 0, -2), rotation=FACING_CAMERA)  # fmt: skip
    scene.add(opaque)  # behind all three, drawn first whatever the order
    renderer = make_renderer(40, 40, samples=4)
    image = renderer.render(scene, front_camera())
    green_over_yellow = blend_over(np.array([1.0, 1.0, 0.0]), np.array([0.0, 1.0, 0.0]), 0.4)
    blue_over_both = blend_over(green_over_yellow, np.array([0.0, 0.0, 1.0]), 0.7)
    np.testing.assert_allclose(image[20, 28] / 255, blue_over_both, atol=2 / 255)
    assert renderer.stats["draw_calls"] >= 4


def test_a_transparent_closed_mesh_shows_its_back_faces_through_its_front(make_renderer):
    """side="both": back faces drawn first, then the front blended over them."""
    scene = lc.Scene(background=(0, 0, 0))
    scene.add(lc.DirectionalLight(direction=(0, 0, -1), ambient=1.0, diffuse=0.0, specular=0.0))
    material = lc.PhongMaterial((0.0, 0.6, 1.0), 0.0, 0.0, opacity=0.5, side="both")
    scene.add(lc.Mesh(lc.geometry.sphere(0.8, 32, 16), material))
    image = make_renderer(32, 32).render(scene, front_camera())
    one_layer = blend_over(np.zeros(3), np.array([0.0, 0.6, 1.0]), 0.5)
    two_layers = blend_over(one_layer, np.array([0.0, 0.6, 1.0]), 0.5)
    np.testing.assert_allclose(image[16, 16] / 255, two_layers, atol=2 / 255)
    material.side = None  # automatic: closed, seen from outside, back faces culled
    image = make_renderer(32, 32).render(scene, front_camera())
    np.testing.assert_allclose(image[16, 16] / 255, one_layer, atol=2 / 255)


def test_opacity_is_animatable_and_one_is_opaque_again(make_renderer):
    scene = _scene((0, 1, 2))
    renderer = make_renderer(40, 40)
    blended = renderer.render(scene, front_camera())
    for mesh in scene.meshes():
        mesh.material.animate("opacity", [0, 1], [mesh.material.opacity, 1.0])
    opaque = renderer.render(scene, front_camera(), time=1.0)
    assert opaque[20, 20].tolist() == [0, 0, 255]  # the nearest plane (blue) hides the others
    assert not np.array_equal(blended, opaque)
