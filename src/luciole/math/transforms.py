"""4x4 homogeneous transforms (float64, column vectors: ``p' = M @ p``)."""

from __future__ import annotations

import numpy as np

from luciole.errors import ValidationError
from luciole.math.quaternion import quat_from_axis_angle, quat_from_matrix, quat_to_matrix
from luciole.math.vectors import FLOAT32_MAX, normalize


def translation(x: float, y: float = None, z: float = None) -> np.ndarray:
    """4x4 translation by ``(x, y, z)`` (a single 3-sequence is accepted too)."""
    if y is None and z is None:
        x, y, z = np.asarray(x, dtype=np.float64).reshape(3)
    m = np.eye(4)
    m[:3, 3] = (x, y, z)
    return m


def rotation(angle_deg: float, axis=(0.0, 1.0, 0.0)) -> np.ndarray:
    """4x4 rotation by ``angle_deg`` degrees counter-clockwise about ``axis``."""
    m = np.eye(4)
    m[:3, :3] = quat_to_matrix(quat_from_axis_angle(axis, angle_deg))
    return m


def scaling(s) -> np.ndarray:
    """4x4 scale: ``s`` is one uniform factor or three per-axis factors."""
    factors = np.broadcast_to(np.asarray(s, dtype=np.float64), (3,))
    return np.diag([*factors, 1.0])


def compose_trs(t, r, s) -> np.ndarray:
    """``T @ R @ S`` from a translation, a quaternion ``(x, y, z, w)`` and a scale."""
    m = np.eye(4)
    m[:3, :3] = quat_to_matrix(r) * np.asarray(s, dtype=np.float64)[None, :]
    m[:3, 3] = t
    return m


def decompose_trs(matrix) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Split an affine ``T @ R @ S`` matrix into translation, quaternion and scale.

    A negative determinant is folded into the X scale. Shear cannot be represented and is
    rejected.
    """
    try:
        m = np.asarray(matrix, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValidationError(f"matrix: expected a 4x4 matrix of numbers, got {matrix!r}") from None
    if m.shape != (4, 4) or not np.all(np.isfinite(m)):
        raise ValidationError(f"matrix: expected a finite 4x4 matrix, got shape {m.shape}")
    if np.any(np.abs(m) > FLOAT32_MAX):
        raise ValidationError(
            f"matrix: holds {float(np.abs(m).max()):g}, beyond what the GPU can represent "
            f"(float32 holds magnitudes up to {FLOAT32_MAX:.3g})"
        )
    if not np.allclose(m[3], (0, 0, 0, 1), atol=1e-9):
        raise ValidationError("matrix: expected an affine matrix (last row 0, 0, 0, 1)")
    t = m[:3, 3].copy()
    basis = m[:3, :3]
    s = np.linalg.norm(basis, axis=0)
    if np.any(s < 1e-12):
        raise ValidationError("matrix: a zero scale cannot be decomposed")
    if np.linalg.det(basis) < 0:
        s[0] = -s[0]
    r = basis / s[None, :]
    if not np.allclose(r.T @ r, np.eye(3), atol=1e-5):
        raise ValidationError("matrix: shear cannot be expressed as translation/rotation/scale")
    return t, quat_from_matrix(r), s


def look_at_rotation(eye, target, up=(0.0, 1.0, 0.0)) -> np.ndarray:
    """Quaternion turning a node at ``eye`` so its local -Z points at ``target``."""
    forward = normalize(np.asarray(target, float) - np.asarray(eye, float), "target - position")
    up = normalize(up, "up")
    right = np.cross(forward, up)
    if np.linalg.norm(right) < 1e-9:  # looking along up: pick any perpendicular
        right = np.cross(forward, [1.0, 0.0, 0.0] if abs(forward[0]) < 0.9 else [0.0, 0.0, 1.0])
    right = normalize(right)
    true_up = np.cross(right, forward)
    basis = np.column_stack([right, true_up, -forward])
    return quat_from_matrix(basis)


def look_at_view(eye, target, up=(0.0, 1.0, 0.0)) -> np.ndarray:
    """World-to-view matrix of a camera at ``eye`` looking at ``target`` (like gluLookAt)."""
    world = compose_trs(eye, look_at_rotation(eye, target, up), (1.0, 1.0, 1.0))
    return np.linalg.inv(world)


def perspective(fov_y_deg: float, aspect: float, near: float, far: float) -> np.ndarray:
    """OpenGL perspective projection (clip z in [-1, 1]) with vertical field of view."""
    f = 1.0 / np.tan(np.radians(fov_y_deg) / 2.0)
    m = np.zeros((4, 4))
    m[0, 0] = f / aspect
    m[1, 1] = f
    m[2, 2] = (far + near) / (near - far)
    m[2, 3] = 2.0 * far * near / (near - far)
    m[3, 2] = -1.0
    return m


def orthographic(
    left: float, right: float, bottom: float, top: float, near: float, far: float
) -> np.ndarray:
    """OpenGL orthographic projection (like glOrtho)."""
    m = np.eye(4)
    m[0, 0] = 2.0 / (right - left)
    m[1, 1] = 2.0 / (top - bottom)
    m[2, 2] = -2.0 / (far - near)
    m[0, 3] = -(right + left) / (right - left)
    m[1, 3] = -(top + bottom) / (top - bottom)
    m[2, 3] = -(far + near) / (far - near)
    return m
