"""Cameras: perspective and orthographic projections on a scene node.

A camera looks along its local -Z with +Y up. Place it with ``position``/``target``/``up``
or through its node transform (it follows its parents like any node). The aspect ratio
comes from the render size unless ``aspect`` is given.
"""

from __future__ import annotations

import numpy as np

from luciole.errors import ValidationError
from luciole.math.transforms import look_at_rotation, orthographic, perspective
from luciole.math.vectors import as_finite_scalar, as_finite_vector
from luciole.scene.node import Node


class Camera(Node):
    """Base camera: clip planes, optional fixed aspect, view matrix from the world matrix."""

    def __init__(
        self,
        position=(0.0, 0.0, 5.0),
        target=None,
        up=(0.0, 1.0, 0.0),
        near: float = 0.1,
        far: float = 100.0,
        aspect: float | None = None,
        **kw,
    ):
        kw.setdefault("translation", position)
        super().__init__(**kw)
        self.set_clip(near, far)
        self.aspect = None if aspect is None else self._positive(aspect, "aspect")
        if target is not None:
            self.look_at(target, up)

    @staticmethod
    def _positive(value, name: str) -> float:
        v = as_finite_scalar(value, name)
        if v <= 0:
            raise ValidationError(f"{name}: expected > 0, got {v}")
        return v

    def set_clip(self, near: float, far: float) -> None:
        near = self._positive(near, f"{type(self).__name__}.near")
        far = self._positive(far, f"{type(self).__name__}.far")
        if far <= near:
            raise ValidationError(f"{type(self).__name__}: far ({far}) must exceed near ({near})")
        self._near, self._far = near, far

    @property
    def near(self) -> float:
        return self._near

    @near.setter
    def near(self, value: float) -> None:
        self.set_clip(value, self._far)

    @property
    def far(self) -> float:
        return self._far

    @far.setter
    def far(self, value: float) -> None:
        self.set_clip(self._near, value)

    @property
    def position(self) -> np.ndarray:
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
        raise NotImplementedError


class PerspectiveCamera(Camera):
    """Perspective camera with a vertical field of view ``fov`` in degrees, in (0, 180)."""

    def __init__(
        self,
        fov: float = 45.0,
        position=(0.0, 0.0, 5.0),
        target=(0.0, 0.0, 0.0),
        up=(0.0, 1.0, 0.0),
        near: float = 0.1,
        far: float = 100.0,
        aspect: float | None = None,
        **kw,
    ):
        super().__init__(position, target, up, near, far, aspect, **kw)
        self.fov = fov

    @property
    def fov(self) -> float:
        return self._fov

    @fov.setter
    def fov(self, value: float) -> None:
        v = as_finite_scalar(value, "PerspectiveCamera.fov")
        if not 0.0 < v < 180.0:
            raise ValidationError(f"PerspectiveCamera.fov: expected degrees in (0, 180), got {v}")
        self._fov = v

    def projection_matrix(self, aspect: float) -> np.ndarray:
        return perspective(self._fov, self.aspect or aspect, self._near, self._far)


class OrthographicCamera(Camera):
    """Orthographic camera showing ``height`` world units vertically (width from aspect)."""

    def __init__(
        self,
        height: float = 10.0,
        position=(0.0, 0.0, 5.0),
        target=(0.0, 0.0, 0.0),
        up=(0.0, 1.0, 0.0),
        near: float = 0.1,
        far: float = 100.0,
        aspect: float | None = None,
        **kw,
    ):
        super().__init__(position, target, up, near, far, aspect, **kw)
        self.height = height

    @property
    def height(self) -> float:
        return self._height

    @height.setter
    def height(self, value: float) -> None:
        self._height = self._positive(value, "OrthographicCamera.height")

    def projection_matrix(self, aspect: float) -> np.ndarray:
        half_h = self._height / 2.0
        half_w = half_h * (self.aspect or aspect)
        return orthographic(-half_w, half_w, -half_h, half_h, self._near, self._far)
