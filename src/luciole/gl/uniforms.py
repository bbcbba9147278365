"""Writing uniform values: NumPy matrices to GLSL's column-major layout, optional uniforms."""

from __future__ import annotations

import moderngl
import numpy as np


def matrix_bytes(m: np.ndarray) -> bytes:
    """A NumPy row-major matrix (4x4 or 3x3) as the column-major float32 bytes GLSL expects."""
    return np.ascontiguousarray(m.T, np.float32).tobytes()


def set_uniform(program: moderngl.Program, name: str, value) -> None:
    """Set ``name`` if the program uses it (unused uniforms are optimized away).

    NumPy arrays are written as float32 in their memory order: pass matrices through
    :func:`matrix_bytes` (or transpose them) first.
    """
    uniform = program.get(name, None)
    if uniform is None:
        return
    if isinstance(value, np.ndarray):
        uniform.write(np.ascontiguousarray(value, np.float32).tobytes())
    else:
        uniform.value = value
