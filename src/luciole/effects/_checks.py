"""Validation helpers shared by the effect classes (pure Python, no GL).

Each has the signature ``(value, name, ...)`` of a :mod:`luciole.validated` converter.
"""

from __future__ import annotations

import numpy as np

from luciole.errors import ValidationError
from luciole.math.vectors import as_finite_scalar, as_finite_vector


def colour(value, name: str) -> np.ndarray:
    """An RGB triple (or one grey value) of finite numbers >= 0, as float64."""
    try:
        array = np.broadcast_to(np.asarray(value, dtype=float), (3,))
    except (TypeError, ValueError):
        raise ValidationError(
            f"{name}: expected an RGB triple or one number, got {value!r}"
        ) from None
    c = as_finite_vector(array, 3, name)
    if np.any(c < 0):
        raise ValidationError(f"{name}: expected non-negative RGB values, got {tuple(c.tolist())}")
    return c


def non_negative(value, name: str, upper: float | None = None) -> float:
    """A finite number >= 0 (and <= ``upper`` when given)."""
    v = as_finite_scalar(value, name)
    if v < 0:
        raise ValidationError(f"{name}: expected a value >= 0, got {v}")
    if upper is not None and v > upper:
        raise ValidationError(f"{name}: expected a value <= {upper}, got {v}")
    return v


def choice(value, name: str, options: tuple[str, ...]) -> str:
    """One of ``options`` (strings, case-sensitive)."""
    if not isinstance(value, str) or value not in options:
        known = ", ".join(repr(o) for o in options)
        raise ValidationError(f"{name}: expected one of {known}, got {value!r}")
    return value
