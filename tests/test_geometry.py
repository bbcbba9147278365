"""Procedural primitives: normals, winding, uvs, bounds, closedness and argument validation."""

from __future__ import annotations

import math

import numpy as np
import pytest

import luciole as lc
from luciole.errors import ValidationError
from luciole.geometry import box, cone, cylinder, plane, sphere, torus

ALL = {
    "plane": lambda: plane(2.0, 3.0, 4, 5),
    "box": lambda: box(2.0, 3.0, 4.0),
    "sphere": lambda: sphere(1.5, 24, 12),
    "cylinder": lambda: cylinder(0.5, 2.0, 16),
    "cylinder_open": lambda: cylinder(0.5, 2.0, 16, caps=False),
    "cone": lambda: cone(0.75, 1.5, 20),
    "cone_open": lambda: cone(0.75, 1.5, 20, cap=False),
    "torus": lambda: torus(2.0, 0.5, 24, 12),
}
CLOSED = ["box", "sphere", "cylinder", "cone", "torus"]


def face_normals(g):
    p = g.positions.astype(np.float64)
    t = g.indices.astype(np.int64)
    return np.cross(p[t[:, 1]] - p[t[:, 0]], p[t[:, 2]] - p[t[:, 0]])


def signed_volume(g):
    p = g.positions.astype(np.float64)[g.indices.astype(np.int64)]
    return float(np.einsum("ij,ij->i", p[:, 0], np.cross(p[:, 1], p[:, 2])).sum() / 6.0)


@pytest.mark.parametrize("name", ALL)
def test_arrays_are_well_formed(name):
    g = ALL[name]()
    assert g.positions.dtype == np.float32 and g.indices.dtype == np.uint32
    assert g.normals.shape == g.positions.shape and g.uvs.shape == (g.vertex_count, 2)
    assert np.isfinite(g.positions).all() and np.isfinite(g.normals).all()
    # every vertex is used by some triangle
    assert np.array_equal(np.unique(g.indices), np.arange(g.vertex_count))


@pytest.mark.parametrize("name", ALL)
def test_normals_are_unit_length(name):
    g = ALL[name]()
    np.testing.assert_allclose(np.linalg.norm(g.normals, axis=1), 1.0, atol=1e-6)


@pytest.mark.parametrize("name", ALL)
def test_winding_agrees_with_vertex_normals(name):
    g = ALL[name]()
    fn = face_normals(g)
    area = np.linalg.norm(fn, axis=1)
    assert area.min() > 1e-9, "degenerate triangle"
    fn /= area[:, None]
    for k in range(3):
        cosines = np.einsum("ij,ij->i", fn, g.normals[g.indices[:, k]])
        assert cosines.min() > 0.5, f"corner {k}: a triangle is wound against its normals"


@pytest.mark.parametrize("name", ALL)
def test_texture_space_is_in_range_and_not_mirrored(name):
    g = ALL[name]()
    assert g.uvs.min() >= 0.0 and g.uvs.max() <= 1.0
    uv = g.uvs.astype(np.float64)[g.indices.astype(np.int64)]
    e1, e2 = uv[:, 1] - uv[:, 0], uv[:, 2] - uv[:, 0]
    assert (e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]).min() > 0.0


@pytest.mark.parametrize("name", ["box", "sphere", "cylinder", "cone", "cone_open"])
def test_convex_normals_point_outward(name):
    g = ALL[name]()
    centre = g.positions.mean(axis=0) * 0  # every primitive is centred at the origin
    assert np.einsum("ij,ij->i", g.normals, g.positions - centre).min() > 0.0


@pytest.mark.parametrize("name", CLOSED)
def test_closed_shapes_are_watertight_with_positive_volume(name):
    g = ALL[name]()
    edges = np.concatenate([g.indices[:, [0, 1]], g.indices[:, [1, 2]], g.indices[:, [2, 0]]])
    # weld duplicated seam/pole/edge vertices by position, then every directed edge must be
    # matched by exactly one opposite edge (closed and consistently wound)
    _, weld = np.unique(np.round(g.positions, 5), axis=0, return_inverse=True)
    e = weld.reshape(-1)[edges]
    e = e[e[:, 0] != e[:, 1]]
    forward = {tuple(x) for x in e.tolist()}
    assert len(forward) == len(e), "an edge is used twice in the same direction"
    assert all((b, a) in forward for a, b in forward), "an edge has no opposite: not closed"
    assert signed_volume(g) > 0.0


@pytest.mark.parametrize(
    ("shape", "exact"),
    [
        (box(2.0, 3.0, 4.0), 2.0 * 3.0 * 4.0),
        (sphere(1.5, 128, 64), 4.0 / 3.0 * math.pi * 1.5**3),
        (cylinder(0.5, 2.0, 128), math.pi * 0.5**2 * 2.0),
        (cone(0.75, 1.5, 128), math.pi * 0.75**2 * 1.5 / 3.0),
        (torus(2.0, 0.5, 128, 64), 2.0 * math.pi**2 * 2.0 * 0.5**2),
    ],
    ids=["box", "sphere", "cylinder", "cone", "torus"],
)
def test_enclosed_volume_matches_the_analytic_shape(shape, exact):
    # fine tessellations: an inscribed polygon loses O(1/n^2) of the volume
    assert signed_volume(shape) == pytest.approx(exact, rel=0.005)


@pytest.mark.parametrize(
    ("name", "low", "high"),
    [
        ("plane", (-1.0, 0.0, -1.5), (1.0, 0.0, 1.5)),
        ("box", (-1.0, -1.5, -2.0), (1.0, 1.5, 2.0)),
        ("sphere", (-1.5, -1.5, -1.5), (1.5, 1.5, 1.5)),
        ("cylinder", (-0.5, -1.0, -0.5), (0.5, 1.0, 0.5)),
        ("cone", (-0.75, -0.75, -0.75), (0.75, 0.75, 0.75)),
        ("torus", (-2.5, -0.5, -2.5), (2.5, 0.5, 2.5)),
    ],
)
def test_bounds_match_sizes(name, low, high):
    np.testing.assert_allclose(ALL[name]().bounds, [low, high], atol=1e-6)


def test_plane_faces_up_with_grid_resolution():
    g = plane(2.0, 3.0, 4, 5)
    assert g.vertex_count == 5 * 6 and g.triangle_count == 2 * 4 * 5
    np.testing.assert_array_equal(g.normals, np.tile([0, 1, 0], (g.vertex_count, 1)))
    assert (face_normals(g)[:, 1] > 0).all()
    # u grows with x; v = 0 on the near edge (+Z) and 1 on the far edge (-Z)
    np.testing.assert_allclose(g.uvs[:, 0], g.positions[:, 0] / 2.0 + 0.5, atol=1e-6)
    np.testing.assert_allclose(g.uvs[:, 1], 0.5 - g.positions[:, 2] / 3.0, atol=1e-6)


def test_box_has_flat_faces_and_full_texture_per_face():
    g = box(2.0, 3.0, 4.0)
    assert g.vertex_count == 24 and g.triangle_count == 12
    for t in g.indices:
        n = g.normals[t]
        assert (n == n[0]).all(), "box normals must be per face"
        assert abs(n[0]).sum() == 1.0  # axis aligned
    for quad in range(6):
        uv = g.uvs[4 * quad : 4 * quad + 4]
        assert {tuple(x) for x in uv.tolist()} == {(0, 0), (1, 0), (1, 1), (0, 1)}
    # the vertices of each face lie on the face plane
    half = np.array([1.0, 1.5, 2.0])
    np.testing.assert_allclose((g.positions * g.normals).sum(axis=1), (abs(g.normals) @ half))


def test_sphere_normals_are_radial_and_positions_on_the_surface():
    g = sphere(2.0, 8, 4)
    assert g.vertex_count == 9 * 3 + 2 * 8 and g.triangle_count == 2 * 8 * 3
    np.testing.assert_allclose(np.linalg.norm(g.positions, axis=1), 2.0, rtol=1e-6)
    np.testing.assert_allclose(g.normals, g.positions / 2.0, atol=1e-6)
    south = g.positions[:, 1] == g.positions[:, 1].min()
    assert (g.uvs[south, 1] == 0.0).all() and (g.positions[south, 1] == -2.0).all()


def test_cylinder_caps_are_flat_and_separate_from_the_side():
    g = cylinder(1.0, 2.0, 12)
    top = np.isclose(g.normals[:, 1], 1.0)
    bottom = np.isclose(g.normals[:, 1], -1.0)
    side = np.isclose(g.normals[:, 1], 0.0, atol=1e-6)
    assert top.sum() == bottom.sum() == 12 + 2 and side.sum() == 2 * 13
    np.testing.assert_allclose(g.positions[top, 1], 1.0)
    np.testing.assert_allclose(g.positions[bottom, 1], -1.0)
    radial = g.positions[side] * [1, 0, 1]
    np.testing.assert_allclose(g.normals[side], radial, atol=1e-6)
    assert cylinder(1.0, 2.0, 12, caps=False).vertex_count == 2 * 13


def test_cone_side_normals_are_perpendicular_to_the_slant():
    r, h = 0.75, 1.5
    g = cone(r, h, 20, cap=False)
    apex = np.array([0.0, h / 2, 0.0])
    base = g.positions[:, 1] < 0
    slant = apex - g.positions[base]
    np.testing.assert_allclose(np.einsum("ij,ij->i", slant, g.normals[base]), 0.0, atol=1e-6)
    np.testing.assert_allclose(g.normals[:, 1], r / math.hypot(r, h), atol=1e-6)
    assert (g.positions[~base] == apex).all()
    # each apex vertex carries the normal of the middle of its facet
    for t in g.indices:
        corner_is_apex = ~base[t]
        mid = g.normals[t[~corner_is_apex]].sum(axis=0)
        mid[1] = 0.0
        horizontal = g.normals[t[corner_is_apex][0]] * [1, 0, 1]
        np.testing.assert_allclose(np.cross(mid, horizontal), 0.0, atol=1e-6)
        assert mid @ horizontal > 0
    assert g.vertex_count == 21 + 20 and g.triangle_count == 20


def test_torus_normals_point_away_from_the_tube_centre():
    g = torus(2.0, 0.5, 24, 12)
    p = g.positions.astype(np.float64)
    ring = p * [1, 0, 1]
    ring *= 2.0 / np.linalg.norm(ring, axis=1, keepdims=True)
    np.testing.assert_allclose(np.linalg.norm(p - ring, axis=1), 0.5, rtol=1e-5)
    np.testing.assert_allclose(g.normals, (p - ring) / 0.5, atol=1e-5)


BAD_ARGS = [
    (plane, {"width": 0.0}),
    (plane, {"depth": -1.0}),
    (plane, {"width": float("nan")}),
    (plane, {"width_segments": 0}),
    (plane, {"depth_segments": 1.5}),
    (box, {"height": 0.0}),
    (box, {"depth": float("inf")}),
    (box, {"width": "wide"}),
    (sphere, {"radius": -1.0}),
    (sphere, {"segments": 2}),
    (sphere, {"rings": 1}),
    (sphere, {"segments": True}),
    (cylinder, {"radius": float("nan")}),
    (cylinder, {"segments": 2}),
    (cylinder, {"caps": "yes"}),
    (cone, {"height": 0.0}),
    (cone, {"segments": 2}),
    (torus, {"minor_radius": 0.0}),
    (torus, {"minor_radius": 1.0}),
    (torus, {"major_segments": 2}),
    (torus, {"minor_segments": 2}),
]


@pytest.mark.parametrize(("factory", "kwargs"), BAD_ARGS)
def test_invalid_arguments_raise_validation_error_naming_the_argument(factory, kwargs):
    with pytest.raises(ValidationError, match=next(iter(kwargs))):
        factory(**kwargs)


def test_public_usage_through_the_package():
    ground = lc.geometry.plane(width=20.0, depth=20.0)
    np.testing.assert_allclose(ground.bounds[:, [0, 2]], [[-10, -10], [10, 10]])
    assert lc.geometry.box(20.0, 0.2, 20.0).bounds[1, 1] == pytest.approx(0.1)
    assert lc.geometry.sphere(2.0).bounds[1, 0] == pytest.approx(2.0)
    assert sphere() is not sphere()  # fresh geometry each call


# -- the bundled monkey head --------------------------------------------------------------------


def test_monkey_has_the_converted_mesh():
    g = lc.geometry.monkey()
    assert (g.vertex_count, g.triangle_count) == (7872, 3936) and g.name == "monkey"
    np.testing.assert_allclose(np.linalg.norm(g.normals, axis=1), 1.0, atol=1e-5)
    assert g.uvs.min() >= 0.0 and g.uvs.max() <= 1.0 and g.uvs.std() > 0.1
    low, high = g.bounds
    assert 2.6 < high[0] - low[0] < 2.7  # ear to ear
    np.testing.assert_allclose((low + high) / 2, 0.0, atol=0.05)  # centred
    fn = face_normals(g)
    agree = np.einsum("ij,ij->i", fn, g.normals[g.indices].mean(axis=1)) > 0
    assert agree.all(), "counter-clockwise front faces"


def test_monkey_is_upright_and_faces_plus_z():
    g = lc.geometry.monkey()
    p = g.positions
    ears = np.abs(p[:, 0]) > 1.1
    assert p[ears, 2].mean() < -0.2, "the ears sit behind the face"
    assert p[ears, 1].mean() > 0.1, "the ears sit in the upper half: +Y is up"
    front = p[:, 2] > 0.5
    assert g.normals[front, 2].mean() > 0.5, "the face looks toward +Z"


def test_monkey_returns_independent_geometry():
    a, b = lc.geometry.monkey(), lc.geometry.monkey()
    assert a is not b and a.id != b.id
    a.positions = np.zeros_like(a.positions)
    assert np.abs(b.positions).max() > 1.0
    assert np.abs(lc.geometry.monkey().positions).max() > 1.0


def test_monkey_asset_and_licence_are_package_data():
    from importlib import resources

    assets = resources.files("luciole") / "assets"
    assert (assets / "suzanne.npz").is_file()
    notice = (assets / "SUZANNE-LICENSE.txt").read_text(encoding="utf-8")
    assert "@gsimone/suzanne" in notice and "ISC" in notice


def test_monkey_is_smooth_by_default_and_flat_on_request():
    smooth, flat = lc.geometry.monkey(), lc.geometry.monkey(smooth=False)
    p, i = flat.positions, flat.indices
    face = np.cross(p[i[:, 1]] - p[i[:, 0]], p[i[:, 2]] - p[i[:, 0]])
    face /= np.linalg.norm(face, axis=1, keepdims=True)
    flat_agreement = np.sum(flat.normals[i[:, 0]] * face, axis=1).mean()
    smooth_agreement = np.sum(smooth.normals[i[:, 0]] * face, axis=1).mean()
    assert flat_agreement > 0.99 > smooth_agreement > 0.8
    # Vertices at one position share one smooth normal, whatever their split.
    key = np.round(smooth.positions, 5)
    _, first, where = np.unique(key, axis=0, return_index=True, return_inverse=True)
    np.testing.assert_allclose(smooth.normals, smooth.normals[first][where.reshape(-1)], atol=1e-6)
