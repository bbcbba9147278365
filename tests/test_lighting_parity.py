"""GPU lit images against the NumPy reference shading the GPU's own debug targets."""

from __future__ import annotations

import numpy as np
import pytest

import luciole as lc
from conftest import assert_images_close
from luciole.reference.debug_shading import shade_debug_targets


def _mixed_scene():
    scene = lc.Scene(background=(0.8, 0.8, 0.8))
    scene.add(
        lc.Mesh(lc.geometry.box(20.0, 0.2, 20.0), lc.materials.PEARL, translation=(0, -1.2, 0))
    )
    scene.add(lc.Mesh(lc.geometry.sphere(1.0), lc.materials.BRONZE, translation=(-1.5, 0, 0)))
    scene.add(
        lc.Mesh(
            lc.geometry.torus(0.8, 0.3),
            lc.materials.EMERALD,
            translation=(1.5, 0, 0),
            rotation=lc.math.quat_from_axis_angle((1, 0, 0), 60),
        )
    )
    scene.add(
        lc.DirectionalLight(
            direction=(0, -1, -1), diffuse=(0.3, 0.3, 0.1), specular=(0.3, 0.3, 0.1)
        )
    )
    scene.add(lc.PointLight(position=(-8, 5, 5), diffuse=(1, 0, 0), specular=(1, 0, 0), linear=0.5))
    scene.add(lc.PointLight(position=(8, 5, 5), diffuse=(0, 0, 1), specular=(0, 0, 1), linear=0.5))
    scene.add(
        lc.SpotLight(
            position=(0, 5, -8),
            direction=(0, -1, 1),
            ambient=0.05,
            diffuse=0.5,
            specular=0.5,
            inner_angle=20,
            outer_angle=40,
        )
    )
    scene.add(
        lc.SpotLight(
            position=(0, 4, 2),
            direction=(0, -1, 0),
            diffuse=(0.4, 0.8, 0.2),
            quadratic=0.05,
            inner_angle=25,
            outer_angle=25,
        )
    )
    return scene


CAMERA = dict(fov=45.0, position=(0, 4, 8), target=(0, -0.3, 0))


def test_mixed_scene_matches_reference(make_renderer):
    renderer = make_renderer(160, 120)
    scene = _mixed_scene()
    camera = lc.PerspectiveCamera(**CAMERA)
    image = renderer.render(scene, camera)
    expected = shade_debug_targets(renderer.render_debug(scene, camera))
    assert_images_close("mixed_scene", image, expected)
    # The test would catch a wrong shader: the image is not trivially background.
    assert (np.abs(image.astype(int) - 204).sum(axis=2) > 30).mean() > 0.5


def test_reference_detects_a_wrong_equation(make_renderer):
    """The comparison is sensitive: swapping one light's colour is far outside tolerance."""
    renderer = make_renderer(96, 72)
    scene = _mixed_scene()
    camera = lc.PerspectiveCamera(**CAMERA)
    image = renderer.render(scene, camera)
    targets = renderer.render_debug(scene, camera)
    targets.frame.light_objects[1].diffuse = (0, 1, 0)
    wrong = shade_debug_targets(targets)
    with pytest.raises(AssertionError):
        assert_images_close("wrong_equation", image, wrong)


def test_thousand_lights_match_reference(make_renderer):
    rng = np.random.default_rng(7)
    scene = lc.Scene(background=0.0)
    scene.add(lc.Mesh(lc.geometry.plane(12.0, 12.0), lc.PhongMaterial(0.2, 0.9, 0.4, 20.0)))
    scene.add(lc.Mesh(lc.geometry.sphere(1.0), lc.materials.SILVER, translation=(0, 1, 0)))
    for _ in range(1000):
        x, z = rng.uniform(-6, 6, 2)
        scene.add(
            lc.PointLight(
                position=(x, rng.uniform(0.5, 3), z),
                diffuse=rng.uniform(0, 0.02, 3),
                specular=0.01,
                quadratic=0.3,
            )
        )
    camera = lc.PerspectiveCamera(fov=50.0, position=(0, 7, 7), target=(0, 0, 0))
    renderer = make_renderer(96, 72)
    image = renderer.render(scene, camera)
    assert renderer.stats["point_lights"] == 1000
    expected = shade_debug_targets(renderer.render_debug(scene, camera))
    assert_images_close("thousand_lights", image, expected, tolerance=2, fraction=0.995)


def test_lights_follow_parents(make_renderer):
    """A spot light under a rotated, translated parent lights where its world pose says."""
    scene = lc.Scene(background=0.0)
    scene.add(lc.Mesh(lc.geometry.plane(10.0, 10.0), lc.PhongMaterial(0.0, 1.0, 0.0, 1.0)))
    rig = scene.add(
        lc.Node("rig", translation=(2, 0, 0), rotation=lc.math.quat_from_axis_angle((0, 0, 1), 30))
    )
    rig.add(lc.SpotLight(position=(0, 3, 0), direction=(0, -1, 0), inner_angle=15, outer_angle=20))
    camera = lc.OrthographicCamera(
        height=10.0, position=(0, 10, 0), target=(0, 0, 0), up=(0, 0, -1)
    )
    renderer = make_renderer(100, 100)
    image = renderer.render(scene, camera)
    assert_images_close(
        "parented_spot", image, shade_debug_targets(renderer.render_debug(scene, camera))
    )
    # World pose: position (0.5, 2.6, 0), direction (0.5, -0.87, 0): the cone's axis meets the
    # plane at x = 2, i.e. column 69.5 of this top view (10 pixels per unit, +x to the right).
    # Ignoring the parent (the original framework's bug) would centre it on column 49.5.
    lit_columns = np.nonzero(image[..., 0].max(axis=0) > 100)[0]
    assert lit_columns.min() > 55 and lit_columns.min() < 69.5 < lit_columns.max()
