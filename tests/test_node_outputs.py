"""Points, emitters, sprites and lines in the data outputs and pick, against the NumPy
reference (luciole.reference.points / .lines)."""

import numpy as np
import pytest

import luciole as lc
from luciole.reference.lines import segment_coverage
from luciole.reference.points import point_coverage, point_diameter_px, window_positions

W, H = 32, 24
OUTPUTS = ("id", "depth", "normal", "position", "instance")


def ortho_camera():
    # one world unit per pixel: window (x, y) = world (x + 16, y + 12); view axis -z
    return lc.OrthographicCamera(height=H, position=(0, 0, 10), target=(0, 0, 0))


def outputs(make_renderer, *nodes, camera=None):
    scene = lc.Scene(background=(0, 0, 0))
    scene.add(*nodes)
    renderer = make_renderer(W, H)
    return renderer, scene, renderer.render(scene, camera or ortho_camera(), outputs=OUTPUTS)


def pixel_centres():
    """World x, y of every pixel centre for the orthographic camera (row 0 at the top)."""
    x = np.arange(W) + 0.5 - W / 2
    y = (np.arange(H) + 0.5 - H / 2)[::-1]
    return np.meshgrid(x, y)


def test_screen_points_write_id_depth_position_normal_and_index(make_renderer):
    positions = [(-10.5, 5.5, 1.0), (-3, 4, -2.0), (4.5, -4.5, 0.5), (11, -6, 3.0)]
    points = lc.Points(positions, sizes=[3, 4, 5, 6], colors=(1, 0.5, 0.25), object_id=77)
    _, _, out = outputs(make_renderer, points)
    camera = ortho_camera()
    vp = camera.projection_matrix(W / H) @ camera.view_matrix
    xy, _ = window_positions(np.array(positions), vp, W, H)
    expected_index = np.full((H, W), -1)
    for k, (centre, size) in enumerate(zip(xy, [3, 4, 5, 6], strict=True)):
        expected_index[point_coverage(centre, size, W, H)] = k
    covered = expected_index >= 0
    np.testing.assert_array_equal(out["instance"], expected_index)
    np.testing.assert_array_equal(out["id"], np.where(covered, 77, 0))
    z = np.array(positions)[:, 2][expected_index]
    np.testing.assert_allclose(out["depth"][covered], (10 - z)[covered], atol=1e-5)
    assert np.isinf(out["depth"][~covered]).all()
    x, y = pixel_centres()
    np.testing.assert_allclose(out["position"][covered], np.stack([x, y, z], -1)[covered],
                               atol=1e-4)  # fmt: skip
    assert np.isnan(out["position"][~covered]).all()
    np.testing.assert_allclose(out["normal"][covered], np.tile([0, 0, 1.0], (covered.sum(), 1)),
                               atol=1e-6)  # fmt: skip
    assert (out["normal"][~covered] == 0).all()


def test_world_size_circles_in_perspective(make_renderer):
    camera = lc.PerspectiveCamera(fov=50, position=(0, 0, 6), target=(0, 0, 0))
    positions = np.array([(-1.5, 0.6, 0.0), (1.2, -0.4, -1.5)])
    points = lc.Points(positions, sizes=[1.2, 1.6], size_space="world", shape="circle",
                       translation=(0.1, 0, 0))  # fmt: skip
    _, _, out = outputs(make_renderer, points, camera=camera)
    world = positions + (0.1, 0, 0)
    projection = camera.projection_matrix(W / H)
    xy, w = window_positions(world, projection @ camera.view_matrix, W, H)
    diameters = point_diameter_px([1.2, 1.6], w, projection, H, "world")
    for k in range(2):
        inside = point_coverage(xy[k], diameters[k] - 0.02, W, H, "circle")
        outside = ~point_coverage(xy[k], diameters[k] + 0.02, W, H, "circle")
        assert (out["instance"][inside] == k).all()
        assert (out["instance"][outside] != k).all()
        mine = out["instance"] == k
        # the camera-facing quad: every pixel at the centre's depth
        np.testing.assert_allclose(out["depth"][mine], 6 - world[k, 2], rtol=1e-5)
        rays = out["position"][mine] - camera.world_position
        assert np.all(rays[:, 2] < 0)  # in front of the camera, on its pixel's ray
    np.testing.assert_allclose(out["normal"][out["instance"] >= 0][:, 2], 1.0, atol=1e-6)


def test_points_in_front_of_a_mesh_and_translucent_ones_too(make_renderer):
    wall = lc.Mesh(lc.geometry.box(40, 40, 0.1), object_id=5, translation=(0, 0, -1))
    opaque = lc.Points([(-6, 0, 0)], sizes=6, object_id=9)
    additive = lc.Points([(6, 0, 0)], sizes=6, blending="additive", object_id=10)
    clear = lc.Points([(0, 6, 0)], colors=(1, 1, 1, 0.0), sizes=6, object_id=11)
    _, _, out = outputs(make_renderer, wall, opaque, additive, clear)
    ids = out["id"]
    assert ids[12, 10] == 9 and ids[12, 22] == 10  # window (10.5, 11.5), (22.5, 11.5)
    assert ids[5, 16] == 5  # alpha 0: not there, the wall is
    assert ids[0, 0] == 5 and out["instance"][0, 0] == -1


def test_emitter_instances_are_particle_numbers(make_renderer):
    emitter = lc.ParticleEmitter(rate=1, lifetime=10, velocity=(3, 0, 0), size=2,
                                 translation=(-12, 0, 0), object_id=40)  # fmt: skip
    scene = lc.Scene(background=(0, 0, 0))
    scene.add(emitter)
    renderer = make_renderer(W, H)
    out = renderer.render(scene, ortho_camera(), time=3.0, outputs=("id", "instance"))
    frame = emitter.frame_at(3.0)
    vp = ortho_camera().projection_matrix(W / H) @ ortho_camera().view_matrix
    xy, _ = window_positions(frame.positions, vp, W, H)
    for k, centre in zip(frame.ids.tolist(), xy, strict=True):
        inside = point_coverage(centre, 2.9, W, H)
        if inside.any():
            assert (out["instance"][inside] == k).all()
    assert set(np.unique(out["instance"]).tolist()) - {-1} == set(frame.ids.tolist())
    assert (out["id"][out["instance"] >= 0] == 40).all()


def test_lines_write_their_segment_and_position(make_renderer):
    a, b, c = (-12.3, -7.1, 0.0), (11.7, 6.4, 0.0), (11.7, -9.4, 2.0)
    lines = lc.Lines([a, b, c], width=3.0, object_id=21)
    _, _, out = outputs(make_renderer, lines)
    first = segment_coverage((a[0] + 16, a[1] + 12), (b[0] + 16, b[1] + 12), 3.0, W, H)
    assert (out["id"][first] == 21).all()
    assert (out["instance"][first] <= 1).all() and (out["instance"][first] == 0).mean() > 0.9
    x, y = pixel_centres()
    mine = out["instance"] == 0
    np.testing.assert_allclose(out["position"][mine][:, 0], x[mine], atol=1e-4)
    np.testing.assert_allclose(out["position"][mine][:, 1], y[mine], atol=1e-4)
    np.testing.assert_allclose(out["position"][mine][:, 2], 0.0, atol=1e-4)
    second = out["instance"] == 1
    assert second.sum() > 10
    # along the second segment, z goes from 0 to 2 as y goes from 6.4 to -9.4
    z = (6.4 - out["position"][second][:, 1]) / 15.8 * 2.0
    np.testing.assert_allclose(out["position"][second][:, 2], z, atol=0.15)


def test_pick_returns_the_point_and_its_index(make_renderer):
    points = lc.Points([(-10.5, 5.5, 1.0), (4.5, -4.5, 0.5)], sizes=5, object_id=3)
    renderer, scene, _ = outputs(make_renderer, points)
    picked = renderer.pick(4.5 + 16, 12 + 4.5)  # window (20.5, 7.5): row 24 - 7.5
    assert picked.node is points and picked.mesh is points
    assert picked.instance == 1 and picked.object_id == 3
    np.testing.assert_allclose(picked.position, (4.5, -4.5, 0.5), atol=1e-4)
    assert picked.depth == pytest.approx(9.5, abs=1e-5)
    np.testing.assert_allclose(picked.normal, (0, 0, 1), atol=1e-6)
    assert renderer.pick(1, 1) is None


def test_pick_a_line_segment(make_renderer):
    lines = lc.Lines([(-10, 0.5, 0), (-2, 0.5, 0), (2, 0.5, 0), (10, 0.5, 0)], width=2.0,
                     segments=True, object_id=8)  # fmt: skip
    renderer, _, _ = outputs(make_renderer, lines)
    picked = renderer.pick(16 + 6.2, 11.5)
    assert picked.node is lines and picked.instance == 1 and picked.object_id == 8
    np.testing.assert_allclose(picked.position, (6.5, 0.5, 0.0), atol=1e-4)  # its centre


def test_loaded_scenes_number_points_after_the_meshes():
    from luciole.scene.object_ids import number_objects

    scene = lc.Scene()
    points = lc.Points([(0, 0, 0)])
    lines = lc.Lines([(0, 0, 0), (1, 0, 0)], object_id=2)
    mesh = lc.Mesh(lc.geometry.box())
    scene.add(points, lines, mesh)
    number_objects(scene)
    assert (mesh.object_id, points.object_id, lines.object_id) == (1, 3, 2)
    assert lines.object_id_is_set and not points.object_id_is_set
    points.object_id = 9
    assert points.object_id == 9 and points.object_id_is_set
