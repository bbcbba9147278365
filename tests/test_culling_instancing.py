"""Face culling, frustum culling, draw order and instancing on the GPU: they must never
change the picture (compared with the same renderer with each of them off, and with the
NumPy reference), and they must do their job (counts of culled meshes, draws, bytes)."""

from __future__ import annotations

import textwrap

import numpy as np
import pytest

import luciole as lc
from luciole.errors import SceneFileError
from luciole.io.scene_file import loads_scene
from luciole.reference.phong import shade_surface, to_unorm8
from luciole.render.batching import INSTANCE_FLOATS


def _busy_scene():
    """Shared geometries and materials under parents, mirrored and sheared instances, an open
    plane, textured, toon and two-sided materials, hull and screen outlines."""
    scene = lc.Scene(background=(0.2, 0.25, 0.3))
    scene.add(lc.Mesh(lc.geometry.plane(12, 12), lc.materials.PEARL, translation=(0, -1, 0)))
    sphere, box, monkey = (
        lc.geometry.sphere(0.4, 24, 12),
        lc.geometry.box(0.6, 0.6, 0.6),
        (lc.geometry.monkey()),
    )
    gold, jade = lc.materials.GOLD, lc.materials.JADE
    toon = lc.ToonMaterial(color=(0.9, 0.4, 0.2))
    checker = lc.PhongMaterial(texture=lc.textures.checker(4), side="both")
    group = scene.add(lc.Node(translation=(0, 0.2, 0), scale=(1.0, 1.3, 0.8),
                              rotation=lc.math.quat_from_axis_angle((0, 1, 0), 25)))  # fmt: skip
    for i in range(24):
        x, z = (i % 6 - 2.5) * 1.1, (i // 6 - 1.5) * 1.1
        parent = group if i % 2 else scene
        material = (gold, jade, toon)[i % 3]
        geometry = sphere if i % 4 < 2 else box
        mirrored = (-1, 1, 1) if i % 5 == 0 else (1, 1, 1)
        parent.add(lc.Mesh(geometry, material, translation=(x, 0, z), scale=mirrored))
    scene.add(lc.Mesh(monkey, checker, translation=(0, 1.2, 0.5), scale=0.6))
    scene.add(lc.Mesh(sphere, gold, translation=(1, 4, 12)))  # behind the camera
    outlined = scene.add(lc.Mesh(box, gold, translation=(2.5, 1.2, 0)))
    outlined.outline = lc.Outline(width=2, method="hull")
    screen = scene.add(lc.Mesh(sphere, jade, translation=(-2.5, 1.2, 0)))
    screen.outline = lc.Outline(width=2, method="screen")
    scene.add(lc.DirectionalLight(direction=(-0.3, -1, -0.4), diffuse=0.6, specular=0.4))
    scene.add(lc.PointLight(position=(2, 2, 3), diffuse=(0.8, 0.6, 0.3), linear=0.3))
    scene.add(lc.SpotLight(position=(-2, 4, 2), direction=(0.4, -1, -0.4), diffuse=0.7))
    camera = lc.PerspectiveCamera(fov=50, position=(1, 4, 7), target=(0, 0, 0))
    return scene, camera


@pytest.mark.parametrize("option", ["instancing", "frustum_culling", "sort_objects"])
def test_turning_an_optimization_off_gives_the_same_image(make_renderer, option):
    scene, camera = _busy_scene()
    renderer = make_renderer(160, 120)
    fast = renderer.render(scene, camera)
    fast_stats = dict(renderer.stats)
    setattr(renderer, option, False)
    slow = renderer.render(scene, camera)
    np.testing.assert_array_equal(fast, slow)
    if option == "instancing":
        assert fast_stats["draw_calls"] < renderer.stats["draw_calls"] == renderer.stats["meshes"]
    elif option == "frustum_culling":
        assert fast_stats["culled_meshes"] > 0 == renderer.stats["culled_meshes"]


def test_the_same_with_msaa_and_side_both_everywhere(make_renderer):
    scene, camera = _busy_scene()
    culled = make_renderer(128, 96, samples=4).render(scene, camera)
    for node in scene.traverse():
        if isinstance(node, lc.Mesh):
            node.material = node.material.copy(side="both")
    np.testing.assert_array_equal(culled, make_renderer(128, 96, samples=4).render(scene, camera))


def test_instancing_draws_a_shared_geometry_and_material_once(make_renderer):
    scene = lc.Scene()
    sphere = lc.geometry.sphere(0.2, 12, 6)
    for i in range(100):
        scene.add(lc.Mesh(sphere, lc.materials.RUBY, translation=(i % 10 - 4.5, i // 10 - 4.5, 0)))
    scene.add(lc.DirectionalLight(direction=(0, 0, -1)))
    renderer = make_renderer(64, 64)
    renderer.render(scene, lc.PerspectiveCamera(position=(0, 0, 14), target=(0, 0, 0)))
    assert renderer.stats["meshes"] == 100 and renderer.stats["draw_calls"] == 1


def test_instance_records_are_rewritten_only_where_a_transform_changed(make_renderer):
    scene = lc.Scene()
    box = lc.geometry.box(0.3, 0.3, 0.3)
    meshes = [scene.add(lc.Mesh(box, translation=(i - 4.5, 0, 0))) for i in range(10)]
    scene.add(lc.DirectionalLight(direction=(0, -1, -1)))
    camera = lc.OrthographicCamera(height=12, position=(0, 0, 10), target=(0, 0, 0))
    renderer = make_renderer(64, 64)
    renderer.render(scene, camera)
    written = renderer.stats["instances_bytes_written"]
    renderer.render(scene, camera)  # nothing moved: nothing written
    assert renderer.stats["instances_bytes_written"] == written
    meshes[3].translation = (-1.5, 0.5, 0)  # same depth: the draw order is unchanged
    renderer.render(scene, camera)
    assert renderer.stats["instances_bytes_written"] - written == INSTANCE_FLOATS * 4


def _edge_scene(offset: float):
    """A unit sphere whose silhouette is ``offset`` outside (> 0) or inside (< 0) the right
    edge of an orthographic view 4 wide."""
    scene = lc.Scene(background=0.0)
    scene.add(lc.Mesh(lc.geometry.sphere(1.0), lc.PhongMaterial(ambient=1.0, diffuse=0.0,
                                                                specular=0.0),
                      translation=(2.0 + 1.0 + offset, 0, 0)))  # fmt: skip
    scene.add(lc.PointLight(position=(0, 0, 5), ambient=1.0, diffuse=0.0, specular=0.0))
    camera = lc.OrthographicCamera(height=4, position=(0, 0, 5), target=(0, 0, 0))
    return scene, camera


def test_a_mesh_just_outside_the_frustum_is_culled_and_one_just_inside_is_not(make_renderer):
    renderer = make_renderer(64, 64)
    image = renderer.render(*_edge_scene(0.02))
    assert renderer.stats["culled_meshes"] == 1 and renderer.stats["meshes"] == 0
    assert image.max() == 0
    image = renderer.render(*_edge_scene(-0.1))  # 0.1 of 4 units = 1.6 pixels inside
    assert renderer.stats["culled_meshes"] == 0 and renderer.stats["meshes"] == 1
    assert image[:, -1].max() > 0  # the sphere's edge shows in the last column


def _plane_scene(side=None):
    scene = lc.Scene(background=0.0)
    material = lc.PhongMaterial(ambient=0.1, diffuse=(0.2, 0.6, 0.9), specular=0.5,
                                shininess=8, side=side)  # fmt: skip
    scene.add(lc.Mesh(lc.geometry.plane(4, 4), material))
    light = scene.add(lc.PointLight(position=(0.3, -2, 0.2), ambient=0.2, linear=0.2))
    return scene, light, material


def test_an_open_plane_is_still_lit_from_below(make_renderer):
    scene, light, material = _plane_scene()
    eye = np.array([0.0, -3.0, 0.0])
    camera = lc.OrthographicCamera(height=2, position=eye, target=(0, 0, 0), up=(0, 0, 1))
    image = make_renderer(48, 48).render(scene, camera)
    # The centre pixel sees the underside: its normal is (0, -1, 0), towards the light.
    expected = to_unorm8(shade_surface([light], material, np.array([0.0, 0, 0]),
                                       np.array([0.0, -1, 0]), eye))  # fmt: skip
    centre = image[23:25, 23:25].reshape(-1, 3).astype(int)
    assert np.abs(centre - expected.astype(int)).max() <= 3
    assert expected.max() > 60  # clearly lit, not the ambient-only side


@pytest.mark.parametrize(
    "side, from_above, drawn",
    [("front", True, True), ("front", False, False), ("back", True, False), ("back", False, True),
     ("both", False, True), (None, False, True)],
)  # fmt: skip
def test_material_side_chooses_the_faces_drawn(make_renderer, side, from_above, drawn):
    scene, _, _ = _plane_scene(side)
    y = 3.0 if from_above else -3.0
    camera = lc.OrthographicCamera(height=2, position=(0, y, 0), target=(0, 0, 0), up=(0, 0, 1))
    image = make_renderer(16, 16).render(scene, camera)
    assert bool(image.max() > 0) is drawn


def test_a_mirrored_mesh_is_lit_on_its_outside(make_renderer):
    def render(scale):
        scene = lc.Scene(background=0.0)
        scene.add(lc.Mesh(lc.geometry.box(1.0, 0.6, 0.8), lc.materials.JADE, scale=scale,
                          rotation=lc.math.quat_from_axis_angle((0, 1, 0), 90)))  # fmt: skip
        scene.add(lc.PointLight(position=(1.5, 2, 3), linear=0.1))
        camera = lc.PerspectiveCamera(position=(0, 2, 4), target=(0, 0, 0))
        return make_renderer(64, 48).render(scene, camera)

    # The box is symmetric in x: mirroring it must not change the picture (it used to be lit
    # from inside, its outward faces seen as back faces).
    np.testing.assert_array_equal(render((1, 1, 1)), render((1, 1, -1)))


def test_a_camera_inside_a_closed_box_sees_its_walls(make_renderer):
    scene = lc.Scene(background=0.0)
    scene.add(lc.Mesh(lc.geometry.box(10, 10, 10), lc.PhongMaterial(ambient=0.5)))
    scene.add(lc.PointLight(position=(0, 0, 0), ambient=1.0))
    camera = lc.PerspectiveCamera(position=(0, 0, 0), target=(0, 0, -1))
    image = make_renderer(32, 32).render(scene, camera)
    assert image.min() > 0


def test_scene_files_take_a_side_and_name_the_key_when_it_is_wrong():
    text = """
        [materials.shell]
        preset = "gold"
        side = "both"
        [[node]]
        type = "mesh"
        geometry = { primitive = "sphere" }
        material = "shell"
        [[node]]
        type = "mesh"
        geometry = { primitive = "box" }
        material = { type = "toon", side = "back" }
    """
    scene = loads_scene(textwrap.dedent(text), "side.toml").scene
    sides = [node.material.side for node in scene.traverse() if isinstance(node, lc.Mesh)]
    assert sides == ["both", "back"]
    with pytest.raises(SceneFileError) as info:
        loads_scene(textwrap.dedent(text.replace('"both"', '"inside"')), "side.toml")
    message = str(info.value)
    assert "side.toml" in message and "materials.shell.side" in message and "front" in message
