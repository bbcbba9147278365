"""Shadow maps on the GL path: analytic shadow shapes, bit identity when off, caching, stats.

A top-down orthographic camera over a 10 x 10 plane maps pixel (row, col) to the world point
x = -5 + (col + 0.5) / 10, z = -5 + (row + 0.5) / 10 (100 x 100 pixels), so the shadow of a
sphere is where the segment from the plane point to the light meets the sphere.
Each test renders three images: shadows on, the same light with ``cast_shadow=False``
(the lit reference) and the light without diffuse and specular (what a shadow must leave:
the ambient term only).
"""

from __future__ import annotations

import numpy as np
import pytest

import luciole as lc

N = 100
CENTRES = -5.0 + (np.arange(N) + 0.5) / 10.0
X, Z = np.meshgrid(CENTRES, CENTRES)
RADIUS = 0.8  # the sphere's
HEIGHT = 1.2  # its centre above the plane
LAMP = 2.5  # height of the spot and point lights
SLANT = (1.0, -1.0, 0.0)  # the directional light's direction, 45 degrees from vertical
BAND = 0.15  # left out on each side of the shadow's edge: ray-to-centre clearance, world units
SHADOW = lc.Shadow(map_size=512)


def _scene(light, *, sphere_casts=True, plane_receives=True):
    scene = lc.Scene(background=0.0)
    plane = scene.add(lc.Mesh(lc.geometry.plane(10.0, 10.0), lc.materials.PEARL))
    plane.receive_shadow = plane_receives
    ball = scene.add(
        lc.Mesh(lc.geometry.sphere(radius=RADIUS), lc.materials.PEARL, translation=(0, HEIGHT, 0))
    )
    ball.cast_shadow = sphere_casts
    scene.add(light)
    return scene


def _top():
    return lc.OrthographicCamera(height=10.0, position=(0, 10, 0), target=(0, 0, 0), up=(0, 0, -1))


def _light(kind, **kw):
    common = dict(ambient=0.2, diffuse=0.8, specular=0.0, shadow=SHADOW, **kw)
    if kind == "spot":
        return lc.SpotLight(position=(0, LAMP, 0), direction=(0, -1, 0), inner_angle=48,
                            outer_angle=50, **common)  # fmt: skip
    if kind == "point":
        return lc.PointLight(position=(0, LAMP, 0), **common)
    return lc.DirectionalLight(direction=SLANT, **common)


def _clearance(kind) -> np.ndarray:
    """Per pixel: how far the ray from the plane point to the light passes from the sphere's
    centre, minus the radius (negative: in shadow)."""
    points = np.stack([X, np.zeros_like(X), Z], axis=-1)
    if kind == "directional":
        towards = -np.array(SLANT) / np.linalg.norm(SLANT)
        towards = np.broadcast_to(towards, points.shape)
    else:
        towards = np.array([0.0, LAMP, 0.0]) - points
        towards = towards / np.linalg.norm(towards, axis=-1, keepdims=True)
    to_centre = np.array([0.0, HEIGHT, 0.0]) - points
    along = np.sum(to_centre * towards, axis=-1, keepdims=True)
    return np.linalg.norm(to_centre - along * towards, axis=-1) - RADIUS


def _render(make_renderer, scene, **kw):
    return make_renderer(N, N, **kw).render(scene, _top()).astype(np.int16)


@pytest.mark.parametrize("kind", ["spot", "point", "directional"])
def test_sphere_shadow_is_the_analytic_disk(make_renderer, kind):
    shadowed = _render(make_renderer, _scene(_light(kind, cast_shadow=True)))
    lit = _render(make_renderer, _scene(_light(kind)))
    dark_light = _light(kind)
    dark_light.diffuse = 0.0
    ambient_only = _render(make_renderer, _scene(dark_light))
    clearance = _clearance(kind)
    outside = clearance > BAND
    visible = np.hypot(X, Z) > RADIUS + 0.15  # the sphere hides the rest from the camera
    inside = (clearance < -BAND) & visible
    assert inside.sum() > 100
    lit_diff = np.abs(shadowed - lit)[outside]
    assert lit_diff.max() <= 1, f"acne or light loss in lit area: {lit_diff.max()}"
    dark_diff = np.abs(shadowed - ambient_only)[inside]
    assert dark_diff.max() <= 1, f"light leaking into the shadow: {dark_diff.max()}"
    assert (lit - ambient_only)[inside].min() > 40  # the shadow removes a real amount


@pytest.mark.parametrize("kind", ["spot", "point", "directional"])
def test_shadows_off_is_bit_identical(make_renderer, kind):
    renderer = make_renderer(N, N)
    scene = _scene(_light(kind))
    before = renderer.render(scene, _top())
    light = scene.lights()[0]
    light.cast_shadow = True
    assert renderer.render(scene, _top()).tolist() != before.tolist()
    assert renderer.stats["shadow_maps"] > 0
    light.cast_shadow = False
    after = renderer.render(scene, _top())
    assert renderer.stats["shadow_maps"] == 0
    assert np.array_equal(before, after)
    fresh = make_renderer(N, N).render(scene, _top())
    assert np.array_equal(before, fresh)


def test_receive_and_cast_shadow_opt_outs(make_renderer):
    lit = _render(make_renderer, _scene(_light("spot")))
    shadowed = _light("spot", cast_shadow=True)
    no_receive = _render(make_renderer, _scene(shadowed, plane_receives=False))
    shadowed = _light("spot", cast_shadow=True)
    no_cast = _render(make_renderer, _scene(shadowed, sphere_casts=False))
    distance = np.hypot(X, Z)
    ring = distance > RADIUS + BAND
    assert np.abs(no_receive - lit)[ring].max() <= 1
    assert np.abs(no_cast - lit)[ring].max() <= 1


def test_static_scene_is_drawn_once_and_a_moving_caster_redraws(make_renderer):
    renderer = make_renderer(N, N)
    scene = _scene(_light("spot", cast_shadow=True))
    camera = _top()
    renderer.render(scene, camera)
    assert renderer.stats["shadow_redraws"] == 1
    renderer.render(scene, camera)
    assert renderer.stats["shadow_redraws"] == 0
    camera.position = (1, 10, 0)  # a spot map does not depend on the camera
    renderer.render(scene, camera)
    assert renderer.stats["shadow_redraws"] == 0
    ball = next(n for n in scene.children if isinstance(n, lc.Mesh) and n.translation[1] > 0)
    ball.translation = (0.5, HEIGHT, 0)
    renderer.render(scene, camera)
    assert renderer.stats["shadow_redraws"] == 1
    assert renderer.stats["shadow_redraws_total"] == 2
    light = next(n for n in scene.children if isinstance(n, lc.Light))
    light.translation = (0.2, 5, 0)
    renderer.render(scene, camera)
    assert renderer.stats["shadow_redraws"] == 1


def test_stats_report_maps_and_memory(make_renderer):
    renderer = make_renderer(N, N)
    scene = _scene(_light("point", cast_shadow=True))
    renderer.render(scene, _top())
    stats = renderer.stats
    assert stats["shadow_maps"] == 6  # the cube's faces, 256 texels each
    width, height = stats["shadow_atlas"]
    assert width * height >= 6 * 256 * 256
    assert stats["shadow_memory_bytes"] == width * height * 4


def test_shadow_settings_are_validated():
    with pytest.raises(lc.ValidationError, match=r"Shadow.map_size: expected a power of two"):
        lc.Shadow(map_size=1000)
    with pytest.raises(lc.ValidationError, match=r"Shadow.filter: expected one of"):
        lc.Shadow(filter="vsm")
    with pytest.raises(lc.ValidationError, match=r"Shadow.samples: expected an integer from 1"):
        lc.Shadow(samples=0)
    with pytest.raises(lc.ValidationError, match=r"Shadow.bias: expected a value >= 0"):
        lc.Shadow(bias=-1)
    with pytest.raises(lc.ValidationError, match=r"SpotLight.shadow: expected a luciole Shadow"):
        lc.SpotLight(shadow=3)
    with pytest.raises(lc.ValidationError, match=r"PointLight.cast_shadow: expected True or"):
        lc.PointLight(cast_shadow=1)
    with pytest.raises(lc.ValidationError, match=r"Mesh.receive_shadow: expected True or"):
        lc.Mesh(lc.geometry.box()).receive_shadow = "yes"


def _lamp_grid(count, **kw):
    scene = lc.Scene(background=0.0)
    scene.add(lc.Mesh(lc.geometry.plane(40.0, 40.0), lc.materials.PEARL))
    for i in range(9):
        scene.add(lc.Mesh(lc.geometry.box(0.6, 1.2, 0.6), lc.materials.GOLD,
                          translation=((i % 3 - 1) * 6.0, 0.6, (i // 3 - 1) * 6.0)))  # fmt: skip
    for k in range(count):
        x, z = (k % 4 - 1.5) * 5.0, (k // 4 - 1.5) * 5.0
        scene.add(lc.SpotLight(position=(x, 4.0, z), outer_angle=45, ambient=0.02,
                               shadow=lc.Shadow(map_size=256), **kw))  # fmt: skip
    return scene


def test_sixteen_shadowed_lights_share_one_program(make_renderer):
    renderer = make_renderer(64, 64)
    camera = lc.PerspectiveCamera(position=(0, 30, 20), target=(0, 0, 0))
    renderer.render(_lamp_grid(2, cast_shadow=True), camera)
    programs = len(renderer.programs._programs)
    image = renderer.render(_lamp_grid(16, cast_shadow=True), camera)
    # One program for the new set of light counts (compiled in up to 16 lights), none per
    # shadowed light.
    assert len(renderer.programs._programs) == programs + 1
    assert renderer.stats["shadow_maps"] == 16
    unshadowed = renderer.render(_lamp_grid(16), camera)
    assert (unshadowed.astype(int) - image).max() > 40  # the boxes' shadows are there


def test_clustered_and_looped_lights_shadow_alike(make_renderer):
    scene = _lamp_grid(16, cast_shadow=True, range=5.0)
    camera = lc.PerspectiveCamera(position=(0, 26, 22), target=(0, 0, 0))
    clustered = make_renderer(160, 120)
    image = clustered.render(scene, camera)
    assert clustered.stats["clustered"], "the frame should use cluster lists"
    looped = make_renderer(160, 120, clustering=False)
    np.testing.assert_array_equal(image, looped.render(scene, camera))
