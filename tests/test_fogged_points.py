"""Translucent and additive points in fog: fogged by their own depth (luciole.reference.fog),
not by the surface behind them (they write no depth)."""

import numpy as np
import pytest

import luciole as lc
from luciole.reference.fog import fog_factor

W, H = 32, 24
FOG = (0.6, 0.7, 0.8)


def camera():
    # one world unit per pixel, looking down -z from z = 10: view depth = 10 - z
    return lc.OrthographicCamera(height=H, position=(0, 0, 10), target=(0, 0, 0), far=100)


def wall(z=-40.0):
    material = lc.PhongMaterial(ambient=(0.9, 0.3, 0.1), diffuse=0, specular=0)
    return lc.Mesh(lc.geometry.box(60, 60, 0.1), material, translation=(0, 0, z))


def render(make_renderer, fog, *nodes, samples=0):
    scene = lc.Scene(background=(0.05, 0.05, 0.05))
    scene.add(lc.DirectionalLight(direction=(0, 0, -1), ambient=1.0, diffuse=0.0, specular=0))
    scene.add(*nodes)
    scene.fog = fog
    return make_renderer(W, H, samples=samples).render(scene, camera()) / 255.0


def test_an_additive_point_against_the_unfogged_sky_is_fogged_by_its_depth(make_renderer):
    fog = lc.Fog("exp", color=FOG, density=0.05)
    spark = lc.Points([(0.5, 0.5, -10.0)], colors=(0.8, 0.6, 0.2), sizes=6,
                      blending="additive")  # fmt: skip
    image = render(make_renderer, fog, spark)
    kept = float(fog_factor(20.0, "exp", 0, 0, 0.05))
    expected = 0.05 + np.array([0.8, 0.6, 0.2]) * kept
    np.testing.assert_allclose(image[11, 16], expected, atol=1.01 / 255)
    assert kept < 0.5  # unfogged, it would add twice as much


def test_a_translucent_point_over_a_fogged_wall(make_renderer):
    fog = lc.Fog("linear", color=FOG, near=0.0, far=60.0)
    behind = render(make_renderer, fog, wall())[11, 16]  # the wall at depth 50, fogged
    point = lc.Points([(0.5, 0.5, 4.0)], colors=(0.1, 0.9, 0.2, 0.5), sizes=6)
    image = render(make_renderer, fog, wall(), point)
    kept = float(fog_factor(6.0, "linear", 0.0, 60.0, 0))
    fogged = kept * np.array([0.1, 0.9, 0.2]) + (1 - kept) * np.array(FOG)
    expected = 0.5 * fogged + 0.5 * behind
    np.testing.assert_allclose(image[11, 16], expected, atol=1.51 / 255)
    # the pixels around the point are the wall's, as without it
    np.testing.assert_array_equal(image[2, 2], behind)


@pytest.mark.parametrize("blending", ["normal", "additive"])
def test_multisampled_frames_fog_points_the_same(make_renderer, blending):
    fog = lc.Fog("exp2", color=FOG, density=0.03)
    points = lc.Points([(-6.5, 0.5, -5.0), (6.5, 0.5, 2.0)], colors=(0.9, 0.4, 0.1, 0.7),
                       sizes=5, blending=blending)  # fmt: skip
    plain = render(make_renderer, fog, wall(), points)
    multisampled = render(make_renderer, fog, wall(), points, samples=4)
    inside = [(11, 9), (11, 22), (2, 2)]  # point interiors and the wall: no edge
    for row, column in inside:
        np.testing.assert_allclose(multisampled[row, column], plain[row, column],
                                   atol=1.01 / 255)  # fmt: skip
