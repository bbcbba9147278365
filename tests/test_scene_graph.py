"""Scene graph: hierarchy, transforms (inherited and geometry-only), cameras; no GL."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import luciole as lc
from luciole.errors import ValidationError
from luciole.math import compose_trs, decompose_trs, quat_from_axis_angle, quat_to_matrix

finite = st.floats(-10, 10, allow_nan=False)
scales = st.floats(0.1, 5.0)


def test_public_api_example_from_the_issue():
    scene = lc.Scene(background=(0.8, 0.8, 0.8))
    mat = lc.PhongMaterial(
        ambient=(0.2, 0.1, 0.1), diffuse=(0.8, 0.7, 0.6), specular=(0.5, 0.5, 0.5), shininess=32.0
    )
    scene.add(lc.Mesh(lc.geometry.plane(width=20.0, depth=20.0), mat))
    scene.add(
        lc.DirectionalLight(
            direction=(0, -1, -1),
            ambient=(0, 0, 0),
            diffuse=(0.3, 0.3, 0.1),
            specular=(0.3, 0.3, 0.1),
        )
    )
    scene.add(
        lc.PointLight(
            position=(-8, 5, 5),
            ambient=(0, 0, 0),
            diffuse=(1, 0, 0),
            specular=(1, 0, 0),
            constant=1.0,
            linear=0.5,
            quadratic=0.0,
        )
    )
    scene.add(
        lc.SpotLight(
            position=(0, 5, -8),
            direction=(0, -1, 1),
            ambient=(0, 0, 0),
            diffuse=(0.5, 0.5, 0.5),
            specular=(0.5, 0.5, 0.5),
            constant=1.0,
            linear=0.0,
            quadratic=0.0,
            inner_angle=20.0,
            outer_angle=40.0,
        )
    )
    head = lc.Mesh(lc.geometry.sphere(1.0), lc.materials.BRONZE, name="head")
    head.translation = (-2.0, 0.0, 0.0)
    head.rotation = (0.0, 0.0, 0.0, 1.0)
    head.scale = (1.0, 1.0, 1.0)
    lamp = head.add(lc.PointLight(position=(0, 2, 0), diffuse=(1, 1, 1)))
    scene.add(head)
    np.testing.assert_allclose(lamp.world_position, (-2, 2, 0))
    np.testing.assert_allclose(head.matrix, lc.translation(-2, 0, 0))
    assert scene.find("head") is head
    assert len(scene.lights()) == 4 and len(scene.meshes()) == 2


def test_children_inherit_transform_but_not_geometry_transform():
    parent = lc.Node(translation=(1, 0, 0), rotation=quat_from_axis_angle((0, 1, 0), 90))
    parent.geometry_scale = 3.0
    parent.geometry_translation = (0, 5, 0)
    child = parent.add(lc.Node(translation=(0, 0, -1)))
    # 90 deg about +Y turns -Z into -X: the child sits at x = 1 - 1 = 0.
    np.testing.assert_allclose(child.world_position, (0, 0, 0), atol=1e-12)
    np.testing.assert_allclose(
        parent.geometry_world_matrix @ [0, 0, 0, 1], [1, 5, 0, 1], atol=1e-12
    )
    np.testing.assert_allclose(child.geometry_world_matrix, child.world_matrix)


def test_world_matrix_is_never_stale():
    root = lc.Node()
    mid = root.add(lc.Node(translation=(0, 1, 0)))
    leaf = mid.add(lc.Node(translation=(0, 1, 0)))
    assert leaf.world_position[1] == 2
    root.translation = (0, 10, 0)
    assert leaf.world_position[1] == 12
    other = lc.Node(translation=(5, 0, 0))
    other.add(mid)  # re-parenting moves the whole subtree
    np.testing.assert_allclose(leaf.world_position, (5, 2, 0))
    assert mid not in root.children


def test_cycles_and_bad_children_are_errors():
    a = lc.Node("a")
    b = a.add(lc.Node("b"))
    with pytest.raises(ValidationError, match="cycle"):
        b.add(a)
    with pytest.raises(ValidationError, match="Node"):
        a.add("not a node")
    with pytest.raises(ValidationError, match="not a child"):
        b.remove(a)


def test_matrix_setter_decomposes():
    node = lc.Node()
    m = lc.translation(1, 2, 3) @ lc.rotation(30, (1, 1, 0)) @ lc.scaling((2, 3, 4))
    node.matrix = m
    np.testing.assert_allclose(node.matrix, m, atol=1e-12)
    np.testing.assert_allclose(node.scale, (2, 3, 4))
    with pytest.raises(ValidationError, match="shear"):
        shear = np.eye(4)
        shear[0, 1] = 0.5
        node.matrix = shear


@given(
    finite,
    finite,
    finite,
    st.floats(-180, 180),
    st.tuples(finite, finite, finite),
    scales,
    scales,
    scales,
)
def test_trs_round_trip(x, y, z, angle, axis, sx, sy, sz):
    if np.linalg.norm(axis) < 1e-3:
        axis = (0.0, 1.0, 0.0)
    q = quat_from_axis_angle(axis, angle)
    m = compose_trs((x, y, z), q, (sx, sy, sz))
    t, r, s = decompose_trs(m)
    np.testing.assert_allclose(compose_trs(t, r, s), m, atol=1e-9)
    np.testing.assert_allclose(quat_to_matrix(r), quat_to_matrix(q), atol=1e-9)


def test_camera_look_at_and_projection():
    cam = lc.PerspectiveCamera(fov=90.0, position=(0, 0, 5), target=(0, 0, 0), near=1.0, far=10.0)
    p = cam.projection_matrix(2.0) @ cam.view_matrix @ [1.0, 1.0, 0.0, 1.0]
    ndc = p[:3] / p[3]
    # At distance 5 with fov 90 the half-height is 5: y = 1 -> 0.2; x is halved by aspect 2.
    np.testing.assert_allclose(ndc[:2], (0.1, 0.2))
    parent = lc.Node(translation=(0, 10, 0))
    parent.add(cam)
    np.testing.assert_allclose(cam.world_position, (0, 10, 5))
    ortho = lc.OrthographicCamera(height=4.0, position=(0, 0, 5), target=(0, 0, 0))
    q = ortho.projection_matrix(1.0) @ ortho.view_matrix @ [2.0, -2.0, 0.0, 1.0]
    np.testing.assert_allclose(q[:2], (1.0, -1.0))


def test_camera_validation():
    with pytest.raises(ValidationError, match="fov"):
        lc.PerspectiveCamera(fov=0.0)
    with pytest.raises(ValidationError, match="far"):
        lc.PerspectiveCamera(near=5.0, far=1.0)
    with pytest.raises(ValidationError, match="non-zero direction"):
        lc.PerspectiveCamera(position=(1, 1, 1), target=(1, 1, 1))
