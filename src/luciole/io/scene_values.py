"""Value types of scene files: numbers, colours, vectors, rotations, matrices, sizes.

Each is an ``Annotated`` type for pydantic whose validator accepts exactly the TOML forms
documented in :mod:`luciole.io.scene_file` and rejects everything else (wrong types, booleans
where a number is expected, strings like ``"1.0"``, NaN and infinity) with a message that
says what was expected and what was found.
"""

from __future__ import annotations

import difflib
import math
import re
from typing import Annotated, Any, NoReturn

from pydantic import PlainValidator, WithJsonSchema
from pydantic_core import PydanticCustomError

from luciole.errors import ValidationError as LucioleValidationError
from luciole.math.quaternion import quat_from_axis_angle, quat_multiply

_KINDS = ((bool, "boolean"), (int, "integer"), (float, "float"), (str, "string"),
          (list, "array"), (dict, "table"))  # fmt: skip


def toml_repr(value: Any, limit: int = 60, _depth: int = 0) -> str:
    """``value`` written as in TOML (``"text"``, ``true``, ``nan``, ``[1, 2]``, ``{a = 1}``);
    arrays and tables nested deeper than ``limit`` characters could show are ``[...]``,
    ``{...}`` (a file may nest 400 levels: no recursion that deep)."""
    if isinstance(value, (list, tuple, dict)) and _depth > limit // 2:
        text = "[...]" if isinstance(value, (list, tuple)) else "{...}"
    elif isinstance(value, bool):
        text = "true" if value else "false"
    elif isinstance(value, str):
        text = '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    elif isinstance(value, float) and not math.isfinite(value):
        text = "nan" if math.isnan(value) else ("inf" if value > 0 else "-inf")
    elif isinstance(value, (list, tuple)):
        text = "[" + ", ".join(toml_repr(v, limit, _depth + 1) for v in value) + "]"
    elif isinstance(value, dict):
        items = (f"{k} = {toml_repr(v, limit, _depth + 1)}" for k, v in value.items())
        text = "{" + ", ".join(items) + "}"
    else:
        text = str(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def describe(value: Any) -> str:
    """``value`` in TOML notation followed by its TOML kind, e.g. ``"abc" (string)``."""
    kind = next((name for t, name in _KINDS if isinstance(value, t)), type(value).__name__)
    return f"{toml_repr(value)} ({kind})"


def suggest(word: Any, valid) -> str:
    """``"; did you mean 'x'?"`` for the closest valid word, or ``""``."""
    if not isinstance(word, str):
        return ""
    close = difflib.get_close_matches(word, [str(v) for v in valid], n=1, cutoff=0.6)
    return f"; did you mean {close[0]!r}?" if close else ""


def fail(message: str) -> NoReturn:
    """Reject the value being validated with ``message`` (no 'Value error' prefix)."""
    raise PydanticCustomError("scene_file", message)


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _number(value: Any) -> float:
    if not _is_number(value):
        fail(f"expected a number, got {describe(value)}")
    if not math.isfinite(value):
        fail(f"expected a finite number, got {toml_repr(value)}")
    return float(value)


def _numbers(value: Any, size: int, what: str) -> tuple[float, ...]:
    if not isinstance(value, list) or len(value) != size or not all(map(_is_number, value)):
        fail(f"expected {what}, got {describe(value)}")
    if not all(math.isfinite(v) for v in value):
        fail(f"expected finite numbers, got {toml_repr(value)}")
    return tuple(float(v) for v in value)


def _vec3(value: Any) -> tuple[float, float, float]:
    return _numbers(value, 3, "3 numbers [x, y, z]")


def _colour(value: Any) -> tuple[float, float, float]:
    if _is_number(value):
        return (_number(value),) * 3
    return _numbers(value, 3, "a colour: one number (grey) or 3 numbers [r, g, b]")


def _scale(value: Any) -> tuple[float, float, float]:
    if _is_number(value):
        return (_number(value),) * 3
    return _numbers(value, 3, "a scale: one number or 3 numbers [x, y, z]")


def _matrix(value: Any) -> tuple[tuple[float, ...], ...]:
    what = "a 4x4 matrix: 4 rows of 4 numbers, translation in the last column"
    if not isinstance(value, list) or len(value) != 4:
        fail(f"expected {what}, got {describe(value)}")
    return tuple(_numbers(row, 4, what) for row in value)


_ROTATION_FORMS = (
    "a rotation: a quaternion [x, y, z, w], {angle = DEGREES, axis = [x, y, z]} "
    'or {euler = [X, Y, Z], order = "XYZ"} in degrees'
)
_AXIS_KEYS = ("angle", "axis")
_EULER_KEYS = ("euler", "order")


def _rotation(value: Any) -> tuple[float, float, float, float]:
    if isinstance(value, list):
        q = _numbers(value, 4, _ROTATION_FORMS)
        if math.hypot(*q) < 1e-12:
            fail("expected a non-zero quaternion [x, y, z, w], got [0, 0, 0, 0]")
        return q
    if not isinstance(value, dict):
        fail(f"expected {_ROTATION_FORMS}, got {describe(value)}")
    keys = _AXIS_KEYS if "angle" in value or "axis" in value else _EULER_KEYS
    unknown = [k for k in value if k not in keys]
    missing = [k for k in keys if k not in value and k != "order"]
    if unknown or missing:
        hint = suggest(unknown[0], keys) if unknown else ""
        fail(f"expected {_ROTATION_FORMS}; got {toml_repr(value)}"
             + (f" (unknown key {unknown[0]!r}{hint})" if unknown else "")
             + (f" (missing {missing[0]!r})" if missing else ""))  # fmt: skip
    if keys is _AXIS_KEYS:
        try:
            return tuple(quat_from_axis_angle(_vec3(value["axis"]), _number(value["angle"])))
        except LucioleValidationError:
            fail(f"expected a non-zero rotation axis, got {toml_repr(value['axis'])}")
    order = value.get("order", "XYZ")
    if not isinstance(order, str) or sorted(order.upper()) != ["X", "Y", "Z"]:
        fail(f'expected an Euler order such as "XYZ" or "ZYX", got {describe(order)}')
    euler = _numbers(value["euler"], 3, "3 angles [X, Y, Z] in degrees")
    angles = dict(zip("XYZ", euler, strict=True))
    q = (0.0, 0.0, 0.0, 1.0)
    for axis in order.upper():  # the first letter is applied first (about the fixed axes)
        unit = [float(axis == a) for a in "XYZ"]
        q = quat_multiply(quat_from_axis_angle(unit, angles[axis]), q)
    return tuple(float(c) for c in q)


def _text(value: Any) -> str:
    if not isinstance(value, str):
        fail(f"expected a string, got {describe(value)}")
    return value


def _name(value: Any) -> str:
    if not isinstance(value, str) or not value.strip():
        fail(f"expected a non-empty name (string), got {describe(value)}")
    return value


def _flag(value: Any) -> bool:
    if not isinstance(value, bool):
        fail(f"expected true or false, got {describe(value)}")
    return value


def integer(minimum: int | None = None) -> Any:
    """An integer type (booleans and floats rejected), optionally ``>= minimum``."""

    def check(value: Any) -> int:
        if not isinstance(value, int) or isinstance(value, bool):
            fail(f"expected an integer, got {describe(value)}")
        if minimum is not None and value < minimum:
            fail(f"expected an integer >= {minimum}, got {value}")
        return value

    schema = {"type": "integer"} | ({} if minimum is None else {"minimum": minimum})
    return Annotated[int, PlainValidator(check), WithJsonSchema(schema)]


_SIZE = re.compile(r"\s*(\d+)\s*[xX\u00d7]\s*(\d+)\s*")


def parse_size(value: Any) -> tuple[int, int]:
    """``"1280x720"`` -> ``(1280, 720)``; both sides must be positive integers.

    Raises
    ------
    ValueError
        With a message naming the expected form ``WIDTHxHEIGHT``.
    """
    match = _SIZE.fullmatch(value) if isinstance(value, str) else None
    if match is None:
        got = describe(value)
        raise ValueError(f'expected a size "WIDTHxHEIGHT" such as "1280x720", got {got}')
    width, height = int(match[1]), int(match[2])
    if width < 1 or height < 1:
        raise ValueError(f'expected "WIDTHxHEIGHT" of at least 1 pixel each, got "{value}"')
    return width, height


_RANGE_FORMS = 'a distance >= 0, inf (never cut) or "auto" (the automatic range)'


def _light_range(value: Any) -> float | None:
    """A light's ``range``: a number >= 0 (TOML's ``inf`` included) or ``"auto"`` (None)."""
    if value == "auto":
        return None
    if not _is_number(value):
        fail(f"expected {_RANGE_FORMS}, got {describe(value)}" + suggest(value, ["auto"]))
    if math.isnan(value) or value < 0:
        fail(f"expected {_RANGE_FORMS}, got {toml_repr(value)}")
    return float(value)


_NUMBER_SCHEMA = {"type": "number"}
_ARRAY3 = {"type": "array", "items": _NUMBER_SCHEMA, "minItems": 3, "maxItems": 3}
_NUMBER_OR_ARRAY3 = {"anyOf": [_NUMBER_SCHEMA, _ARRAY3]}

Number = Annotated[float, PlainValidator(_number), WithJsonSchema(_NUMBER_SCHEMA)]
Vec3 = Annotated[tuple, PlainValidator(_vec3), WithJsonSchema(_ARRAY3)]
Colour = Annotated[tuple, PlainValidator(_colour), WithJsonSchema(_NUMBER_OR_ARRAY3)]
Scale = Annotated[tuple, PlainValidator(_scale), WithJsonSchema(_NUMBER_OR_ARRAY3)]
Rotation = Annotated[tuple, PlainValidator(_rotation), WithJsonSchema({})]
Matrix4 = Annotated[tuple, PlainValidator(_matrix), WithJsonSchema({"type": "array"})]
Text = Annotated[str, PlainValidator(_text), WithJsonSchema({"type": "string"})]
Name = Annotated[str, PlainValidator(_name), WithJsonSchema({"type": "string", "minLength": 1})]
Flag = Annotated[bool, PlainValidator(_flag), WithJsonSchema({"type": "boolean"})]
LightRange = Annotated[
    Any,
    PlainValidator(_light_range),
    WithJsonSchema({"anyOf": [_NUMBER_SCHEMA, {"const": "auto"}]}),
]
