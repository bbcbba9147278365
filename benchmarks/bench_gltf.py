"""glTF loading time: ``lc.load_gltf`` against trimesh's glTF loader on the same files.

    python benchmarks/bench_gltf.py [--rounds 5]

The files are written here (tests/gltf_builder.py): a big mesh (one sphere of about 2 M
triangles), many nodes (2000 nodes sharing ten small meshes, with materials), and a long
animation (50 nodes x 3 channels x 2000 keys). Both loaders read the same bytes from disk and
build what they build: luciole its scene graph, geometries, materials and tracks; trimesh
(``trimesh.load_scene(process=False)``, the baseline: a widely used loader that parses the
same accessors with NumPy) its scene graph and meshes, without animations, which it does not
read. Medians over alternating rounds; the machine is shared, so expect noise of 10-20 %.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests"))

import pygltflib as g  # noqa: E402
import trimesh  # noqa: E402

import luciole as lc  # noqa: E402
from gltf_builder import GltfBuilder  # noqa: E402


def add(builder, geometry, material=None):
    uvs = np.column_stack([geometry.uvs[:, 0], 1 - geometry.uvs[:, 1]])
    indices = geometry.indices.reshape(-1)
    mesh = builder.mesh(geometry.positions, None, geometry.normals, uvs, material=material)
    primitive = builder.gltf.meshes[mesh].primitives[0]
    primitive.indices = builder.accessor(indices, 5125)
    return mesh


def big_mesh(folder: Path) -> Path:
    b = GltfBuilder()
    b.node(mesh=add(b, lc.geometry.sphere(1.0, 1024, 1024)))
    return b.save_glb(folder / "big.glb")


def many_nodes(folder: Path) -> Path:
    b = GltfBuilder()
    meshes = []
    for k in range(10):
        material = b.material(
            pbrMetallicRoughness=g.PbrMetallicRoughness(
                baseColorFactor=[k / 10, 0.5, 0.5, 1.0], metallicFactor=0.0, roughnessFactor=0.5
            )
        )
        meshes.append(add(b, lc.geometry.sphere(0.3, 16, 8), material))
    for i in range(2000):
        b.node(mesh=meshes[i % 10], translation=[i % 50, (i // 50) % 40, 0], name=f"n{i}")
    return b.save_glb(folder / "nodes.glb")


def long_animation(folder: Path) -> Path:
    b = GltfBuilder()
    times = np.linspace(0, 60, 2000)
    channels = []
    for i in range(50):
        node = b.node(name=f"a{i}")
        angles = times * (i + 1) * 0.1
        rotations = np.stack([np.zeros_like(times), np.sin(angles / 2), np.zeros_like(times),
                              np.cos(angles / 2)], 1)  # fmt: skip
        channels += [(node, "translation", times, np.stack([times, times, times], 1), "LINEAR"),
                     (node, "rotation", times, rotations, "LINEAR"),
                     (node, "scale", times, np.ones((len(times), 3)), "STEP")]  # fmt: skip
    b.animation(channels)
    return b.save_glb(folder / "anim.glb")


def luciole_load(path):
    lc.load_gltf(path)


def trimesh_load(path):
    trimesh.load_scene(str(path), process=False)


def timed(function, path) -> float:
    start = time.perf_counter()
    function(path)
    return time.perf_counter() - start


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=5)
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory() as folder:
        cases = [("one mesh, 2.1 M triangles", big_mesh(Path(folder))),
                 ("2000 nodes, 10 meshes", many_nodes(Path(folder))),
                 ("150 channels x 2000 keys", long_animation(Path(folder)))]  # fmt: skip
        print("| file | size | luciole ms | trimesh ms | ratio |")
        print("|---|---:|---:|---:|---:|")
        for label, path in cases:
            ours, theirs = [], []
            luciole_load(path), trimesh_load(path)  # warm the caches and the imports
            for _ in range(args.rounds):
                ours.append(timed(luciole_load, path))
                theirs.append(timed(trimesh_load, path))
            a, b = statistics.median(ours) * 1e3, statistics.median(theirs) * 1e3
            size = f"{path.stat().st_size / 1e6:.1f} MB"
            print(f"| {label} | {size} | {a:.0f} | {b:.0f} | {a / b:.2f} |", flush=True)


if __name__ == "__main__":
    main()
