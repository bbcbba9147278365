"""Camera controllers: pure math, no window."""

import math

import numpy as np
import pytest

from luciole.math.quaternion import quat_from_axis_angle, quat_to_matrix
from luciole.math.transforms import look_at_rotation
from luciole.scene import Node, PerspectiveCamera
from luciole.viewer.controllers import (
    CONTROLLER_NAMES,
    PITCH_LIMIT_DEG,
    FirstPersonController,
    FlyController,
    Movement,
    OrbitController,
    apply_pose,
    make_controller,
    pose_from_camera,
)


def forward_of(controller):
    return quat_to_matrix(controller.rotation) @ np.array([0.0, 0.0, -1.0])


def same_rotation(q1, q2):
    return np.allclose(quat_to_matrix(q1), quat_to_matrix(q2), atol=1e-9)


# -- orbit ------------------------------------------------------------------------------------
def test_orbit_default_pose_looks_at_target_from_plus_z():
    orbit = OrbitController(target=(1, 2, 3), distance=4)
    assert np.allclose(orbit.position, (1, 2, 7))
    assert np.allclose(forward_of(orbit), (0, 0, -1))


@pytest.mark.parametrize("dx, dy", [(100, 0), (0, 80), (-250, 40), (1000, -3000)])
def test_orbit_rotation_keeps_distance_and_aims_at_target(dx, dy):
    orbit = OrbitController(target=(0.5, -1, 2), distance=3)
    orbit.drag(dx, dy)
    offset = orbit.target - orbit.position
    assert np.linalg.norm(offset) == pytest.approx(3.0)
    assert np.allclose(forward_of(orbit), offset / 3.0)


def test_orbit_drag_right_moves_camera_left_and_drag_down_raises_eye():
    orbit = OrbitController(distance=5)
    orbit.drag(50, 0)
    assert orbit.position[0] < 0  # circled to the left: the scene turns with the mouse
    orbit = OrbitController(distance=5)
    orbit.drag(0, 50)
    assert orbit.position[1] > 0


def test_orbit_pitch_clamps_at_89_degrees():
    orbit = OrbitController(distance=2)
    orbit.drag(0, 10_000)
    assert orbit.pitch == pytest.approx(PITCH_LIMIT_DEG)
    elevation = math.degrees(math.asin(orbit.position[1] / 2.0))
    assert elevation == pytest.approx(89.0)
    orbit.drag(0, -30_000)
    assert orbit.pitch == pytest.approx(-PITCH_LIMIT_DEG)
    up = quat_to_matrix(orbit.rotation) @ np.array([0.0, 1.0, 0.0])
    assert up[1] > 0  # never flipped upside down


def test_orbit_zoom_scales_distance_and_clamps():
    orbit = OrbitController(distance=5, min_distance=1, max_distance=10, zoom_step=2)
    orbit.scroll(1)
    assert orbit.distance == pytest.approx(2.5)
    orbit.scroll(-1)
    assert orbit.distance == pytest.approx(5.0)
    orbit.scroll(10)
    assert orbit.distance == pytest.approx(1.0)
    orbit.scroll(-100)
    assert orbit.distance == pytest.approx(10.0)
    assert np.linalg.norm(orbit.position - orbit.target) == pytest.approx(10.0)


@pytest.mark.parametrize("how", [{"button": "middle"}, {"button": "left", "shift": True}])
def test_orbit_pan_moves_target_and_eye_together_in_view_plane(how):
    orbit = OrbitController(target=(0, 0, 0), distance=5, yaw=30, pitch=20)
    before_eye, before_target, before_rot = orbit.position, orbit.target.copy(), orbit.rotation
    orbit.drag(40, -25, **how)
    shift = orbit.target - before_target
    assert np.linalg.norm(shift) > 0
    assert np.allclose(orbit.position - before_eye, shift)
    assert same_rotation(orbit.rotation, before_rot)
    assert abs(np.dot(shift, forward_of(orbit))) < 1e-9  # in the view plane
    right = quat_to_matrix(orbit.rotation) @ np.array([1.0, 0, 0])
    assert np.dot(shift, right) < 0  # drag right: scene follows the mouse, target goes left


def test_orbit_pan_follows_the_mouse_on_the_target_plane():
    orbit = OrbitController(distance=10)
    orbit.fov, orbit.view_height = 90.0, 500.0
    orbit.pan(250, 0)  # half the window height: tan(45 deg) * 10 = 10 units at the target
    assert np.allclose(orbit.target, (-10.0, 0, 0))


def test_orbit_reset_reproduces_an_existing_camera_exactly():
    cam = PerspectiveCamera(position=(3, 4, 5), target=(0.5, 0.2, -0.3))
    orbit = OrbitController()
    orbit.reset_from_camera(cam)
    pos, rot = pose_from_camera(cam)
    assert np.allclose(orbit.position, pos)
    assert same_rotation(orbit.rotation, rot)
    # The target is the view-ray point nearest the pivot (origin), on the view ray.
    assert np.allclose(np.cross(orbit.target - pos, forward_of(orbit)), 0, atol=1e-9)


def test_orbit_reset_with_explicit_target():
    orbit = OrbitController()
    rot = look_at_rotation((0, 0, 8), (0, 0, 0))
    orbit.reset((0, 0, 8), rot, target=(0, 0, 0))
    assert orbit.distance == pytest.approx(8)
    assert np.allclose(orbit.target, 0)


def test_orbit_keys_slide_target_with_eye():
    orbit = OrbitController(distance=5)
    orbit.move_speed = 2.0
    orbit.update(0.5, Movement(forward=1))
    assert np.allclose(orbit.target, (0, 0, -1))
    assert orbit.distance == pytest.approx(5)


# -- first person -----------------------------------------------------------------------------
def test_first_person_forward_moves_along_view_direction():
    fp = FirstPersonController(position=(1, 2, 3), yaw=35, pitch=-20)
    fp.move_speed = 3.0
    direction = forward_of(fp)
    fp.update(2.0, Movement(forward=1))
    assert np.allclose(fp.position - (1, 2, 3), 6.0 * direction)


def test_first_person_strafe_and_vertical_axes():
    fp = FirstPersonController(position=(0, 0, 0), yaw=90, pitch=40)
    fp.update(1.0, Movement(right=1))
    right = quat_to_matrix(fp.rotation) @ np.array([1.0, 0, 0])
    assert np.allclose(fp.position, 2.0 * right)
    assert abs(right[1]) < 1e-12  # no roll: right stays horizontal
    fp = FirstPersonController(position=(0, 0, 0), yaw=90, pitch=40)
    fp.update(1.0, Movement(up=1))
    assert np.allclose(fp.position, (0, 2.0, 0))  # world up, whatever the pitch


def test_first_person_is_frame_rate_independent():
    a = FirstPersonController(yaw=10, pitch=5)
    b = FirstPersonController(yaw=10, pitch=5)
    move = Movement(forward=1, right=-1, up=1, fast=True)
    a.update(1.0, move)
    for _ in range(60):
        b.update(1.0 / 60.0, move)
    assert np.allclose(a.position, b.position)


def test_first_person_fast_factor():
    fp = FirstPersonController(position=(0, 0, 0))
    fp.update(1.0, Movement(forward=1, fast=True))
    assert np.linalg.norm(fp.position) == pytest.approx(fp.move_speed * fp.fast_factor)


def test_first_person_look_clamps_pitch_and_never_rolls():
    fp = FirstPersonController()
    fp.drag(0, -100_000)  # mouse up: look up
    assert fp.pitch == pytest.approx(PITCH_LIMIT_DEG)
    assert forward_of(fp)[1] == pytest.approx(math.sin(math.radians(89)))
    fp.drag(123, 100_000)
    assert fp.pitch == pytest.approx(-PITCH_LIMIT_DEG)
    right = quat_to_matrix(fp.rotation) @ np.array([1.0, 0, 0])
    assert abs(right[1]) < 1e-12


def test_first_person_drag_right_looks_right():
    fp = FirstPersonController()
    fp.drag(10, 0)
    assert forward_of(fp)[0] > 0


def test_first_person_wheel_scales_speed():
    fp = FirstPersonController()
    fp.move_speed = 2.0
    fp.scroll(2)
    assert fp.move_speed == pytest.approx(2.0 * 1.25**2)


def test_first_person_reset_from_camera():
    cam = PerspectiveCamera(position=(-2, 1, 4), target=(1, 0, 0))
    fp = FirstPersonController()
    fp.reset_from_camera(cam)
    pos, rot = pose_from_camera(cam)
    assert np.allclose(fp.position, pos)
    assert same_rotation(fp.rotation, rot)


# -- fly --------------------------------------------------------------------------------------
def test_fly_moves_along_its_own_axes_and_can_roll():
    fly = FlyController(position=(0, 0, 0))
    fly.drag(-300, 0, button="right")  # roll by 90 degrees
    up = quat_to_matrix(fly.rotation) @ np.array([0.0, 1.0, 0.0])
    assert abs(up[1]) < 1e-9  # rolled on its side: the first person camera cannot do this
    fly.update(1.0, Movement(up=1))
    assert np.allclose(fly.position, 2.0 * up)


def test_fly_loops_past_the_vertical():
    fly = FlyController()
    for _ in range(10):
        fly.drag(0, -60)  # 10 x 18 degrees = 180 degrees of pitch: upside down, facing +Z
    assert np.allclose(forward_of(fly), (0, 0, 1), atol=1e-9)


def test_fly_frame_rate_independence_and_rotation_stays_unit():
    a, b = FlyController(), FlyController()
    for c in (a, b):
        c.drag(37, -12)
    a.update(0.9, Movement(forward=1, right=1))
    for _ in range(9):
        b.update(0.1, Movement(forward=1, right=1))
    assert np.allclose(a.position, b.position)
    assert np.linalg.norm(a.rotation) == pytest.approx(1.0)


def test_fly_reset_keeps_roll():
    q = quat_from_axis_angle((0.3, 1, 0.2), 70)
    fly = FlyController()
    fly.reset((1, 2, 3), q)
    assert same_rotation(fly.rotation, q)


# -- camera nodes -----------------------------------------------------------------------------
def test_apply_pose_in_a_parents_space():
    parent = Node(translation=(10, 0, 0), rotation=quat_from_axis_angle((0, 1, 0), 90))
    cam = PerspectiveCamera(position=(0, 0, 1))
    parent.add(cam)
    target_rot = look_at_rotation((1, 2, 3), (0, 0, 0))
    apply_pose(cam, (1, 2, 3), target_rot)
    pos, rot = pose_from_camera(cam)
    assert np.allclose(pos, (1, 2, 3))
    assert same_rotation(rot, target_rot)


def test_controller_writes_view_matrix_like_look_at():
    cam = PerspectiveCamera(position=(0, 0, 9))
    orbit = OrbitController(target=(0, 0, 0), distance=4, yaw=90, pitch=0)
    orbit.apply_to(cam)
    eye = cam.view_matrix @ np.array([0.0, 0.0, 0.0, 1.0])
    assert np.allclose(eye[:3], (0, 0, -4))  # the target is 4 units straight ahead


def test_make_controller_by_name_and_unknown_name():
    assert [make_controller(n).name for n in CONTROLLER_NAMES] == list(CONTROLLER_NAMES)
    from luciole.errors import ValidationError

    with pytest.raises(ValidationError, match="orbit"):
        make_controller("trackball")


def test_mirror_camera_copies_projection_and_world_pose_without_touching_the_source():
    from luciole.scene import OrthographicCamera
    from luciole.viewer.view_camera import mirror_camera

    parent = Node(translation=(0, 1, 0))
    source = PerspectiveCamera(fov=70, position=(1, 2, 3), target=(0, 0, 0), near=0.5, far=50)
    parent.add(source)
    copy = mirror_camera(source)
    assert copy is not source and copy.parent is None
    assert (copy.fov, copy.near, copy.far) == (70, 0.5, 50)
    assert np.allclose(copy.view_matrix, source.view_matrix)
    before = source.matrix
    OrbitController(distance=3).apply_to(copy)
    assert np.allclose(source.matrix, before)
    ortho = mirror_camera(OrthographicCamera(height=4.0), copy)
    assert isinstance(ortho, OrthographicCamera) and ortho.height == 4.0
