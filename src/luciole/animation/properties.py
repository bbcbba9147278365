"""Which properties of an object can be animated, and how animated values are written back.

A property is animatable when reading it gives a number or a 1-D vector of numbers and it can
be assigned (a plain attribute, or a property with a setter, which validates the value).
Booleans, ``None``, matrices and read-only properties are not animatable.

Some objects validate properties together (a spot light's ``inner_angle <= outer_angle``, a
point light's attenuation, a camera's ``near < far``). Writing them one at a time could pass
through a state the setters reject, so the values of such a group are written in one call of
the object's combined setter (``set_cone``, ``set_attenuation``, ``set_clip``), with the
current value for any member that is not animated. A class can declare more groups in a
class attribute ``animation_setters = {"set_x": ("a", "b")}``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from luciole.errors import AnimationError, ValidationError

#: combined setter name -> the properties it takes, in argument order
COMBINED_SETTERS: dict[str, tuple[str, ...]] = {
    "set_cone": ("inner_angle", "outer_angle"),
    "set_attenuation": ("constant", "linear", "quadratic"),
    "set_clip": ("near", "far"),
}

#: properties that hold a unit quaternion (x, y, z, w) and interpolate by slerp
ROTATION_PROPERTIES = frozenset({"rotation", "geometry_rotation"})


@dataclass(frozen=True)
class PropertySpec:
    """What an animatable property holds.

    ``kind`` is ``"scalar"`` (a float), ``"vector"`` (``size`` floats) or ``"rotation"``
    (a quaternion, ``size`` 4).
    """

    name: str
    kind: str
    size: int


def object_label(target) -> str:
    """The name used in messages: the object's ``name`` if it has one, else its class."""
    name = getattr(target, "name", None)
    return name if isinstance(name, str) and name else type(target).__name__


def canonical_property(target, name: str) -> str:
    """Resolve aliases: a point light's or camera's ``position`` is its ``translation``.

    A class declares its aliases as ``animation_aliases = {"position": "translation"}``; an
    alias holds while the property is the one that class defines (a subclass redefining
    ``position`` as something else animates its own property). The animation package thus
    needs no import of the classes it animates.
    """
    for cls in type(target).__mro__:
        aliases = vars(cls).get("animation_aliases")
        if aliases and name in aliases:
            own = getattr(type(target), name, None) is vars(cls).get(name)
            return aliases[name] if own else name
    return name


def resolve_property(target, name) -> PropertySpec:
    """Check that ``target.name`` is an animatable number or vector, and describe it.

    Raises
    ------
    AnimationError
        Naming the object and the property, if it does not exist, is read-only, is
        private, or does not hold numbers.
    """
    label = object_label(target)
    if not isinstance(name, str) or not name or name.startswith("_"):
        raise AnimationError(f"{label}: {name!r} is not a property name that can be animated")
    where = f"{label}.{name}"
    attribute = getattr(type(target), name, None)
    if isinstance(attribute, property):
        if attribute.fset is None:
            raise AnimationError(f"{where}: the property is read-only and cannot be animated")
    elif callable(attribute):
        raise AnimationError(f"{where}: is a method, not a property that can be animated")
    elif attribute is None and name not in getattr(target, "__dict__", {}):
        raise AnimationError(f"{where}: {type(target).__name__} has no property {name!r}")
    excluded = getattr(type(target), "animation_excluded", {})
    if name in excluded:  # declared by the class (the scene's duration)
        raise AnimationError(f"{where}: {excluded[name]}")
    current = getattr(target, name)
    if isinstance(current, (bool, np.bool_)) or current is None:
        raise AnimationError(f"{where}: holds {current!r}, not a number or a vector")
    try:
        array = np.asarray(current, dtype=np.float64)
    except (TypeError, ValueError):
        raise AnimationError(
            f"{where}: holds a {type(current).__name__}, not a number or a vector"
        ) from None
    if array.ndim == 0:
        return PropertySpec(name, "scalar", 1)
    if array.ndim != 1 or array.size == 0:
        raise AnimationError(
            f"{where}: holds an array of shape {array.shape}; only numbers and 1-D vectors "
            "can be animated (animate a matrix through translation, rotation and scale)"
        )
    if name in ROTATION_PROPERTIES and array.size == 4:
        return PropertySpec(name, "rotation", 4)
    return PropertySpec(name, "vector", int(array.size))


def setter_groups(target) -> dict[str, tuple[str, ...]]:
    """The combined setters this object has (a method of that name must exist)."""
    declared = {**COMBINED_SETTERS, **getattr(type(target), "animation_setters", {})}
    return {m: names for m, names in declared.items() if callable(getattr(target, m, None))}


def grouped_properties(target) -> frozenset[str]:
    """Properties of ``target`` that are written through a combined setter."""
    return frozenset(n for names in setter_groups(target).values() for n in names)


def write_values(target, values: dict[str, object]) -> None:
    """Assign ``values`` (property name -> value) to ``target``, grouped properties together.

    Raises
    ------
    ValidationError
        From the object's setters, when they reject a value.
    """
    remaining = dict(values)
    for method, names in setter_groups(target).items():
        if any(n in remaining for n in names):
            args = [remaining.pop(n) if n in remaining else getattr(target, n) for n in names]
            getattr(target, method)(*args)
    for name, value in remaining.items():
        setattr(target, name, value)


def check_accepted(target, name: str, value, where: str) -> None:
    """Try ``value`` on ``target.name`` through its setter, then restore the current value.

    Properties written through a combined setter are skipped: whether a value is valid there
    depends on the other members of the group at the same time.

    Raises
    ------
    AnimationError
        Prefixed by ``where`` (the track and key), when the setter rejects the value.
    """
    if name in grouped_properties(target):
        return
    original = getattr(target, name)
    try:
        setattr(target, name, value)
    except ValidationError as error:
        raise AnimationError(f"{where}: the value is rejected by {name}: {error}") from None
    finally:
        setattr(target, name, original)
