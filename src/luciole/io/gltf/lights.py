"""``KHR_lights_punctual`` lights as luciole's Phong lights.

glTF lights are photometric (directional: lux, point and spot: candela) and three.js shades
them with a Lambert term ``albedo / pi``. luciole's Phong diffuse term is ``Kd * Ld * N.L``,
so each light maps to::

    Ld = Ls = color * intensity / pi          La = 0
    point, spot: constant 1e-4, linear 0, quadratic 1      (1 / d^2, finite at d = 0)
    range: the file's (a hard cut where three.js fades out), else automatic
    spot:  inner_angle, outer_angle = degrees(innerConeAngle), degrees(outerConeAngle)
    direction (0, 0, -1): glTF lights shine along their node's -Z

With the materials of :func:`luciole.io.gltf.materials.phong_from_pbr` (``Kd`` = the base
colour) a surface facing a light gets three.js's diffuse brightness. What differs: three.js
fades point and spot lights smoothly to zero at their range (``(1 - (d/range)^4)^2``), luciole
cuts them there; its spot cone is a smoothstep in cosine between the two angles, luciole's a
linear ramp.
"""

from __future__ import annotations

import math

import numpy as np

from luciole.errors import ValidationError
from luciole.io.gltf.document import Document
from luciole.scene.lights import DirectionalLight, Light, PointLight, SpotLight

EXTENSION = "KHR_lights_punctual"
#: Attenuation (constant, linear, quadratic) of glTF's inverse-square law; the tiny constant
#: keeps it finite at the light itself.
INVERSE_SQUARE = (1e-4, 0.0, 1.0)
#: luciole's spot cones need a positive inner angle; glTF's default 0 becomes this (degrees)
MIN_INNER_ANGLE = 1e-3


def light_definitions(doc: Document) -> list:
    """The file's ``extensions.KHR_lights_punctual.lights`` (an empty list without it)."""
    ext = (doc.raw.get("extensions") or {}).get(EXTENSION) or {}
    lights = ext.get("lights") or []
    if not isinstance(lights, list):
        raise doc.error(f"extensions.{EXTENSION}.lights", "expected an array")
    return lights


def node_light(doc: Document, node, where: str) -> int | None:
    """The light index a node refers to, or None."""
    ext = (node.extensions or {}).get(EXTENSION)
    if ext is None:
        return None
    index = ext.get("light") if isinstance(ext, dict) else None
    count = len(light_definitions(doc))
    if isinstance(index, bool) or not isinstance(index, int) or not 0 <= index < count:
        raise doc.error(
            f"{where}.extensions.{EXTENSION}.light",
            f"index {index!r} is out of range: the file has {count} lights",
        )
    return index


def build_light(doc: Document, index: int) -> Light:
    """A new luciole light for ``KHR_lights_punctual.lights[index]`` (mapping above)."""
    spec = light_definitions(doc)[index]
    here = f"extensions.{EXTENSION}.lights[{index}]"
    if not isinstance(spec, dict):
        raise doc.error(here, "expected an object")
    colour = _numbers(doc, spec.get("color", [1.0, 1.0, 1.0]), 3, f"{here}.color")
    intensity = _number(doc, spec.get("intensity", 1.0), f"{here}.intensity", minimum=0.0)
    strength = tuple(float(c) * intensity / math.pi for c in colour)
    name = spec.get("name") if isinstance(spec.get("name"), str) else None
    kind = spec.get("type")
    common = dict(ambient=0.0, diffuse=strength, specular=strength, name=name)
    try:
        if kind == "directional":
            return DirectionalLight(direction=(0.0, 0.0, -1.0), **common)
        if kind not in ("point", "spot"):
            raise doc.error(f"{here}.type", f"expected directional, point or spot, got {kind!r}")
        reach = spec.get("range")
        reach = None if reach is None else _number(doc, reach, f"{here}.range", minimum=0.0)
        constant, linear, quadratic = INVERSE_SQUARE
        attenuation = dict(constant=constant, linear=linear, quadratic=quadratic, range=reach)
        if kind == "point":
            return PointLight(**attenuation, **common)
        cone = spec.get("spot") or {}
        outer = _number(
            doc, cone.get("outerConeAngle", math.pi / 4), f"{here}.spot.outerConeAngle", minimum=0.0
        )
        inner = _number(
            doc, cone.get("innerConeAngle", 0.0), f"{here}.spot.innerConeAngle", minimum=0.0
        )
        outer_deg = min(max(math.degrees(outer), MIN_INNER_ANGLE), 90.0)
        inner_deg = min(max(math.degrees(inner), MIN_INNER_ANGLE), outer_deg)
        return SpotLight(
            direction=(0.0, 0.0, -1.0),
            inner_angle=inner_deg,
            outer_angle=outer_deg,
            **attenuation,
            **common,
        )
    except ValidationError as exc:
        if str(exc).startswith(doc.name):
            raise
        raise doc.error(here, str(exc)) from None


def _number(doc, value, where, minimum=None) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise doc.error(where, f"expected a number, got {value!r}")
    if minimum is not None and value < minimum:
        raise doc.error(where, f"expected a number >= {minimum:g}, got {value!r}")
    return float(value)


def _numbers(doc, value, size, where) -> np.ndarray:
    if not isinstance(value, list) or len(value) != size:
        raise doc.error(where, f"expected {size} numbers, got {value!r}")
    return np.array([_number(doc, v, where, minimum=0.0) for v in value])
