"""Surface materials (pure data) and the classic OpenGL material table.

A :class:`PhongMaterial` gives the ``Ka``, ``Kd``, ``Ks`` colours and the shininess ``s`` of
the Phong model described in :mod:`luciole.scene.lights`.
"""

from __future__ import annotations

import numpy as np

from luciole.animation.animatable import Animatable
from luciole.changes import CHANGES
from luciole.cube_textures import as_cube_texture
from luciole.errors import ValidationError
from luciole.presets import MATERIAL_TABLE
from luciole.textures import Texture, as_texture
from luciole.validated import (
    colour_property,
    scalar_property,
    validated_property,
)

SIDES = ("front", "back", "both")
SHADINGS = ("phong", "blinn")


def _as_side(value, where: str) -> str:
    if value not in SIDES:
        raise ValidationError(f"{where}: expected one of {', '.join(map(repr, SIDES))} or None, "
                              f"got {value!r}")  # fmt: skip
    return value


def _as_shading(value, where: str) -> str:
    if not isinstance(value, str) or value.lower() not in SHADINGS:
        raise ValidationError(f"{where}: expected one of {', '.join(map(repr, SHADINGS))}, "
                              f"got {value!r}")  # fmt: skip
    return value.lower()


def _as_normal_map(value, where: str) -> Texture | None:
    texture = as_texture(value, where)
    if texture is not None and texture.colorspace == "srgb":
        # Refused, not warned: sRGB decoding bends every stored vector (the flat texel
        # (128, 128, 255) would read as a normal tilted 47 degrees), and no normal map is
        # authored that way; the fix is one argument.
        raise ValidationError(
            f"{where}: {texture._label()} has colorspace='srgb', but a normal map holds "
            "vectors, not colours: sRGB decoding would bend every normal (a flat texel "
            "(128, 128, 255) would read as tilted by 47 degrees); create it with "
            "colorspace='linear'"
        )
    return texture


class Material(Animatable):
    """Base class of all materials.

    Every material has a ``side`` (three.js's vocabulary): which faces of a mesh are drawn,
    and an ``opacity``: below 1 the mesh is blended over what is behind it.
    """

    name: str | None = None
    _side: str | None = None
    _opacity: float = 1.0

    def __setattr__(self, name: str, value) -> None:
        # Any value may change how frames batch (opacity, side, the program's features):
        # frame planners keep their tables only while no material a mesh holds changed
        # (one no mesh was given yet, being built, changes no frame).
        object.__setattr__(self, name, value)
        if self.__dict__.get("_in_use"):
            CHANGES.changed_structure()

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
    opacity = scalar_property(
        "opacity",
        "Opacity ``a`` in [0, 1], default 1 (opaque). Below 1 the mesh is blended over what "
        'is behind it, premultiplied "over": ``out = a * colour + (1 - a) * behind`` '
        "(times the diffuse map's alpha where there is one). Transparent meshes are drawn "
        "after the opaque ones, back to front (by the centre of their bounding sphere), "
        "without writing depth; both sides of a mesh drawn double-sided go back faces first. "
        "Animatable. ``alpha_cutoff`` still discards below its threshold.",
        minimum=0,
        maximum=1,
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

        with each light's attenuation and spot factor as in :mod:`luciole.scene.lights`.
    alpha_cutoff : float in [0, 1], optional
        With a texture: fragments whose texture alpha is below it are discarded (cut-outs:
        leaves, lettering); ``None`` (default) keeps every fragment. Ignored without a texture.
    side : {"front", "back", "both"} or None
        Which faces are drawn (see :attr:`Material.side`); ``None``: automatic.
    normal_map : luciole.Texture (``colorspace="linear"``), optional
        A tangent-space normal map, OpenGL / glTF convention: a texel ``c`` (in [0, 1]) is
        the normal ``n = 2c - 1`` in the frame of the vertex tangent ``T = dP/du`` (red),
        bitangent ``B = dP/dv`` (green) and normal ``N`` (blue); the shaded normal is
        ``normalize(n.x * s * T + n.y * s * B + n.z * N)`` with ``s = normal_scale``,
        flipped on back faces. Needs texture coordinates (:attr:`Geometry.has_uvs`);
        tangents come from :attr:`Geometry.tangents`. An sRGB texture is refused.
    normal_scale : float >= 0, default 1
        Scales the map's x and y (0: the map has no effect). Animatable.
    specular_map : luciole.Texture, optional
        Its RGB multiplies ``Ks`` per texel.
    emissive : RGB (linear, >= 0), default black
        Light the surface gives off, added after lighting and before the clamp:
        ``colour = clamp(lit + emissive * E, 0, 1)``, ``E`` the ``emissive_map``'s RGB (1
        without a map). Animatable.
    emissive_map : luciole.Texture, optional
    shading : {"phong", "blinn"}, default "phong"
        ``"phong"``: the report's ``pow(clamp(V . reflect(-L, N), 0, 1), s)``. ``"blinn"``:
        Blinn-Phong's half vector (three.js's MeshPhongMaterial),
        ``pow(clamp(N . normalize(L + V), 0, 1), s)`` where ``N . L > 0``, else 0.
    environment : luciole.CubeTexture, optional
        Reflected environment: ``colour = mix(lit, env(reflect(-V, N)), reflectivity)``
        (three.js's MixOperation), with ``lit`` the Phong colour plus the emissive term,
        before the clamp. ``None`` (default) uses :attr:`Scene.environment`, if any.
    reflectivity : float in [0, 1], optional
        The mix weight; animatable. Omitted: 1 when ``environment`` is given (a mirror, as
        in three.js), 0 otherwise, so that :attr:`Scene.environment` only shows in
        materials that ask for a reflectivity.
    opacity : float in [0, 1], default 1
        See :attr:`Material.opacity`.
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
        normal_map=None,
        normal_scale: float = 1.0,
        specular_map=None,
        emissive=(0.0, 0.0, 0.0),
        emissive_map=None,
        shading: str = "phong",
        environment=None,
        reflectivity: float | None = None,
        opacity: float = 1.0,
    ):
        self.name = name
        self.side = side
        self.ambient = ambient
        self.diffuse = diffuse
        self.specular = specular
        self.shininess = shininess
        self.texture = texture
        self.alpha_cutoff = alpha_cutoff
        self.normal_map = normal_map
        self.normal_scale = normal_scale
        self.specular_map = specular_map
        self.emissive = emissive
        self.emissive_map = emissive_map
        self.shading = shading
        self.environment = environment
        if reflectivity is None:
            reflectivity = 0.0 if environment is None else 1.0
        self.reflectivity = reflectivity
        self.opacity = opacity

    def __repr__(self) -> str:
        return (
            f"{type(self).__name__}(ambient={tuple(self._ambient)}, "
            f"diffuse={tuple(self._diffuse)}, specular={tuple(self._specular)}, "
            f"shininess={self._shininess}"
            + (f", texture={self._texture!r}" if self._texture is not None else "")
            + (f", alpha_cutoff={self._alpha_cutoff}" if self._alpha_cutoff is not None else "")
            + (f", side={self._side!r}" if self._side is not None else "")
            + "".join(
                f", {key}={_shown(value)}"
                for key, value in self._copy_values().items()
                if key in _OPTIONAL_DEFAULTS and _differs(value, _OPTIONAL_DEFAULTS[key])
            )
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

    normal_map = validated_property(
        "normal_map",
        _as_normal_map,
        "Tangent-space normal map (:class:`luciole.Texture`, linear) or ``None``; see the "
        "class docstring for the convention.",
    )
    normal_scale = scalar_property(
        "normal_scale", "Scale of the normal map's x and y, >= 0 (default 1).", minimum=0
    )
    specular_map = validated_property(
        "specular_map", as_texture, "Texture whose RGB multiplies ``Ks``, or ``None``."
    )
    emissive = colour_property(
        "emissive", "Emitted colour (linear RGB, >= 0), added after lighting, before the clamp."
    )
    emissive_map = validated_property(
        "emissive_map", as_texture, "Texture whose RGB multiplies ``emissive``, or ``None``."
    )
    shading = validated_property(
        "shading", _as_shading, '``"phong"`` (the report\'s, default) or ``"blinn"``.'
    )
    environment = validated_property(
        "environment",
        as_cube_texture,
        "Reflected :class:`luciole.CubeTexture`, or ``None`` (the scene's environment).",
    )
    reflectivity = scalar_property(
        "reflectivity",
        "Weight of the reflected environment, in [0, 1]: "
        "``mix(lit, env(reflect(-V, N)), reflectivity)``.",
        minimum=0,
        maximum=1,
    )

    @property
    def uses_tangents(self) -> bool:
        """Whether drawing needs the geometry's uvs and tangents (a normal map)."""
        return self._normal_map is not None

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
            normal_map=self._normal_map,
            normal_scale=self._normal_scale,
            specular_map=self._specular_map,
            emissive=self._emissive,
            emissive_map=self._emissive_map,
            shading=self._shading,
            environment=self._environment,
            reflectivity=self._reflectivity,
            opacity=self._opacity,
        )

    def copy(self, **changes) -> PhongMaterial:
        """A new material with the same values, except those given (a texture is shared)."""
        values = self._copy_values()
        values.update(changes)
        return type(self)(**values)


# Values repr() leaves out when they are the defaults.
_OPTIONAL_DEFAULTS = {"normal_map": None, "normal_scale": 1.0, "specular_map": None,
                      "emissive": (0.0, 0.0, 0.0), "emissive_map": None, "shading": "phong",
                      "environment": None, "reflectivity": 0.0, "opacity": 1.0}  # fmt: skip


def _shown(value) -> str:
    return repr(tuple(value.tolist())) if isinstance(value, np.ndarray) else repr(value)


def _differs(value, default) -> bool:
    if value is None or default is None:
        return value is not default
    if isinstance(value, str):
        return value != default
    return bool(np.any(np.asarray(value, float) != np.asarray(default, float)))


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
