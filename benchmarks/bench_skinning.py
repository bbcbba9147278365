"""Skinning cost: luciole's GPU skinning against skinning on the CPU and uploading, per frame.

    python benchmarks/bench_skinning.py [--frames 20] [--size 640x360]

The scene: ``COPIES`` tubes of ``RINGS`` rings of ``RING`` vertices, each skinned to a chain
of ``JOINTS`` joints that bend over the animation (one light, Phong). Rows, each a median
frame time over alternating blocks (the machine is shared: expect 10-20 % noise):

* ``static``: the same tubes, not skinned (what the frame costs without any deformation);
* ``gpu skin``: luciole (joint matrices in a float texture per mesh, the vertex stage blends
  four of them; each skinned mesh is its own draw);
* ``cpu skin + upload`` (the baseline: the simple hand-written way, NumPy skinning as
  ``luciole.reference.skinning`` does it, then ``geometry.set_arrays`` so the renderer uploads
  the new vertices, drawn as plain meshes).

Ratios are against ``static`` in the same run.
"""

from __future__ import annotations

import argparse
import math
import statistics
import time

import numpy as np

import luciole as lc
from luciole.animation import evaluate_scene
from luciole.reference.skinning import skin_vertices

COPIES, RINGS, RING, JOINTS = 16, 200, 32, 8


def tube():
    """Positions, normals, indices, joints and weights of a tube along +Y (height JOINTS)."""
    angles = np.arange(RING) * 2 * math.pi / RING
    ring = np.column_stack([np.cos(angles), np.zeros(RING), -np.sin(angles)])
    heights = np.linspace(0.0, JOINTS, RINGS)
    positions = np.concatenate([ring * 0.3 + (0, h, 0) for h in heights])
    normals = np.tile(ring, (RINGS, 1))
    a = np.arange(RINGS - 1)[:, None] * RING + np.arange(RING)[None, :]
    b = np.arange(RINGS - 1)[:, None] * RING + (np.arange(RING)[None, :] + 1) % RING
    indices = np.stack([a, b, b + RING, a, b + RING, a + RING], -1).reshape(-1, 3)
    y = positions[:, 1]
    low = np.clip(np.floor(y), 0, JOINTS - 1).astype(int)
    high = np.clip(low + 1, 0, JOINTS - 1)
    t = np.clip(y - low, 0.0, 1.0)
    joints = np.column_stack([low, high, np.zeros_like(low), np.zeros_like(low)])
    weights = np.column_stack([1 - t, t, np.zeros_like(t), np.zeros_like(t)])
    return positions, normals, indices, joints, weights


def bend(degrees):
    half = math.radians(degrees) / 2
    return (0.0, 0.0, math.sin(half), math.cos(half))


def build(kind: str):
    """The scene of a row; for "cpu", a callable updating the geometries at a time."""
    positions, normals, indices, joints, weights = tube()
    scene = lc.Scene(background=(0.1, 0.1, 0.1))
    scene.add(lc.DirectionalLight(direction=(0.3, -1, -0.5)))
    material = lc.PhongMaterial(0.2, (0.7, 0.5, 0.3), 0.5, 30.0)
    updates = []
    for copy in range(COPIES):
        x = (copy % 4 - 1.5) * 4.0
        z = (copy // 4 - 1.5) * 4.0
        chain, parent = [], scene
        for j in range(JOINTS):
            node = lc.Node(translation=(x, 0, z) if j == 0 else (0, 1, 0))
            parent.add(node)
            node.animate("rotation", [0.0, 1.0, 2.0], [bend(0), bend(12), bend(0)])
            chain.append(node)
            parent = node
        binds = np.tile(np.eye(4), (JOINTS, 1, 1))
        for j in range(JOINTS):
            binds[j, :3, 3] = (-x, -j, -z)
        offset = positions + (x, 0, z)
        if kind == "static":
            scene.add(lc.Mesh(lc.geometry.Geometry(offset, normals, None, indices), material))
        elif kind == "gpu":
            geometry = lc.geometry.Geometry(offset, normals, None, indices, joints=joints,
                                            weights=weights)  # fmt: skip
            mesh = scene.add(lc.Mesh(geometry, material))
            mesh.skin = lc.Skin(chain, binds)
        else:
            skin = lc.Skin(chain, binds)
            geometry = lc.geometry.Geometry(offset, normals, None, indices)
            scene.add(lc.Mesh(geometry, material))
            updates.append((geometry, skin, offset))
    camera = lc.PerspectiveCamera(position=(0, 12, 28), target=(0, 4, 0))

    def update(t):
        evaluate_scene(scene, t)
        for geometry, skin, rest in updates:
            p, n = skin_vertices(rest, normals, joints, weights, skin.joint_matrices(np.eye(4)))
            geometry.set_arrays(p, n, None, indices, closed=False)

    return scene, camera, update if kind == "cpu" else None


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=20)
    parser.add_argument("--size", default="640x360")
    args = parser.parse_args(argv)
    width, height = (int(v) for v in args.size.split("x"))
    rows = {"static": [], "gpu": [], "cpu": []}
    built = {kind: build(kind) for kind in rows}
    with lc.Renderer(width, height) as renderer:
        for scene, camera, update in built.values():  # warm-up: compile, upload
            if update is not None:
                update(0.5)
            renderer.render(scene, camera, time=0.5 if update is None else None)
        for block in range(3):
            for kind, (scene, camera, update) in built.items():
                for frame in range(args.frames):
                    t = (block * args.frames + frame) / (3 * args.frames) * 2.0
                    start = time.perf_counter()
                    if update is None:
                        renderer.render(scene, camera, time=t)
                    else:
                        update(t)
                        renderer.render(scene, camera)
                    rows[kind].append(time.perf_counter() - start)
    vertices = COPIES * RINGS * RING
    triangles = COPIES * (RINGS - 1) * RING * 2
    print(f"{COPIES} tubes, {vertices} vertices, {triangles} triangles, {JOINTS} joints each, "
          f"{width}x{height}, {3 * args.frames} frames per row")  # fmt: skip
    base = statistics.median(rows["static"])
    print(f"{'row':<20} {'ms / frame':>11} {'vs static':>10}")
    names = {"static": "static", "gpu": "gpu skin", "cpu": "cpu skin + upload"}
    for kind, times in rows.items():
        median = statistics.median(times)
        print(f"{names[kind]:<20} {median * 1e3:>11.1f} {median / base:>10.2f}")


if __name__ == "__main__":
    main()
