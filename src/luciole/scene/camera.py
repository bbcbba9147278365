"""Cameras: perspective and orthographic projections on a scene node.

A camera looks along its local -Z with +Y up. Place it with ``position``/``target``/``up``
or through its node transform (it follows its parents like any node). The aspect ratio
comes from the render size unless ``aspect`` is given.
"""

from __future__ import annotations

import warnings

import numpy as np

from luciole.errors import PrecisionWarning, ValidationError
from luciole.math.transforms import look_at_rotation, orthographic, perspective
from luciole.math.vectors import FLOAT32_MAX, as_finite_vector
from luciole.scene.node import Node
from luciole.validated import bounded_scalar, member_property, scalar_property

_CLIP = ("near", "far")
#: Perspective depth is ``1 - near / d`` for ``far >> near``; a 24-bit depth buffer (and the
#: float32 clip coordinates) cannot tell it from the cleared 1.0 once ``near / d < 2**-24``.
DEPTH_RESOLUTION = 2.0**-24


def _positive(value, name: str) -> float:
    return bounded_scalar(value, name, minimum=0, exclusive_minimum=True)


class Camera(Node):
    """Base camera: clip planes, optional fixed aspect, view matrix from the world matrix.

    Parameters
    ----------
    position : 3 floats, default (0, 0, 5)
        The camera's place in its parent's space (its ``translation``).
    target : 3 floats or None, default (0, 0, 0)
        A point to look at, in the parent's space (see :meth:`look_at`); ``None`` keeps the
        node's rotation (the ``rotation`` keyword, or looking along -Z).
    up : 3 floats, default (0, 1, 0)
        The direction that appears upward when looking at ``target``.
    near, far : float, 0 < near < far, default 0.1 and 100.0
        Distances of the clip planes along the viewing axis (scene units).
    aspect : float > 0 or None, default None
        Width / height of the view; ``None`` takes the render size's.
    exposure : float, default 0
        Exposure in stops: the linear image is multiplied by ``2^exposure`` before the
        renderer's tone mapping (see :class:`~luciole.Renderer`) and the sRGB encode; 0
        leaves the image as it is. Animatable.
    **kw
        :class:`~luciole.scene.node.Node` keywords (``name``, ``rotation``, ...).
    """

    def __init__(
        self,
        position=(0.0, 0.0, 5.0),
        target=(0.0, 0.0, 0.0),
        up=(0.0, 1.0, 0.0),
        near: float = 0.1,
        far: float = 100.0,
        aspect: float | None = None,
        exposure: float = 0.0,
        **kw,
    ):
        kw.setdefault("translation", position)
        super().__init__(**kw)
        self.set_clip(near, far)
        self.aspect = None if aspect is None else _positive(aspect, "aspect")
        self.exposure = exposure
        if target is not None:
            self.look_at(target, up)

    def set_clip(self, near: float, far: float) -> None:
        """Set both clip distances at once, checked together (``0 < near < far``)."""
        near = _positive(near, f"{type(self).__name__}.near")
        far = _positive(far, f"{type(self).__name__}.far")
        if far <= near:
            raise ValidationError(f"{type(self).__name__}: far ({far}) must exceed near ({near})")
        self._near, self._far = near, far

    exposure = scalar_property(
        "exposure",
        "Exposure in stops (the image is scaled by ``2^exposure`` before tone mapping), "
        "finite, default 0.",
        minimum=-64,
        maximum=64,
    )
    near = member_property(
        "near", "set_clip", _CLIP, "Distance of the near clip plane (scene units, > 0)."
    )
    far = member_property(
        "far", "set_clip", _CLIP, "Distance of the far clip plane (scene units, > near)."
    )

    #: ``position`` is animated as ``translation`` (see luciole.animation.properties)
    animation_aliases = {"position": "translation"}

    @property
    def position(self) -> np.ndarray:
        """The camera's position relative to its parent (the same as ``translation``)."""
        return self.translation

    @position.setter
    def position(self, value) -> None:
        self.translation = value

    def look_at(self, target, up=(0.0, 1.0, 0.0)) -> None:
        """Turn the camera (in its parent's space) so it looks at ``target``."""
        target = as_finite_vector(target, 3, "camera target")
        up = as_finite_vector(up, 3, "camera up")
        self.rotation = look_at_rotation(self.translation, target, up)

    @property
    def view_matrix(self) -> np.ndarray:
        """World-to-view 4x4 matrix (the inverse of the world matrix, scale removed)."""
        world = self.world_matrix
        basis = world[:3, :3] / np.linalg.norm(world[:3, :3], axis=0)
        rigid = np.eye(4)
        rigid[:3, :3] = basis
        rigid[:3, 3] = world[:3, 3]
        return np.linalg.inv(rigid)

    def projection_matrix(self, aspect: float) -> np.ndarray:
        """View-to-clip 4x4 matrix for ``aspect`` (used when :attr:`aspect` is ``None``)."""
        raise NotImplementedError


class PerspectiveCamera(Camera):
    """Perspective camera with a vertical field of view ``fov`` in degrees, in (0, 180).

    ``PerspectiveCamera(fov=45.0, position, target, up, near, far, aspect, **kw)``: the
    parameters after ``fov`` are those of :class:`Camera`, with the same defaults.
    """

    def __init__(self, fov: float = 45.0, *args, **kw):
        super().__init__(*args, **kw)
        self.fov = fov

    fov = scalar_property(
        "fov",
        "Vertical field of view in degrees, in (0, 180).",
        minimum=0,
        maximum=180,
        exclusive_minimum=True,
        exclusive_maximum=True,
        expected="degrees in (0, 180)",
    )

    def set_clip(self, near: float, far: float) -> None:
        """As :meth:`Camera.set_clip`; warns (:class:`~luciole.errors.PrecisionWarning`) when
        ``far / near`` exceeds the depth buffer's resolution, so that surfaces beyond
        ``near / 2**-24`` (about ``1.7e7 * near``) could not be drawn."""
        super().set_clip(near, far)
        reach = self._near / DEPTH_RESOLUTION
        if self._far > reach:
            warnings.warn(
                f"{type(self).__name__}: near = {self._near:g} with far = {self._far:g}: the "
                f"depth buffer cannot draw surfaces farther than {reach:.3g} (about 1.7e7 x "
                f"near); raise near (e.g. to {self._far * 1e-4:g}) or lower far",
                PrecisionWarning,
                stacklevel=3,
            )

    def projection_matrix(self, aspect: float) -> np.ndarray:
        with np.errstate(over="ignore", divide="ignore"):
            matrix = perspective(self._fov, self.aspect or aspect, self._near, self._far)
        return _representable(
            self, matrix, f"fov = {self._fov:g}, aspect {self.aspect or aspect:g}"
        )


class OrthographicCamera(Camera):
    """Orthographic camera showing ``height`` world units vertically (width from aspect).

    ``OrthographicCamera(height=10.0, position, target, up, near, far, aspect, **kw)``: the
    parameters after ``height`` are those of :class:`Camera`, with the same defaults.
    """

    def __init__(self, height: float = 10.0, *args, **kw):
        super().__init__(*args, **kw)
        self.height = height

    height = scalar_property(
        "height",
        "Height of the view in world units, > 0.",
        minimum=0,
        exclusive_minimum=True,
    )

    def projection_matrix(self, aspect: float) -> np.ndarray:
        half_h = self._height / 2.0
        half_w = half_h * (self.aspect or aspect)
        with np.errstate(over="ignore", divide="ignore"):
            matrix = orthographic(-half_w, half_w, -half_h, half_h, self._near, self._far)
        what = f"height = {self._height:g}, aspect {self.aspect or aspect:g}"
        return _representable(self, matrix, f"{what}, near {self._near:g}, far {self._far:g}")


def _representable(camera, matrix: np.ndarray, what: str) -> np.ndarray:
    """``matrix`` if the GPU can hold it (finite in float32), else :class:`ValidationError`."""
    if not np.all(np.isfinite(matrix)) or np.abs(matrix).max() > FLOAT32_MAX:
        raise ValidationError(
            f"{type(camera).__name__}: {what} gives a projection beyond what the GPU can "
            "represent (float32); use a wider view"
        )
    return matrix
