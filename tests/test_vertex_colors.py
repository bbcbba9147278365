"""Vertex colours: Geometry.colors from NumPy, glTF COLOR_0 and trimesh-read PLY/OBJ files."""

from __future__ import annotations

import numpy as np
import pytest

import luciole as lc
from gltf_builder import UBYTE, USHORT, GltfBuilder, quad

RGB = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])


def triangle(**arrays) -> lc.geometry.Geometry:
    positions = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], float)
    return lc.geometry.Geometry(positions, **arrays)


def test_colors_from_numpy_rgb_and_rgba():
    geometry = triangle(colors=RGB)
    assert geometry.has_colors and geometry.colors.dtype == np.float32
    np.testing.assert_array_equal(geometry.colors, np.column_stack([RGB, np.ones(3)]))
    rgba = np.column_stack([RGB, [0.5, 1.0, 0.25]])
    np.testing.assert_array_equal(triangle(colors=rgba).colors, rgba.astype(np.float32))
    assert triangle().colors is None and not triangle().has_colors


def test_colors_are_replaced_validated_and_kept_across_edits():
    geometry = triangle(colors=RGB)
    version = geometry.version
    geometry.positions = geometry.positions * 2.0  # same vertex count: colours stay
    assert geometry.has_colors and geometry.version > version
    geometry.colors = None
    assert geometry.colors is None
    geometry.colors = RGB[::-1]
    np.testing.assert_array_equal(geometry.colors[:, :3], RGB[::-1])
    with pytest.raises(lc.ValidationError, match="Geometry.colors is read-only"):
        geometry.colors[0] = 1.0
    with pytest.raises(lc.ValidationError, match=r"colors: expected 3 rows"):
        geometry.colors = RGB[:2]
    with pytest.raises(lc.ValidationError, match=r"colors: row 1 .* expected values >= 0"):
        geometry.colors = [[1, 1, 1], [-1, 0, 0], [0, 0, 0]]
    with pytest.raises(lc.ValidationError, match=r"colors: expected finite numbers"):
        geometry.colors = [[1, 1, 1], [np.nan, 0, 0], [0, 0, 0]]
    geometry.positions = np.zeros((6, 3))  # a new vertex count drops them
    assert geometry.colors is None


def _colored_quad(tmp_path, colors, component=None, normalized=False, normals=True):
    builder = GltfBuilder()
    positions, quad_normals, _, _, indices = quad()
    mesh = builder.mesh(positions, indices, quad_normals if normals else None)
    accessor = (
        builder.accessor(colors)
        if component is None
        else builder.accessor(colors, component, normalized=normalized)
    )
    builder.gltf.meshes[mesh].primitives[0].attributes.COLOR_0 = accessor
    builder.node(mesh=mesh)
    return builder.save_glb(tmp_path / "colors.glb")


def test_gltf_color_0_float_and_normalized(tmp_path, recwarn):
    rgba = np.array([[1, 0, 0, 1], [0, 1, 0, 0.5], [0, 0, 1, 1], [1, 1, 1, 0]], np.float32)
    geometry = lc.load_gltf(_colored_quad(tmp_path, rgba)).nodes[0].geometry
    np.testing.assert_array_equal(geometry.colors, rgba)
    rgb8 = np.array([[255, 0, 0], [0, 255, 0], [0, 0, 255], [51, 102, 153]], np.uint8)
    geometry = lc.load_gltf(_colored_quad(tmp_path, rgb8, UBYTE, True)).nodes[0].geometry
    np.testing.assert_allclose(geometry.colors[:, :3], rgb8 / 255.0, rtol=1e-6)
    np.testing.assert_array_equal(geometry.colors[:, 3], 1.0)
    rgb16 = (rgb8.astype(np.uint16) * 257).astype(np.uint16)
    geometry = lc.load_gltf(_colored_quad(tmp_path, rgb16, USHORT, True)).nodes[0].geometry
    np.testing.assert_allclose(geometry.colors[:, :3], rgb8 / 255.0, rtol=1e-6)
    assert not [w for w in recwarn if "colour" in str(w.message)]


def test_gltf_colors_follow_flat_normals(tmp_path):
    """Without NORMAL the triangles' corners are split: the colours are split with them."""
    rgba = np.array([[1, 0, 0, 1], [0, 1, 0, 1], [0, 0, 1, 1], [1, 1, 0, 1]], np.float32)
    geometry = lc.load_gltf(_colored_quad(tmp_path, rgba, normals=False)).nodes[0].geometry
    corners = np.array([0, 1, 2, 0, 2, 3])
    np.testing.assert_array_equal(geometry.colors, rgba[corners])


def test_gltf_bad_colors_are_named(tmp_path):
    plain = np.full((4, 3), 200, np.uint8)
    with pytest.raises(lc.ValidationError, match=r"COLOR_0: vertex colours must be floats"):
        lc.load_gltf(_colored_quad(tmp_path, plain, UBYTE, False))
    negative = np.array([[1, 0, 0], [0, -1, 0], [0, 0, 1], [1, 1, 1]], np.float32)
    with pytest.raises(lc.ValidationError, match=r"COLOR_0: colour components must be >= 0"):
        lc.load_gltf(_colored_quad(tmp_path, negative))


PLY = """ply
format ascii 1.0
element vertex 3
property float x
property float y
property float z
property uchar red
property uchar green
property uchar blue
element face 1
property list uchar int vertex_indices
end_header
0 0 0 255 0 0
1 0 0 0 255 0
0 1 0 51 102 153
3 0 1 2
"""


def test_ply_and_obj_vertex_colors_through_trimesh(tmp_path):
    expected = np.array([[255, 0, 0], [0, 255, 0], [51, 102, 153]]) / 255.0
    (tmp_path / "c.ply").write_text(PLY)
    geometry = lc.geometry.load(tmp_path / "c.ply")
    np.testing.assert_allclose(geometry.colors[:, :3], expected, rtol=1e-6)
    obj = "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0.2 0.4 0.6\nf 1 2 3\n"
    (tmp_path / "c.obj").write_text(obj)
    geometry = lc.geometry.load(tmp_path / "c.obj")
    np.testing.assert_allclose(geometry.colors[:, :3], expected, atol=1 / 255)
    (tmp_path / "plain.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    assert lc.geometry.load(tmp_path / "plain.obj").colors is None
