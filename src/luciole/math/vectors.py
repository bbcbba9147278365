"""Validated conversion of user input to NumPy vectors."""

from __future__ import annotations

import math

import numpy as np

from luciole.errors import ValidationError

#: The largest magnitude a value may have: what a float32 (the GPU's float) can hold.
FLOAT32_MAX = float(np.finfo(np.float32).max)


def _beyond_float32(name: str, value) -> ValidationError:
    return ValidationError(
        f"{name}: {value!r} is beyond what the GPU can represent (float32 holds magnitudes up "
        f"to {FLOAT32_MAX:.3g}; it would become infinity)"
    )


def require_finite(
    array: np.ndarray,
    name: str,
    *,
    minimum: float | None = None,
    above: float | None = None,
    float32: bool = False,
    what: str = "numbers",
) -> np.ndarray:
    """Return ``array`` if every value is finite, else raise :class:`ValidationError`.

    The one finite-number check of user arrays: ``minimum`` (values ``>=``) and ``above``
    (values ``>``) bound them too, ``float32`` refuses magnitudes a float32 cannot hold, and
    ``what`` names the values in the message (``"colours"``, ``"sizes"``).
    """
    bound = "" if minimum is None else f" >= {minimum:g}"
    bound += "" if above is None else f" > {above:g}"
    if not np.all(np.isfinite(array)):
        raise ValidationError(f"{name}: expected finite {what}{bound} (NaN or infinity found)")
    if array.size and minimum is not None and array.min() < minimum:
        raise ValidationError(f"{name}: expected finite {what}{bound}, got {array.min():g}")
    if array.size and above is not None and array.min() <= above:
        raise ValidationError(f"{name}: expected finite {what}{bound}, got {array.min():g}")
    if float32 and array.size and np.abs(array).max() > FLOAT32_MAX:
        raise _beyond_float32(name, float(np.abs(array).max()))
    return array


def as_finite_vector(value, size: int, name: str) -> np.ndarray:
    """Return ``value`` as a float64 vector of ``size`` finite numbers.

    Raises
    ------
    ValidationError
        If the value has another length, is not numeric, or holds NaN or infinity, or a
        magnitude beyond :data:`FLOAT32_MAX` (finite in float64, infinite on the GPU).
    """
    if type(value) is np.ndarray and value.size == size and value.dtype.kind in "fiu":
        value = value.ravel().tolist()
    if type(value) in (tuple, list) and len(value) == size:
        # The common case in plain Python, ~5x faster than NumPy's reductions on 3 numbers;
        # anything unusual (NaN, out of range, nested) takes the general path below.
        try:
            numbers = [float(v) for v in value]
        except (TypeError, ValueError):
            numbers = None
        if numbers is not None and all(-FLOAT32_MAX <= x <= FLOAT32_MAX for x in numbers):
            return np.array(numbers)
    try:
        array = np.asarray(value, dtype=np.float64).reshape(-1)
    except (TypeError, ValueError):
        raise ValidationError(f"{name}: expected {size} numbers, got {value!r}") from None
    if array.shape != (size,):
        raise ValidationError(f"{name}: expected {size} numbers, got {array.size} ({value!r})")
    if not np.all(np.isfinite(array)):
        raise ValidationError(f"{name}: expected finite numbers, got {value!r} (NaN or infinity)")
    if np.any(np.abs(array) > FLOAT32_MAX):
        raise _beyond_float32(name, tuple(array.tolist()))
    return array


def as_finite_scalar(value, name: str) -> float:
    """``value`` as a finite float within float32 range, or raise :class:`ValidationError`."""
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ValidationError(f"{name}: expected a number, got {value!r}") from None
    if not math.isfinite(number):
        raise ValidationError(f"{name}: expected a finite number, got {value!r}")
    if abs(number) > FLOAT32_MAX:
        raise _beyond_float32(name, number)
    return number


def is_scalar(value) -> bool:
    """Whether ``value`` is one number (or a 0-d array): the "one number means all three"
    forms of colours and scales. False for anything else, ragged nests of lists included."""
    if isinstance(value, (int, float)):
        return True
    try:
        return np.ndim(value) == 0
    except ValueError:  # a ragged nest of lists: as_finite_vector reports it
        return False


def normalize(vector, name: str = "vector") -> np.ndarray:
    """Return ``vector`` scaled to unit length; a zero-length vector is an error."""
    v = np.asarray(vector, dtype=np.float64)
    length = float(np.linalg.norm(v))
    if not np.isfinite(length) or length < 1e-12:
        raise ValidationError(f"{name}: expected a non-zero direction, got {tuple(v.tolist())}")
    return v / length


def as_colour(value, name: str, *, non_negative: bool = True) -> np.ndarray:
    """An RGB triple (linear) from three numbers or one grey value."""
    if is_scalar(value):
        value = (value, value, value)
    c = as_finite_vector(value, 3, name)
    if non_negative and (c[0] < 0 or c[1] < 0 or c[2] < 0):
        raise ValidationError(f"{name}: expected non-negative RGB values, got {tuple(c.tolist())}")
    return c
