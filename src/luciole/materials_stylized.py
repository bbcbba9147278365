"""Stylized materials (pure data): the report's cartoon texture shader and toon shading.

Both light every light of the scene, of every kind, with the attenuation and spot cones of
:mod:`luciole.scene.lights`. Every effect parameter is a plain number or vector with a validating
setter, so it can be keyframed (``material.animate("steps", [0, 2], [8, 2])``).
"""

from __future__ import annotations

import numpy as np

from luciole.errors import ValidationError
from luciole.materials import Material, PhongMaterial
from luciole.math.vectors import require_finite
from luciole.textures import as_texture
from luciole.validated import (
    colour_property,
    flag_property,
    member_property,
    scalar_property,
    validated_property,
)

MAX_TOON_BANDS = 8  # the size of the GLSL band arrays (passed to the shader as a #define)

_BANDS = ("thresholds", "levels")


class CartoonTextureMaterial(PhongMaterial):
    """The report's cartoon texture shader: Phong over all lights times a posterized texture.

    For each fragment, with ``tex`` the texture's linear RGBA at the fragment's texture
    coordinates and ``light`` the Phong colour summed over every light (unclamped)::

        if tex.a < alpha_cutoff: discard
        posterize(v, n) = floor(v * n) / n
        tex = tex * posterize(sqrt(length(tex)), steps)     # length of the RGBA vector
        colour = clamp(tex.rgb * light, 0, 1)

    ``length(tex)`` is in [0, 2], so the brightness factor is in [0, sqrt 2]: bright texels
    get brighter, dark ones darker, in ``steps`` flat levels (the report's figure 5).
    Unlike the textured :class:`PhongMaterial`, the texture multiplies the whole lit colour,
    specular included, as the report's shader does.

    Parameters
    ----------
    ambient, diffuse, specular, shininess
        The Phong coefficients, as for :class:`PhongMaterial`.
    texture : luciole.Texture, image path or (H, W, 3|4) uint8 array
        Required.
    steps : float >= 1, default 8
        Posterize levels; usually an integer (fractions are allowed so it can be animated).
    alpha_cutoff : float in [0, 1] or None, default 0.8
        Texels with alpha below it are discarded; 0 or ``None`` keeps every fragment.
    side : {"front", "back", "both"} or None
        Which faces are drawn (:attr:`luciole.materials.Material.side`); ``None``: automatic.
    **phong_options
        The other keywords of :class:`PhongMaterial` are accepted and stored (so ``copy``
        works), but the cartoon shader draws only the values above and ``opacity`` (float
        in [0, 1], default 1: below 1 the mesh is blended,
        :attr:`luciole.materials.Material.opacity`).
    """

    def __init__(
        self,
        ambient=(0.1, 0.1, 0.1),
        diffuse=(0.8, 0.8, 0.8),
        specular=(0.5, 0.5, 0.5),
        shininess: float = 32.0,
        texture=None,
        steps: float = 8,
        alpha_cutoff: float | None = 0.8,
        *,
        side: str | None = None,
        name: str | None = None,
        **phong_options,
    ):
        if texture is None:
            raise ValidationError(
                "CartoonTextureMaterial: a texture is required (a luciole.Texture, an image "
                "path or an (H, W, 3|4) uint8 array)"
            )
        super().__init__(
            ambient,
            diffuse,
            specular,
            shininess,
            texture,
            alpha_cutoff,
            side=side,
            name=name,
            **phong_options,
        )
        self.steps = steps

    @PhongMaterial.texture.setter
    def texture(self, value) -> None:
        if value is None:
            raise ValidationError("CartoonTextureMaterial.texture: cannot be None")
        PhongMaterial.texture.fset(self, value)

    steps = scalar_property("steps", "Posterize levels, >= 1 (fractions allowed).", minimum=1)

    def __repr__(self) -> str:
        return f"{super().__repr__()[:-1]}, steps={self._steps})"

    def _copy_values(self) -> dict:
        return {**super()._copy_values(), "steps": self._steps}


class ToonMaterial(Material):
    """Toon (cel) shading over every light, with the course's bands as defaults.

    Per light, with ``d = max(N.L, 0)``, ``falloff`` the attenuation (1 for directional
    lights) and ``spot`` the cone factor (1 except for spot lights)::

        level(d) = levels[i] for the first i with d > thresholds[i], else shadow_level
                   (or the ramp texture's RGB at u = d, v = 0.5 when ``ramp`` is set)
        highlight = 1 if pow(clamp(R.V, 0, 1), shininess) > specular_threshold else 0
        light_i = falloff * (Ia*ambient + spot * (level(d)*Id*color + highlight*Is*specular))

    The colour is the sum over lights, then, with ``rim`` on, ``rim_color`` wherever
    ``V.N <= rim_threshold`` (the course's cheap view-dependent silhouette), clamped to
    [0, 1]. A diffuse ``texture`` multiplies ``color`` and ``ambient`` by its linear RGB.

    Parameters
    ----------
    color : RGB (linear, >= 0) or grey, default (0.8, 0.8, 0.8)
        The lit colour ``Kd``.
    ambient : RGB or grey, default 0
        ``Ka``, times each light's ambient colour.
    thresholds : up to 8 floats in [0, 1], strictly decreasing, default (0.8, 0.4, 0.0)
    levels : floats >= 0, one per threshold, default (1.0, 0.8, 0.3)
        The course's bands: ``d > 0.8 -> 1.0``, ``> 0.4 -> 0.8``, ``> 0 -> 0.3``.
        Change both together with :meth:`set_bands` when the count changes.
    shadow_level : float >= 0, default 0.0
        The level at or below the last threshold.
    ramp : luciole.Texture, optional
        A lookup texture replacing the bands (see :func:`luciole.textures.ramp`).
    specular : RGB or grey, default 0 (no highlight)
        ``Ks`` of the hard-edged highlight.
    shininess : float >= 0, default 32
    specular_threshold : float in [0, 1], default 0.5
    rim : bool, default False
    rim_threshold : float in [0, 1], default 0.35
    rim_color : RGB, default black
    texture : luciole.Texture, image path or array, optional
    alpha_cutoff : float in [0, 1], optional
        With a texture: texels with alpha below it are discarded.
    side : {"front", "back", "both"} or None
        Which faces are drawn (:attr:`luciole.materials.Material.side`); ``None``: automatic.
    opacity : float in [0, 1], default 1
        Below 1 the mesh is blended (:attr:`luciole.materials.Material.opacity`).
    """

    animation_setters = {"set_bands": ("thresholds", "levels")}

    def __init__(
        self,
        color=(0.8, 0.8, 0.8),
        *,
        ambient=(0.0, 0.0, 0.0),
        thresholds=(0.8, 0.4, 0.0),
        levels=(1.0, 0.8, 0.3),
        shadow_level: float = 0.0,
        ramp=None,
        specular=(0.0, 0.0, 0.0),
        shininess: float = 32.0,
        specular_threshold: float = 0.5,
        rim: bool = False,
        rim_threshold: float = 0.35,
        rim_color=(0.0, 0.0, 0.0),
        texture=None,
        alpha_cutoff: float | None = None,
        side: str | None = None,
        name: str | None = None,
        opacity: float = 1.0,
    ):
        self.name = name
        self.side = side
        self.opacity = opacity
        self.color = color
        self.ambient = ambient
        self.set_bands(thresholds, levels)
        self.shadow_level = shadow_level
        self.ramp = ramp
        self.specular = specular
        self.shininess = shininess
        self.specular_threshold = specular_threshold
        self.rim = rim
        self.rim_threshold = rim_threshold
        self.rim_color = rim_color
        self.texture = texture
        self.alpha_cutoff = alpha_cutoff

    def __repr__(self) -> str:
        return (
            f"ToonMaterial(color={tuple(self._color.tolist())}, "
            f"thresholds={tuple(self._thresholds.tolist())}, "
            f"levels={tuple(self._levels.tolist())}, rim={self._rim})"
        )

    # -- colours -----------------------------------------------------------------------------
    color = colour_property("color", "The lit colour ``Kd`` (linear RGB, >= 0).")
    ambient = colour_property("ambient", "``Ka``, times each light's ambient colour (RGB, >= 0).")
    specular = colour_property("specular", "``Ks`` of the hard-edged highlight (RGB, >= 0).")
    rim_color = colour_property("rim_color", "Colour of the rim (linear RGB, >= 0).")

    # -- bands -------------------------------------------------------------------------------
    def set_bands(self, thresholds, levels) -> None:
        """Set the thresholds and their levels together (their count may change, 1 to 8)."""
        t = _numbers(thresholds, "ToonMaterial.thresholds")
        lv = _numbers(levels, "ToonMaterial.levels")
        if not 1 <= t.size <= MAX_TOON_BANDS:
            raise ValidationError(
                f"ToonMaterial.thresholds: expected 1 to {MAX_TOON_BANDS} values, got {t.size}"
            )
        if lv.size != t.size:
            raise ValidationError(
                f"ToonMaterial.levels: expected one level per threshold ({t.size}), got "
                f"{lv.size}; give thresholds and levels together when their count changes"
            )
        if np.any((t < 0) | (t > 1)) or np.any(np.diff(t) >= 0):
            raise ValidationError(
                "ToonMaterial.thresholds: expected strictly decreasing values in [0, 1], "
                f"got {tuple(t.tolist())}"
            )
        if np.any(lv < 0):
            raise ValidationError(f"ToonMaterial.levels: expected values >= 0, got {tuple(lv)}")
        self._thresholds, self._levels = t, lv

    thresholds = member_property(
        "thresholds",
        "set_bands",
        _BANDS,
        "Lower bounds of ``N.L`` of the bands, strictly decreasing, in [0, 1].",
        copy=True,
    )
    levels = member_property(
        "levels", "set_bands", _BANDS, "The level of each band (>= 0).", copy=True
    )
    shadow_level = scalar_property(
        "shadow_level", "The level at or below the last threshold, >= 0.", minimum=0
    )

    ramp = validated_property(
        "ramp",
        as_texture,
        "The ramp :class:`luciole.Texture` replacing the bands, or ``None``.",
    )

    # -- highlight and rim -------------------------------------------------------------------
    shininess = scalar_property("shininess", "Exponent of the highlight, >= 0.", minimum=0)
    specular_threshold = scalar_property(
        "specular_threshold",
        "Specular term above which the highlight shows, in [0, 1].",
        minimum=0,
        maximum=1,
    )
    rim = flag_property("rim", "Whether the rim (``V.N <= rim_threshold``) is drawn.")
    rim_threshold = scalar_property(
        "rim_threshold",
        "``V.N`` at or below which the rim colour shows, in [0, 1].",
        minimum=0,
        maximum=1,
    )

    # -- diffuse map -------------------------------------------------------------------------
    texture = PhongMaterial.texture
    alpha_cutoff = PhongMaterial.alpha_cutoff

    def copy(self, **changes) -> ToonMaterial:
        """A new material with the same values, except those given (textures are shared)."""
        values = dict(
            color=self._color,
            ambient=self._ambient,
            thresholds=self._thresholds,
            levels=self._levels,
            shadow_level=self._shadow_level,
            ramp=self._ramp,
            specular=self._specular,
            shininess=self._shininess,
            specular_threshold=self._specular_threshold,
            rim=self._rim,
            rim_threshold=self._rim_threshold,
            rim_color=self._rim_color,
            texture=self._texture,
            alpha_cutoff=self._alpha_cutoff,
            side=self._side,
            name=self.name,
            opacity=self._opacity,
        )
        values.update(changes)
        return ToonMaterial(**values)


def _numbers(value, name: str) -> np.ndarray:
    try:
        array = np.asarray(value, dtype=np.float64).reshape(-1)
    except (TypeError, ValueError):
        raise ValidationError(f"{name}: expected a sequence of numbers, got {value!r}") from None
    return require_finite(array, name)
