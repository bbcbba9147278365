"""Shadow-map settings of a light (pure data; the renderer draws and samples the maps).

>>> import luciole as lc
>>> lamp = lc.SpotLight(position=(0, 4, 0), cast_shadow=True)
>>> lamp.shadow = lc.Shadow(map_size=1024, softness=2.0)
>>> track = lamp.shadow.animate("softness", [0.0, 2.0], [0.0, 4.0])
"""

from __future__ import annotations

from functools import partial

from luciole.animation.animatable import Animatable
from luciole.errors import ValidationError
from luciole.math.vectors import as_finite_scalar
from luciole.validated import as_choice, as_non_negative, validated_property

SHADOW_FILTERS = ("pcf", "pcss")
MIN_MAP_SIZE, MAX_MAP_SIZE = 64, 8192
MAX_CASCADES = 4
MAX_SAMPLES = 16  # the Poisson disk's size (shadow_sampling.glsl)


def _map_size(value, where: str) -> int:
    if isinstance(value, bool) or not float(as_finite_scalar(value, where)).is_integer():
        raise ValidationError(f"{where}: expected a power of two in [64, 8192], got {value!r}")
    size = int(value)
    if not MIN_MAP_SIZE <= size <= MAX_MAP_SIZE or size & (size - 1):
        raise ValidationError(f"{where}: expected a power of two in [64, 8192], got {size}")
    return size


def _count(value, where: str, low: int, high: int, extra: str = "") -> int:
    expected = f"{where}: expected an integer from {low} to {high}{extra}"
    if isinstance(value, bool) or not float(as_finite_scalar(value, where)).is_integer():
        raise ValidationError(f"{expected}, got {value!r}")
    count = int(value)
    if not low <= count <= high:
        raise ValidationError(f"{expected}, got {count}")
    return count


def _cascades(value, where: str) -> int:
    return _count(value, where, 1, MAX_CASCADES, " (or None: automatic)")


def _positive(value, where: str) -> float:
    number = as_finite_scalar(value, where)
    if number <= 0:
        raise ValidationError(f"{where}: expected a distance > 0, got {number}")
    return number


class Shadow(Animatable):
    """How a light's shadow map is drawn and filtered (``light.shadow``).

    A light with ``cast_shadow = True`` renders the depth of every mesh with
    ``cast_shadow = True`` into a map; a surfel of a mesh with ``receive_shadow = True`` is lit
    by that light to the fraction ``s`` in [0, 1] of its filtered depth comparisons that pass,
    and ``s`` scales the light's diffuse and specular terms only (never its ambient term)::

        colour = La*Ka + s * (diffuse*Ld*Kd + specular*Ls*Ks)     (times attenuation, cone)

    Biases are measured in **texels**: one unit is the world-space width of one shadow-map
    texel at the shaded point (for spot and point lights it grows with the distance to the
    light; for directional cascades it is the cascade's width over ``map_size``), so the
    defaults are clean whatever the scene's scale.

    Parameters
    ----------
    map_size : int, power of two in [64, 8192], default 2048
        Side of the map in texels: of a spot light's map, of each directional cascade, and
        twice the side of each of a point light's six cube faces (so a point light holds 1.5
        maps' texels). All maps share one atlas; if they do not fit in the largest atlas the
        driver allows (at most 8192 x 8192), every map is halved until they do.
    bias : float >= 0, default 1.0
        Depth bias, in texels: a receiver is lit when it is at most this much farther from
        the light than the stored depth, which removes acne. It grows with the surface's
        slope to the light and the filter's reach: ``bias * (1 + tan(theta)) + (softness +
        1) * tan(theta)`` texels, ``tan(theta)`` capped at 9.
    normal_bias : float >= 0, default 1.0
        How far the lookup point moves along the surface normal, in texels, times
        ``sin(theta)`` (zero facing the light, full at grazing light) where ``theta`` is the
        angle between the normal and the direction to the light.
    softness : float >= 0, default 1.5
        Radius of the percentage-closer filter, in texels: ``samples`` taps of a Poisson
        disk rotated per pixel, each a bilinear 2x2 comparison. 0 gives the hard (bilinear
        only) edge. With ``filter = "pcss"`` it is the smallest radius (in contact).
    samples : int in [1, 16], default 16
        Filter taps per lookup, each a texture comparison per pixel and light; fewer are
        noisier in the penumbra. A lookup stops after four taps where they agree (away
        from any shadow edge, most pixels), so fewer than 16 mostly saves time in penumbrae:
        on llvmpipe, 4 or 8 taps made the practical-6 frame under one shadowed point light
        no faster than 16 (2.99 and 2.95x the unshadowed frame, against 2.98x).
    filter : {"pcf", "pcss"}, default "pcf"
        ``"pcss"``: percentage-closer soft shadows (Fernando 2005); the penumbra widens with
        the distance between blocker and receiver, ``w = light_size * (d_receiver -
        d_blocker) / d_blocker`` (contact hardening).
    light_size : float > 0, default 0.5
        For ``"pcss"``: the emitter's diameter in scene units (point and spot lights) or its
        angular diameter in degrees (directional lights; the sun is about 0.53).
    cascades : int in [1, 4] or None, default None
        Directional lights only: the number of cascades splitting the camera's view depth.
        ``None`` picks 1 to 4 from the ratio of the shadowed depth range (far / near),
        one cascade per factor of 8. Cascades are blended over the last 10 % of each.
    max_distance : float > 0 or None, default None
        Directional lights only: no shadow beyond this view depth from the camera (scene
        units); ``None`` reaches as far as the scene's bounds.

    Notes
    -----
    Every numeric parameter can be keyframed (``shadow.animate("softness", ...)``).
    """

    def __init__(
        self,
        map_size: int = 2048,
        bias: float = 1.0,
        normal_bias: float = 1.0,
        softness: float = 1.5,
        filter: str = "pcf",
        light_size: float = 0.5,
        cascades: int | None = None,
        max_distance: float | None = None,
        samples: int = 16,
    ):
        self.map_size = map_size
        self.bias = bias
        self.normal_bias = normal_bias
        self.softness = softness
        self.filter = filter
        self.light_size = light_size
        self.cascades = cascades
        self.max_distance = max_distance
        self.samples = samples

    def __repr__(self) -> str:
        return (
            f"Shadow(map_size={self._map_size}, bias={self._bias}, "
            f"normal_bias={self._normal_bias}, softness={self._softness}, "
            f"filter={self._filter!r}, light_size={self._light_size}, "
            f"cascades={self._cascades}, max_distance={self._max_distance}, "
            f"samples={self._samples})"
        )

    map_size = validated_property(
        "map_size", _map_size, "Side of the map in texels (a power of two in [64, 8192])."
    )
    bias = validated_property("bias", as_non_negative, "Depth bias in texels (>= 0).")
    normal_bias = validated_property(
        "normal_bias", as_non_negative, "Normal offset in texels (>= 0), times sin(theta)."
    )
    softness = validated_property(
        "softness", as_non_negative, "Filter radius in texels (>= 0; 0: hard edge)."
    )
    filter = validated_property(
        "filter",
        partial(as_choice, options=SHADOW_FILTERS),
        '``"pcf"`` (default) or ``"pcss"`` (contact-hardening).',
    )
    light_size = validated_property(
        "light_size",
        _positive,
        "PCSS emitter size: scene units (point, spot) or degrees (directional), > 0.",
    )
    cascades = validated_property(
        "cascades", _cascades, "Directional cascades, 1 to 4, or None (automatic).", optional=True
    )
    max_distance = validated_property(
        "max_distance",
        _positive,
        "Directional lights: view depth beyond which nothing is shadowed (None: the scene).",
        optional=True,
    )

    samples = validated_property(
        "samples", lambda v, w: _count(v, w, 1, MAX_SAMPLES), "Filter taps per lookup, 1 to 16."
    )
