"""Geometry.tangents: computed from positions and uvs (MikkTSpace on usual meshes) or given."""

from __future__ import annotations

import numpy as np
import pytest

import luciole as lc
from luciole.geometry.tangents import vertex_tangents


def _angle_degrees(a, b):
    a = a / np.linalg.norm(a, axis=-1, keepdims=True)
    b = b / np.linalg.norm(b, axis=-1, keepdims=True)
    return np.degrees(np.arccos(np.clip(np.sum(a * b, axis=-1), -1, 1)))


def test_sphere_tangents_follow_analytic_dp_du():
    """P = r (sin t sin p, cos t, sin t cos p), p = 2 pi u + pi: dP/du ~ (cos p, 0, -sin p)."""
    g = lc.geometry.sphere(2.0, segments=48, rings=24)
    t = g.tangents
    assert t.shape == (g.vertex_count, 4) and t.dtype == np.float32
    p = g.positions.astype(np.float64)
    away_from_poles = np.abs(p[:, 1]) < 0.95 * 2.0
    phi = np.arctan2(p[:, 0], p[:, 2])
    analytic = np.stack([np.cos(phi), np.zeros_like(phi), -np.sin(phi)], axis=-1)
    error = _angle_degrees(t[:, :3].astype(np.float64), analytic)
    seam = (g.uvs[:, 0] == 0.0) | (g.uvs[:, 0] == 1.0)
    assert error[away_from_poles & ~seam].max() < 0.5
    # A seam vertex sees the cells on one side only: their chords turn by half a cell.
    assert error[away_from_poles & seam].max() < 360 / 48 / 2
    assert np.all(t[:, 3] == 1.0)  # dP/dv points to the north pole: right-handed
    # unit and perpendicular to the normal everywhere, poles included
    np.testing.assert_allclose(np.linalg.norm(t[:, :3], axis=1), 1.0, atol=1e-5)
    assert np.abs(np.sum(t[:, :3] * g.normals, axis=1)).max() < 1e-5


def test_plane_and_box_tangents_point_along_u():
    plane = lc.geometry.plane(2.0, 3.0, 2, 2)
    np.testing.assert_allclose(plane.tangents, np.tile([1, 0, 0, 1], (plane.vertex_count, 1)),
                               atol=1e-6)  # fmt: skip
    box = lc.geometry.box()
    # each face: u grows along the face's texture right (primitives._unit_box)
    right = {(1, 0, 0): (0, 0, -1), (-1, 0, 0): (0, 0, 1), (0, 1, 0): (1, 0, 0),
             (0, -1, 0): (1, 0, 0), (0, 0, 1): (1, 0, 0), (0, 0, -1): (-1, 0, 0)}  # fmt: skip
    for normal, tangent in zip(box.normals, box.tangents, strict=True):
        np.testing.assert_allclose(tangent[:3], right[tuple(int(c) for c in normal)], atol=1e-6)
        assert tangent[3] == 1.0


def test_mirrored_uvs_give_negative_handedness():
    """u growing along -X on a +Y plane: T = -X, B = dP/dv = -Z still, and
    cross(N, T) = +Y x -X = +Z is opposite to B: w = -1."""
    g = lc.geometry.plane()
    mirrored = g.uvs.copy()
    mirrored[:, 0] = 1.0 - mirrored[:, 0]
    g.uvs = mirrored
    np.testing.assert_allclose(g.tangents[:, :3], np.tile([-1, 0, 0], (4, 1)), atol=1e-6)
    assert np.all(g.tangents[:, 3] == -1.0)
    # the frame rebuilt as the vertex stage does gives back dP/dv
    n, t = g.normals[0], g.tangents[0]
    np.testing.assert_allclose(t[3] * np.cross(n, t[:3]), [0, 0, -1], atol=1e-6)


def test_given_tangents_are_kept_and_normalized():
    g = lc.geometry.plane()
    given = np.tile([0.0, 0.0, 3.0, -0.5], (4, 1))
    h = lc.geometry.Geometry(g.positions, g.normals, g.uvs, g.indices, tangents=given)
    assert h.tangents_given
    np.testing.assert_array_equal(h.tangents, np.tile([0, 0, 1, -1], (4, 1)))
    h.positions = h.positions * 2.0  # same vertex count: kept, like given normals
    assert h.tangents_given
    h.tangents = np.tile([1.0, 0.0, 0.0], (4, 1))  # three columns: w = 1
    np.testing.assert_array_equal(h.tangents, np.tile([1, 0, 0, 1], (4, 1)))
    assert not lc.geometry.plane().tangents_given


def test_computed_tangents_follow_new_uvs():
    g = lc.geometry.plane()
    before = g.tangents.copy()
    swapped = g.uvs[:, ::-1].copy()  # u now grows along -Z
    g.uvs = swapped
    assert not np.array_equal(before, g.tangents)
    np.testing.assert_allclose(g.tangents[:, :3], np.tile([0, 0, -1], (4, 1)), atol=1e-6)


@pytest.mark.parametrize(
    "tangents, message",
    [
        (np.zeros((4, 4)), "row 0 is a zero vector"),
        (np.ones((3, 4)), "expected 4 rows"),
        (np.full((4, 4), np.nan), "finite"),
        (np.ones((4, 2)), "shape"),
    ],
)
def test_bad_tangents_are_refused(tangents, message):
    g = lc.geometry.plane()
    with pytest.raises(lc.ValidationError, match=message):
        lc.geometry.Geometry(g.positions, g.normals, g.uvs, g.indices, tangents=tangents)


def test_has_uvs_and_tangents_without_uvs():
    g = lc.geometry.plane()
    bare = lc.geometry.Geometry(g.positions, g.normals, None, g.indices)
    assert g.has_uvs and not bare.has_uvs
    t = bare.tangents  # no usable uv triangle: any unit vector perpendicular to N
    np.testing.assert_allclose(np.sum(t[:, :3] * bare.normals, axis=1), 0.0, atol=1e-6)
    bare.positions = bare.positions + 1.0
    assert not bare.has_uvs


def test_tangents_are_read_only():
    g = lc.geometry.sphere(1.0, 8, 4)
    with pytest.raises(lc.ValidationError, match="Geometry.tangents is read-only"):
        g.tangents[0] = 0.0


def test_vertex_tangents_of_a_sheared_chart():
    """dP/du of one triangle with a non-orthogonal chart: T along the solved dP/du."""
    positions = np.array([[0, 0, 0], [1, 0, 0], [0, 0, -1]], float)
    normals = np.tile([0.0, 1.0, 0.0], (3, 1))
    uvs = np.array([[0, 0], [1, 0.5], [0, 1]], float)  # P = u * (1,0,0) + (v - u/2) * (0,0,-1)
    t = vertex_tangents(positions, normals, uvs, [[0, 1, 2]])
    expected = np.array([1.0, 0.0, 0.5]) / np.sqrt(1.25)  # dP/du = (1, 0, 0.5)
    np.testing.assert_allclose(t[:, :3], np.tile(expected, (3, 1)), atol=1e-6)
    assert np.all(t[:, 3] == 1.0)
