"""World matrices that float32 (the GPU's) cannot hold are refused, naming the node."""

from __future__ import annotations

import numpy as np
import pytest

import luciole as lc
from luciole.errors import ValidationError
from luciole.scene.world_limits import FLOAT32_MAX, check_world_matrices


def _scene(inner_scale: float):
    scene = lc.Scene()
    top = scene.add(lc.Node(name="top", scale=1e20))
    middle = top.add(lc.Node(name="middle", scale=inner_scale))
    middle.add(lc.Mesh(lc.geometry.box(), lc.PhongMaterial(), name="crate"))
    return scene, lc.PerspectiveCamera(position=(0, 0, 5))


def test_scales_multiplying_past_float32_are_refused_naming_the_node():
    scene, camera = _scene(1e20)  # 1e20 under 1e20: 1e40 > 3.4e38
    with pytest.raises(ValidationError) as caught:
        lc.render(scene, camera, 16, 16)
    message = str(caught.value)
    assert "Mesh 'crate': its world matrix reaches 1e+40" in message
    assert "crate 1 x middle 1e+20 x top 1e+20" in message and "float32" in message


def test_large_scales_that_fit_render():
    scene, camera = _scene(1e10)  # 1e30: large, but float32 holds it
    image = lc.render(scene, camera, 16, 16)
    assert image.shape == (16, 16, 3)


def test_a_light_past_float32_is_refused_naming_it():
    scene = lc.Scene()
    top = scene.add(lc.Node(name="top", scale=1e20))
    top.add(lc.Node(name="arm", scale=1e20)).add(lc.PointLight(position=(1, 0, 0), name="lamp"))
    with pytest.raises(ValidationError, match="PointLight 'lamp': its world matrix reaches"):
        lc.render(scene, lc.PerspectiveCamera(position=(0, 0, 5)), 16, 16)


def test_the_check_itself():
    nodes = [lc.Node(name="a"), lc.Node(name="b")]
    fine = np.stack([np.eye(4), np.eye(4) * FLOAT32_MAX])
    check_world_matrices(nodes, fine)
    for bad in (np.inf, np.nan, FLOAT32_MAX * 2):
        matrices = fine.copy()
        matrices[1, 0, 3] = bad
        with pytest.raises(ValidationError, match="Node 'b'"):
            check_world_matrices(nodes, matrices)
