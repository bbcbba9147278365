"""Camera controllers of the viewer: pure math, no window and no OpenGL.

Each controller turns mouse drags, wheel steps and held movement keys into a camera pose: a
world-space ``position`` and a unit ``rotation`` quaternion ``(x, y, z, w)``. The camera looks
along its local -Z with +Y up (the luciole convention), so

* ``forward = R @ (0, 0, -1)``, ``right = R @ (1, 0, 0)``, ``up = R @ (0, 1, 0)``.

Angles are in degrees, drags in window pixels (x to the right, y *down*, as windows report
them), time steps in seconds. Movement is integrated as ``position += velocity * dt`` with a
constant velocity while keys are held, so the distance travelled depends on the time held,
never on the frame rate.

Three controllers:

* :class:`OrbitController` (the default): a turntable orbit around a ``target`` point. Drag
  to rotate (yaw about world +Y, elevation clamped to +-89 degrees), wheel to zoom (distance
  clamped), middle-drag or shift-drag to pan the target in the view plane.
* :class:`FirstPersonController`: mouse look (yaw about world +Y, pitch clamped to +-89
  degrees, never any roll); the movement keys move along the view direction (forward/back),
  the camera's right vector (strafe) and world +Y (up/down).
* :class:`FlyController`: free six degrees of freedom. Drags turn about the camera's own
  axes (left-drag: yaw and pitch; right-drag horizontally: roll), so it can loop and roll;
  movement is along the camera's own axes.

:func:`pose_from_camera` and :func:`apply_pose` move poses in and out of a luciole camera node.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from luciole.math.quaternion import (
    quat_from_axis_angle,
    quat_from_matrix,
    quat_multiply,
    quat_normalize,
    quat_to_matrix,
)
from luciole.math.transforms import compose_trs

PITCH_LIMIT_DEG = 89.0
"""Largest elevation/pitch of the orbit and first-person controllers, degrees."""

_FORWARD = np.array([0.0, 0.0, -1.0])
_RIGHT = np.array([1.0, 0.0, 0.0])
_UP = np.array([0.0, 1.0, 0.0])


@dataclass(frozen=True)
class Movement:
    """What the held movement keys ask for, each component in [-1, 1].

    ``right`` > 0 strafes right, ``up`` > 0 rises, ``forward`` > 0 moves ahead. ``fast``
    multiplies the speed by the controller's ``fast_factor``.
    """

    right: float = 0.0
    up: float = 0.0
    forward: float = 0.0
    fast: bool = False

    @property
    def is_still(self) -> bool:
        return self.right == 0.0 and self.up == 0.0 and self.forward == 0.0


# -- poses in and out of camera nodes ---------------------------------------------------------
def pose_from_camera(camera) -> tuple[np.ndarray, np.ndarray]:
    """The world-space ``(position, rotation)`` of a camera node (its scale removed)."""
    world = camera.world_matrix
    basis = world[:3, :3] / np.linalg.norm(world[:3, :3], axis=0)
    return world[:3, 3].copy(), quat_from_matrix(basis)


def apply_pose(camera, position, rotation) -> None:
    """Place a camera node so its *world* pose is ``(position, rotation)``.

    The pose is converted into the parent's space, so a camera attached to a moving node is
    placed correctly too; the camera's own scale is kept.
    """
    parent = camera.parent
    if parent is None or np.allclose(parent.world_matrix, np.eye(4)):
        camera.translation = position
        camera.rotation = rotation
        return
    world = compose_trs(position, rotation, camera.scale)
    camera.matrix = np.linalg.inv(parent.world_matrix) @ world


def _yaw_pitch_rotation(yaw_deg: float, pitch_deg: float) -> np.ndarray:
    """``Ry(yaw) @ Rx(pitch)``: positive pitch looks up, positive yaw turns left."""
    return quat_normalize(
        quat_multiply(quat_from_axis_angle(_UP, yaw_deg), quat_from_axis_angle(_RIGHT, pitch_deg))
    )


def _yaw_pitch_of(forward: np.ndarray) -> tuple[float, float]:
    """Inverse of :func:`_yaw_pitch_rotation` for a unit forward vector (degrees)."""
    pitch = math.degrees(math.asin(float(np.clip(forward[1], -1.0, 1.0))))
    yaw = math.degrees(math.atan2(-forward[0], -forward[2]))
    return yaw, pitch


def _clamp(value: float, low: float, high: float) -> float:
    return min(max(value, low), high)


class CameraController:
    """Common interface of the controllers (see the module docstring for conventions).

    Attributes
    ----------
    rotate_speed : float
        Degrees of rotation per pixel dragged (default 0.3).
    move_speed : float
        World units per second of the movement keys (default 2.0); the wheel scales it in the
        first-person and fly controllers.
    fast_factor : float
        Speed multiplier while ``Movement.fast`` is set (default 4).
    """

    name = "controller"

    def __init__(self, *, rotate_speed: float = 0.3, move_speed: float = 2.0):
        self.rotate_speed = float(rotate_speed)
        self.move_speed = float(move_speed)
        self.fast_factor = 4.0

    # Pose -------------------------------------------------------------------------------------
    @property
    def position(self) -> np.ndarray:
        raise NotImplementedError

    @property
    def rotation(self) -> np.ndarray:
        raise NotImplementedError

    def reset(self, position, rotation) -> None:
        """Start from the world pose ``(position, rotation)`` without changing the view."""
        raise NotImplementedError

    def reset_from_camera(self, camera) -> None:
        """Start from a camera node's current world pose."""
        self.reset(*pose_from_camera(camera))

    def apply_to(self, camera) -> None:
        """Write this controller's pose into a camera node (see :func:`apply_pose`)."""
        apply_pose(camera, self.position, self.rotation)

    @property
    def axes(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """World-space unit ``(right, up, forward)`` vectors of the current pose."""
        m = quat_to_matrix(self.rotation)
        return m @ _RIGHT, m @ _UP, m @ _FORWARD

    # Input ------------------------------------------------------------------------------------
    def drag(self, dx: float, dy: float, *, button: str = "left", shift: bool = False) -> None:
        """The mouse moved by ``(dx, dy)`` pixels with ``button`` held ("left", "middle" or
        "right")."""

    def scroll(self, steps: float) -> None:
        """The wheel turned by ``steps`` notches (positive: away from the user)."""

    def update(self, dt: float, movement: Movement) -> None:
        """Advance by ``dt`` seconds with the movement keys held as in ``movement``."""

    def _velocity_scale(self, dt: float, movement: Movement) -> float:
        return self.move_speed * (self.fast_factor if movement.fast else 1.0) * max(dt, 0.0)


class OrbitController(CameraController):
    """Turntable orbit around ``target``.

    The eye sits at ``target + distance * (sin(yaw) cos(e), sin(e), cos(yaw) cos(e))`` with
    ``e`` the elevation (``pitch``, degrees, clamped to +-89) and looks at the target, +Y up.

    Parameters
    ----------
    target : 3 floats, default origin
    distance : float > 0, default 5
    yaw, pitch : float, degrees
    min_distance, max_distance : float
        The zoom clamps (defaults 0.05 and 1000 world units).
    zoom_step : float > 1
        Distance factor per wheel notch (default 1.1; a notch away from the user zooms in).

    Notes
    -----
    The pan speed matches the picture for a perspective camera of vertical field of view
    ``fov`` degrees in a window ``view_height`` pixels tall (both attributes; defaults 45 and
    720): a point on the target plane follows the mouse.
    """

    name = "orbit"

    def __init__(
        self,
        target=(0.0, 0.0, 0.0),
        distance: float = 5.0,
        yaw: float = 0.0,
        pitch: float = 0.0,
        *,
        min_distance: float = 0.05,
        max_distance: float = 1000.0,
        zoom_step: float = 1.1,
        **kw,
    ):
        super().__init__(**kw)
        self.min_distance = float(min_distance)
        self.max_distance = float(max_distance)
        self.zoom_step = float(zoom_step)
        self.fov = 45.0
        self.view_height = 720.0
        self.target = np.asarray(target, dtype=np.float64).copy()
        self.distance = _clamp(float(distance), self.min_distance, self.max_distance)
        self.yaw = float(yaw)
        self.pitch = _clamp(float(pitch), -PITCH_LIMIT_DEG, PITCH_LIMIT_DEG)

    @property
    def rotation(self) -> np.ndarray:
        return _yaw_pitch_rotation(self.yaw, -self.pitch)

    @property
    def position(self) -> np.ndarray:
        back = quat_to_matrix(self.rotation) @ -_FORWARD
        return self.target + self.distance * back

    def reset(self, position, rotation, target=None, *, pivot=(0.0, 0.0, 0.0)) -> None:
        """Orbit from ``position`` looking along ``rotation``'s forward.

        Without ``target`` the new target is the point of the view ray nearest to ``pivot``
        (e.g. the scene's centre), so the picture does not jump; a camera that looks away
        from the pivot orbits a point at the pivot's distance straight ahead. Roll cannot be
        represented by a turntable and is dropped.
        """
        position = np.asarray(position, dtype=np.float64)
        forward = quat_to_matrix(rotation) @ _FORWARD
        if target is None:
            to_pivot = np.asarray(pivot, dtype=np.float64) - position
            distance = float(np.dot(to_pivot, forward))
            if distance <= self.min_distance:
                distance = max(float(np.linalg.norm(to_pivot)), 1.0)
            target = position + distance * forward
        target = np.asarray(target, dtype=np.float64)
        offset = target - position
        distance = float(np.linalg.norm(offset))
        if distance < 1e-9:
            offset, distance = forward, 1.0
        self.target = target.copy()
        self.distance = _clamp(distance, self.min_distance, self.max_distance)
        yaw, pitch = _yaw_pitch_of(offset / distance)
        self.yaw = yaw
        self.pitch = _clamp(-pitch, -PITCH_LIMIT_DEG, PITCH_LIMIT_DEG)

    def rotate(self, dx: float, dy: float) -> None:
        """Drag right: the camera circles left, so the scene turns with the mouse; drag down:
        the eye rises."""
        self.yaw = (self.yaw - dx * self.rotate_speed) % 360.0
        self.pitch = _clamp(self.pitch + dy * self.rotate_speed, -PITCH_LIMIT_DEG, PITCH_LIMIT_DEG)

    def pan(self, dx: float, dy: float) -> None:
        """Move the target (and the eye with it) so the scene follows the mouse."""
        per_pixel = 2.0 * self.distance * math.tan(math.radians(self.fov) / 2.0)
        per_pixel /= max(self.view_height, 1.0)
        right, up, _ = self.axes
        self.target = self.target + per_pixel * (-dx * right + dy * up)

    def zoom(self, steps: float) -> None:
        """Divide the distance by ``zoom_step ** steps`` (clamped to the zoom limits)."""
        self.distance = _clamp(
            self.distance / self.zoom_step**steps, self.min_distance, self.max_distance
        )

    def drag(self, dx, dy, *, button="left", shift=False) -> None:
        if button == "middle" or shift:
            self.pan(dx, dy)
        else:
            self.rotate(dx, dy)

    def scroll(self, steps: float) -> None:
        self.zoom(steps)

    def update(self, dt: float, movement: Movement) -> None:
        # The movement keys slide the target (and the eye) along the view axes.
        if movement.is_still:
            return
        right, up, forward = self.axes
        step = self._velocity_scale(dt, movement)
        self.target = self.target + step * (
            movement.right * right + movement.up * up + movement.forward * forward
        )


class FirstPersonController(CameraController):
    """Mouse-look camera with no roll: yaw about world +Y, pitch clamped to +-89 degrees.

    Dragging (any button) turns the view: drag right looks right, drag up looks up. Movement:
    ``forward`` along the view direction, ``right`` along the camera's right vector, ``up``
    along world +Y; speed ``move_speed`` units per second. The wheel scales ``move_speed`` by
    ``1.25`` per notch.
    """

    name = "first_person"

    def __init__(self, position=(0.0, 0.0, 5.0), yaw: float = 0.0, pitch: float = 0.0, **kw):
        super().__init__(**kw)
        self._position = np.asarray(position, dtype=np.float64).copy()
        self.yaw = float(yaw)
        self.pitch = _clamp(float(pitch), -PITCH_LIMIT_DEG, PITCH_LIMIT_DEG)

    @property
    def position(self) -> np.ndarray:
        return self._position.copy()

    @property
    def rotation(self) -> np.ndarray:
        return _yaw_pitch_rotation(self.yaw, self.pitch)

    def reset(self, position, rotation) -> None:
        self._position = np.asarray(position, dtype=np.float64).copy()
        yaw, pitch = _yaw_pitch_of(quat_to_matrix(rotation) @ _FORWARD)
        self.yaw = yaw
        self.pitch = _clamp(pitch, -PITCH_LIMIT_DEG, PITCH_LIMIT_DEG)

    def look(self, dx: float, dy: float) -> None:
        self.yaw = (self.yaw - dx * self.rotate_speed) % 360.0
        self.pitch = _clamp(self.pitch - dy * self.rotate_speed, -PITCH_LIMIT_DEG, PITCH_LIMIT_DEG)

    def drag(self, dx, dy, *, button="left", shift=False) -> None:
        self.look(dx, dy)

    def scroll(self, steps: float) -> None:
        self.move_speed = _clamp(self.move_speed * 1.25**steps, 1e-3, 1e4)

    def update(self, dt: float, movement: Movement) -> None:
        if movement.is_still:
            return
        right, _, forward = self.axes
        step = self._velocity_scale(dt, movement)
        self._position = self._position + step * (
            movement.right * right + movement.up * _UP + movement.forward * forward
        )


class FlyController(CameraController):
    """Free six-degree-of-freedom camera (a spaceship).

    Left-drag yaws about the camera's own up axis and pitches about its own right axis; a
    horizontal right-drag rolls about the view direction (drag right rolls clockwise as
    seen by the camera). Movement is along the camera's own right, up and forward axes. The
    wheel scales ``move_speed`` by 1.25 per notch.
    """

    name = "fly"

    def __init__(self, position=(0.0, 0.0, 5.0), rotation=(0.0, 0.0, 0.0, 1.0), **kw):
        super().__init__(**kw)
        self._position = np.asarray(position, dtype=np.float64).copy()
        self._rotation = quat_normalize(rotation)

    @property
    def position(self) -> np.ndarray:
        return self._position.copy()

    @property
    def rotation(self) -> np.ndarray:
        return self._rotation.copy()

    def reset(self, position, rotation) -> None:
        self._position = np.asarray(position, dtype=np.float64).copy()
        self._rotation = quat_normalize(rotation)

    def turn(self, yaw_deg: float, pitch_deg: float, roll_deg: float = 0.0) -> None:
        """Rotate about the camera's local axes: +yaw turns left, +pitch looks up, +roll
        rolls counter-clockwise as seen by the camera."""
        local = quat_multiply(
            quat_multiply(
                quat_from_axis_angle(_UP, yaw_deg), quat_from_axis_angle(_RIGHT, pitch_deg)
            ),
            quat_from_axis_angle(-_FORWARD, roll_deg),
        )
        self._rotation = quat_normalize(quat_multiply(self._rotation, local))

    def drag(self, dx, dy, *, button="left", shift=False) -> None:
        if button == "right":
            self.turn(0.0, 0.0, -dx * self.rotate_speed)
        else:
            self.turn(-dx * self.rotate_speed, -dy * self.rotate_speed)

    def scroll(self, steps: float) -> None:
        self.move_speed = _clamp(self.move_speed * 1.25**steps, 1e-3, 1e4)

    def update(self, dt: float, movement: Movement) -> None:
        if movement.is_still:
            return
        right, up, forward = self.axes
        step = self._velocity_scale(dt, movement)
        self._position = self._position + step * (
            movement.right * right + movement.up * up + movement.forward * forward
        )


CONTROLLERS: tuple[type[CameraController], ...] = (
    OrbitController,
    FirstPersonController,
    FlyController,
)
"""The controllers in the order the C key cycles them."""

CONTROLLER_NAMES: tuple[str, ...] = tuple(c.name for c in CONTROLLERS)


def make_controller(name: str) -> CameraController:
    """A new controller by name ("orbit", "first_person" or "fly")."""
    for cls in CONTROLLERS:
        if cls.name == name:
            return cls()
    from luciole.errors import ValidationError

    raise ValidationError(
        f"camera controller: unknown name {name!r}; expected one of {', '.join(CONTROLLER_NAMES)}"
    )
