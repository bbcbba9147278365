"""Pure parts of the viewer's overlays: light gizmos, scene bounds and text boxes."""

import numpy as np
import pytest

import luciole as lc
from luciole.scene.framing import scene_bounds
from luciole.viewer.gizmos import light_gizmos
from luciole.viewer.text import fitted_text_image, text_image


def test_gizmos_follow_lights_and_parents():
    scene = lc.Scene()
    arm = scene.add(lc.Node(translation=(1, 0, 0)))
    arm.add(lc.PointLight(position=(0, 2, 0), diffuse=(2.0, 1.0, 0.0)))
    scene.add(lc.SpotLight(position=(0, 3, 0), direction=(0, -1, 0)))
    off = scene.add(lc.PointLight(position=(9, 9, 9)))
    off.enabled = False
    g = light_gizmos(scene, size=0.5)
    assert g.points.dtype == np.float32
    assert sorted(map(tuple, g.points.tolist())) == [(0, 3, 0), (1, 2, 0)]
    i = [tuple(p) for p in g.points.tolist()].index((1, 2, 0))
    assert np.allclose(g.point_colours[i], (1.0, 0.5, 0.0))  # hue kept, brightest channel 1
    assert np.allclose(g.lines, [(0, 3, 0), (0, 2.5, 0)])  # the spot's direction
    assert len(g.line_colours) == len(g.lines)


def test_directional_gizmo_points_at_the_centre():
    scene = lc.Scene()
    scene.add(lc.DirectionalLight(direction=(0, -1, 0)))
    g = light_gizmos(scene, size=1.0, centre=(0, 0, 0))
    assert np.allclose(g.points, [(0, 4, 0)])
    assert np.allclose(g.lines, [(0, 4, 0), (0, 1, 0)])


def test_no_lights_no_gizmos():
    g = light_gizmos(lc.Scene())
    assert g.points.shape == (0, 3) and g.lines.shape == (0, 3)


def test_scene_bounds_use_world_space_boxes():
    scene = lc.Scene()
    scene.add(lc.Mesh(lc.geometry.box(width=2, height=2, depth=2), translation=(10, 0, 0)))
    centre, radius = scene_bounds(scene)
    assert np.allclose(centre, (10, 0, 0))
    assert radius == pytest.approx(np.sqrt(3))
    assert scene_bounds(lc.Scene())[1] == 1.0


def test_text_image_size_and_colours():
    img = text_image(["hello", "world!"], colour=(255, 0, 0, 255), background=(0, 0, 255, 100))
    assert img.dtype == np.uint8 and img.shape[2] == 4
    assert img.shape[0] > 20 and img.shape[1] > 30
    assert tuple(img[0, 0]) == (0, 0, 255, 100)
    assert (img[..., 0] > 200).any()  # red text was drawn
    assert text_image(["x" * 40]).shape[1] > text_image(["x"]).shape[1]


def test_long_lines_wrap_inside_max_width():
    line = "a very long error message " * 10
    img = text_image([line], max_width=200)
    assert img.shape[1] <= 200
    assert img.shape[0] > text_image(["a"]).shape[0] * 3


def test_fitted_text_shrinks_and_splits_to_fit():
    lines = [f"line {i} with some words" for i in range(40)]
    tall = text_image(lines)
    fitted = fitted_text_image(lines, 800, tall.shape[0] // 2)
    assert fitted.shape[0] <= tall.shape[0] // 2 and fitted.shape[1] <= 800
