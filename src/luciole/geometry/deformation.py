"""Validation of a geometry's deformation arrays: skin joints and weights, morph targets.

:class:`~luciole.geometry.Geometry` keeps them beside its vertices (read-only, replaced
whole); the renderer deforms the vertices on the GPU (see :mod:`luciole.scene.skin` and
:mod:`luciole.reference.skinning` for the equations).
"""

from __future__ import annotations

import numpy as np

from luciole.errors import ValidationError
from luciole.math.vectors import require_finite

#: joints a vertex can follow (glTF's JOINTS_0 / WEIGHTS_0)
JOINTS_PER_VERTEX = 4
#: morph targets a geometry can hold (the vertex stage's weight array)
MAX_MORPH_TARGETS = 32


def joint_array(value, rows: int) -> np.ndarray:
    """(rows, 4) uint16 joint indices (fewer columns are padded with joint 0)."""
    array = _numbers(value, "joints")
    if array.ndim == 1:
        array = array.reshape(-1, 1)
    if array.ndim != 2 or array.shape[0] != rows or not 1 <= array.shape[1] <= JOINTS_PER_VERTEX:
        raise ValidationError(
            f"joints: expected shape ({rows}, {JOINTS_PER_VERTEX}), one row per vertex, "
            f"got {array.shape}"
        )
    if array.size and (np.any(array != np.round(array)) or array.min() < 0 or array.max() > 65535):
        raise ValidationError("joints: expected whole joint indices in [0, 65535]")
    padded = np.zeros((rows, JOINTS_PER_VERTEX), np.uint16)
    padded[:, : array.shape[1]] = array
    return padded


def weight_array(value, rows: int) -> np.ndarray:
    """(rows, 4) float32 joint weights, finite and >= 0 (fewer columns padded with 0)."""
    array = _numbers(value, "weights")
    if array.ndim == 1:
        array = array.reshape(-1, 1)
    if array.ndim != 2 or array.shape[0] != rows or not 1 <= array.shape[1] <= JOINTS_PER_VERTEX:
        raise ValidationError(
            f"weights: expected shape ({rows}, {JOINTS_PER_VERTEX}), one row per vertex, "
            f"got {array.shape}"
        )
    require_finite(array, "weights", minimum=0, what="weights")
    padded = np.zeros((rows, JOINTS_PER_VERTEX), np.float32)
    padded[:, : array.shape[1]] = array
    return padded


def morph_array(value, rows: int, name: str) -> np.ndarray:
    """(K, rows, 3) float32 per-target vertex deltas, K <= MAX_MORPH_TARGETS."""
    array = _numbers(value, name)
    if array.ndim == 2:
        array = array[None]
    if array.ndim != 3 or array.shape[1:] != (rows, 3):
        raise ValidationError(
            f"{name}: expected shape (targets, {rows}, 3), a delta per target and vertex, "
            f"got {array.shape}"
        )
    if len(array) > MAX_MORPH_TARGETS:
        raise ValidationError(
            f"{name}: {len(array)} morph targets; luciole draws at most {MAX_MORPH_TARGETS}"
        )
    require_finite(array, name, float32=True, what="deltas")
    return np.ascontiguousarray(array, np.float32)


def _numbers(value, name: str) -> np.ndarray:
    try:
        return np.asarray(value, np.float64)
    except (TypeError, ValueError):
        raise ValidationError(f"{name}: expected a numeric array") from None
