"""Write ``examples/assets/gltf_samples/*.glb``: generated equivalents of Khronos glTF sample
models, for the docs' glTF gallery (``tools/build_docs.py``) and the tests.

The Khronos glTF-Sample-Assets are not on any package registry this project can reach
(PyPI, npm, Debian), so these files are built here, from each sample's README description,
with the tests' ``GltfBuilder`` (pygltflib): the same features in the same glTF constructs,
not the same meshes or pixels. Run from the repository root (the files are a few KB each
and committed, so the docs need no tool)::

    .venv/bin/python tools/make_gltf_samples.py
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from gltf_builder import UBYTE, GltfBuilder, cube, quad  # noqa: E402
from skinned_models import morph_cube, rigged_simple  # noqa: E402

OUTPUT = ROOT / "examples" / "assets" / "gltf_samples"

#: name -> (what it shows, after which Khronos sample)
SAMPLES: dict[str, tuple[str, str]] = {}


def sample(name: str, after: str, shows: str):
    def register(build):
        SAMPLES[name] = (shows, after)
        build.sample_name = name
        return build

    return register


def _about(axis, degrees):
    half = math.radians(degrees) / 2.0
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    return [*(axis * math.sin(half)).tolist(), math.cos(half)]


@sample("box", "Box", "a red material that leaves metallicFactor out: glTF's default, a metal")
def box(builder: GltfBuilder):
    positions, normals, indices = cube()
    red = builder.material(name="Red", pbrMetallicRoughness={"baseColorFactor": [0.8, 0, 0, 1]})
    builder.node(mesh=builder.mesh(positions, indices, normals, material=red),
                 rotation=_about((1, 0, 0), -90))  # fmt: skip


@sample("box_vertex_colors", "BoxVertexColors", "COLOR_0 (normalized unsigned bytes)")
def box_vertex_colors(builder: GltfBuilder):
    positions, normals, indices = cube()
    colors = np.round(255 * (positions + 0.5)).astype(np.uint8)
    mesh = builder.mesh(positions, indices, normals)
    builder.gltf.meshes[mesh].primitives[0].attributes.COLOR_0 = builder.accessor(
        colors, UBYTE, normalized=True
    )
    builder.gltf.meshes[mesh].primitives[0].material = builder.material(
        pbrMetallicRoughness={"metallicFactor": 0.0}
    )
    builder.node(mesh=mesh, rotation=_about((1, 1, 0), 30))


@sample("box_textured", "BoxTextured", "a base colour texture (sRGB) with a sampler")
def box_textured(builder: GltfBuilder):
    positions, normals, indices = cube()
    uvs = np.tile([[0, 1], [1, 1], [1, 0], [0, 0]], (6, 1)).astype(np.float32)
    y, x = np.mgrid[0:32, 0:32]
    checks = ((x // 8 + y // 8) % 2)[..., None]
    pixels = np.where(checks, [230, 160, 40], [40, 90, 200]).astype(np.uint8)
    texture = builder.texture(pixels, {"magFilter": 9729, "minFilter": 9987})
    material = builder.material(pbrMetallicRoughness={
        "baseColorTexture": {"index": texture}, "metallicFactor": 0.0})  # fmt: skip
    builder.node(mesh=builder.mesh(positions, indices, normals, uvs, material=material),
                 rotation=_about((1, 1, 0), 30))  # fmt: skip


@sample("box_animated", "BoxAnimated", "a box that slides and turns over its animation")
def box_animated(builder: GltfBuilder):
    positions, normals, indices = cube()
    grey = builder.material(pbrMetallicRoughness={"baseColorFactor": [0.8, 0.8, 0.8, 1],
                                                  "metallicFactor": 0.0})  # fmt: skip
    builder.node(mesh=builder.mesh(positions * [2, 0.2, 2], indices, normals, material=grey))
    inner = builder.mesh(
        positions * 0.6,
        indices,
        normals,
        material=builder.material(
            pbrMetallicRoughness={"baseColorFactor": [0.2, 0.5, 0.9, 1], "metallicFactor": 0.0}
        ),
    )
    moving = builder.node(mesh=inner, translation=[0, 0.5, 0])
    times = [0.0, 1.25, 2.5, 3.7]
    builder.animation([
        (moving, "translation", times, [[0, 0.5, 0], [0, 2.5, 0], [1.5, 2.5, 0], [0, 0.5, 0]],
         "LINEAR"),
        (moving, "rotation", times, [_about((0, 1, 0), a) for a in (0, 90, 180, 0)], "LINEAR"),
    ], name="slide")  # fmt: skip


@sample("triangle", "Triangle", "one indexed triangle and no material (the default material)")
def triangle(builder: GltfBuilder):
    positions = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], np.float32)
    builder.node(mesh=builder.mesh(positions, np.array([0, 1, 2])))


@sample("triangle_without_indices", "TriangleWithoutIndices", "a triangle without indices")
def triangle_without_indices(builder: GltfBuilder):
    positions = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], np.float32)
    builder.node(mesh=builder.mesh(positions))


@sample("animated_triangle", "AnimatedTriangle", "a triangle turning about Z (rotation keys)")
def animated_triangle(builder: GltfBuilder):
    positions = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], np.float32)
    node = builder.node(mesh=builder.mesh(positions, np.array([0, 1, 2])))
    times = [0.0, 1.0, 2.0, 3.0, 4.0]
    builder.animation(
        [
            (
                node,
                "rotation",
                times,
                [_about((0, 0, 1), a) for a in (0, 90, 180, 270, 360)],
                "LINEAR",
            )
        ]
    )


@sample("simple_meshes", "SimpleMeshes", "one mesh drawn by two nodes")
def simple_meshes(builder: GltfBuilder):
    positions = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], np.float32)
    mesh = builder.mesh(positions, np.array([0, 1, 2]))
    builder.node(mesh=mesh)
    builder.node(mesh=mesh, translation=[1, 0, 0])


@sample("simple_sparse_accessor", "SimpleSparseAccessor", "a grid raised by a sparse accessor")
def simple_sparse_accessor(builder: GltfBuilder):
    ys, xs = np.mgrid[0:4, 0:7]
    base = np.column_stack([xs.ravel(), ys.ravel(), np.zeros(xs.size)]).astype(np.float32)
    raised = [8, 10, 12]
    values = base[raised] + [0, 1, 0]
    position = builder.sparse_accessor(base, raised, values)
    indices = []
    for j in range(3):
        for i in range(6):
            a = j * 7 + i
            indices += [a, a + 1, a + 8, a, a + 8, a + 7]
    mesh = builder.mesh(base, np.array(indices))
    builder.gltf.meshes[mesh].primitives[0].attributes.POSITION = position
    builder.node(mesh=mesh)


@sample("texture_transform", "TextureTransformTest", "KHR_texture_transform (rotation, "
        "offset, scale), wrapS / wrapT apart, and a map on TEXCOORD_1")  # fmt: skip
def texture_transform(builder: GltfBuilder):
    positions, normals, uvs, tangents, indices = quad(2.0)
    y, x = np.mgrid[0:16, 0:16]
    arrow = np.where((x > 6) & (x < 10) | (y > 10) & (abs(x - 8) < 16 - y), 255, 40)
    pixels = np.stack([arrow, 80 + 0 * x, 255 - arrow], axis=-1).astype(np.uint8)
    texture = builder.texture(pixels, {"wrapS": 33648, "wrapT": 33071, "magFilter": 9728,
                                       "minFilter": 9728})  # fmt: skip
    transform = {"KHR_texture_transform": {"rotation": 0.5, "offset": [0.2, 0.1],
                                           "scale": [1.5, 1.5]}}  # fmt: skip
    glow = builder.texture(np.full((2, 2, 3), 90, np.uint8))
    material = builder.material(
        pbrMetallicRoughness={"baseColorTexture": {"index": texture, "extensions": transform},
                              "metallicFactor": 0.0},
        emissiveTexture={"index": glow, "texCoord": 1}, emissiveFactor=[1, 1, 1],
    )  # fmt: skip
    builder.gltf.extensionsUsed.append("KHR_texture_transform")
    mesh = builder.mesh(positions, indices, normals, uvs, tangents, material=material)
    builder.gltf.meshes[mesh].primitives[0].attributes.TEXCOORD_1 = builder.accessor(uvs * 2)
    builder.node(mesh=mesh)


@sample("cameras", "Cameras", "a perspective and an orthographic camera (the first is used)")
def cameras(builder: GltfBuilder):
    import pygltflib as g

    positions, normals, uvs, _, indices = quad(1.0)
    builder.node(mesh=builder.mesh(positions, indices, normals), rotation=_about((0, 1, 0), 20))
    builder.gltf.cameras += [
        g.Camera(type="perspective", perspective=g.Perspective(yfov=0.66, znear=0.01)),
        g.Camera(type="orthographic",
                 orthographic=g.Orthographic(xmag=1.0, ymag=1.0, znear=0.01, zfar=100.0)),
    ]  # fmt: skip
    builder.node(camera=0, translation=[0.5, 0.5, 3.0])
    builder.node(camera=1, translation=[0.5, 0.5, 3.0])


def main() -> None:
    OUTPUT.mkdir(parents=True, exist_ok=True)
    builds = [box, box_vertex_colors, box_textured, box_animated, triangle,
              triangle_without_indices, animated_triangle, simple_meshes,
              simple_sparse_accessor, texture_transform, cameras]  # fmt: skip
    for build in builds:
        builder = GltfBuilder()
        build(builder)
        path = builder.save_glb(OUTPUT / f"{build.sample_name}.glb")
        print(f"wrote {path.relative_to(ROOT)} ({path.stat().st_size} bytes)")
    for name, make, after, shows in (
        ("rigged_simple", rigged_simple, "RiggedSimple", "a tube skinned to two joints, bending"),
        ("animated_morph_cube", morph_cube, "AnimatedMorphCube", "two morph targets, animated"),
    ):
        SAMPLES[name] = (shows, after)
        path = make(OUTPUT)
        path.rename(OUTPUT / f"{name}.glb")
        print(f"wrote {(OUTPUT / f'{name}.glb').relative_to(ROOT)}")
    lines = ["| file | after the Khronos sample | what it shows |", "|---|---|---|"]
    lines += [f"| `{n}.glb` | {a} | {s} |" for n, (s, a) in sorted(SAMPLES.items())]
    (OUTPUT / "SAMPLES.md").write_text(
        "# Generated glTF samples\n\nWritten by `tools/make_gltf_samples.py` from the "
        "descriptions of the Khronos glTF sample models (not the Khronos files, which no "
        "registry this project reaches ships).\n\n" + "\n".join(lines) + "\n",
        encoding="utf-8",
    )


if __name__ == "__main__":
    main()
