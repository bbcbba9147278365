"""Translation / rotation / scale with a matrix view, used twice by every node."""

from __future__ import annotations

import numpy as np

from luciole.changes import CHANGES
from luciole.errors import ValidationError
from luciole.math.quaternion import quat_normalize
from luciole.math.transforms import compose_trs, decompose_trs
from luciole.math.vectors import as_finite_vector, is_scalar

_IDENTITY = np.eye(4)
_IDENTITY.flags.writeable = False  # shared by identity transforms, as composed() leaves it


class Transform:
    """A ``T @ R @ S`` transform; ``rotation`` is a unit quaternion ``(x, y, z, w)``.

    A change is logged in :data:`luciole.changes.CHANGES` under the node that owns the
    transform (``_owner``, set by :class:`~luciole.scene.node.Node`), so frame planners
    recompute that node's subtree only; a geometry transform's change (``_structural``)
    counts as a change of structure.
    """

    __slots__ = ("_translation", "_rotation", "_scale", "_matrix", "_identity", "_owner",
                 "_structural")  # fmt: skip

    def __init__(self, translation=(0.0, 0.0, 0.0), rotation=(0.0, 0.0, 0.0, 1.0), scale=1.0):
        self._owner = None
        self._structural = False
        if (type(translation) is tuple and translation == (0.0, 0.0, 0.0)
                and type(rotation) is tuple and rotation == (0.0, 0.0, 0.0, 1.0)
                and type(scale) in (int, float) and scale == 1.0):  # fmt: skip
            # The identity (every node's geometry transform, most nodes): what the setters
            # and composed() would store, without validating and composing it again.
            self._translation, self._rotation = np.zeros(3), np.array([0.0, 0.0, 0.0, 1.0])
            self._scale, self._matrix, self._identity = np.ones(3), _IDENTITY, True
            return
        self.translation = translation
        if type(rotation) is tuple and rotation == (0.0, 0.0, 0.0, 1.0):
            self._rotation = np.array([0.0, 0.0, 0.0, 1.0])  # what the setter would store
        else:
            self.rotation = rotation
        if type(scale) in (int, float) and scale == 1.0:
            self._scale = np.ones(3)
        else:
            self.scale = scale

    def __getstate__(self) -> dict:
        # Without the owner: a transform pickles alone (the farm names what cannot be
        # pickled by pickling a node's fields); Node.__setstate__ links it again.
        return {name: getattr(self, name) for name in self.__slots__ if name != "_owner"
                and hasattr(self, name)}  # fmt: skip

    def __setstate__(self, state: dict) -> None:
        self._owner = None
        for name, value in state.items():
            setattr(self, name, value)

    @property
    def translation(self) -> np.ndarray:
        return self._translation.copy()

    @translation.setter
    def translation(self, value) -> None:
        self._translation = as_finite_vector(value, 3, "translation")
        self._matrix = None
        if self._owner is not None:
            CHANGES.moved(self._owner)
        elif self._structural:
            CHANGES.changed_structure()

    @property
    def rotation(self) -> np.ndarray:
        return self._rotation.copy()

    @rotation.setter
    def rotation(self, value) -> None:
        self._rotation = quat_normalize(as_finite_vector(value, 4, "rotation (x, y, z, w)"))
        self._matrix = None
        if self._owner is not None:
            CHANGES.moved(self._owner)
        elif self._structural:
            CHANGES.changed_structure()

    @property
    def scale(self) -> np.ndarray:
        return self._scale.copy()

    @scale.setter
    def scale(self, value) -> None:
        if is_scalar(value):
            value = (value, value, value)
        s = as_finite_vector(value, 3, "scale")
        if np.any(np.abs(s) < 1e-12):
            raise ValidationError(f"scale: expected non-zero factors, got {tuple(s.tolist())}")
        self._scale = s
        self._matrix = None
        if self._owner is not None:
            CHANGES.moved(self._owner)
        elif self._structural:
            CHANGES.changed_structure()

    @property
    def matrix(self) -> np.ndarray:
        """The 4x4 matrix ``T @ R @ S``; setting it decomposes it (no shear allowed)."""
        return self.composed().copy()

    def composed(self) -> np.ndarray:
        """The cached ``T @ R @ S`` itself (not a copy: do not modify), for the renderer."""
        if self._matrix is None:  # composed once per change, not once per frame
            self._matrix = compose_trs(self._translation, self._rotation, self._scale)
            self._matrix.flags.writeable = False
            self._identity = bool(np.array_equal(self._matrix, _IDENTITY))
        return self._matrix

    def composed_or_none(self) -> np.ndarray | None:
        """:meth:`composed`, or ``None`` when it is exactly the identity (nothing to apply)."""
        matrix = self.composed()
        return None if self._identity else matrix

    @matrix.setter
    def matrix(self, value) -> None:
        self._translation, self._rotation, self._scale = decompose_trs(value)
        self._matrix = None
        if self._owner is not None:
            CHANGES.moved(self._owner)
        elif self._structural:
            CHANGES.changed_structure()

    @property
    def is_identity(self) -> bool:
        return (
            not self._translation.any()
            and np.allclose(self._rotation, (0, 0, 0, 1))
            and np.allclose(self._scale, 1.0)
        )
