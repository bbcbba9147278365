"""The underwater look: per-channel absorption and scattering, on when the camera dives.

>>> import luciole as lc
>>> scene = lc.Scene()
>>> scene.fog = lc.UnderwaterFog(level=0.0, absorption=(0.35, 0.07, 0.03), density=0.06)
>>> scene.fog.is_underwater((0.0, -1.0, 5.0))
True
"""

from __future__ import annotations

import numpy as np

from luciole.animation.animatable import Animatable
from luciole.effects.fog import Fog
from luciole.errors import ValidationError
from luciole.math.vectors import as_finite_scalar, as_finite_vector
from luciole.validated import as_non_negative, as_rgb, validated_property


def _fog(value, name: str) -> Fog | None:
    if value is not None and not isinstance(value, Fog):
        raise ValidationError(f"{name}: expected a Fog or None, got {type(value).__name__}")
    return value


class UnderwaterFog(Animatable):
    """Water below the height ``level``, seen when the camera is under it.

    While the camera's world-space ``y`` is below ``level`` (checked every frame, so an
    animated camera dives in and out), every pixel covered by a surface at distance ``d`` from
    the camera (the length of the view ray, scene units, taken as metres) becomes, per channel
    ``c`` of linear RGB::

        T_c = exp(-absorption_c * d)                 Beer-Lambert transmittance
        s   = exp(-density * d)                      light not scattered away
        out_c = s * T_c * colour_c + (1 - s) * scatter_color_c

    Red is absorbed first with the default coefficients (red largest), so distant objects turn
    blue-green, then vanish into ``scatter_color``. Pixels no surface covers (the background,
    infinitely far) take ``scatter_color``. Above the water the ``above`` fog applies, or
    nothing. The surface itself is not drawn: add a plane at ``level`` for that.

    Parameters
    ----------
    level : float, default 0.0
        World-space height of the water surface.
    absorption : RGB triple or one number, >= 0, per metre, default (0.35, 0.07, 0.03)
        Absorption coefficients (clear water absorbs red about ten times faster than blue).
    scatter_color : RGB triple, linear, >= 0, default (0.05, 0.28, 0.36)
        Colour of the light scattered toward the camera by the water.
    density : float >= 0, per metre, default 0.06
        Scattering coefficient: how fast the view fades into ``scatter_color``.
    above : Fog or None, default None
        Fog used while the camera is above the water.

    Raises
    ------
    ValidationError
        Naming the parameter: negative coefficients or density, a malformed colour, an
        ``above`` that is not a :class:`Fog`.
    """

    def __init__(
        self,
        level: float = 0.0,
        absorption=(0.35, 0.07, 0.03),
        scatter_color=(0.05, 0.28, 0.36),
        density: float = 0.06,
        *,
        above: Fog | None = None,
        name: str | None = None,
    ):
        self.name = name
        self.level = level
        self.absorption = absorption
        self.scatter_color = scatter_color
        self.density = density
        self.above = above

    def __repr__(self) -> str:
        return (
            f"UnderwaterFog(level={self._level}, absorption={tuple(self._absorption.tolist())}, "
            f"scatter_color={tuple(self._scatter_color.tolist())}, density={self._density})"
        )

    level = validated_property(
        "level", as_finite_scalar, "World-space height of the water surface."
    )
    absorption = validated_property(
        "absorption",
        as_rgb,
        "Per-channel absorption coefficients per metre (RGB, >= 0).",
        copy=True,
    )
    scatter_color = validated_property(
        "scatter_color", as_rgb, "Colour the view fades into (linear RGB).", copy=True
    )
    density = validated_property(
        "density", as_non_negative, "Scattering coefficient per metre, >= 0."
    )
    above = validated_property("above", _fog, "Fog used above the water, or None.")

    def is_underwater(self, camera_position) -> bool:
        """Whether a camera at world-space ``camera_position`` is below the surface."""
        position = as_finite_vector(camera_position, 3, "camera position")
        return bool(position[1] < self._level)

    def apply(self, colour_in, distance) -> np.ndarray:
        """The equation above in NumPy (see :func:`luciole.reference.fog.underwater_color`)."""
        from luciole.reference.fog import underwater_color

        return underwater_color(
            colour_in, distance, self._absorption, self._scatter_color, self._density
        )
