"""Surface materials (pure data) and the classic OpenGL material table.

A :class:`PhongMaterial` gives the ``Ka``, ``Kd``, ``Ks`` colours and the shininess ``s`` of
the Phong model described in :mod:`luciole.lights`.
"""

from __future__ import annotations

from luciole.animation.animatable import Animatable
from luciole.errors import ValidationError
from luciole.presets import MATERIAL_TABLE
from luciole.textures import as_texture
from luciole.validated import (
    colour_property,
    scalar_property,
    validated_property,
)

SIDES = ("front", "back", "both")


def _as_side(value, where: str) -> str:
    if value not in SIDES:
        raise ValidationError(f"{where}: expected one of {', '.join(map(repr, SIDES))} or None, "
                              f"got {value!r}")  # fmt: skip
    return value


class Material(Animatable):
    """Base class of all materials.

    Every material has a ``side`` (three.js's vocabulary): which faces of a mesh are drawn.
    """

    name: str | None = None
    _side: str | None = None

    side = validated_property(
        "side",
        _as_side,
        'Which faces are drawn: ``"front"`` (counter-clockwise as seen), ``"back"``, '
        '``"both"``, or ``None`` (default, automatic): back faces are culled only where '
        "that cannot change the picture, i.e. on closed geometry (``Geometry.closed``) "
        "that the camera is outside of; everything else is drawn on both sides. Back faces "
        "are lit on the side the camera sees (their normal is flipped).",
        optional=True,
    )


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
    side : {"front", "back", "both"} or None
        Which faces are drawn (see :attr:`Material.side`); ``None``: automatic.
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
        side: str | None = None,
        name: str | None = None,
    ):
        self.name = name
        self.side = side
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
            + (f", side={self._side!r}" if self._side is not None else "")
            + ")"
        )

    ambient = colour_property("ambient", "Ambient coefficient ``Ka`` (linear RGB, >= 0).")
    diffuse = colour_property("diffuse", "Diffuse coefficient ``Kd`` (linear RGB, >= 0).")
    specular = colour_property("specular", "Specular coefficient ``Ks`` (linear RGB, >= 0).")
    shininess = scalar_property("shininess", "Specular exponent ``s``, >= 0.", minimum=0)

    texture = validated_property(
        "texture",
        as_texture,
        "The diffuse map (:class:`luciole.Texture`) or ``None``; shared, not copied.",
    )
    alpha_cutoff = scalar_property(
        "alpha_cutoff",
        "Texture alpha below which fragments are discarded, in [0, 1], or ``None`` (keep all).",
        minimum=0,
        maximum=1,
        optional=True,
    )

    def _copy_values(self) -> dict:
        """Constructor arguments that rebuild this material (used by :meth:`copy`)."""
        return dict(
            ambient=self._ambient,
            diffuse=self._diffuse,
            specular=self._specular,
            shininess=self._shininess,
            texture=self._texture,
            alpha_cutoff=self._alpha_cutoff,
            side=self._side,
            name=self.name,
        )

    def copy(self, **changes) -> PhongMaterial:
        """A new material with the same values, except those given (a texture is shared)."""
        values = self._copy_values()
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
