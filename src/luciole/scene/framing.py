"""Framing: where a camera must stand to show everything a scene draws (pure NumPy, no GL).

The scene's extent is the set of world-space corners of each visible mesh's geometry box
(eight per mesh, through the mesh's geometry world matrix): tighter than one box around the
whole scene, and exact for boxes. :func:`fit_camera` places a camera on a given viewing
direction so that every corner projects inside the image, with a margin, and the corner
nearest the image's edge lies at ``1 / margin`` of the half-width or half-height
(normalized device coordinates): the tightest view from that direction.

For a perspective camera of vertical half-angle ``a`` and aspect ``w / h``, each corner at
view-space offset ``(x, y, z)`` from the centre (``z`` toward the camera) needs the camera at
distance ``d >= z + margin * max(|x| / tan(a_h), |y| / tan(a))`` with
``tan(a_h) = aspect * tan(a)``; the distance is the largest of these. An orthographic camera
takes ``height = 2 * margin * max(|y|, |x| / aspect)``.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np

from luciole.errors import ValidationError
from luciole.math.vectors import as_finite_vector
from luciole.scene.camera import Camera, OrthographicCamera, PerspectiveCamera

#: Seen from the front, a little above: the three-quarter-ish view most scenes are built for.
DEFAULT_DIRECTION = (0.0, 0.45, 1.0)
DEFAULT_MARGIN = 1.1
_EMPTY_RADIUS = 1.0  # a scene with nothing drawn is framed as a unit sphere at the origin


def scene_corners(scene, times: Iterable[float] | None = None) -> np.ndarray:
    """World-space corners (N, 3) of every visible mesh's geometry bounds, float64.

    With ``times``, the scene is evaluated at each (its animated properties are set, as a
    render at that time would) and the corners of all of them are returned together: the
    extent of the whole animation. An empty array when nothing is drawn.
    """
    if times is None:
        return _corners_now(scene)
    from luciole.animation import evaluate_scene

    found = []
    for t in times:
        evaluate_scene(scene, t)
        found.append(_corners_now(scene))
    return np.concatenate(found) if found else np.zeros((0, 3))


def _corners_now(scene) -> np.ndarray:
    corners = []
    for mesh in scene.meshes():
        if mesh.geometry.vertex_count == 0:
            continue
        lo, hi = mesh.geometry.bounds.astype(np.float64)
        box = np.array([[x, y, z, 1.0] for x in (lo[0], hi[0]) for y in (lo[1], hi[1])
                        for z in (lo[2], hi[2])])  # fmt: skip
        corners.append((box @ mesh.geometry_world_matrix.T)[:, :3])
    return np.concatenate(corners) if corners else np.zeros((0, 3))


def scene_bounds(scene, times: Iterable[float] | None = None) -> tuple[np.ndarray, float]:
    """Centre and radius (world units) of the box around :func:`scene_corners`.

    The radius is half the box's diagonal (at least 1e-3); a scene that draws nothing gives
    the origin and radius 1.
    """
    corners = scene_corners(scene, times)
    if not len(corners):
        return np.zeros(3), _EMPTY_RADIUS
    lo, hi = corners.min(axis=0), corners.max(axis=0)
    return (lo + hi) / 2.0, max(float(np.linalg.norm(hi - lo)) / 2.0, 1e-3)


def animation_samples(scene, count: int = 16) -> list[float] | None:
    """``count`` times spread over the scene's animation (None when nothing is animated)."""
    from luciole.animation import animation_duration

    duration = animation_duration(scene)
    if not duration:
        return None
    return [duration * k / count for k in range(count)]


def fit_camera(
    camera: Camera,
    points,
    aspect: float,
    *,
    direction=DEFAULT_DIRECTION,
    up=(0.0, 1.0, 0.0),
    margin: float = DEFAULT_MARGIN,
) -> Camera:
    """Move ``camera`` (in place; also returned) to show every one of ``points``.

    Parameters
    ----------
    camera : PerspectiveCamera or OrthographicCamera
        Its ``fov`` is kept; an orthographic camera's ``height`` is set. It must have no
        parent (its position is set in world space).
    points : (N, 3) array
        World-space points to show (e.g. :func:`scene_corners`); none frames a unit sphere
        at the origin.
    aspect : float > 0
        Width / height of the image (the camera's own ``aspect`` wins when set).
    direction : 3 floats, default (0, 0.45, 1)
        From the points' centre toward the camera; need not be unit length.
    up : 3 floats, default +Y
        Must not be parallel to ``direction``.
    margin : float >= 1, default 1.1
        The nearest point to the image edge sits at ``1 / margin`` of the way from the
        centre to the edge.

    Returns
    -------
    Camera
        ``camera``, looking at the centre of the points' box, clip planes enclosing them.
    """
    if camera.parent is not None:
        raise ValidationError("fit_camera: the camera has a parent; frame a camera without one")
    aspect = float(camera.aspect or aspect)
    if not (math.isfinite(aspect) and aspect > 0):
        raise ValidationError(f"fit_camera: aspect must be a number > 0, got {aspect!r}")
    if not (math.isfinite(margin) and margin >= 1):
        raise ValidationError(f"fit_camera: margin must be a number >= 1, got {margin!r}")
    points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    if not len(points):
        points = np.array([[-1.0, -1.0, -1.0], [1.0, 1.0, 1.0]]) * _EMPTY_RADIUS / math.sqrt(3)
    lo, hi = points.min(axis=0), points.max(axis=0)
    centre = (lo + hi) / 2.0
    radius = max(float(np.linalg.norm(hi - lo)) / 2.0, 1e-3)
    back, right, true_up = _view_basis(direction, up)
    offsets = points - centre
    x, y, z = offsets @ right, offsets @ true_up, offsets @ back  # view space, z toward camera
    if isinstance(camera, OrthographicCamera):
        camera.height = 2.0 * margin * max(float(np.abs(y).max()), float(np.abs(x).max()) / aspect,
                                           1e-3 * radius)  # fmt: skip
        distance = 2.0 * radius
    elif isinstance(camera, PerspectiveCamera):
        tan_v = math.tan(math.radians(camera.fov) / 2.0)
        tan_h = tan_v * aspect
        needed = z + margin * np.maximum(np.abs(x) / tan_h, np.abs(y) / tan_v)
        distance = max(float(needed.max()), float(z.max()) + 1e-3 * radius)
    else:
        raise ValidationError(f"fit_camera: cannot frame a {type(camera).__name__}")
    position = centre + back * distance
    depths = distance - z  # along the viewing axis
    near = max(float(depths.min()) * 0.5, distance * 1e-3, 1e-6)
    far = max(float(depths.max()) * 1.5, near * 2.0)
    camera.set_clip(near, far)
    camera.translation = position
    camera.look_at(centre, true_up)
    return camera


def frame_scene(
    scene,
    aspect: float = 16 / 9,
    *,
    camera: Camera | None = None,
    times: Iterable[float] | None = None,
    direction=DEFAULT_DIRECTION,
    margin: float = DEFAULT_MARGIN,
) -> Camera:
    """A camera showing everything ``scene`` draws (a new 45-degree perspective by default).

    ``times`` frames the whole animation (e.g. :func:`animation_samples`); the other
    arguments are those of :func:`fit_camera`.
    """
    camera = camera if camera is not None else PerspectiveCamera(fov=45.0, target=None)
    return fit_camera(camera, scene_corners(scene, times), aspect, direction=direction,
                      margin=margin)  # fmt: skip


def _view_basis(direction, up) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Unit vectors (back, right, up) of a camera looking along ``-direction``."""
    back = as_finite_vector(direction, 3, "framing direction").astype(np.float64)
    up = as_finite_vector(up, 3, "framing up").astype(np.float64)
    length = float(np.linalg.norm(back))
    if length == 0:
        raise ValidationError("framing direction must not be zero")
    back = back / length
    right = np.cross(up, back)
    if float(np.linalg.norm(right)) < 1e-9:
        raise ValidationError(
            f"framing: up {tuple(up)} is parallel to the direction {tuple(back)}; pick another up"
        )
    right /= np.linalg.norm(right)
    return back, right, np.cross(back, right)
