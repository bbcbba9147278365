"""Generated skinned and morphed glTF files for the tests (RiggedSimple- and
AnimatedMorphCube-like), written with tests/gltf_builder.py."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from gltf_builder import GltfBuilder, cube

#: where the bone joint sits in the bind pose
BONE_ORIGIN = np.array([0.0, 1.0, 0.0])
RING = 8
LEVELS = np.array([0.0, 0.5, 1.0, 1.5, 2.0])


def tube(radius=0.25):
    """A closed-side tube along +Y from 0 to 2: positions, normals, indices, and each
    vertex's weight on the bone (0 at the foot, 1 from y = 1.5 up)."""
    angles = np.arange(RING) * 2.0 * math.pi / RING
    ring = np.column_stack([np.cos(angles), np.zeros(RING), -np.sin(angles)])
    positions = np.concatenate([ring * radius + (0.0, y, 0.0) for y in LEVELS])
    normals = np.tile(ring, (len(LEVELS), 1))
    indices = []
    for level in range(len(LEVELS) - 1):
        for k in range(RING):
            a, b = level * RING + k, level * RING + (k + 1) % RING
            c, d = a + RING, b + RING
            indices += [a, b, d, a, d, c]
    bone = np.clip((positions[:, 1] - 0.5) / 1.0, 0.0, 1.0)
    return positions, normals, np.array(indices), bone


def z_rotation(degrees):
    """glTF quaternion (x, y, z, w) of a turn about +Z."""
    half = math.radians(degrees) / 2.0
    return [0.0, 0.0, math.sin(half), math.cos(half)]


def rigged_simple(folder: Path, *, mesh_offset=(3.0, 0.0, 0.0), angles=(0.0, 90.0),
                  times=(0.0, 1.0)) -> Path:  # fmt: skip
    """A tube skinned to two joints, the upper one turning about Z over the animation.

    Nodes: 0 the skinned mesh (placed at ``mesh_offset``, which glTF ignores for skinned
    meshes), 1 the root joint at the origin, 2 the bone joint at (0, 1, 0), its child.
    """
    builder = GltfBuilder()
    positions, normals, indices, bone = tube()
    joints = np.tile([0, 1, 0, 0], (len(positions), 1))
    weights = np.column_stack([1.0 - bone, bone, np.zeros((len(positions), 2))])
    mesh = builder.mesh(positions, indices, normals, joints=joints, weights=weights)
    builder.node(name="skinned", mesh=mesh, translation=list(mesh_offset), skin=0)
    root = builder.node(name="root")
    bone_node = builder.node(root=False, name="bone", translation=BONE_ORIGIN.tolist())
    builder.gltf.nodes[root].children = [bone_node]
    binds = np.stack([np.eye(4), np.eye(4)])
    binds[1, :3, 3] = -BONE_ORIGIN  # world to the bone's space in the bind pose
    builder.skin([root, bone_node], binds, name="rig")
    rotations = [z_rotation(a) for a in angles]
    builder.animation([(bone_node, "rotation", list(times), rotations, "LINEAR")], name="bend")
    return builder.save_glb(folder / "rigged_simple.glb")


def morph_cube(folder: Path, *, times=(0.0, 1.0, 2.0)) -> Path:
    """A cube with two morph targets (its top pushed up; its +X side pushed out, with
    normal deltas), their weights animated, LINEAR."""
    builder = GltfBuilder()
    positions, normals, indices = cube(1.0)
    up = np.where(positions[:, 1:2] > 0, [0.0, 0.8, 0.0], 0.0)
    out = np.where(positions[:, :1] > 0, [0.6, 0.0, 0.0], 0.0)
    tilt = np.where(positions[:, :1] > 0, [0.0, 0.3, 0.0], 0.0)
    targets = [{"POSITION": up}, {"POSITION": out, "NORMAL": tilt}]
    mesh = builder.mesh(positions, indices, normals, targets=targets, weights_default=[0.25, 0.0])
    node = builder.node(name="morphed", mesh=mesh)
    weights = np.array([[0.0, 0.0], [1.0, 0.5], [0.5, 1.0]])[: len(times)]
    builder.animation([(node, "weights", list(times), weights.reshape(-1), "LINEAR")],
                      name="morph")  # fmt: skip
    return builder.save_glb(folder / "morph_cube.glb")
