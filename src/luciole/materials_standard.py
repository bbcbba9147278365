"""The glTF 2.0 metallic-roughness material (pure data; the renderer owns its GPU side).

:class:`StandardMaterial` is three.js's ``MeshStandardMaterial`` and glTF's core material:
a base colour, a metalness and a roughness, with the maps of the glTF specification.
"""

from __future__ import annotations

import numpy as np

from luciole.cube_textures import as_cube_texture
from luciole.errors import ValidationError
from luciole.materials import Material, _as_normal_map
from luciole.textures import Texture, as_texture
from luciole.validated import colour_property, scalar_property, validated_property


def _as_data_map(value, where: str) -> Texture | None:
    """A map holding numbers, not colours (metallic-roughness, occlusion): linear only."""
    texture = as_texture(value, where)
    if texture is not None and texture.colorspace == "srgb":
        raise ValidationError(
            f"{where}: {texture._label()} has colorspace='srgb', but this map holds numbers "
            "(roughness, metalness, occlusion), not colours: glTF stores it linear; create "
            "it with colorspace='linear'"
        )
    return texture


class StandardMaterial(Material):
    r"""Physically based metallic-roughness material (glTF 2.0, three.js's MeshStandardMaterial).

    Per light, with unit vectors ``N`` (normal), ``L`` (to the light), ``V`` (to the
    camera), ``H = normalize(L + V)``, the light's diffuse colour ``Ld`` and its attenuation
    and cone factor exactly as for :class:`~luciole.PhongMaterial` (see
    :mod:`luciole.scene.lights`)::

        alpha      = roughness^2
        D          = alpha^2 / (pi ((N.H)^2 (alpha^2 - 1) + 1)^2)
        V_smith    = 0.5 / (N.L sqrt((N.V)^2 (1 - alpha^2) + alpha^2)
                            + N.V sqrt((N.L)^2 (1 - alpha^2) + alpha^2))
        F0         = mix(0.04, base, metallic)
        F          = F0 + (1 - F0) (1 - V.H)^5
        c_diff     = mix(base, 0, metallic)
        f_diffuse  = (1 - F) c_diff / pi
        f_specular = F D V_smith
        reflected  = pi Ld max(N.L, 0) (f_diffuse + f_specular)

    and the ambient term ``La * c_diff * occlusion``. The ``pi`` makes a white, fully rough
    dielectric (``base=1, metallic=0, roughness=1``) reflect about what a white Phong
    diffuse surface (``Kd=1``) does under the same light. The sum over lights, plus
    ``emissive * E``, is clamped to [0, 1] (or tone mapped, see
    :class:`~luciole.Renderer`). The shaders use ``max(roughness, 0.03)`` (a mirror's ``D``
    is a Dirac peak no float can hold), ``N.L`` and ``N.V`` clamped to [1e-4, 1] in
    ``V_smith``, ``V.H`` clamped to [0, 1]. The light's specular colour ``Ls`` is not used.

    Parameters
    ----------
    base_color : RGB (linear, >= 0) or one grey value, default white
        ``base``: the diffuse colour of a dielectric, the reflectance of a metal.
    metallic : float in [0, 1], default 0
    roughness : float in [0, 1], default 1
        Perceptual roughness; ``alpha = roughness^2``.
    base_color_map : luciole.Texture, optional
        Its RGB (decoded to linear: usually ``colorspace="srgb"``) multiplies
        ``base_color``; its alpha multiplies ``opacity``.
    metallic_roughness_map : luciole.Texture (``colorspace="linear"``), optional
        glTF's packing: green multiplies ``roughness``, blue multiplies ``metallic``.
    normal_map : luciole.Texture (``colorspace="linear"``), optional
        As for :class:`~luciole.PhongMaterial` (tangent space, OpenGL / glTF convention).
    normal_scale : float >= 0, default 1
    occlusion_map : luciole.Texture (``colorspace="linear"``), optional
        Red is the ambient occlusion ``ao``; ``occlusion = 1 + occlusion_strength (ao - 1)``
        scales the ambient (and environment) light, never the lights' direct terms.
    occlusion_strength : float in [0, 1], default 1
    emissive : RGB (linear, >= 0), default black
        Emitted light ``emissive * E`` (``E`` the ``emissive_map``'s RGB, else 1), added
        after lighting. May exceed 1 (glTF's ``KHR_materials_emissive_strength``).
    emissive_map : luciole.Texture, optional
    opacity : float in [0, 1], default 1
        See :attr:`luciole.materials.Material.opacity`.
    alpha_cutoff : float in [0, 1], optional
        Fragments whose alpha (``opacity`` times the ``base_color_map``'s alpha) is below it
        are discarded (glTF's ``MASK``). ``None`` (default): keep all.
    side : {"front", "back", "both"} or None
        Which faces are drawn (glTF's ``doubleSided`` is ``"both"``); ``None``: automatic.
    environment : luciole.CubeTexture, optional
        The image-based light of this material; ``None`` (default) uses
        :attr:`luciole.Scene.environment`.
    name : str, optional

    Notes
    -----
    All scalar and colour parameters are animatable.
    """

    def __init__(
        self,
        base_color=(1.0, 1.0, 1.0),
        metallic: float = 0.0,
        roughness: float = 1.0,
        *,
        base_color_map=None,
        metallic_roughness_map=None,
        normal_map=None,
        normal_scale: float = 1.0,
        occlusion_map=None,
        occlusion_strength: float = 1.0,
        emissive=(0.0, 0.0, 0.0),
        emissive_map=None,
        opacity: float = 1.0,
        alpha_cutoff: float | None = None,
        side: str | None = None,
        environment=None,
        name: str | None = None,
    ):
        self.name = name
        self.base_color = base_color
        self.metallic = metallic
        self.roughness = roughness
        self.base_color_map = base_color_map
        self.metallic_roughness_map = metallic_roughness_map
        self.normal_map = normal_map
        self.normal_scale = normal_scale
        self.occlusion_map = occlusion_map
        self.occlusion_strength = occlusion_strength
        self.emissive = emissive
        self.emissive_map = emissive_map
        self.opacity = opacity
        self.alpha_cutoff = alpha_cutoff
        self.side = side
        self.environment = environment

    base_color = colour_property("base_color", "Base colour (linear RGB, >= 0).")
    metallic = scalar_property("metallic", "Metalness in [0, 1].", minimum=0, maximum=1)
    roughness = scalar_property(
        "roughness", "Perceptual roughness in [0, 1] (``alpha = roughness^2``).", minimum=0,
        maximum=1,
    )  # fmt: skip
    base_color_map = validated_property(
        "base_color_map", as_texture, "Texture whose RGB multiplies ``base_color`` (or None)."
    )
    metallic_roughness_map = validated_property(
        "metallic_roughness_map",
        _as_data_map,
        "Linear texture: green scales roughness, blue scales metallic (or None).",
    )
    normal_map = validated_property(
        "normal_map", _as_normal_map, "Tangent-space normal map (linear Texture) or None."
    )
    normal_scale = scalar_property(
        "normal_scale", "Scale of the normal map's x and y, >= 0 (default 1).", minimum=0
    )
    occlusion_map = validated_property(
        "occlusion_map", _as_data_map, "Linear texture whose red is the ambient occlusion."
    )
    occlusion_strength = scalar_property(
        "occlusion_strength", "Weight of the occlusion map in [0, 1].", minimum=0, maximum=1
    )
    emissive = colour_property("emissive", "Emitted colour (linear RGB, >= 0).")
    emissive_map = validated_property(
        "emissive_map", as_texture, "Texture whose RGB multiplies ``emissive`` (or None)."
    )
    alpha_cutoff = scalar_property(
        "alpha_cutoff",
        "Alpha below which fragments are discarded, in [0, 1], or ``None`` (keep all).",
        minimum=0,
        maximum=1,
        optional=True,
    )
    environment = validated_property(
        "environment",
        as_cube_texture,
        "Image-based light (:class:`luciole.CubeTexture`), or ``None`` (the scene's).",
    )

    @property
    def uses_tangents(self) -> bool:
        """Whether drawing needs the geometry's uvs and tangents (a normal map)."""
        return self._normal_map is not None

    # The diffuse-map name the shared texture code reads (luciole.gl, reference.surface).
    @property
    def texture(self) -> Texture | None:
        """The ``base_color_map`` (the name the renderer's shared texture code reads)."""
        return self._base_color_map

    def _copy_values(self) -> dict:
        """Constructor arguments that rebuild this material (used by :meth:`copy`)."""
        return dict(
            base_color=self._base_color,
            metallic=self._metallic,
            roughness=self._roughness,
            base_color_map=self._base_color_map,
            metallic_roughness_map=self._metallic_roughness_map,
            normal_map=self._normal_map,
            normal_scale=self._normal_scale,
            occlusion_map=self._occlusion_map,
            occlusion_strength=self._occlusion_strength,
            emissive=self._emissive,
            emissive_map=self._emissive_map,
            opacity=self._opacity,
            alpha_cutoff=self._alpha_cutoff,
            side=self._side,
            environment=self._environment,
            name=self.name,
        )

    def copy(self, **changes) -> StandardMaterial:
        """A new material with the same values, except those given (textures are shared)."""
        values = self._copy_values()
        values.update(changes)
        return type(self)(**values)

    def __repr__(self) -> str:
        shown = []
        for key, value in self._copy_values().items():
            default = _DEFAULTS.get(key)
            if isinstance(value, np.ndarray):
                if default is None or np.any(value != np.asarray(default, float)):
                    shown.append(f"{key}={tuple(value.tolist())}")
            elif value is not default and value != default:
                shown.append(f"{key}={value!r}")
        return f"{type(self).__name__}({', '.join(shown)})"


_DEFAULTS = {"base_color": (1.0, 1.0, 1.0), "metallic": 0.0, "roughness": 1.0,
             "normal_scale": 1.0, "occlusion_strength": 1.0, "emissive": (0.0, 0.0, 0.0),
             "opacity": 1.0}  # fmt: skip
