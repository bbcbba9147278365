"""Skins and morph targets: read from glTF, deformed by luciole.reference.skinning as the
glTF 2.0 specification describes (checked against hand-derived positions)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import luciole as lc
from luciole.animation import evaluate_scene
from luciole.reference.skinning import deformed_vertices, skin_vertices
from skinned_models import BONE_ORIGIN, morph_cube, rigged_simple, tube


def rotate_z(points, degrees):
    c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
    x, y = points[..., 0], points[..., 1]
    return np.stack([c * x - s * y, s * x + c * y, points[..., 2]], axis=-1)


def test_rigged_file_loads_its_skin(tmp_path, recwarn):
    model = lc.load_gltf(rigged_simple(tmp_path))
    mesh = model.scene.find("skinned")
    assert isinstance(mesh.skin, lc.Skin) and mesh.skin.joint_count == 2
    assert [j.name for j in mesh.skin.joints] == ["root", "bone"]
    np.testing.assert_allclose(mesh.skin.inverse_bind_matrices[1][:3, 3], -BONE_ORIGIN)
    assert mesh.geometry.joints.dtype == np.uint16 and mesh.geometry.weights.shape == (40, 4)
    assert not [w for w in recwarn if "skin" in str(w.message) or "bind pose" in str(w.message)]


@pytest.mark.parametrize("time, angle", [(0.0, 0.0), (0.5, 45.0), (1.0, 90.0)])
def test_reference_skinning_follows_the_joints(tmp_path, time, angle):
    """Vertices wholly on the bone turn about its origin; the foot stays; the mesh node's
    own offset is ignored (glTF's rule); the middle ring is the weights' blend."""
    model = lc.load_gltf(rigged_simple(tmp_path), loop=False)
    evaluate_scene(model.scene, time)
    mesh = model.scene.find("skinned")
    positions, normals = deformed_vertices(mesh)
    world = positions @ mesh.geometry_world_matrix[:3, :3].T + mesh.geometry_world_matrix[:3, 3]
    rest, rest_normals, _, bone = tube()
    turned = rotate_z(rest - BONE_ORIGIN, angle) + BONE_ORIGIN
    expected = (1.0 - bone)[:, None] * rest + bone[:, None] * turned
    np.testing.assert_allclose(world, expected, atol=1e-5)
    top = bone == 1.0
    np.testing.assert_allclose(normals[top], rotate_z(rest_normals[top], angle), atol=1e-6)


def test_skinning_weights_blend_matrices_not_positions():
    """S = sum w J: one vertex, two joints, against the matrices applied by hand."""
    j0 = np.eye(4)
    j1 = np.eye(4)
    j1[:3, :3] = [[0, -1, 0], [1, 0, 0], [0, 0, 1]]
    j1[:3, 3] = (1, 2, 3)
    p, n = np.array([[1.0, 0.0, 0.0]]), np.array([[0.0, 1.0, 0.0]])
    moved, turned = skin_vertices(p, n, [[0, 1, 0, 0]], [[0.25, 0.75, 0, 0]], [j0, j1])
    np.testing.assert_allclose(moved[0], 0.25 * np.array([1, 0, 0]) + 0.75 * np.array([1, 3, 3]))
    blended = 0.25 * np.array([0, 1, 0]) + 0.75 * np.array([-1, 0, 0])
    np.testing.assert_allclose(turned[0], blended / np.linalg.norm(blended))


def test_morph_tangent_deltas_are_reported_not_dropped_silently(tmp_path):
    from gltf_builder import GltfBuilder, cube
    from luciole.io.gltf import GltfWarning

    builder = GltfBuilder()
    positions, normals, indices = cube(1.0)
    up = np.where(positions[:, 1:2] > 0, [0.0, 0.8, 0.0], 0.0)
    turn = np.where(positions[:, :1] > 0, [0.0, 0.2, 0.0], 0.0)
    mesh = builder.mesh(positions, indices, normals, targets=[{"POSITION": up, "TANGENT": turn}])
    builder.node(name="morphed", mesh=mesh)
    path = builder.save_glb(tmp_path / "tangent_morph.glb")
    with pytest.warns(GltfWarning, match=r"meshes\[0\].*TANGENT deltas are ignored"):
        model = lc.load_gltf(path)
    assert model.scene.find("morphed").geometry.morph_target_count == 1


def test_morph_targets_load_and_animate(tmp_path, recwarn):
    model = lc.load_gltf(morph_cube(tmp_path), loop=False)
    mesh = model.scene.find("morphed")
    geometry = mesh.geometry
    assert geometry.morph_target_count == 2 and geometry.morph_normals.shape == (2, 24, 3)
    np.testing.assert_allclose(mesh.morph_weights, [0.0, 0.0])  # the track's first key wins
    assert not [w for w in recwarn if "morph" in str(w.message)]
    evaluate_scene(model.scene, 1.5)  # halfway from (1, 0.5) to (0.5, 1)
    np.testing.assert_allclose(mesh.morph_weights, [0.75, 0.75])
    positions, _ = deformed_vertices(mesh)
    rest = geometry.positions.astype(np.float64)
    up = np.where(rest[:, 1:2] > 0, [0.0, 0.8, 0.0], 0.0)
    out = np.where(rest[:, :1] > 0, [0.6, 0.0, 0.0], 0.0)
    np.testing.assert_allclose(positions, rest + 0.75 * up + 0.75 * out, atol=1e-6)


def test_default_weights_without_animation(tmp_path):
    model = lc.load_gltf(morph_cube(tmp_path), animation=None)
    np.testing.assert_allclose(model.scene.find("morphed").morph_weights, [0.25, 0.0])


def test_skin_and_morph_errors_are_clear(tmp_path):
    geometry = lc.geometry.box(1, 1, 1)
    mesh = lc.Mesh(geometry)
    with pytest.raises(lc.ValidationError, match=r"skin: the geometry has no joints"):
        mesh.skin = lc.Skin([lc.Node()])
    with pytest.raises(lc.ValidationError, match=r"Skin.joints: a skin needs at least one"):
        lc.Skin([])
    with pytest.raises(lc.ValidationError, match=r"inverse_bind_matrices: expected shape"):
        lc.Skin([lc.Node()], np.eye(4))
    with pytest.raises(lc.ValidationError, match=r"joints and weights: give both"):
        lc.geometry.Geometry(geometry.positions, indices=geometry.indices,
                             joints=np.zeros((geometry.vertex_count, 4)))  # fmt: skip
    skinned = lc.geometry.Geometry(geometry.positions, indices=geometry.indices,
                                   joints=np.full((geometry.vertex_count, 4), 3),
                                   weights=np.ones((geometry.vertex_count, 4)))  # fmt: skip
    with pytest.raises(lc.ValidationError, match=r"uses joint 3, the skin has 2 joints"):
        lc.Mesh(skinned).skin = lc.Skin([lc.Node(), lc.Node()])
    with pytest.raises(lc.ValidationError, match=r"morph_weights: expected 0 finite weights"):
        mesh.morph_weights = [1.0]
