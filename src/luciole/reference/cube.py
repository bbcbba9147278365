"""Cube maps and environment reflection in NumPy: the oracle of ``cube_sampling.glsl``.

Written from the face table of :mod:`luciole.cube_textures` (what a camera at the cube's
centre sees along each axis, upright and unmirrored), independently of how the renderer
stores the faces for OpenGL.
"""

from __future__ import annotations

import numpy as np

FACES = ("+X", "-X", "+Y", "-Y", "+Z", "-Z")


def cube_face_coordinates(direction):
    """Face index and texel-space position of directions (..., 3).

    Returns ``(face, a, b)``: ``face`` in 0..5 (+X, -X, +Y, -Y, +Z, -Z) by the largest
    component's magnitude, ``a`` in [-1, 1] toward the face picture's right and ``b`` in
    [-1, 1] toward its top:

    ====  ============  ============
    face  a             b
    ====  ============  ============
    +X     z / |x|       y / |x|
    -X    -z / |x|       y / |x|
    +Y     x / |y|       z / |y|
    -Y     x / |y|      -z / |y|
    +Z    -x / |z|       y / |z|
    -Z     x / |z|       y / |z|
    ====  ============  ============
    """
    d = np.asarray(direction, np.float64)
    x, y, z = d[..., 0], d[..., 1], d[..., 2]
    ax, ay, az = np.abs(x), np.abs(y), np.abs(z)
    along_x = (ax >= ay) & (ax >= az)
    along_y = ~along_x & (ay >= az)
    face = np.where(along_x, np.where(x > 0, 0, 1),
                    np.where(along_y, np.where(y > 0, 2, 3), np.where(z > 0, 4, 5)))  # fmt: skip
    with np.errstate(divide="ignore", invalid="ignore"):
        a = np.select(
            [face == 0, face == 1, face == 2, face == 3, face == 4],
            [z / ax, -z / ax, x / ay, x / ay, -x / az],
            x / az,
        )
        b = np.select(
            [face == 0, face == 1, face == 2, face == 3, face == 4],
            [y / ax, y / ax, z / ay, -z / ay, y / az],
            y / az,
        )
    return face, a, b


def cube_texel(direction, size: int):
    """``(face, row, column)`` of the texel that nearest filtering reads (row 0 on top)."""
    face, a, b = cube_face_coordinates(direction)
    column = np.clip(np.floor((a + 1.0) / 2.0 * size), 0, size - 1).astype(np.int64)
    row = np.clip(np.floor((1.0 - b) / 2.0 * size), 0, size - 1).astype(np.int64)
    return face, row, column


def sample_cube_nearest(faces, direction) -> np.ndarray:
    """The texel values (float64, as stored) nearest filtering reads for each direction."""
    stack = np.stack([np.asarray(f, np.float64) for f in faces])
    face, row, column = cube_texel(direction, stack.shape[1])
    return stack[face, row, column]


def sample_cube_linear(faces, direction) -> np.ndarray:
    """Bilinear within the face the direction points at (texel centres at ``(k + 0.5)``),
    clamped at its edges. Exact away from the outermost half texel of each face, where a
    seamless GPU lookup blends in the neighbouring face."""
    stack = np.stack([np.asarray(f, np.float64) for f in faces])
    size = stack.shape[1]
    face, a, b = cube_face_coordinates(direction)
    x = (a + 1.0) / 2.0 * size - 0.5
    y = (1.0 - b) / 2.0 * size - 0.5
    x0, y0 = np.floor(x).astype(np.int64), np.floor(y).astype(np.int64)
    fx, fy = (x - x0)[..., None], (y - y0)[..., None]
    xa, xb = np.clip(x0, 0, size - 1), np.clip(x0 + 1, 0, size - 1)
    ya, yb = np.clip(y0, 0, size - 1), np.clip(y0 + 1, 0, size - 1)
    top = stack[face, ya, xa] * (1 - fx) + stack[face, ya, xb] * fx
    bottom = stack[face, yb, xa] * (1 - fx) + stack[face, yb, xb] * fx
    return top * (1 - fy) + bottom * fy


def equirect_direction(longitude, latitude) -> np.ndarray:
    """The direction of a panorama's longitude (from -Z toward +X) and latitude, radians."""
    longitude, latitude = np.asarray(longitude, np.float64), np.asarray(latitude, np.float64)
    return np.stack([np.sin(longitude) * np.cos(latitude), np.sin(latitude),
                     -np.cos(longitude) * np.cos(latitude)], axis=-1)  # fmt: skip


def equirect_pixel(direction, width: int, height: int):
    """Continuous ``(x, y)`` pixel coordinates (pixel k spans [k, k + 1], row 0 on top)
    of directions in a ``width x height`` panorama (see :func:`equirect_direction`)."""
    d = np.asarray(direction, np.float64)
    d = d / np.linalg.norm(d, axis=-1, keepdims=True)
    longitude = np.arctan2(d[..., 0], -d[..., 2])
    latitude = np.arcsin(np.clip(d[..., 1], -1.0, 1.0))
    return (longitude / (2 * np.pi) + 0.5) * width, (0.5 - latitude / np.pi) * height


def reflect(incident, normal) -> np.ndarray:
    """GLSL's ``reflect(I, N) = I - 2 dot(N, I) N`` for unit ``N`` (..., 3)."""
    incident, normal = np.asarray(incident, np.float64), np.asarray(normal, np.float64)
    return incident - 2.0 * np.sum(normal * incident, axis=-1, keepdims=True) * normal


def mirror_direction(position, normal, camera_position) -> np.ndarray:
    """``reflect(-V, N)``: the direction a mirror at ``position`` shows (unit vectors)."""
    position = np.asarray(position, np.float64)
    to_camera = np.asarray(camera_position, np.float64) - position
    to_camera /= np.linalg.norm(to_camera, axis=-1, keepdims=True)
    normal = np.asarray(normal, np.float64)
    normal = normal / np.linalg.norm(normal, axis=-1, keepdims=True)
    return reflect(-to_camera, normal)


def environment_mix(lit, environment, reflectivity) -> np.ndarray:
    """three.js's MixOperation: ``mix(lit, environment, reflectivity)`` (before the clamp)."""
    lit, environment = np.asarray(lit, np.float64), np.asarray(environment, np.float64)
    return lit + (environment - lit) * reflectivity
