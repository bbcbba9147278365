"""Frustum tests, face-culling rules, closed-geometry detection and draw batches (no GL)."""

from __future__ import annotations

import numpy as np
import pytest

import luciole as lc
from luciole.geometry.geometry import Geometry, is_closed
from luciole.render import visibility
from luciole.render.batching import build_batches, instance_records
from luciole.render.frame_state import DrawItem, build_frame_state


def _camera():
    return lc.PerspectiveCamera(fov=60.0, position=(0, 0, 5), target=(0, 0, 0), near=0.1, far=50)


def _view_projection(aspect=1.0):
    camera = _camera()
    return camera.projection_matrix(aspect) @ camera.view_matrix


def test_frustum_planes_contain_the_view_and_exclude_what_is_behind():
    planes = visibility.frustum_planes(_view_projection())
    inside = visibility.in_frustum(planes, np.array([[0.0, 0, 0], [0, 0, 5.5], [0, 0, -50]]),
                                   np.array([0.0, 0.0, 0.0]))  # fmt: skip
    assert inside.tolist() == [True, False, False]  # origin in; behind the eye; past far


@pytest.mark.parametrize("gap, seen", [(-0.01, True), (0.01, False)])
def test_a_sphere_just_inside_a_side_plane_is_kept_and_just_outside_is_culled(gap, seen):
    # The right plane at depth 5 is at x = 5 tan(30 deg); place a unit sphere touching it.
    x_edge = 5.0 * np.tan(np.radians(30.0))
    distance = 1.0 / np.cos(np.radians(30.0))  # the sphere's centre offset along x
    centre = np.array([[x_edge + distance + gap / np.cos(np.radians(30.0)), 0.0, 0.0]])
    inside = visibility.in_frustum(visibility.frustum_planes(_view_projection()), centre,
                                   np.array([1.0]))  # fmt: skip
    assert bool(inside[0]) is seen


def test_world_spheres_cover_scaled_sheared_and_rotated_vertices():
    rng = np.random.default_rng(0)
    points = rng.normal(size=(200, 3))
    centre = points.mean(axis=0)
    radius = np.linalg.norm(points - centre, axis=1).max()
    for _ in range(20):
        model = np.eye(4)
        model[:3, :3] = rng.normal(size=(3, 3))  # any linear map, shear included
        model[:3, 3] = rng.normal(size=3)
        centres, radii = visibility.world_spheres(model[None], centre[None], np.array([radius]))
        moved = points @ model[:3, :3].T + model[:3, 3]
        assert np.linalg.norm(moved - centres[0], axis=1).max() <= radii[0] * (1 + 1e-9)


def test_near_reach_is_the_distance_to_the_near_rectangle_corners():
    reach = visibility.near_reach(_view_projection(aspect=1.0), np.array([0.0, 0.0, 5.0]))
    half = 0.1 * np.tan(np.radians(30.0))
    assert reach == pytest.approx(np.sqrt(0.1**2 + 2 * half**2))


@pytest.mark.parametrize(
    "side, closed, outside, culled",
    [(None, True, True, "back"), (None, True, False, None), (None, False, True, None),
     ("front", False, False, "back"), ("back", True, True, "front"), ("both", True, True, None)],
)  # fmt: skip
def test_cull_faces_rules(side, closed, outside, culled):
    assert visibility.cull_faces(side, closed, outside) == culled


@pytest.mark.parametrize(
    "make, closed",
    [(lambda: lc.geometry.box(), True), (lambda: lc.geometry.sphere(), True),
     (lambda: lc.geometry.sphere(1, 8, 4), True), (lambda: lc.geometry.torus(), True),
     (lambda: lc.geometry.cylinder(), True), (lambda: lc.geometry.cylinder(caps=False), False),
     (lambda: lc.geometry.cone(), True), (lambda: lc.geometry.cone(cap=False), False),
     (lambda: lc.geometry.plane(), False), (lambda: lc.geometry.monkey(), False)],
)  # fmt: skip
def test_primitives_declare_closedness_that_detection_confirms(make, closed):
    geometry = make()
    assert geometry.closed is closed
    assert is_closed(geometry.positions, geometry.indices) is closed


def test_detection_refuses_inside_out_holed_and_inconsistent_meshes():
    box = lc.geometry.box()
    assert Geometry(box.positions, box.normals, box.uvs, box.indices).closed  # detected
    inside_out = Geometry(box.positions, None, None, box.indices[:, ::-1])
    assert not inside_out.closed
    holed = Geometry(box.positions, None, None, box.indices[:-1])
    assert not holed.closed
    flipped_one = box.indices.copy()
    flipped_one[0] = flipped_one[0, ::-1]
    assert not Geometry(box.positions, None, None, flipped_one).closed


def test_closed_can_be_set_and_is_detected_again_after_new_arrays():
    box = lc.geometry.box()
    box.closed = False
    assert box.closed is False
    box.set_arrays(box.positions, box.normals, box.uvs, box.indices)
    assert box.closed is True


def test_material_side_is_validated_and_copied():
    material = lc.PhongMaterial(side="back")
    assert material.side == "back" and material.copy().side == "back"
    assert lc.ToonMaterial(side="both").copy().side == "both"
    with pytest.raises(lc.ValidationError, match="PhongMaterial.side: expected one of"):
        lc.PhongMaterial(side="outside")


def _item(mesh, depth, index):
    model = np.eye(4)
    model[2, 3] = -depth
    return DrawItem(mesh, model, np.eye(3), depth, "back", False)


def test_batches_group_shared_geometry_and_material_and_go_front_to_back():
    sphere, box = lc.geometry.sphere(), lc.geometry.box()
    gold, jade = lc.PhongMaterial(diffuse=(1, 1, 0)), lc.PhongMaterial(diffuse=(0, 1, 0))
    toon = lc.ToonMaterial()
    meshes = [lc.Mesh(sphere, gold), lc.Mesh(sphere, gold), lc.Mesh(box, gold),
              lc.Mesh(sphere, jade), lc.Mesh(sphere, gold), lc.Mesh(box, toon)]  # fmt: skip
    depths = [5.0, 1.0, 3.0, 2.0, 4.0, 0.5]
    items = [_item(m, d, i) for i, (m, d) in enumerate(zip(meshes, depths, strict=True))]
    records = instance_records(np.array([i.model for i in items]), np.eye(3)[None].repeat(6, 0))
    batches = build_batches(items, records, lambda m: type(m).__name__)
    # Toon (nearest program) first; then Phong: gold (nearest 1.0) before jade (2.0); inside
    # gold, the sphere batch (nearest 1.0) before the box (3.0); instances front to back.
    assert [b.items.tolist() for b in batches] == [[5], [1, 4, 0], [2], [3]]
    assert batches[1].instances[:, 25].tolist() == [1, 4, 0]  # draw-item index per instance
    separate = build_batches(items, records, lambda m: type(m).__name__, instancing=False)
    assert sorted(b.items.tolist() for b in separate) == [[i] for i in range(6)]


def test_transparent_materials_come_last_back_to_front_one_draw_each():
    sphere = lc.geometry.sphere()
    glass, gold = lc.PhongMaterial(opacity=0.5), lc.PhongMaterial()
    meshes = [lc.Mesh(sphere, glass), lc.Mesh(sphere, gold), lc.Mesh(sphere, glass)]
    items = [_item(m, d, i) for i, (m, d) in enumerate(zip(meshes, [1.0, 9.0, 3.0], strict=True))]
    records = instance_records(np.array([i.model for i in items]), np.eye(3)[None].repeat(3, 0))
    batches = build_batches(items, records, lambda m: "phong")
    assert [b.items.tolist() for b in batches] == [[1], [2], [0]]
    assert [b.transparent for b in batches] == [False, True, True]


def test_frame_state_culls_outside_meshes_and_resolves_faces():
    scene = lc.Scene()
    inside = scene.add(lc.Mesh(lc.geometry.box(), translation=(0, 0, 0)))
    scene.add(lc.Mesh(lc.geometry.box(), translation=(50, 0, 0)))
    mirrored = scene.add(lc.Mesh(lc.geometry.box(), translation=(1, 0, 0), scale=(-1, 1, 1)))
    plane = scene.add(lc.Mesh(lc.geometry.plane(), translation=(-1, 0, 0)))
    frame = build_frame_state(scene, _camera(), 1.0)
    assert frame.culled_count == 1
    faces = {id(item.mesh): (item.cull, item.mirrored) for item in frame.draw_items}
    assert faces[id(inside)] == ("back", False)
    assert faces[id(mirrored)] == ("back", True)
    assert faces[id(plane)] == (None, False)
    every = build_frame_state(scene, _camera(), 1.0, frustum_culling=False)
    assert len(every.draw_items) == 4 and every.culled_count == 0


def test_a_camera_inside_a_closed_mesh_draws_both_sides():
    scene = lc.Scene()
    scene.add(lc.Mesh(lc.geometry.box(20, 20, 20)))
    frame = build_frame_state(scene, _camera(), 1.0)
    assert frame.draw_items[0].cull is None
