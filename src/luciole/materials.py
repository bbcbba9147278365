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
    texture : luciole.Texture, image path or (H, W, 3|4) uint8 array, optional
        A diffuse map sampled at the mesh's texture coordinates. Its linear RGB colour ``T``
        multiplies the ambient and diffuse coefficients, the specular highlight keeps the
        light's colour (the conventional textured Phong)::

            colour = sum over lights of  Ia*(Ka*T) + Id*(Kd*T)*max(N.L, 0) + Is*Ks*spec

        with each light's attenuation and spot factor as in :mod:`luciole.lights`.
    alpha_cutoff : float in [0, 1], optional
        With a texture: fragments whose texture alpha is below it are discarded (cut-outs:
        leaves, lettering); ``None`` (default) keeps every fragment. Ignored without a texture.
    """

    def __init__(
        self,
        ambient=(0.1, 0.1, 0.1),
        diffuse=(0.8, 0.8, 0.8),
        specular=(0.5, 0.5, 0.5),
        shininess: float = 32.0,
        texture=None,
        alpha_cutoff: float | None = None,
        *,
        name: str | None = None,
    ):
        self.name = name
        self.ambient = ambient
        self.diffuse = diffuse
        self.specular = specular
        self.shininess = shininess
        self.texture = texture
        self.alpha_cutoff = alpha_cutoff

    def __repr__(self) -> str:
        return (
            f"{type(self).__name__}(ambient={tuple(self._ambient)}, "
            f"diffuse={tuple(self._diffuse)}, specular={tuple(self._specular)}, "
            f"shininess={self._shininess}"
            + (f", texture={self._texture!r}" if self._texture is not None else "")
            + (f", alpha_cutoff={self._alpha_cutoff}" if self._alpha_cutoff is not None else "")
            + ")"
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

    @property
    def texture(self):
        """The diffuse map (:class:`luciole.Texture`) or ``None``; shared, not copied."""
        return self._texture

    @texture.setter
    def texture(self, value) -> None:
        from luciole.textures import as_texture

        self._texture = as_texture(value, f"{type(self).__name__}.texture")

    @property
    def alpha_cutoff(self) -> float | None:
        return self._alpha_cutoff

    @alpha_cutoff.setter
    def alpha_cutoff(self, value: float | None) -> None:
        name = f"{type(self).__name__}.alpha_cutoff"
        self._alpha_cutoff = None if value is None else unit_interval(value, name)

    def _copy_values(self) -> dict:
        """Constructor arguments that rebuild this material (used by :meth:`copy`)."""
        return dict(
            ambient=self._ambient,
            diffuse=self._diffuse,
            specular=self._specular,
            shininess=self._shininess,
            texture=self._texture,
            alpha_cutoff=self._alpha_cutoff,
            name=self.name,
        )

    def copy(self, **changes) -> PhongMaterial:
        """A new material with the same values, except those given (a texture is shared)."""
        values = self._copy_values()
        values.update(changes)
        return type(self)(**values)


def unit_interval(value, name: str) -> float:
    """``value`` as a float in [0, 1], or raise :class:`ValidationError` naming ``name``."""
    number = as_finite_scalar(value, name)
    if not 0.0 <= number <= 1.0:
        raise ValidationError(f"{name}: expected a number in [0, 1], got {number}")
    return number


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
