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
``1 / (constant + linear*d + quadratic*d^2)`` with ``d = |position - P|``, and add nothing at
all where ``d >= range`` (see :func:`automatic_range` for the default range). Spot lights
multiply the diffuse and specular terms by the cone factor
``clamp((cos_theta - cos(outer)) / (cos(inner) - cos(outer)), 0, 1)`` with
``cos_theta = L . -direction``; with ``inner == outer`` it is a hard cut-off (1 inside, 0
outside). The sum over all lights is clamped to [0, 1] (linear colour, no gamma).

Positions and directions are in the light node's local space and follow its parents.

**Ranges.** The attenuation never reaches zero, so without a range every light would have to
be evaluated at every pixel. A point or spot light's ``range`` is the distance from which it
adds nothing (``d >= range``; the formula is unchanged for ``d < range``): ``None`` (the
default) means :func:`automatic_range`, where the light's strongest colour times its
attenuation stays below half of one 8-bit step (:data:`AUTOMATIC_RANGE_THRESHOLD`, 1/510)
divided by the number ``n`` of the scene's lights with an automatic range, so that all the
automatic cuts together change no pixel by more than half a step (``range=None`` is exact to
the 8-bit output whatever the number of lights), and ``math.inf`` means never cut. The
renderer uses the ranges to shade each pixel with only the lights that reach it (clustered
shading).
"""

from __future__ import annotations

import math

import numpy as np

from luciole.errors import ValidationError
from luciole.math.vectors import as_finite_scalar, as_finite_vector, normalize
from luciole.scene.node import Node
from luciole.scene.shadow import Shadow
from luciole.validated import (
    colour_property,
    flag_property,
    member_property,
    validated_property,
)

_ATTENUATION = ("constant", "linear", "quadratic")
_CONE = ("inner_angle", "outer_angle")

#: What all the automatic ranges of a scene may cut together, at any point: half of one 8-bit
#: step. Each of ``n`` lights with an automatic range ends where its strongest colour times
#: its attenuation falls to ``AUTOMATIC_RANGE_THRESHOLD / n``.
AUTOMATIC_RANGE_THRESHOLD = 1.0 / 510.0


def automatic_count(lights) -> int:
    """How many of ``lights`` are point or spot lights with an automatic range (``None``)."""
    return sum(1 for light in lights if isinstance(light, PointLight) and light._range is None)


def automatic_range(light: PointLight, count: int = 1) -> float:
    """The distance from which ``light`` adds less than ``T = AUTOMATIC_RANGE_THRESHOLD / count``.

    ``count`` is the number of lights with an automatic range in the scene (at least 1), so
    the ``count`` cuts add up to at most half of one 8-bit step at any point. With ``m`` the
    largest component of ``ambient``, ``diffuse`` and ``specular``, the range is the smallest
    ``d >= 0`` with ``m / (c + l*d + q*d^2) <= T``::

        K = m / T
        range = 0                                       if c >= K (dim everywhere, m = 0 too)
              = inf                                     if l = q = 0 and c < K
              = 2*(K - c) / (l + sqrt(l^2 + 4*q*(K - c)))   otherwise (the positive root)

    So a range of 0 means the light adds nothing anywhere, and ``linear = 0.5`` with a white
    light alone gives about 1018 scene units (20,000 such lights: about 2e7). The ``range``
    property (not ``None``) overrides it; :attr:`PointLight.effective_range` gives whichever
    applies.
    """
    strongest = max(light._ambient.max(), light._diffuse.max(), light._specular.max())
    return float(
        automatic_ranges(strongest, light._constant, light._linear, light._quadratic, count)
    )


def automatic_ranges(strongest, constant, linear, quadratic, count: int = 1) -> np.ndarray:
    """:func:`automatic_range` of many lights at once from their largest colour component and
    attenuation coefficients (arrays that broadcast; the result is float64), ``count`` lights
    with an automatic range in the scene."""
    strongest, c, l, q = np.broadcast_arrays(
        *(np.asarray(v, np.float64) for v in (strongest, constant, linear, quadratic))
    )
    excess = strongest / (AUTOMATIC_RANGE_THRESHOLD / max(int(count), 1)) - c
    with np.errstate(divide="ignore", invalid="ignore"):
        root = 2.0 * excess / (l + np.sqrt(l * l + 4.0 * q * np.maximum(excess, 0.0)))
    return np.where(excess <= 0.0, 0.0, np.where((l == 0.0) & (q == 0.0), np.inf, root))


def stacked(lights, name: str) -> np.ndarray:
    """The stored value of property ``name`` of every light, stacked (float64).

    For per-frame packing of many lights: the same values as the getters, without their
    per-light copies.
    """
    return np.array([getattr(light, f"_{name}") for light in lights], np.float64)


def world_matrices(lights) -> np.ndarray:
    """The lights' local-to-world matrices, (n, 4, 4): each parent's world matrix is computed
    once for all its lights (the same products as ``light.world_matrix``)."""
    parents: dict[int, np.ndarray] = {}
    worlds = np.empty((len(lights), 4, 4))
    locals_ = np.array([light.transform.matrix for light in lights]).reshape(-1, 4, 4)
    for row, light in enumerate(lights):
        parent = light.parent
        if parent is None:
            worlds[row] = np.eye(4)
            continue
        key = id(parent)
        if key not in parents:
            parents[key] = parent.world_matrix
        worlds[row] = parents[key]
    return worlds @ locals_


def _range(value, where: str) -> float:
    if isinstance(value, (bool, np.bool_, str)):
        raise ValidationError(f"{where}: {_RANGE_EXPECTED}, got {value!r}")
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ValidationError(f"{where}: {_RANGE_EXPECTED}, got {value!r}") from None
    if math.isnan(number) or number < 0.0:
        raise ValidationError(f"{where}: {_RANGE_EXPECTED}, got {number}")
    return number


_RANGE_EXPECTED = "expected a distance >= 0, math.inf (never cut) or None (automatic)"


def _shadow(value, where: str) -> Shadow:
    if not isinstance(value, Shadow):
        raise ValidationError(f"{where}: expected a luciole Shadow, got {type(value).__name__}")
    return value


def _direction(value, name: str) -> np.ndarray:
    d = as_finite_vector(value, 3, name)
    normalize(d, name)  # rejects a zero-length direction
    return d


class Light(Node):
    """Base of all lights: the ambient, diffuse and specular colours (linear RGB, >= 0).

    ``cast_shadow`` (default False) makes the light cast shadows of meshes whose
    ``cast_shadow`` is True onto meshes whose ``receive_shadow`` is True; ``shadow`` holds the
    map's settings (:class:`~luciole.scene.shadow.Shadow`). A shadow scales the light's diffuse and
    specular terms, never its ambient term.
    """

    def __init__(
        self,
        ambient=0.0,
        diffuse=1.0,
        specular=1.0,
        *,
        name=None,
        cast_shadow: bool = False,
        shadow: Shadow | None = None,
        **node_kwargs,
    ):
        super().__init__(name, **node_kwargs)
        self.ambient = ambient
        self.diffuse = diffuse
        self.specular = specular
        self.enabled = True
        self.cast_shadow = cast_shadow
        self.shadow = Shadow() if shadow is None else shadow

    ambient = colour_property("ambient", "Ambient colour ``La`` (linear RGB; a scalar means grey).")
    diffuse = colour_property(
        "diffuse", "Diffuse colour ``Ld`` (linear RGB; may exceed 1 for a bright light)."
    )
    specular = colour_property("specular", "Specular colour ``Ls`` (linear RGB).")
    cast_shadow = flag_property(
        "cast_shadow", "Whether the light casts shadows (default False; see ``shadow``)."
    )
    shadow = validated_property(
        "shadow", _shadow, "The shadow-map settings (:class:`~luciole.scene.shadow.Shadow`)."
    )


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
    coefficients are >= 0 and not all zero. From ``d >= range`` on the light adds nothing;
    ``range=None`` (the default) is :func:`automatic_range`, ``math.inf`` never cuts.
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
        range: float | None = None,
        **kw,
    ):
        kw.setdefault("translation", position)
        super().__init__(ambient, diffuse, specular, **kw)
        self.set_attenuation(constant, linear, quadratic)
        self.range = range

    animation_aliases = {"position": "translation"}  # see luciole.animation.properties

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
    range = validated_property(
        "range",
        _range,
        "Distance (scene units) from which the light adds nothing (``d >= range``): a number "
        ">= 0 (0: nowhere), ``math.inf`` (never cut) or ``None`` (default: "
        ":func:`automatic_range`, recomputed from the current colours and attenuation).",
        optional=True,
    )

    @property
    def effective_range(self) -> float:
        """``range``, or :func:`automatic_range` when it is ``None`` (scene units, may be inf),
        counting the lights with an automatic range in this light's scene (the root of its
        tree when that is a :class:`~luciole.Scene`, else this light alone)."""
        if self._range is not None:
            return self._range
        from luciole.scene.scene import Scene

        root = self
        while root.parent is not None:
            root = root.parent
        count = automatic_count(root.lights()) if isinstance(root, Scene) else 1
        return automatic_range(self, count)

    def effective_range_among(self, count: int) -> float:
        """``range``, or :func:`automatic_range` among ``count`` automatic-range lights."""
        return automatic_range(self, count) if self._range is None else self._range


class SpotLight(PointLight):
    """A point light restricted to a cone around ``direction``.

    ``inner_angle`` and ``outer_angle`` are half-angles from the axis in degrees, in (0, 90],
    ``inner_angle <= outer_angle``. Between them the light fades linearly in cosine; equal
    angles give the report's hard cut-off. ``range`` is a point light's.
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
        range: float | None = None,
        **kw,
    ):
        super().__init__(
            position, ambient, diffuse, specular, constant, linear, quadratic, range, **kw
        )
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
