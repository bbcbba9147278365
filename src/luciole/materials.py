"""Surface materials (pure data) and the classic OpenGL material table.

A :class:`PhongMaterial` gives the ``Ka``, ``Kd``, ``Ks`` colours and the shininess ``s`` of
the Phong model described in :mod:`luciole.lights`.
"""

from __future__ import annotations

import numpy as np

from luciole.animation.animatable import Animatable
from luciole.errors import ValidationError
from luciole.math.vectors import as_colour, as_finite_scalar
from luciole.presets import MATERIAL_TABLE


class Material(Animatable):
    """Base class of all materials."""

    name: str | None = None


class PhongMaterial(Material):
    """Classic Phong material.

    Parameters
    ----------
    ambient, diffuse, specular : RGB triples (linear, >= 0) or one grey value
        ``Ka``, ``Kd`` and ``Ks``.
    shininess : float >= 0
        Specular exponent ``s``; sent to the GPU as ``max(s, 1e-4)`` so ``pow(0, 0)`` never
        occurs (as in the original framework).
    """

    def __init__(
        self,
        ambient=(0.1, 0.1, 0.1),
        diffuse=(0.8, 0.8, 0.8),
        specular=(0.5, 0.5, 0.5),
        shininess: float = 32.0,
        *,
        name: str | None = None,
    ):
        self.name = name
        self.ambient = ambient
        self.diffuse = diffuse
        self.specular = specular
        self.shininess = shininess

    def __repr__(self) -> str:
        return (
            f"{type(self).__name__}(ambient={tuple(self._ambient)}, "
            f"diffuse={tuple(self._diffuse)}, specular={tuple(self._specular)}, "
            f"shininess={self._shininess})"
        )

    @property
    def ambient(self) -> np.ndarray:
        return self._ambient.copy()

    @ambient.setter
    def ambient(self, value) -> None:
        self._ambient = as_colour(value, f"{type(self).__name__}.ambient")

    @property
    def diffuse(self) -> np.ndarray:
        return self._diffuse.copy()

    @diffuse.setter
    def diffuse(self, value) -> None:
        self._diffuse = as_colour(value, f"{type(self).__name__}.diffuse")

    @property
    def specular(self) -> np.ndarray:
        return self._specular.copy()

    @specular.setter
    def specular(self, value) -> None:
        self._specular = as_colour(value, f"{type(self).__name__}.specular")

    @property
    def shininess(self) -> float:
        return self._shininess

    @shininess.setter
    def shininess(self, value: float) -> None:
        s = as_finite_scalar(value, f"{type(self).__name__}.shininess")
        if s < 0:
            raise ValidationError(f"{type(self).__name__}.shininess: expected >= 0, got {s}")
        self._shininess = s

    def copy(self, **changes) -> PhongMaterial:
        """A new material with the same values, except those given."""
        values = dict(
            ambient=self._ambient,
            diffuse=self._diffuse,
            specular=self._specular,
            shininess=self._shininess,
            name=self.name,
        )
        values.update(changes)
        return type(self)(**values)


def preset(name: str) -> PhongMaterial:
    """A new :class:`PhongMaterial` from the classic table (``"pearl"``, ``"gold"``, ...)."""
    try:
        ambient, diffuse, specular, shininess = MATERIAL_TABLE[name.lower()]
    except KeyError:
        known = ", ".join(sorted(MATERIAL_TABLE))
        raise ValidationError(f"unknown material preset {name!r}; known presets: {known}") from None
    return PhongMaterial(ambient, diffuse, specular, shininess, name=name.lower())


EMERALD = preset("emerald")
JADE = preset("jade")
OBSIDIAN = preset("obsidian")
PEARL = preset("pearl")
RUBY = preset("ruby")
TURQUOISE = preset("turquoise")
BRASS = preset("brass")
BRONZE = preset("bronze")
CHROME = preset("chrome")
COPPER = preset("copper")
GOLD = preset("gold")
SILVER = preset("silver")
BLACK_PLASTIC = preset("black_plastic")
CYAN_PLASTIC = preset("cyan_plastic")
GREEN_PLASTIC = preset("green_plastic")
RED_PLASTIC = preset("red_plastic")
WHITE_PLASTIC = preset("white_plastic")
YELLOW_PLASTIC = preset("yellow_plastic")
BLACK_RUBBER = preset("black_rubber")
CYAN_RUBBER = preset("cyan_rubber")
GREEN_RUBBER = preset("green_rubber")
RED_RUBBER = preset("red_rubber")
WHITE_RUBBER = preset("white_rubber")
YELLOW_RUBBER = preset("yellow_rubber")
