"""Validated properties: one definition of the getter/setter pair the scene classes repeat.

Each factory returns a plain :class:`property` (so the animation system, which looks for
``isinstance(attribute, property)`` with an ``fset``, sees it as animatable) that stores its
value in ``self._<name>``. The setter converts and checks the value; an invalid one raises
:class:`~luciole.errors.ValidationError` naming ``Owner.name``, where ``Owner`` is the class
name of the object (or what ``label(obj)`` returns when a ``label`` is given).

>>> from luciole.validated import colour_property, scalar_property
>>> class Lamp:
...     colour = colour_property("colour", "Emitted colour (linear RGB, >= 0).")
...     power = scalar_property("power", "Power in watts, > 0.", minimum=0,
...                             exclusive_minimum=True)
>>> lamp = Lamp()
>>> lamp.power = 60
>>> lamp.power = 0
Traceback (most recent call last):
...
luciole.errors.ValidationError: Lamp.power: expected > 0, got 0.0
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from luciole.errors import ValidationError
from luciole.math.vectors import as_colour, as_finite_scalar, as_finite_vector

#: ``convert(value, where) -> stored value``; raises ValidationError naming ``where``
Converter = Callable[[Any, str], Any]


def validated_property(
    name: str,
    convert: Converter,
    doc: str,
    *,
    copy: bool = False,
    optional: bool = False,
    label: Callable[[Any], str] | None = None,
) -> property:
    """A property stored in ``self._<name>`` whose setter stores ``convert(value, where)``.

    Parameters
    ----------
    name : str
        The public name; messages say ``f"{Owner}.{name}"``.
    convert : callable ``(value, where) -> stored``
        Checks and converts a value, raising :class:`ValidationError` that names ``where``.
    doc : str
        The property's docstring.
    copy : bool, default False
        Return ``stored.copy()`` from the getter (for NumPy arrays the caller must not
        modify in place).
    optional : bool, default False
        Accept and store ``None`` without calling ``convert``.
    label : callable ``obj -> str``, optional
        How messages name the object (default: its class name).
    """
    attribute = f"_{name}"
    owner = label or _class_name

    def fget(self):
        value = getattr(self, attribute)
        return value.copy() if copy and value is not None else value

    def fset(self, value) -> None:
        if not (optional and value is None):
            value = convert(value, f"{owner(self)}.{name}")
        setattr(self, attribute, value)

    fget.__name__ = fset.__name__ = name
    return property(fget, fset, doc=doc)


def colour_property(
    name: str,
    doc: str,
    *,
    non_negative: bool = True,
    label: Callable[[Any], str] | None = None,
) -> property:
    """An RGB colour (linear; one number means grey), see :func:`~luciole.math.vectors.as_colour`.

    The getter returns a copy (a float64 array of 3). With ``non_negative`` (the default) a
    negative channel is rejected with "expected non-negative RGB values".
    """

    def convert(value, where: str) -> np.ndarray:
        return as_colour(value, where, non_negative=non_negative)

    return validated_property(name, convert, doc, copy=True, label=label)


def scalar_property(
    name: str,
    doc: str,
    *,
    minimum: float | None = None,
    maximum: float | None = None,
    exclusive_minimum: bool = False,
    exclusive_maximum: bool = False,
    expected: str | None = None,
    optional: bool = False,
    label: Callable[[Any], str] | None = None,
) -> property:
    """A finite float within optional bounds, checked by :func:`bounded_scalar`.

    ``optional`` also accepts ``None`` (meaning "unset"); the other parameters are those of
    :func:`bounded_scalar`.
    """

    def convert(value, where: str) -> float:
        return bounded_scalar(
            value,
            where,
            minimum=minimum,
            maximum=maximum,
            exclusive_minimum=exclusive_minimum,
            exclusive_maximum=exclusive_maximum,
            expected=expected,
        )

    return validated_property(name, convert, doc, optional=optional, label=label)


def flag_property(name: str, doc: str, *, label: Callable[[Any], str] | None = None) -> property:
    """A boolean (``True``/``False`` or a NumPy bool; numbers and strings are rejected)."""
    return validated_property(name, as_flag, doc, label=label)


def member_property(
    name: str, setter: str, members: Sequence[str], doc: str, *, copy: bool = False
) -> property:
    """One value of a group that is validated together by the combined method ``setter``.

    Assigning ``obj.<name> = v`` calls ``obj.<setter>(*values)`` with ``v`` in ``name``'s
    place and the current ``obj._<member>`` for the others (as a spot light's
    ``inner_angle`` goes through ``set_cone(inner, outer)``). The combined method validates
    and stores every ``self._<member>``.
    """
    if name not in members:
        raise ValueError(f"member_property: {name!r} is not one of {tuple(members)}")
    attribute = f"_{name}"

    def fget(self):
        value = getattr(self, attribute)
        return value.copy() if copy else value

    def fset(self, value) -> None:
        values = [value if m == name else getattr(self, f"_{m}") for m in members]
        getattr(self, setter)(*values)

    fget.__name__ = fset.__name__ = name
    return property(fget, fset, doc=doc)


def uploaded_array_property(name: str, store: Callable[[Any, Any], np.ndarray],
                            doc: str) -> property:  # fmt: skip
    """A per-element array a renderer uploads, stored in ``self._<name>``.

    The getter returns a read-only view (write by assigning); the setter stores
    ``store(self, value)`` (which converts and checks it, and may adjust the object's other
    arrays) and increments ``self.version``, which tells the renderer to upload again.
    """
    attribute = f"_{name}"

    def fget(self):
        view = getattr(self, attribute).view()
        view.flags.writeable = False
        return view

    def fset(self, value) -> None:
        setattr(self, attribute, store(self, value))
        self.version += 1

    fget.__name__ = fset.__name__ = name
    return property(fget, fset, doc=doc)


def bounded_scalar(
    value,
    where: str,
    *,
    minimum: float | None = None,
    maximum: float | None = None,
    exclusive_minimum: bool = False,
    exclusive_maximum: bool = False,
    expected: str | None = None,
) -> float:
    """``value`` as a finite float within the bounds, or raise :class:`ValidationError`.

    The message is ``f"{where}: expected {expected}, got {number}"``. Without ``expected``
    it is made from the bounds, written as given (pass ``0``, not ``0.0``, to read
    ``>= 0``): ``>= minimum`` (``>`` when exclusive), ``<= maximum`` (``<``), or with both
    ``a number in [minimum, maximum]`` with ``(`` / ``)`` for exclusive ends.
    """
    number = as_finite_scalar(value, where)
    below = minimum is not None and (number <= minimum if exclusive_minimum else number < minimum)
    above = maximum is not None and (number >= maximum if exclusive_maximum else number > maximum)
    if below or above:
        if expected is None:
            expected = _describe_bounds(minimum, maximum, exclusive_minimum, exclusive_maximum)
        raise ValidationError(f"{where}: expected {expected}, got {number}")
    return number


def as_flag(value, where: str) -> bool:
    """A boolean (True/False, not a number or a string)."""
    if not isinstance(value, (bool, np.bool_)):
        raise ValidationError(f"{where}: expected True or False, got {value!r}")
    return bool(value)


def _describe_bounds(minimum, maximum, exclusive_minimum: bool, exclusive_maximum: bool) -> str:
    if maximum is None:
        return f"{'>' if exclusive_minimum else '>='} {minimum}"
    if minimum is None:
        return f"{'<' if exclusive_maximum else '<='} {maximum}"
    opening = "(" if exclusive_minimum else "["
    closing = ")" if exclusive_maximum else "]"
    return f"a number in {opening}{minimum}, {maximum}{closing}"


def _class_name(obj) -> str:
    return type(obj).__name__


# -- converters with the (value, name, ...) signature, shared by the data classes ----------
def as_rgb(value, name: str) -> np.ndarray:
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


def as_non_negative(value, name: str, upper: float | None = None) -> float:
    """A finite number >= 0 (and <= ``upper`` when given)."""
    v = as_finite_scalar(value, name)
    if v < 0:
        raise ValidationError(f"{name}: expected a value >= 0, got {v}")
    if upper is not None and v > upper:
        raise ValidationError(f"{name}: expected a value <= {upper}, got {v}")
    return v


def as_choice(value, name: str, options: tuple[str, ...], *, ignore_case: bool = False) -> str:
    """One of ``options`` (strings; with ``ignore_case``, any case, returned lower-case)."""
    if ignore_case and isinstance(value, str) and value.lower() in options:
        return value.lower()
    if not isinstance(value, str) or value not in options:
        known = ", ".join(repr(o) for o in options)
        raise ValidationError(f"{name}: expected one of {known}, got {value!r}")
    return value
