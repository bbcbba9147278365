"""Transforms, quaternions and small vector helpers (pure NumPy, float64).

Conventions: right-handed, +Y up, column vectors (``p' = M @ p``), quaternions as
``(x, y, z, w)``.
"""

from luciole.math.quaternion import (
    quat_from_axis_angle,
    quat_from_matrix,
    quat_multiply,
    quat_normalize,
    quat_to_matrix,
    slerp,
)
from luciole.math.transforms import (
    compose_trs,
    decompose_trs,
    look_at_rotation,
    look_at_view,
    orthographic,
    perspective,
    rotation,
    scaling,
    translation,
)
from luciole.math.vectors import as_finite_vector, normalize

__all__ = [
    "as_finite_vector",
    "compose_trs",
    "decompose_trs",
    "look_at_rotation",
    "look_at_view",
    "normalize",
    "orthographic",
    "perspective",
    "quat_from_axis_angle",
    "quat_from_matrix",
    "quat_multiply",
    "quat_normalize",
    "quat_to_matrix",
    "rotation",
    "scaling",
    "slerp",
    "translation",
]
