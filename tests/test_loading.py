"""Mesh loading through trimesh: OBJ, glTF/GLB, PLY, STL, and the errors users can cause."""

from __future__ import annotations

import base64
import json
import math

import numpy as np
import pytest

import luciole as lc
from luciole.errors import ResourceError
from luciole.geometry import load, load_all

TWO_OBJECTS_OBJ = """\
# two objects; the second one's faces use the file-wide vertex numbers 4..7
o tri_a
v 0 0 0
v 1 0 0
v 0 1 0
vt 0.25 0.0
vt 1.0 0.0
vt 0.0 0.75
vn 0 0.6 0.8
f 1/1/1 2/2/1 3/3/1
o quad_b
v 0 0 2
v 1 0 2
v 1 1 2
v 0 1 2
f 4 5 6
f 4 6 7
"""

CUBE_CORNERS = np.array(
    [[x, y, z] for x in (-1.0, 1.0) for y in (-1.0, 1.0) for z in (-1.0, 1.0)], dtype=float
)
# outward (counter-clockwise) quads of the cube, as indices into CUBE_CORNERS
CUBE_QUADS = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]


def triangles(g):
    return g.positions[g.indices.astype(np.int64)].astype(np.float64)


def assert_winding_matches_normals(g):
    p = triangles(g)
    face = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    for k in range(3):
        assert (np.einsum("ij,ij->i", face, g.normals[g.indices[:, k]]) > 0).all()


def write_cube_obj(path):
    lines = [f"v {x} {y} {z}" for x, y, z in CUBE_CORNERS]
    lines += ["f " + " ".join(str(i + 1) for i in quad) for quad in CUBE_QUADS]
    path.write_text("\n".join(lines) + "\n")


def write_cube_stl(path):
    out = ["solid cube"]
    for a, b, c, d in CUBE_QUADS:
        for tri in ((a, b, c), (a, c, d)):
            out += ["facet normal 0 0 0", "outer loop"]
            out += [f"vertex {x} {y} {z}" for x, y, z in CUBE_CORNERS[list(tri)]]
            out += ["endloop", "endfacet"]
    path.write_text("\n".join(out + ["endsolid cube"]) + "\n")


def gltf_two_nodes() -> dict:
    """One triangle instanced by two child nodes of a rotated, translated parent.

    ``plain`` is translated by +1 in x; ``mirrored`` is scaled by -1 in x (a mirroring matrix,
    which must flip the winding). The parent turns 90 degrees about +Y and moves +5 in z.
    """
    positions = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], np.float32)
    normals = np.array([[0, 0, 1]] * 3, np.float32)
    uvs = np.array([[0, 0], [1, 0], [0, 1]], np.float32)  # glTF: v = 0 at the TOP
    indices = np.array([0, 1, 2, 0], np.uint16)  # padded to 4 bytes
    blob = positions.tobytes() + normals.tobytes() + uvs.tobytes() + indices.tobytes()
    views = [(0, 36), (36, 36), (72, 24), (96, 6)]
    s = math.sqrt(0.5)
    return {
        "asset": {"version": "2.0"},
        "buffers": [
            {
                "byteLength": len(blob),
                "uri": "data:application/octet-stream;base64," + base64.b64encode(blob).decode(),
            }
        ],
        "bufferViews": [{"buffer": 0, "byteOffset": o, "byteLength": n} for o, n in views],
        "accessors": [
            {
                "bufferView": 0,
                "componentType": 5126,
                "count": 3,
                "type": "VEC3",
                "min": [0, 0, 0],
                "max": [1, 1, 0],
            },
            {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC3"},
            {"bufferView": 2, "componentType": 5126, "count": 3, "type": "VEC2"},
            {"bufferView": 3, "componentType": 5123, "count": 3, "type": "SCALAR"},
        ],  # fmt: skip
        "materials": [{"name": "plain"}],
        "meshes": [
            {
                "name": "tri",
                "primitives": [
                    {
                        "attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2},
                        "indices": 3,
                        "material": 0,
                    }
                ],
            }
        ],
        "nodes": [
            {
                "name": "parent",
                "translation": [0, 0, 5],
                "rotation": [0, s, 0, s],
                "children": [1, 2],
            },
            {"name": "plain", "mesh": 0, "translation": [1, 0, 0]},
            {"name": "mirrored", "mesh": 0, "scale": [-1, 1, 1]},
        ],  # fmt: skip
        "scenes": [{"nodes": [0]}],
        "scene": 0,
    }


# -- OBJ ----------------------------------------------------------------------------------------


def test_obj_with_two_objects_is_merged_with_offset_indices(tmp_path):
    path = tmp_path / "two.obj"
    path.write_text(TWO_OBJECTS_OBJ)
    g = load(path)
    assert g.vertex_count == 7 and g.triangle_count == 3 and g.name == "two"
    # the original framework reused the second shape's local indices 0..3 on the first
    # shape's vertices; here every triangle must be one of the file's triangles
    expected = {
        ((0, 0, 0), (1, 0, 0), (0, 1, 0)),
        ((0, 0, 2), (1, 0, 2), (1, 1, 2)),
        ((0, 0, 2), (1, 1, 2), (0, 1, 2)),
    }
    got = {tuple(map(tuple, t.tolist())) for t in triangles(g)}
    assert got == expected
    # the first object's normals and uvs survive the merge; the second gets zero uvs
    tri_a = g.positions[:, 2] == 0
    np.testing.assert_allclose(g.normals[tri_a], [[0, 0.6, 0.8]] * 3, atol=1e-6)
    assert {tuple(uv) for uv in g.uvs[tri_a].tolist()} == {(0.25, 0.0), (1.0, 0.0), (0.0, 0.75)}
    np.testing.assert_array_equal(g.uvs[~tri_a], 0.0)


def test_obj_load_all_gives_each_named_object(tmp_path):
    path = tmp_path / "two.obj"
    path.write_text(TWO_OBJECTS_OBJ)
    shapes = load_all(path)
    assert set(shapes) == {"tri_a", "quad_b"}
    tri, quad = shapes["tri_a"], shapes["quad_b"]
    assert (tri.vertex_count, tri.triangle_count) == (3, 1)
    assert (quad.vertex_count, quad.triangle_count) == (4, 2)
    assert quad.indices.max() == 3 and quad.name == "quad_b"
    # no normals in the file for quad_b: computed, facing +Z (counter-clockwise)
    np.testing.assert_allclose(quad.normals, [[0, 0, 1]] * 4, atol=1e-6)
    np.testing.assert_allclose(quad.bounds, [[0, 0, 2], [1, 1, 2]])


def test_obj_without_normals_gets_smooth_normals(tmp_path):
    path = tmp_path / "cube.obj"
    write_cube_obj(path)
    g = load(path)
    assert g.vertex_count == 8 and g.triangle_count == 12
    # area-weighted over the faces around each corner: outward, between the three faces
    assert (np.einsum("ij,ij->i", g.normals, g.positions) > 1.0).all()
    assert (np.sign(g.normals) == np.sign(g.positions)).all()
    np.testing.assert_allclose(np.linalg.norm(g.normals, axis=1), 1.0, atol=1e-6)
    assert_winding_matches_normals(g)


def test_obj_in_latin1_encoding_loads(tmp_path):
    path = tmp_path / "latin.obj"
    path.write_bytes("# caf\xe9\no t\xeate\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n".encode("latin-1"))
    assert load(path).triangle_count == 1


# -- STL and PLY --------------------------------------------------------------------------------


def test_stl_vertices_repeated_per_face_still_get_smooth_normals(tmp_path):
    path = tmp_path / "cube.stl"
    write_cube_stl(path)
    g = load(path)
    assert g.triangle_count == 12 and g.vertex_count == 36 and g.name == "cube"
    # the same smooth normals as the cube that shares its corners, not flat face normals
    write_cube_obj(tmp_path / "shared.obj")
    shared = load(tmp_path / "shared.obj")
    corner = [np.flatnonzero((shared.positions == p).all(axis=1))[0] for p in g.positions]
    np.testing.assert_allclose(g.normals, shared.normals[corner], atol=1e-6)
    assert_winding_matches_normals(g)
    assert list(load_all(path)) == ["cube"]


def test_ply_keeps_file_normals_and_uvs(tmp_path):
    path = tmp_path / "quad.ply"
    header = [
        "ply", "format ascii 1.0", "element vertex 4",
        *(f"property float {p}" for p in ("x", "y", "z", "nx", "ny", "nz", "s", "t")),
        "element face 2", "property list uchar int vertex_indices", "end_header",
    ]  # fmt: skip
    # normals deliberately tilted (not the geometric +Z) to show they come from the file
    body = [
        "0 0 0 0 0.6 0.8 0 0",
        "1 0 0 0 0.6 0.8 1 0",
        "1 1 0 0 0.6 0.8 1 1",
        "0 1 0 0 0.6 0.8 0 1",
        "3 0 1 2",
        "3 0 2 3",
    ]
    path.write_text("\n".join(header + body) + "\n")
    g = load(path)
    np.testing.assert_allclose(g.normals, [[0, 0.6, 0.8]] * 4, atol=1e-6)
    np.testing.assert_allclose(g.uvs, g.positions[:, :2])
    assert list(load_all(path)) == ["quad"]


# -- glTF and GLB -------------------------------------------------------------------------------


def test_gltf_node_transforms_are_applied_to_positions_and_normals(tmp_path):
    path = tmp_path / "nodes.gltf"
    path.write_text(json.dumps(gltf_two_nodes()))
    shapes = load_all(path)
    assert set(shapes) == {"plain", "mirrored"}
    plain, mirrored = shapes["plain"], shapes["mirrored"]
    # parent: x -> -z, z -> +x, then +5 in z
    np.testing.assert_allclose(plain.positions, [[0, 0, 4], [0, 0, 3], [0, 1, 4]], atol=1e-6)
    np.testing.assert_allclose(mirrored.positions, [[0, 0, 5], [0, 0, 6], [0, 1, 5]], atol=1e-6)
    for g in (plain, mirrored):
        np.testing.assert_allclose(g.normals, [[1, 0, 0]] * 3, atol=1e-6)
        assert_winding_matches_normals(g)  # the mirrored node's winding was flipped
        # glTF's v runs down the image; ours runs up
        np.testing.assert_allclose(g.uvs, [[0, 1], [1, 1], [0, 0]], atol=1e-6)
    merged = load(path)
    assert merged.vertex_count == 6 and merged.triangle_count == 2
    assert merged.indices.max() == 5
    assert_winding_matches_normals(merged)


def test_glb_instances_are_merged_with_their_transforms(tmp_path):
    trimesh = pytest.importorskip("trimesh")
    scene = trimesh.Scene()
    box = trimesh.creation.box(extents=(1.0, 1.0, 1.0))
    right = np.eye(4)
    right[:3, 3] = [10.0, 0.0, 0.0]
    scene.add_geometry(box, node_name="left", geom_name="box")
    scene.add_geometry(box, node_name="right", geom_name="box", transform=right)
    path = tmp_path / "pair.glb"
    path.write_bytes(scene.export(file_type="glb"))
    g = load(path)
    assert g.triangle_count == 24 and g.indices.max() == g.vertex_count - 1
    np.testing.assert_allclose(g.bounds, [[-0.5, -0.5, -0.5], [10.5, 0.5, 0.5]], atol=1e-6)
    shapes = load_all(path)
    assert set(shapes) == {"left", "right"}
    np.testing.assert_allclose(shapes["right"].bounds[0], [9.5, -0.5, -0.5], atol=1e-6)
    for shape in shapes.values():
        assert_winding_matches_normals(shape)


# -- errors -------------------------------------------------------------------------------------


def test_missing_file_names_the_path(tmp_path):
    path = tmp_path / "nowhere" / "ghost.obj"
    with pytest.raises(ResourceError, match="ghost.obj.*not found"):
        load(path)
    with pytest.raises(ResourceError, match="ghost.obj"):
        load_all(str(path))


def test_unsupported_extension_lists_supported_ones(tmp_path):
    path = tmp_path / "model.fbx"
    path.write_bytes(b"Kaydara FBX Binary")
    with pytest.raises(ResourceError, match=r"model\.fbx.*'\.fbx'.*\.obj.*\.gltf.*\.glb.*\.ply"):
        load(path)


def test_directory_is_not_a_mesh(tmp_path):
    folder = tmp_path / "folder.obj"
    folder.mkdir()
    with pytest.raises(ResourceError, match="folder.obj"):
        load(folder)


@pytest.mark.parametrize(
    ("name", "content", "reason"),
    [
        ("broken.glb", b"glTF\x07\x00\x00\x00garbage", "cannot read GLB"),
        ("broken.gltf", b'{"asset": ', "not valid JSON"),
        ("broken.ply", b"ply\nformat ascii 1.0\nelement vertex 3\n", "cannot read PLY"),
        ("points.obj", b"v 0 0 0\nv 1 0 0\n", "no triangles"),
        ("empty.stl", b"", "not an STL file"),
    ],
)
def test_corrupt_or_empty_files_raise_resource_error_with_path_and_reason(
    tmp_path, name, content, reason
):
    path = tmp_path / name
    path.write_bytes(content)
    with pytest.raises(ResourceError, match=reason) as info:
        load(path)
    assert str(path) in str(info.value)


def test_no_raw_trimesh_exception_escapes(tmp_path, monkeypatch):
    trimesh = pytest.importorskip("trimesh")

    def explode(*args, **kwargs):
        raise KeyError("accessors")

    monkeypatch.setattr(trimesh, "load_scene", explode)
    path = tmp_path / "fine.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    with pytest.raises(ResourceError, match=r"fine\.obj.*KeyError.*accessors"):
        load(path)


def test_public_usage(tmp_path):
    path = tmp_path / "cube.obj"
    write_cube_obj(path)
    assert lc.geometry.load(str(path)).triangle_count == 12
