"""Outline settings (pure data), the welded hull mesh and the clip-space extrusion (NumPy)."""

from __future__ import annotations

import numpy as np
import pytest

import luciole as lc
from luciole.errors import AnimationError, ValidationError
from luciole.math.transforms import perspective
from luciole.reference.outline import extrude_clip_position
from luciole.render.hull_mesh import weld_for_outline


def test_outline_defaults_and_repr():
    outline = lc.Outline()
    assert outline.method == "hull" and outline.width == 2.0 and outline.visible
    assert outline.color.tolist() == [0.0, 0.0, 0.0]
    assert "hull" in repr(outline)
    assert not lc.Outline(width=0).visible
    assert not lc.Outline(enabled=False).visible


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"width": -1.0}, "Outline.width"),
        ({"width": 33.0}, "Outline.width"),
        ({"width": float("nan")}, "Outline.width"),
        ({"method": "sobel"}, "Outline.method"),
        ({"method": None}, "Outline.method"),
        ({"color": (0, -1, 0)}, "Outline.color"),
        ({"color": (0, 0)}, "Outline.color"),
        ({"enabled": 1}, "Outline.enabled"),
    ],
)
def test_outline_rejects_bad_values_naming_the_parameter(kwargs, name):
    with pytest.raises(ValidationError, match=name):
        lc.Outline(**kwargs)


def test_outline_width_and_colour_are_keyframable():
    outline = lc.Outline(width=1.0)
    outline.animate("width", [0.0, 2.0], [1.0, 5.0])
    outline.animate("color", [0.0, 2.0], [(0, 0, 0), (1, 0.5, 0)])
    outline.evaluate_animation(1.0)
    assert outline.width == pytest.approx(3.0)
    assert outline.color.tolist() == pytest.approx([0.5, 0.25, 0.0])
    with pytest.raises(AnimationError, match="width"):
        outline.animate("width", [0.0, 1.0], [1.0, -2.0])


def test_scene_evaluation_reaches_mesh_outlines():
    scene = lc.Scene()
    mesh = scene.add(lc.Mesh(lc.geometry.box()))
    mesh.outline = lc.Outline(width=1.0)
    mesh.outline.animate("width", [0.0, 1.0], [1.0, 3.0])
    lc.evaluate_scene(scene, 0.5)
    assert mesh.outline.width == pytest.approx(2.0)


def test_weld_merges_box_corners_into_diagonal_normals():
    box = lc.geometry.box(2.0, 2.0, 2.0)
    assert box.vertex_count == 24  # one vertex per face corner, face normals
    hull = weld_for_outline(box.positions, box.normals, box.indices)
    assert hull.positions.shape == (8, 3) and hull.smooth_normals.shape == (8, 3)
    expected = np.sign(hull.positions) / np.sqrt(3.0)
    np.testing.assert_allclose(hull.smooth_normals, expected, atol=1e-6)
    assert hull.indices.shape == box.indices.shape and hull.indices.max() == 7
    # Same triangles, only re-indexed.
    np.testing.assert_allclose(hull.positions[hull.indices], box.positions[box.indices])


def test_weld_closes_the_sphere_seam_and_keeps_smooth_normals():
    sphere = lc.geometry.sphere(1.0)
    hull = weld_for_outline(sphere.positions, sphere.normals, sphere.indices)
    assert len(hull.positions) < sphere.vertex_count
    # A closed mesh: every edge is shared by exactly two triangles.
    tri = hull.indices.astype(np.int64)
    keep = (tri[:, 0] != tri[:, 1]) & (tri[:, 1] != tri[:, 2]) & (tri[:, 0] != tri[:, 2])
    edges = np.sort(np.concatenate([tri[keep][:, [0, 1]], tri[keep][:, [1, 2]],
                                    tri[keep][:, [2, 0]]]), axis=1)  # fmt: skip
    _, counts = np.unique(edges, axis=0, return_counts=True)
    assert np.all(counts == 2)
    radial = hull.positions / np.linalg.norm(hull.positions, axis=1, keepdims=True)
    np.testing.assert_allclose(hull.smooth_normals, radial, atol=1e-3)


def test_weld_of_a_two_sided_sheet_falls_back_to_the_own_normal():
    positions = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]] * 2, np.float32)
    normals = np.array([[0, 0, 1]] * 3 + [[0, 0, -1]] * 3, np.float32)
    hull = weld_for_outline(positions, normals, np.array([[0, 1, 2], [3, 5, 4]]))
    assert len(hull.positions) == 3
    assert np.all(np.isfinite(hull.smooth_normals))
    np.testing.assert_allclose(np.linalg.norm(hull.smooth_normals, axis=1), 1.0, atol=1e-6)


@pytest.mark.parametrize("width", [1.0, 2.5, 6.0])
def test_extrusion_moves_the_projected_vertex_by_the_width_in_pixels(width):
    viewport = np.array([200.0, 100.0])
    projection = perspective(50.0, 2.0, 0.1, 100.0)
    rng = np.random.default_rng(3)
    for _ in range(20):
        point = np.array([*rng.uniform(-1.5, 1.5, 2), -rng.uniform(3.0, 8.0), 1.0])
        normal = np.array([*rng.normal(size=3), 0.0])
        normal[:3] /= np.linalg.norm(normal[:3])
        clip, clip_normal = projection @ point, projection @ normal
        moved = extrude_clip_position(clip, clip_normal, width, viewport)
        pixels = (moved[:2] / moved[3] - clip[:2] / clip[3]) / 2.0 * viewport
        assert np.linalg.norm(pixels) == pytest.approx(width, rel=1e-9)
        assert moved[2] == clip[2] and moved[3] == clip[3]  # depth unchanged
        # ... in the direction the normal projects to on screen
        step = projection @ (point + 1e-5 * normal)
        towards = (step[:2] / step[3] - clip[:2] / clip[3]) * viewport
        cosine = pixels @ towards / np.linalg.norm(pixels) / np.linalg.norm(towards)
        assert cosine == pytest.approx(1.0, abs=1e-6)


def test_extrusion_leaves_a_vertex_whose_normal_faces_the_camera():
    clip = np.array([0.0, 0.0, 0.5, 1.0])
    moved = extrude_clip_position(clip, np.array([0.0, 0.0, 1.0, 0.0]), 3.0, (64, 64))
    np.testing.assert_array_equal(moved, clip)
