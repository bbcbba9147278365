"""Light sources of the Phong model (pure data; the renderer packs them for the GPU).

For a surface point ``P`` with unit normal ``N``, unit vector to the camera ``V`` and material
colours ``Ka, Kd, Ks`` and shininess ``s``, every light contributes (classic Phong, not
Blinn-Phong)::

    L        = -direction                       (directional)
             = normalize(position - P)          (point, spot)
    diffuse  = max(N . L, 0)
    specular = pow(clamp(V . reflect(-L, N), 0, 1), s)
    colour   = La*Ka + diffuse*Ld*Kd + specular*Ls*Ks

Point and spot lights multiply all three terms (ambient included) by the attenuation
``1 / (constant + linear*d + quadratic*d^2)`` with ``d = |position - P|``. Spot lights
multiply the diffuse and specular terms by the cone factor
``clamp((cos_theta - cos(outer)) / (cos(inner) - cos(outer)), 0, 1)`` with
``cos_theta = L . -direction``; with ``inner == outer`` it is a hard cut-off (1 inside, 0
outside). The sum over all lights is clamped to [0, 1] (linear colour, no gamma).

Positions and directions are in the light node's local space and follow its parents.
"""

from __future__ import annotations

import numpy as np

from luciole.errors import ValidationError
from luciole.math.vectors import as_finite_scalar, as_finite_vector, normalize
from luciole.scene.node import Node
from luciole.validated import colour_property, member_property, validated_property

_ATTENUATION = ("constant", "linear", "quadratic")
_CONE = ("inner_angle", "outer_angle")


def _direction(value, name: str) -> np.ndarray:
    d = as_finite_vector(value, 3, name)
    normalize(d, name)  # rejects a zero-length direction
    return d


class Light(Node):
    """Base of all lights: the ambient, diffuse and specular colours (linear RGB, >= 0)."""

    def __init__(self, ambient=0.0, diffuse=1.0, specular=1.0, *, name=None, **node_kwargs):
        super().__init__(name, **node_kwargs)
        self.ambient = ambient
        self.diffuse = diffuse
        self.specular = specular
        self.enabled = True

    ambient = colour_property("ambient", "Ambient colour ``La`` (linear RGB; a scalar means grey).")
    diffuse = colour_property(
        "diffuse", "Diffuse colour ``Ld`` (linear RGB; may exceed 1 for a bright light)."
    )
    specular = colour_property("specular", "Specular colour ``Ls`` (linear RGB).")


class DirectionalLight(Light):
    """A light infinitely far away whose rays travel along ``direction`` (need not be unit).

    ``L = -normalize(world direction)``; no attenuation.
    """

    def __init__(self, direction=(0.0, -1.0, 0.0), ambient=0.0, diffuse=1.0, specular=1.0, **kw):
        super().__init__(ambient, diffuse, specular, **kw)
        self.direction = direction

    direction = validated_property(
        "direction",
        _direction,
        "Direction of travel of the light's rays in its local space (3 numbers, not zero; "
        "need not be unit length).",
        copy=True,
    )

    @property
    def world_direction(self) -> np.ndarray:
        """Unit direction of travel of the light in world space."""
        return normalize(self.world_matrix[:3, :3] @ self._direction, "world direction")


class PointLight(Light):
    """A light at ``position`` (the node's translation) radiating in all directions.

    All three terms are scaled by ``1 / (constant + linear*d + quadratic*d^2)``; the three
    coefficients are >= 0 and not all zero.
    """

    def __init__(
        self,
        position=(0.0, 0.0, 0.0),
        ambient=0.0,
        diffuse=1.0,
        specular=1.0,
        constant: float = 1.0,
        linear: float = 0.0,
        quadratic: float = 0.0,
        **kw,
    ):
        kw.setdefault("translation", position)
        super().__init__(ambient, diffuse, specular, **kw)
        self.set_attenuation(constant, linear, quadratic)

    @property
    def position(self) -> np.ndarray:
        """The light's position relative to its parent (the same as ``translation``)."""
        return self.translation

    @position.setter
    def position(self, value) -> None:
        self.translation = value

    def set_attenuation(self, constant: float, linear: float, quadratic: float) -> None:
        """Set the three attenuation coefficients at once (checked together)."""
        values = [
            as_finite_scalar(v, f"{type(self).__name__}.{n}")
            for v, n in ((constant, "constant"), (linear, "linear"), (quadratic, "quadratic"))
        ]
        for v, n in zip(values, ("constant", "linear", "quadratic"), strict=True):
            if v < 0:
                raise ValidationError(f"{type(self).__name__}.{n}: expected >= 0, got {v}")
        if sum(values) <= 0:
            raise ValidationError(
                f"{type(self).__name__}: constant + linear + quadratic must not all be zero "
                "(the attenuation 1 / (c + l*d + q*d^2) would divide by zero)"
            )
        self._constant, self._linear, self._quadratic = values

    constant = member_property(
        "constant",
        "set_attenuation",
        _ATTENUATION,
        "Constant term ``c`` of the attenuation ``1 / (c + l*d + q*d^2)``, >= 0.",
    )
    linear = member_property(
        "linear",
        "set_attenuation",
        _ATTENUATION,
        "Linear term ``l`` of the attenuation (per scene unit), >= 0.",
    )
    quadratic = member_property(
        "quadratic",
        "set_attenuation",
        _ATTENUATION,
        "Quadratic term ``q`` of the attenuation (per squared scene unit), >= 0.",
    )


class SpotLight(PointLight):
    """A point light restricted to a cone around ``direction``.

    ``inner_angle`` and ``outer_angle`` are half-angles from the axis in degrees, in (0, 90],
    ``inner_angle <= outer_angle``. Between them the light fades linearly in cosine; equal
    angles give the report's hard cut-off.
    """

    def __init__(
        self,
        position=(0.0, 0.0, 0.0),
        direction=(0.0, -1.0, 0.0),
        ambient=0.0,
        diffuse=1.0,
        specular=1.0,
        constant: float = 1.0,
        linear: float = 0.0,
        quadratic: float = 0.0,
        inner_angle: float = 20.0,
        outer_angle: float = 30.0,
        **kw,
    ):
        super().__init__(position, ambient, diffuse, specular, constant, linear, quadratic, **kw)
        self.direction = direction
        self.set_cone(inner_angle, outer_angle)

    direction = DirectionalLight.direction
    world_direction = DirectionalLight.world_direction

    def set_cone(self, inner_angle: float, outer_angle: float) -> None:
        """Set both half-angles (degrees) at once, checked together."""
        inner = as_finite_scalar(inner_angle, "SpotLight.inner_angle")
        outer = as_finite_scalar(outer_angle, "SpotLight.outer_angle")
        for v, n in ((inner, "inner_angle"), (outer, "outer_angle")):
            if not 0.0 < v <= 90.0:
                raise ValidationError(
                    f"SpotLight.{n}: expected a half-angle in (0, 90] degrees, got {v}"
                )
        if inner > outer:
            raise ValidationError(
                f"SpotLight: inner_angle ({inner}) must not exceed outer_angle ({outer})"
            )
        self._inner_angle, self._outer_angle = inner, outer

    inner_angle = member_property(
        "inner_angle",
        "set_cone",
        _CONE,
        "Half-angle (degrees) of the fully lit cone, in (0, 90], <= ``outer_angle``.",
    )
    outer_angle = member_property(
        "outer_angle",
        "set_cone",
        _CONE,
        "Half-angle (degrees) beyond which the spot gives no light, in (0, 90].",
    )
