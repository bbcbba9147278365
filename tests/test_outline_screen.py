"""Screen-space outlines rendered headless, against the NumPy reference and on masks."""

from __future__ import annotations

import math

import numpy as np
import pytest

import luciole as lc
from luciole.gl.passes.present import read_texture
from luciole.gl.passes.screen_outline import outline_table
from luciole.reference.outline import edge_pixels, screen_outline
from outline_helpers import dilate, erode, flood_from_border

WHITE = (1.0, 1.0, 1.0)


def _light_material(colour):
    return lc.PhongMaterial(ambient=colour, diffuse=0.2, specular=0.0)


def _mixed_scene(width_box=3.0):
    """A box, a sphere and a tilted torus on a floor; three of them outlined."""
    scene = lc.Scene(background=WHITE)
    box = scene.add(lc.Mesh(lc.geometry.box(), _light_material((0.9, 0.5, 0.4)),
                            translation=(-0.8, 0, 0)))  # fmt: skip
    ball = scene.add(lc.Mesh(lc.geometry.sphere(0.7), _light_material((0.5, 0.6, 0.9)),
                             translation=(0.9, 0, 0.3)))  # fmt: skip
    ring = scene.add(lc.Mesh(lc.geometry.torus(), _light_material((0.5, 0.9, 0.5)),
                             translation=(0, -0.2, -1.5),
                             rotation=lc.math.quat_from_axis_angle((1, 0, 0), 60)))  # fmt: skip
    scene.add(lc.Mesh(lc.geometry.plane(10, 10), _light_material(0.75), translation=(0, -0.5, 0)))
    scene.add(lc.DirectionalLight(direction=(-1, -2, -1), ambient=0.8))
    outlines = {
        box: lc.Outline(color=(0.1, 0.0, 0.0), width=width_box, method="screen"),
        ball: lc.Outline(color=(0.0, 0.0, 0.2), width=2.0, method="screen"),
        ring: lc.Outline(color=(0.0, 0.15, 0.0), width=2.5, method="screen"),
    }
    camera = lc.PerspectiveCamera(position=(1.5, 2.5, 4.5), target=(0, 0, 0))
    return scene, outlines, camera


def _surface_buffers(renderer):
    targets = renderer.effect_chain.screen.targets
    normal = read_texture(targets.normal)[..., :3].astype(np.float32)
    depth_id = read_texture(targets.depth_id)
    edges = read_texture(targets.edges) > 127
    return normal, depth_id, edges


def test_matches_the_numpy_reference(make_renderer):
    renderer = make_renderer(160, 120)
    scene, outlines, camera = _mixed_scene()
    plain = renderer.render(scene, camera)
    for mesh, outline in outlines.items():
        mesh.outline = outline
    image = renderer.render(scene, camera)
    assert renderer.stats["effects"] == ("scene", "screen_outlines")
    normal, depth_id, edges_gpu = _surface_buffers(renderer)
    ids = np.rint(depth_id[..., 1]).astype(np.int64)
    items = renderer.last_frame.draw_items
    table = outline_table(len(items), {i: it.mesh.outline for i, it in enumerate(items)
                                       if it.mesh.outline is not None}).reshape(-1, 4)  # fmt: skip
    chain = renderer.effects
    crease_cos = math.cos(math.radians(chain.crease_angle))
    edges = edge_pixels(depth_id[..., 0], ids, normal, table[:, 3], chain.depth_threshold,
                        crease_cos)  # fmt: skip
    assert edges.sum() > 20
    assert np.sum(edges != edges_gpu) <= 2  # float32 ties at most
    colour = plain[::-1].astype(np.float64) / 255.0
    depth = read_texture(renderer.target.depth)
    expected, _, mask = screen_outline(colour, depth, depth_id[..., 0], ids, depth_id[..., 2],
                                       edges_gpu, table, chain.depth_threshold)  # fmt: skip
    expected8 = np.round(expected * 255.0)[::-1]
    wrong = np.any(np.abs(image.astype(np.int64) - expected8) > 1, axis=2)
    assert mask.sum() > 500
    assert wrong.sum() <= 0.002 * wrong.size


def _box_scene(method_outline):
    scene = lc.Scene(background=WHITE)
    mesh = scene.add(lc.Mesh(lc.geometry.box(), _light_material((0.5, 0.7, 0.9))))
    mesh.outline = method_outline
    scene.add(lc.DirectionalLight(direction=(-1, -2, -3), ambient=1.0))
    return scene, mesh


@pytest.mark.parametrize("width", [2.0, 3.0])
def test_box_from_a_corner_closed_ring_and_clean_faces(make_renderer, width):
    renderer = make_renderer(128, 96)
    camera = lc.PerspectiveCamera(position=(2.2, 1.8, 2.6), target=(0, 0, 0))
    scene, mesh = _box_scene(None)
    plain = renderer.render(scene, camera)
    box = np.any(plain != 255, axis=2)
    mesh.outline = lc.Outline(width=width, method="screen")
    image = renderer.render(scene, camera)
    line = np.all(image < 40, axis=2)
    assert not np.any(flood_from_border(~line) & box)
    assert np.all(line[dilate(box, int(width) - 1) & ~box])  # the silhouette, all around
    assert not np.any(line & ~dilate(box, 2 * int(width)))
    # Faces: group box pixels by their view-space normal; deep inside each, nothing changed.
    normal = read_texture(renderer.effect_chain.screen.targets.normal)[::-1, :, :3]
    labels = np.round(normal.astype(np.float64) * 4).astype(np.int64) @ np.array([81, 9, 1])
    faces = [labels == value for value in np.unique(labels[box])]
    faces = [face & box for face in faces if (face & box).sum() > 50]
    assert len(faces) == 3  # three faces seen from a corner
    for face in faces:
        inner = erode(face, int(np.ceil(width / 2)) + 1)
        assert inner.sum() > 50
        np.testing.assert_array_equal(image[inner], plain[inner])
    # ... and the creases between them are drawn.
    creases = line & erode(box, 2)
    assert creases.sum() > 20


def test_only_objects_that_ask_get_lines(make_renderer):
    renderer = make_renderer(128, 64)
    camera = lc.OrthographicCamera(height=3.0, position=(0, 0, 5), target=(0, 0, 0))
    scene = lc.Scene(background=WHITE)
    left = scene.add(
        lc.Mesh(lc.geometry.sphere(0.8), _light_material(0.8), translation=(-1.5, 0, 0))
    )
    scene.add(lc.Mesh(lc.geometry.sphere(0.8), _light_material(0.8), translation=(1.5, 0, 0)))
    scene.add(lc.DirectionalLight(direction=(0, 0, -1), ambient=1.0))
    plain = renderer.render(scene, camera)
    left.outline = lc.Outline(width=3.0, method="screen")
    image = renderer.render(scene, camera)
    changed = np.any(image != plain, axis=2)
    assert changed[:, :64].sum() > 100
    assert not np.any(changed[:, 64:])


def test_works_on_open_surfaces(make_renderer):
    renderer = make_renderer(96, 72)
    camera = lc.PerspectiveCamera(position=(0, 3, 3), target=(0, 0, 0))
    scene = lc.Scene(background=WHITE)
    sheet = scene.add(lc.Mesh(lc.geometry.plane(1.5, 1.5), _light_material(0.8)))
    scene.add(lc.DirectionalLight(direction=(0, -1, 0), ambient=1.0))
    plain = renderer.render(scene, camera)
    quad = np.any(plain != 255, axis=2)
    sheet.outline = lc.Outline(width=2.0, method="screen")
    line = np.all(renderer.render(scene, camera) < 40, axis=2)
    assert not np.any(flood_from_border(~line) & quad)
    assert not np.any(line & erode(quad, 1))


def test_screen_outlines_are_fogged_like_their_objects(make_renderer):
    renderer = make_renderer(96, 72)
    camera = lc.PerspectiveCamera(position=(2.2, 1.8, 2.6), target=(0, 0, 0))
    scene, mesh = _box_scene(lc.Outline(width=3.0, method="screen"))
    line = np.all(renderer.render(scene, camera) < 40, axis=2)
    scene.fog = lc.Fog("linear", color=WHITE, near=0.0, far=8.0)
    fogged = renderer.render(scene, camera)
    assert renderer.stats["effects"] == ("scene", "screen_outlines", "fog")
    # The line over the white background is about 4 units away: about half fogged.
    values = fogged[line].mean()
    assert 80 < values < 200
