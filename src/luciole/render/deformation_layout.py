"""How skin joint matrices and morph-target deltas are laid out in float textures, for the
GL executor (``gl/deformation.py``) and the page alike (``chunks/vertex_deformation.glsl``
reads them): joint ``j``'s matrix is row ``j``, its columns the 4 RGBA texels; target
``t``'s position deltas fill rows ``[2t R, (2t + 1) R)``, its normal deltas the next ``R``,
``R = ceil(N / MORPH_WIDTH)`` rows of ``MORPH_WIDTH`` vertices.
"""

from __future__ import annotations

import math

import numpy as np

#: vertices per row of a morph texture
MORPH_WIDTH = 1024


def joint_matrix_texels(matrices: np.ndarray) -> np.ndarray:
    """(J, 4, 4) matrices as (J, 4, 4) float32 texels: row j, texel c = column c."""
    return np.ascontiguousarray(np.asarray(matrices).transpose(0, 2, 1), np.float32)


def morph_texels(geometry) -> tuple[np.ndarray, int]:
    """The morph texture's (rows, MORPH_WIDTH, 4) float32 texels and R (rows per block)."""
    positions = np.asarray(geometry.morph_positions, np.float32)
    count, n = positions.shape[:2]
    normals = geometry.morph_normals
    normals = np.zeros_like(positions) if normals is None else np.asarray(normals, np.float32)
    rows = max(1, math.ceil(n / MORPH_WIDTH))
    texels = np.zeros((2 * count, rows * MORPH_WIDTH, 4), np.float32)
    texels[0::2, :n, :3] = positions
    texels[1::2, :n, :3] = normals
    return texels.reshape(2 * count * rows, MORPH_WIDTH, 4), rows
