"""Light ranges and clustered shading on the GPU: ranges cut exactly, clusters change nothing."""

from __future__ import annotations

import math

import numpy as np
import pytest

import luciole as lc
from conftest import assert_images_close
from luciole.reference.debug_shading import shade_debug_targets
from luciole.render.clusters import ClusterSettings

FINE = ClusterSettings(tile_size=16, slices=16)  # small test images still get many tiles


def _floor_scene(lights, background=0.1):
    scene = lc.Scene(background=background)
    scene.add(lc.Mesh(lc.geometry.plane(24.0, 24.0), lc.PhongMaterial(0.3, 0.8, 0.5, 16.0)))
    scene.add(lc.Mesh(lc.geometry.sphere(1.0, 32, 16), lc.materials.SILVER, translation=(0, 1, 0)))
    scene.add(
        lc.Mesh(
            lc.geometry.torus(0.8, 0.3, 32, 16),
            lc.ToonMaterial(color=(0.9, 0.5, 0.2), ambient=0.1, specular=0.4),
            translation=(3, 0.5, -2),
        )
    )
    scene.add(lc.Mesh(lc.geometry.box(1, 1, 1), lc.materials.RUBY, translation=(-3, 0.5, 1)))
    scene.add(lc.DirectionalLight(direction=(0.3, -1, -0.2), diffuse=0.15, specular=0.1))
    for light in lights:
        scene.add(light)
    return scene


def _ranged_lights(count, seed=4, spots=True, spread=11.0):
    rng = np.random.default_rng(seed)
    lights = []
    for k in range(count):
        x, z = rng.uniform(-spread, spread, 2)
        colour = rng.uniform(0.2, 0.8, 3)
        position = (x, rng.uniform(0.3, 2.5), z)
        if spots and k % 4 == 0:
            lights.append(
                lc.SpotLight(
                    position=position,
                    direction=(rng.normal(), -1.0, rng.normal()),
                    diffuse=colour,
                    specular=colour,
                    ambient=0.02 if k % 8 else 0.0,
                    quadratic=2.0,
                    inner_angle=20,
                    outer_angle=40,
                    range=float(rng.uniform(2.0, 5.0)),
                )
            )
        else:  # one light's automatic range (about 2.5 to 4.5 scene units), given explicitly:
            # among many automatic ranges each one grows (their cuts share half a step)
            light = lc.PointLight(position=position, diffuse=colour, specular=colour, quadratic=8.0)
            light.range = lc.scene.lights.automatic_range(light)
            lights.append(light)
    return lights


PERSPECTIVE = dict(fov=50.0, position=(0, 8, 14), target=(0, 0, 0))


def _render(make_renderer, scene, camera, clustering=True, size=(160, 96), **kw):
    renderer = make_renderer(*size, clustering=clustering, **kw)
    renderer.lights.cluster_settings = FINE
    assert renderer.lights.clustering is clustering
    image = renderer.render(scene, camera)
    return renderer, image


@pytest.mark.parametrize("kind", ["point", "spot"])
def test_a_light_whose_range_ends_before_a_surface_leaves_it_unchanged(make_renderer, kind):
    camera = lc.PerspectiveCamera(**PERSPECTIVE)
    scene = _floor_scene([])
    _, without = _render(make_renderer, scene, camera)
    # 3 units above the floor, reaching 2.9: bright, but nothing it lights is in range
    # except the top of the sphere (radius 1 at y = 1), 1 unit below it.
    if kind == "point":
        light = lc.PointLight(position=(6, 3, 4), ambient=0.5, diffuse=3.0, range=2.9)
    else:
        light = lc.SpotLight(
            position=(6, 3, 4), ambient=0.5, diffuse=3.0, outer_angle=80, range=2.9
        )
    scene.add(light)
    for clustering in (True, False):
        renderer, image = _render(make_renderer, scene, camera, clustering)
        np.testing.assert_array_equal(image, without)
    assert renderer.lights.stats["clustered_lights"] + renderer.lights.stats["culled_lights"] >= 0
    light.range = 3.5  # now it reaches the floor below it
    _, lit = _render(make_renderer, scene, camera)
    assert np.abs(lit.astype(int) - without).max() > 50


def test_range_cuts_where_it_ends_like_the_reference(make_renderer):
    """A top view of a bright point light with a hard range: lit inside, unlit outside."""
    scene = lc.Scene(background=0.0)
    scene.add(lc.Mesh(lc.geometry.plane(10.0, 10.0), lc.PhongMaterial(0.5, 1.0, 0.0, 1.0)))
    scene.add(lc.PointLight(position=(0, 1, 0), ambient=0.4, diffuse=1.0, range=3.0))
    camera = lc.OrthographicCamera(
        height=10.0, position=(0, 10, 0), target=(0, 0, 0), up=(0, 0, -1)
    )
    renderer = make_renderer(100, 100)
    # One light covering a third of the view: use the lists even if barely shorter.
    renderer.lights.cluster_settings = ClusterSettings(10, 4, max_list_fraction=1.0)
    image = renderer.render(scene, camera)
    assert renderer.lights.stats["clustered"]
    expected = shade_debug_targets(renderer.render_debug(scene, camera))
    assert_images_close("range_top_view", image, expected)
    centres = -5.0 + (np.arange(100) + 0.5) / 10.0
    x, z = np.meshgrid(centres, centres)
    reach = np.sqrt(x * x + z * z + 1.0)
    assert image[reach < 2.95].min() > 40 and image[reach > 3.05].max() == 0


@pytest.mark.parametrize(
    "camera",
    [
        lc.PerspectiveCamera(**PERSPECTIVE),
        lc.PerspectiveCamera(fov=70.0, position=(1, 1.2, 3), target=(-2, 0.5, -6)),  # inside
        lc.OrthographicCamera(height=18.0, position=(2, 12, 10), target=(0, 0, 0)),
    ],
    ids=["perspective", "among-the-lights", "orthographic"],
)
def test_clustered_image_equals_the_unclustered_one(make_renderer, camera):
    scene = _floor_scene(_ranged_lights(160))
    renderer, clustered = _render(make_renderer, scene, camera, clustering=True)
    stats = renderer.lights.stats
    assert stats["clustered"] and stats["cluster_indices"] > 0
    assert stats["cluster_lights_mean"] < 0.5 * stats["clustered_lights"]
    _, everything = _render(make_renderer, scene, camera, clustering=False)
    # The same terms in the same order per kind: equal but for rare rounding of one step.
    difference = np.abs(clustered.astype(int) - everything)
    assert difference.max() <= 1 and (difference > 0).mean() < 1e-3


def test_clustered_image_equals_the_unclustered_one_with_multisampling(make_renderer):
    scene = _floor_scene(_ranged_lights(80, seed=9))
    camera = lc.PerspectiveCamera(**PERSPECTIVE)
    renderer, clustered = _render(make_renderer, scene, camera, samples=4)
    assert renderer.lights.stats["clustered"]
    _, everything = _render(make_renderer, scene, camera, clustering=False, samples=4)
    assert np.abs(clustered.astype(int) - everything).max() <= 1


@pytest.mark.parametrize("count", [300, 800], ids=["fewer-than-the-block-holds", "more"])
def test_many_ranged_lights_match_the_reference_with_clusters(make_renderer, count):
    scene = _floor_scene(_ranged_lights(count, seed=count, spread=12.0))
    scene.remove(next(n for n in scene.children if isinstance(n.material, lc.ToonMaterial)))
    camera = lc.PerspectiveCamera(**PERSPECTIVE)
    renderer, image = _render(make_renderer, scene, camera, size=(112, 64))
    assert renderer.lights.stats["clustered"]
    assert renderer.lights.in_texture  # the listed lights' copies live in the data texture
    expected = shade_debug_targets(renderer.render_debug(scene, camera))
    assert_images_close(f"ranged_{count}", image, expected)


def test_clustering_is_decided_per_frame_without_compiling(make_renderer):
    """Lights that reach everything loop over all; small ranges use the lists; same programs."""
    camera = lc.PerspectiveCamera(**PERSPECTIVE)
    wide = [  # range 49: each reaches all that is seen, not the whole view volume
        lc.PointLight(position=(x, 2, 0), diffuse=0.05, specular=0.05, linear=0.5, range=49.0)
        for x in range(-4, 5)
    ]
    scene = _floor_scene(wide)
    renderer = make_renderer(160, 96)
    renderer.lights.cluster_settings = FINE
    renderer.render(scene, camera)
    stats = renderer.lights.stats
    assert not stats["clustered"] and stats["cluster_estimate"] is not None
    programs = dict(renderer.programs._programs)
    for light in wide:
        light.range = 1.5
    renderer.render(scene, camera)
    assert renderer.lights.stats["clustered"]
    for light in wide:
        light.range = math.inf
    renderer.render(scene, camera)
    assert not renderer.lights.stats["clustered"]
    assert renderer.lights.stats["global_lights"] == len(wide)
    assert renderer.programs._programs == programs


def test_stats_keys(make_renderer):
    camera = lc.PerspectiveCamera(**PERSPECTIVE)
    scene = _floor_scene(_ranged_lights(30) + [lc.PointLight(position=(0, 1, 60), range=1.0)])
    renderer, _ = _render(make_renderer, scene, camera)
    stats = renderer.lights.stats
    assert set(stats) == {
        "clustered",
        "cluster_grid",
        "global_lights",
        "clustered_lights",
        "culled_lights",
        "cluster_lights_max",
        "cluster_lights_mean",
        "cluster_indices",
        "cluster_estimate",
        "cluster_ms",
    }
    assert stats["clustered"] and stats["cluster_grid"][:2] == (10, 6)
    assert stats["culled_lights"] >= 1
    assert stats["global_lights"] + stats["clustered_lights"] + stats["culled_lights"] == 31


def test_renderer_stats_carry_the_light_stats(make_renderer):
    camera = lc.PerspectiveCamera(**PERSPECTIVE)
    renderer, _ = _render(make_renderer, _floor_scene(_ranged_lights(30)), camera)
    assert renderer.stats.items() >= renderer.lights.stats.items()
    assert renderer.stats["clustered"] is True
    renderer.clustering = False
    renderer.render(_floor_scene(_ranged_lights(30)), camera)
    assert renderer.stats["clustered"] is False
