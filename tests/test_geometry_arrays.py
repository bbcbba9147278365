"""Geometry arrays: read-only in place, validated and uploaded again when assigned."""

from __future__ import annotations

import numpy as np
import pytest

import luciole as lc
from luciole.errors import ValidationError


def scene_of(geometry):
    scene = lc.Scene(background=0.0)
    scene.add(lc.Mesh(geometry, lc.materials.PEARL))
    scene.add(lc.DirectionalLight(direction=(-1, -1, -1)))
    return scene, lc.PerspectiveCamera(position=(0, 0, 6))


def test_assigned_positions_are_uploaded_again(make_renderer):
    renderer = make_renderer(48, 36)
    geometry = lc.geometry.box()
    scene, camera = scene_of(geometry)
    before = renderer.render(scene, camera)
    version = geometry.version
    geometry.positions = geometry.positions * 2.0 + (0.5, 0, 0)
    assert geometry.version == version + 1
    moved = lc.geometry.Geometry(np.asarray(geometry.positions), indices=geometry.indices)
    moved.normals = lc.geometry.box().normals  # the box's own flat normals
    after = renderer.render(scene, camera)
    assert not np.array_equal(after, before)
    assert np.array_equal(after, make_renderer(48, 36).render(*scene_of(moved)))


def test_in_place_writes_explain_the_way(make_renderer):
    geometry = lc.geometry.sphere()
    with pytest.raises(ValidationError, match=r"Geometry.positions is read-only.*assign"):
        geometry.positions[0] = np.nan
    with pytest.raises(ValidationError, match="Geometry.normals is read-only"):
        geometry.normals[:, 0] = 0.0
    with pytest.raises(ValidationError, match="Geometry.indices is read-only"):
        geometry.indices[0, 0] = 1


def test_assignment_is_validated_like_the_constructor():
    geometry = lc.geometry.box()
    bad = np.array(geometry.positions)
    bad[3, 1] = np.nan
    with pytest.raises(ValidationError, match=r"positions: expected finite numbers, row 3"):
        geometry.positions = bad
    with pytest.raises(ValidationError, match="normals: expected 24 rows"):
        geometry.normals = np.ones((3, 3))
    with pytest.raises(ValidationError, match="indices: expected values in"):
        geometry.indices = [[0, 1, 99]]
    assert np.isfinite(geometry.positions).all()  # unchanged after each refusal


def test_in_place_operators_assign_a_new_array():
    geometry = lc.geometry.plane()
    version = geometry.version
    geometry.positions += (0.0, 1.0, 0.0)
    assert geometry.version == version + 1
    assert np.all(geometry.positions[:, 1] == 1.0)


def test_derived_values_follow_the_new_arrays():
    geometry = lc.geometry.box()
    assert geometry.closed
    radius = geometry.bounding_sphere[1]
    geometry.positions = geometry.positions * 3.0
    assert geometry.bounding_sphere[1] == pytest.approx(3.0 * radius)
    geometry.indices = geometry.indices[:6]  # half the faces: no longer closed
    assert not geometry.closed


def test_computed_normals_are_recomputed_given_ones_kept():
    triangle = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
    computed = lc.geometry.Geometry(triangle)
    computed.positions = [[0, 0, 0], [0, 0, 1], [0, 1, 0]]  # now faces -X
    assert np.allclose(computed.normals, [[-1, 0, 0]] * 3)
    given = lc.geometry.Geometry(triangle, normals=[[0, 0, 1]] * 3)
    given.positions = [[0, 0, 0], [0, 0, 1], [0, 1, 0]]
    assert np.allclose(given.normals, [[0, 0, 1]] * 3)


def test_arrays_computed_from_them_are_ordinary():
    positions = lc.geometry.box().positions
    doubled = positions * 2
    doubled[0] = 0.0  # writable
    copy = positions.copy()
    copy[0] = 1.0
