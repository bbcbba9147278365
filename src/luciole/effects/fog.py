"""Distance fog, applied as a post-process on the linearized depth buffer.

>>> import luciole as lc
>>> scene = lc.Scene()
>>> scene.fog = lc.Fog("exp2", color=(0.7, 0.75, 0.8), density=0.08)
>>> track = scene.fog.animate("density", [0.0, 2.0], [0.0, 0.2])
"""

from __future__ import annotations

from functools import partial

import numpy as np

from luciole.animation.animatable import Animatable
from luciole.errors import ValidationError
from luciole.validated import (
    as_choice,
    as_non_negative,
    as_rgb,
    flag_property,
    member_property,
    validated_property,
)

FOG_MODES = ("linear", "exp", "exp2")
_RANGE = ("near", "far")


class Fog(Animatable):
    """The classic OpenGL fog equations on the view-space depth ``z``.

    ``z`` is the distance from the camera along its viewing axis (positive, scene units),
    recovered per pixel from the depth buffer (:func:`luciole.reference.fog.linearize_depth`).
    The fraction of the surface colour that is kept is::

        linear: f = clamp((far - z) / (far - near), 0, 1)
        exp:    f = exp(-density * z)
        exp2:   f = exp(-(density * z)^2)

        colour_out = mix(color, colour_in, f) = f * colour_in + (1 - f) * color

    per channel, in linear RGB, on the lit (and outlined) image.

    Parameters
    ----------
    mode : {"linear", "exp", "exp2"}, default "linear"
    color : RGB triple or one grey value, linear, >= 0, default (0.8, 0.8, 0.8)
        The fog colour (the colour of infinitely distant surfaces).
    near, far : float, 0 <= near < far, default 1.0 and 50.0
        Where linear fog starts and where it is complete (scene units along the view axis).
        Unused by the exponential modes.
    density : float >= 0, default 0.05
        Per scene unit, for the exponential modes; 0 means no fog. Unused by linear fog.
    fog_background : bool, default False
        The background (pixels no surface covers) is not fogged by default, as
        ``scene.background`` is not in three.js; with True it is treated as infinitely far
        (``f = 0``) and takes the fog colour.

    Raises
    ------
    ValidationError
        Naming the parameter: an unknown mode, a negative density or near, ``far <= near``,
        a negative or malformed colour.

    Every numeric parameter can be keyframed: ``fog.animate("density", ...)``; ``near`` and
    ``far`` are written together (:meth:`set_range`) so a track may move both.
    """

    animation_setters = {"set_range": ("near", "far")}

    def __init__(
        self,
        mode: str = "linear",
        color=(0.8, 0.8, 0.8),
        near: float = 1.0,
        far: float = 50.0,
        density: float = 0.05,
        *,
        fog_background: bool = False,
        name: str | None = None,
    ):
        self.name = name
        self.mode = mode
        self.color = color
        self.set_range(near, far)
        self.density = density
        self.fog_background = fog_background

    def __repr__(self) -> str:
        return (
            f"Fog(mode={self._mode!r}, color={tuple(self._color.tolist())}, near={self._near}, "
            f"far={self._far}, density={self._density})"
        )

    mode = validated_property(
        "mode", partial(as_choice, options=FOG_MODES), '``"linear"``, ``"exp"`` or ``"exp2"``.'
    )
    color = validated_property("color", as_rgb, "Fog colour (linear RGB).", copy=True)

    def set_range(self, near: float, far: float) -> None:
        """Set the linear fog's start and end distances together (``0 <= near < far``)."""
        near = as_non_negative(near, "Fog.near")
        far = as_non_negative(far, "Fog.far")
        if far <= near:
            raise ValidationError(f"Fog.far: must exceed Fog.near ({near}), got {far}")
        self._near, self._far = near, far

    near = member_property(
        "near", "set_range", _RANGE, "Distance where linear fog starts (scene units)."
    )
    far = member_property(
        "far", "set_range", _RANGE, "Distance where linear fog is complete (scene units)."
    )
    density = validated_property(
        "density", as_non_negative, "Exponential fog density per scene unit, >= 0."
    )
    fog_background = flag_property(
        "fog_background", "Whether the background takes the fog colour (as if infinitely far)."
    )

    def factor(self, z) -> np.ndarray:
        """The fraction of surface colour kept at view depth ``z`` (NumPy, any shape)."""
        from luciole.reference.fog import fog_factor

        return fog_factor(z, self._mode, self._near, self._far, self._density)
