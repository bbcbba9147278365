"""Frames that keep what did not change never show a stale frame.

A renderer keeps the scene's table (world matrices, spheres) and the frame's batches across
frames and updates only what the setters reported (luciole.changes). After each change at
every level of a hierarchy, its image must equal the image planned from scratch, and its
table's rows must equal a fresh walk's bit for bit.
"""

from __future__ import annotations

import numpy as np
import pytest

import luciole as lc
from luciole.render.scene_table import SceneTable


def _scene():
    scene = lc.Scene(background=0.1)
    box, ball = lc.geometry.box(0.6, 0.6, 0.6), lc.geometry.sphere(0.35, 16, 8)
    red = lc.PhongMaterial(diffuse=(0.9, 0.2, 0.2))
    blue = lc.PhongMaterial(diffuse=(0.2, 0.3, 0.9))
    outer = scene.add(lc.Node("outer", translation=(-0.5, 0, 0)))
    inner = outer.add(lc.Node("inner", translation=(0, 0.8, 0)))
    leaves = [inner.add(lc.Mesh(box, red, name=f"leaf{i}", translation=(i - 1.0, 0, 0)))
              for i in range(3)]  # fmt: skip
    parent_mesh = outer.add(lc.Mesh(ball, blue, name="parent", translation=(1.5, -1, 0)))
    parent_mesh.add(lc.Mesh(box, blue, name="child", translation=(0, -0.8, 0), scale=0.5))
    scene.add(lc.Mesh(ball, red, name="root", translation=(-2, -1, 0)))
    scene.add(lc.DirectionalLight(direction=(-0.3, -1, -0.6)))
    scene.add(lc.PointLight(position=(0, 2, 3), diffuse=(0.4, 0.4, 0.3)))
    camera = lc.PerspectiveCamera(fov=50, position=(0, 0.5, 6), target=(0, 0, 0))
    return scene, camera, leaves


def _fresh(make_renderer, scene, camera):
    """The image planned from scratch (no table kept on the scene)."""
    kept = scene.__dict__.pop("_scene_table", None)
    try:
        return make_renderer(48, 40).render(scene, camera)
    finally:
        if kept is not None:
            object.__setattr__(scene, "_scene_table", kept)


def _same_rows(scene):
    kept = scene.__dict__["_scene_table"]
    fresh = SceneTable(scene)
    fresh.update()
    assert [m.name for m in kept.meshes] == [m.name for m in fresh.meshes]
    assert kept.lights == fresh.lights
    for name in ("models", "normals", "centres", "radii", "mirrored"):
        assert np.array_equal(getattr(kept, name), getattr(fresh, name)), name


def _changes():
    """(label, change(scene, camera, leaves)) pairs applied one after the other."""

    def find(scene, name):
        return scene.find(name)

    return [
        ("move a leaf", lambda s, c, l: setattr(l[0], "translation", (-1.2, 0.3, 0.5))),
        ("rotate the inner group", lambda s, c, l: setattr(
            find(s, "inner"), "rotation", (0, 0, np.sin(0.3), np.cos(0.3)))),
        ("scale the outer group", lambda s, c, l: setattr(find(s, "outer"), "scale", 0.8)),
        ("move the scene root", lambda s, c, l: setattr(s, "translation", (0.2, 0, 0))),
        ("move a mesh with a child", lambda s, c, l: setattr(
            find(s, "parent"), "translation", (1.2, -0.5, 0.4))),
        ("move a child and its parent's parent", lambda s, c, l: (
            setattr(find(s, "child"), "translation", (0.3, -0.7, 0)),
            setattr(find(s, "outer"), "translation", (-0.4, 0.1, 0)))),
        ("a geometry transform", lambda s, c, l: setattr(l[1], "geometry_scale", (1, 2, 1))),
        ("a matrix", lambda s, c, l: setattr(l[2], "matrix", np.diag([-1.0, 1, 1, 1]))),
        ("move and move back", lambda s, c, l: (setattr(l[0], "translation", (5, 5, 5)),
                                                setattr(l[0], "translation", (-1.2, 0.3, 0.5)))),
        ("re-parent a leaf", lambda s, c, l: find(s, "outer").add(l[1])),
        ("re-parent a group", lambda s, c, l: s.add(find(s, "inner"))),
        ("re-material", lambda s, c, l: setattr(l[0], "material", lc.materials.GOLD)),
        ("a material value", lambda s, c, l: setattr(l[0].material, "diffuse", (0, 1, 0))),
        ("transparency", lambda s, c, l: setattr(find(s, "root").material, "opacity", 0.5)),
        ("hide a group", lambda s, c, l: setattr(find(s, "outer"), "visible", False)),
        ("move inside the hidden group", lambda s, c, l: setattr(
            find(s, "parent"), "translation", (0.5, 0.5, 0))),
        ("show it again", lambda s, c, l: setattr(find(s, "outer"), "visible", True)),
        ("remove a mesh", lambda s, c, l: find(s, "parent").remove(find(s, "child"))),
        ("add a mesh deep down", lambda s, c, l: find(s, "parent").add(
            lc.Mesh(lc.geometry.box(0.3, 0.3, 0.3), name="new", translation=(0, 0.6, 0)))),
        ("replace a geometry", lambda s, c, l: setattr(l[2], "geometry",
                                                       lc.geometry.sphere(0.4, 12, 6))),
        ("a geometry's arrays", lambda s, c, l: l[2].geometry.set_arrays(
            positions=l[2].geometry.positions * 1.3, indices=l[2].geometry.indices)),
        ("a light moves", lambda s, c, l: setattr(s.lights()[1], "translation", (2, 1, 1))),
        ("a light is disabled", lambda s, c, l: setattr(s.lights()[0], "enabled", False)),
        ("the camera moves", lambda s, c, l: setattr(c, "translation", (1, 1, 5))),
    ]  # fmt: skip


def test_every_change_shows_as_a_fresh_renderer_draws_it(make_renderer):
    scene, camera, leaves = _scene()
    renderer = make_renderer(48, 40)
    renderer.render(scene, camera)
    for label, change in _changes():
        change(scene, camera, leaves)
        image = renderer.render(scene, camera)
        expected = _fresh(make_renderer, scene, camera)
        assert np.array_equal(image, expected), label
        _same_rows(scene)


def test_a_still_frame_keeps_its_plan(make_renderer):
    scene, camera, leaves = _scene()
    renderer = make_renderer(48, 40)
    first = renderer.frame_state(scene, camera)
    again = renderer.frame_state(scene, camera)
    assert again.batches is first.batches  # nothing changed: nothing planned again
    leaves[0].translation = (0, 0, 0)
    assert renderer.frame_state(scene, camera).batches is not first.batches


@pytest.mark.parametrize("attribute", ["visible", "outline", "cast_shadow", "receive_shadow"])
def test_structure_setters_drop_the_plan(make_renderer, attribute):
    scene, camera, leaves = _scene()
    renderer = make_renderer(48, 40)
    first = renderer.frame_state(scene, camera)
    value = {"outline": lc.Outline(), "visible": False}.get(attribute, False)
    setattr(leaves[0], attribute, value)
    assert renderer.frame_state(scene, camera).batches is not first.batches


def _many_materials(count: int = 60):
    """Boxes and spheres of ``count`` plain Phong materials (some Blinn-Phong)."""
    rng = np.random.default_rng(5)
    scene = lc.Scene(background=0.2)
    box, ball = lc.geometry.box(0.5, 0.5, 0.5), lc.geometry.sphere(0.3, 12, 6)
    for i in range(count):
        colour = rng.uniform(0.1, 1.0, 3)
        material = lc.PhongMaterial(ambient=0.2 * colour, diffuse=colour,
                                    specular=rng.uniform(0, 1), shininess=rng.uniform(1, 90),
                                    shading="blinn" if i % 7 == 0 else "phong")  # fmt: skip
        x, y = i % 10 - 4.5, i // 10 - 2.5
        scene.add(lc.Mesh(box if i % 3 else ball, material, translation=(x, y, -i * 0.01)))
    scene.add(lc.DirectionalLight(direction=(-0.3, -1, -0.6)))
    scene.add(lc.PointLight(position=(0, 2, 4), diffuse=(0.5, 0.4, 0.3)))
    return scene, lc.PerspectiveCamera(fov=60, position=(0, 0, 8), target=(0, 0, 0))


@pytest.mark.parametrize("samples", [0, 4])
def test_batching_across_materials_draws_the_image_of_separate_draws(make_renderer, samples):
    scene, camera = _many_materials()
    together = make_renderer(96, 64, samples=samples)
    image = together.render(scene, camera)
    assert together.stats["draw_calls"] <= 4  # two geometries, phong and blinn
    separate = make_renderer(96, 64, samples=samples)
    separate.instancing = False
    expected = separate.render(scene, camera)
    assert separate.stats["draw_calls"] == 60
    assert np.array_equal(image, expected)
    # A material value changes between frames: its row follows.
    scene.children[5].material.diffuse = (1, 0, 1)
    assert np.array_equal(together.render(scene, camera), separate.render(scene, camera))


def test_a_moving_light_or_camera_keeps_the_batches(make_renderer):
    scene, camera, leaves = _scene()
    other = lc.Scene()  # (adding anywhere counts as structure: one counter for all scenes)
    stranger = other.add(lc.Mesh(lc.geometry.box()))
    renderer = make_renderer(48, 40)
    first = renderer.frame_state(scene, camera)
    scene.lights()[1].translation = (1, 3, 2)  # lights are packed every frame anyway
    assert renderer.frame_state(scene, camera).batches is first.batches
    stranger.translation = (1, 0, 0)  # another scene's node
    assert renderer.frame_state(scene, camera).batches is first.batches
    camera.translation = (0, 1, 6)  # the camera's view changes the order: planned again
    assert renderer.frame_state(scene, camera).batches is not first.batches
