"""Few heavy instances drawn one a draw, their records in uniforms (``Renderer.draw_apart``,
``render.batching.drawn_apart``): what a CPU driver does by default. The images, the shadow
maps, the screen-space shadow mask (which numbers instances) and every data output must be
exactly those of the instanced draws, and the draws must really be apart."""

from __future__ import annotations

import numpy as np
import pytest

import luciole as lc
from luciole.render import batching
from luciole.render.batching import APART_MAX_INSTANCES, APART_MIN_TRIANGLES, heavy_and_few


def test_heavy_and_few_is_a_triangle_floor_and_an_instance_cap():
    heavy = lc.geometry.sphere(1.0, 32, 18)  # 1,088 triangles
    light = lc.geometry.sphere(1.0, 12, 6)
    assert heavy.triangle_count >= APART_MIN_TRIANGLES > light.triangle_count
    assert heavy_and_few(heavy, 1) and heavy_and_few(heavy, APART_MAX_INSTANCES)
    assert not heavy_and_few(heavy, APART_MAX_INSTANCES + 1)
    assert not heavy_and_few(light, 1)


def _heavy_scene(shadows: bool = True):
    """Heavy spheres of three materials in a row going away from the camera (one batch
    drawn from material rows, the nearest in the first material, the farthest in the
    last), a heavy torus of the first material drawn after them (the material uniform must
    be set again), a light floor (instanced as always), shadow-casting lights of every
    kind."""
    scene = lc.Scene(background=(0.15, 0.2, 0.25))
    sphere = lc.geometry.sphere(0.5, 48, 24)
    torus = lc.geometry.torus(0.6, 0.2, 64, 24)
    materials = [lc.PhongMaterial(diffuse=c, specular=0.5, shininess=30)
                 for c in ((0.9, 0.3, 0.2), (0.2, 0.8, 0.3), (0.3, 0.4, 0.9))]  # fmt: skip
    for i in range(6):
        x = (1.2 if i % 2 else -1.2) * (1 + i / 3)
        scene.add(lc.Mesh(sphere, materials[i % 3], translation=(x, 0.5, 3.0 - 1.2 * i)))
    scene.add(lc.Mesh(torus, materials[0], translation=(0, 0.8, -6.0)))
    scene.add(lc.Mesh(lc.geometry.plane(14, 14), lc.materials.PEARL))
    lights = [
        lc.DirectionalLight(direction=(-0.3, -1, -0.4), diffuse=0.6, specular=0.4),
        lc.PointLight(position=(2, 3, 3), diffuse=(0.8, 0.6, 0.3), linear=0.2),
        lc.SpotLight(position=(-2, 4, 3), direction=(0.4, -1, -0.6), diffuse=0.7),
    ]
    for light in lights:
        light.cast_shadow = shadows
        scene.add(light)
    camera = lc.PerspectiveCamera(fov=50, position=(0.5, 3, 7), target=(0, 0.5, 0))
    return scene, camera


@pytest.mark.parametrize("samples", [0, 4])
def test_drawing_apart_changes_no_pixel(make_renderer, samples):
    scene, camera = _heavy_scene()
    renderer = make_renderer(160, 120, samples=samples)
    renderer.draw_apart = True
    apart = renderer.render(scene, camera)
    apart_calls = renderer.stats["draw_calls"]
    batches = renderer.last_frame.batches
    drawn_apart = [b for b in batches if batching.drawn_apart(b)]
    # the spheres (several materials: rows) and the torus, in that order, and the floor
    assert [b.count for b in drawn_apart] == [6, 1] and drawn_apart[0].material_rows
    assert batches.index(drawn_apart[0]) < batches.index(drawn_apart[1])
    # a renderer of its own: the first one would keep the maps it drew apart (cached)
    renderer = make_renderer(160, 120, samples=samples)
    renderer.draw_apart = False
    instanced = renderer.render(scene, camera)
    assert apart_calls == renderer.stats["draw_calls"] + 5
    assert renderer.stats["shadow_maps"] > 0 and renderer.stats["shadow_redraws"] > 0
    np.testing.assert_array_equal(apart, instanced)
    assert len(np.unique(apart.reshape(-1, 3), axis=0)) > 50  # a real picture


def test_the_rows_of_a_batch_drawn_apart_are_its_materials(make_renderer):
    """Each sphere in its own material's colour, and the torus after them in the first
    material, not in the last sphere's (which its draws leave in the uniform)."""
    scene, camera = _heavy_scene(shadows=False)
    renderer = make_renderer(160, 120)
    renderer.draw_apart = True
    apart = renderer.render(scene, camera)
    for node in scene.traverse():
        if isinstance(node, lc.Mesh):
            node.material = node.material.copy()  # every mesh a batch of its own
    renderer.draw_apart = False
    np.testing.assert_array_equal(apart, renderer.render(scene, camera))


def test_data_outputs_and_screen_outlines_are_the_same_apart(make_renderer):
    scene, camera = _heavy_scene()
    for node in scene.traverse():
        if isinstance(node, lc.Mesh) and node.geometry.triangle_count > 100:
            node.outline = lc.Outline(width=2, method="screen")
    results = {}
    for apart in (True, False):
        renderer = make_renderer(128, 96)
        renderer.draw_apart = apart
        results[apart] = renderer.render(scene, camera, outputs=("color", "depth", "normal",
                                                                 "id", "instance"))  # fmt: skip
    for key, array in results[True].items():
        np.testing.assert_array_equal(np.asarray(array), np.asarray(results[False][key]), key)
    assert len(np.unique(np.asarray(results[True]["id"]))) >= 8


def test_the_instances_drawn_apart_keep_their_numbers(make_renderer):
    """The vertex stage's instance number (v_instance: the shadow mask numbers triangles
    with it) is the instance's place in its batch, as when instanced: read back from the
    screen outlines' surface buffer, which stores it + 1 in w."""
    scene, camera = _heavy_scene(shadows=False)
    for node in scene.traverse():
        if isinstance(node, lc.Mesh):
            node.outline = lc.Outline(width=1, method="screen")
    numbers = {}
    for apart in (True, False):
        renderer = make_renderer(160, 120)
        renderer.draw_apart = apart
        renderer.render(scene, camera)
        texture = renderer.effect_chain.screen.targets.depth_id
        texels = np.frombuffer(texture.read(), np.float32).reshape(-1, 4)
        numbers[apart] = texels[:, 3]
    np.testing.assert_array_equal(numbers[True], numbers[False])
    assert set(np.unique(numbers[True])) >= {1.0, 2.0, 3.0, 4.0, 5.0, 6.0}


def test_a_gpu_keeps_the_instanced_draws(make_renderer):
    renderer = make_renderer(16, 16)
    expected = any(name in renderer.info()["renderer"] for name in ("llvmpipe", "softpipe"))
    assert renderer.draw_apart is expected
