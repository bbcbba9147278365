"""Inverted-hull outlines rendered headless: closed rings, constant width, none inside faces."""

from __future__ import annotations

import numpy as np
import pytest

import luciole as lc
from outline_helpers import dilate, erode, flood_from_border

WHITE = (1.0, 1.0, 1.0)


def _scene(geometry=None, outline=None, **mesh_kwargs):
    scene = lc.Scene(background=WHITE)
    material = lc.PhongMaterial(ambient=(0.5, 0.7, 0.9), diffuse=0.3, specular=0.0)
    mesh = scene.add(lc.Mesh(geometry or lc.geometry.box(), material, **mesh_kwargs))
    mesh.outline = outline
    scene.add(lc.DirectionalLight(direction=(-1, -2, -3), ambient=1.0))
    return scene, mesh


def _corner_camera():
    return lc.PerspectiveCamera(position=(2.2, 1.8, 2.6), target=(0, 0, 0))


def _dark(image: np.ndarray) -> np.ndarray:
    """Outline pixels: the surfaces here are light (every channel >= 0.5), lines black."""
    return np.all(image < 40, axis=2)


@pytest.mark.parametrize("width", [2.0, 3.0, 5.0])
def test_box_from_a_corner_has_a_closed_ring_and_nothing_inside(make_renderer, width):
    renderer = make_renderer(128, 96)
    camera = _corner_camera()
    scene, mesh = _scene()
    plain = renderer.render(scene, camera)
    box = np.any(plain != 255, axis=2)
    mesh.outline = lc.Outline(color=(0, 0, 0), width=width)
    image = renderer.render(scene, camera)
    line = _dark(image)
    assert renderer.stats["effects"] == ("scene", "hull_outlines")
    # Closed: filling the background from the border never gets into the box.
    reached = flood_from_border(~line)
    assert not np.any(reached & box)
    # All around the silhouette: every pixel touching the box from outside is a line pixel,
    # and so is every pixel within width - 1 of it; nothing much farther than the width.
    assert np.all(line[dilate(box, int(width) - 1) & ~box])
    assert not np.any(line & ~dilate(box, 2 * int(width)))
    ring = line & ~box
    mean_width = ring.sum() / (dilate(box) & ~box).sum()
    assert mean_width == pytest.approx(width, rel=0.15)
    # No outline pixel inside the faces: the hull hides behind them, pixels unchanged.
    inner = erode(box, 1)
    np.testing.assert_array_equal(image[inner], plain[inner])


@pytest.mark.parametrize("width", [2.0, 4.0])
def test_sphere_ring_has_the_width_in_pixels(make_renderer, width):
    renderer = make_renderer(128, 96)
    camera = lc.OrthographicCamera(height=3.0, position=(0, 0, 5), target=(0, 0, 0))
    scene, mesh = _scene(lc.geometry.sphere(1.0))
    disk = np.any(renderer.render(scene, camera) != 255, axis=2)
    mesh.outline = lc.Outline(width=width)
    ring = _dark(renderer.render(scene, camera)) & ~disk
    radius = np.sqrt(disk.sum() / np.pi)
    expected = np.pi * ((radius + width) ** 2 - radius**2)
    assert ring.sum() == pytest.approx(expected, rel=0.06)


def test_width_is_constant_on_screen_whatever_the_distance(make_renderer):
    renderer = make_renderer(128, 96)
    for distance in (4.0, 9.0):
        camera = lc.PerspectiveCamera(position=(0, 0, distance), target=(0, 0, 0))
        scene, mesh = _scene(lc.geometry.sphere(1.0, 48, 24))
        disk = np.any(renderer.render(scene, camera) != 255, axis=2)
        mesh.outline = lc.Outline(width=3.0)
        ring = _dark(renderer.render(scene, camera)) & ~disk
        radius = np.sqrt(disk.sum() / np.pi)
        assert ring.sum() == pytest.approx(np.pi * ((radius + 3.0) ** 2 - radius**2), rel=0.08)


def test_nearer_objects_hide_the_outline(make_renderer):
    renderer = make_renderer(128, 96)
    camera = lc.PerspectiveCamera(position=(0, 0, 6), target=(0, 0, 0))
    scene, back = _scene(translation=(0.4, 0.0, -1.0))
    front_material = lc.PhongMaterial(ambient=(0.9, 0.6, 0.5), diffuse=0.1, specular=0.0)
    front = scene.add(lc.Mesh(lc.geometry.box(), front_material, translation=(-0.3, 0, 1)))
    plain = renderer.render(scene, camera)
    back.outline = lc.Outline(width=3.0)
    image = renderer.render(scene, camera)
    front_only = lc.Scene(background=WHITE)
    front_only.add(lc.Mesh(front.geometry, front_material, translation=(-0.3, 0, 1)))
    front_mask = np.any(make_renderer(128, 96).render(front_only, camera) != 255, axis=2)
    inside_front = erode(front_mask, 1)
    np.testing.assert_array_equal(image[inside_front], plain[inside_front])
    assert (_dark(image) & ~front_mask).sum() > 40  # the back box keeps its visible outline


def test_mirrored_mesh_still_gets_its_outline(make_renderer):
    renderer = make_renderer(96, 72)
    camera = _corner_camera()
    normal, _ = _scene(outline=lc.Outline(width=3.0))
    mirrored, _ = _scene(outline=lc.Outline(width=3.0), scale=(-1.0, 1.0, 1.0))
    a = renderer.render(normal, camera)
    b = renderer.render(mirrored, camera)
    assert abs(int(_dark(a).sum()) - int(_dark(b).sum())) < 0.1 * _dark(a).sum()
    box = np.any(b != 255, axis=2) & ~_dark(b)
    assert not np.any(flood_from_border(~_dark(b)) & box)


def test_hull_outline_with_multisampling_and_colour(make_renderer):
    renderer = make_renderer(96, 72, samples=4)
    scene, mesh = _scene(outline=lc.Outline(color=(1.0, 0.0, 0.0), width=3.0))
    image = renderer.render(scene, _corner_camera())
    red = (image[..., 0] > 230) & (image[..., 1] < 30) & (image[..., 2] < 30)
    assert red.sum() > 150
    mesh.outline.enabled = False
    plain = renderer.render(scene, _corner_camera())
    assert not np.any((plain[..., 0] > 230) & (plain[..., 1] < 30))


def test_hull_is_welded_once_per_geometry_version(make_renderer):
    renderer = make_renderer(64, 48)
    scene, mesh = _scene(outline=lc.Outline(width=2.0))
    hull = renderer.effect_chain.hull
    renderer.render(scene, _corner_camera())
    renderer.render(scene, _corner_camera())
    assert hull.uploads == 1
    geometry = mesh.geometry
    geometry.set_arrays(geometry.positions * 0.5, geometry.normals, geometry.uvs, geometry.indices)
    renderer.render(scene, _corner_camera())
    assert hull.uploads == 2


def test_animated_outline_width_renders_at_each_time(make_renderer):
    renderer = make_renderer(96, 72)
    scene, mesh = _scene(outline=lc.Outline(width=1.0))
    mesh.outline.animate("width", [0.0, 1.0], [2.0, 6.0])
    thin = _dark(renderer.render(scene, _corner_camera(), time=0.0)).sum()
    thick = _dark(renderer.render(scene, _corner_camera(), time=1.0)).sum()
    assert mesh.outline.width == 6.0
    assert thick > 2.2 * thin
