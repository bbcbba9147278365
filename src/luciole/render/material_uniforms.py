"""Material -> uniform values and texture bindings, as data (no GL).

Each material kind registers a function giving the uniforms its program reads
(:func:`register_material_uniforms`, looked up along the class's MRO), so that the GL side
applies them (:func:`luciole.gl.material_binders.apply_material_uniforms`) and the page
records them, from one mapping. :data:`ANIMATED_UNIFORMS` says, beside the functions, which
uniform each animatable property becomes, for the page's own evaluation of material tracks.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from luciole.materials import Material, PhongMaterial
from luciole.materials_standard import StandardMaterial
from luciole.materials_stylized import MAX_TOON_BANDS, CartoonTextureMaterial, ToonMaterial
from luciole.render.layouts import TEXTURE_UNITS
from luciole.textures import Texture


@dataclass(frozen=True)
class TextureBinding:
    """A 2D texture on a ``sampler2D`` uniform and texture unit; its ``TextureMapping``
    (``texture_sampling.glsl``) is ``<uniform less _map>_mapping``."""

    uniform: str
    texture: Texture
    unit: int
    data: bool = False  # a normal map: an "auto" colour space reads the values as stored

    @property
    def mapping(self) -> str:
        name = self.uniform
        return (name[: -len("_map")] if name.endswith("_map") else name) + "_mapping"


@dataclass(frozen=True)
class CubeBinding:
    """A cube texture on a texture unit (its ``samplerCube`` uniform holds the unit)."""

    cube: object
    unit: int


@dataclass
class MaterialUniforms:
    """What a material's program reads: ``values`` (uniform name -> float, int, bool or
    float array, written as float32), 2D ``textures`` and ``cubes``."""

    values: dict = field(default_factory=dict)
    textures: list[TextureBinding] = field(default_factory=list)
    cubes: list[CubeBinding] = field(default_factory=list)
    #: the CubeTexture whose image-based light the program reads (``image_based_light.glsl``:
    #: its prefiltered cube, SH irradiance and the BRDF table), or None
    environment_light: object = None

    def bind_texture(self, uniform: str, texture: Texture, unit_name: str,
                     data: bool = False) -> None:  # fmt: skip
        self.textures.append(TextureBinding(uniform, texture, TEXTURE_UNITS[unit_name], data))


Describer = Callable[[Material, object], MaterialUniforms]
_REGISTRY: dict[type, Describer] = {}


def register_material_uniforms(material_type: type, describe: Describer) -> None:
    """``describe(material, environment) -> MaterialUniforms`` for ``material_type``;
    ``environment`` is the frame's ``scene.environment`` (a CubeTexture or None)."""
    _REGISTRY[material_type] = describe


def material_uniforms(material: Material, environment=None) -> MaterialUniforms:
    """The uniforms and textures ``material``'s program reads, in a frame whose scene
    environment is ``environment``."""
    for cls in type(material).__mro__:
        if cls in _REGISTRY:
            return _REGISTRY[cls](material, environment)
    raise TypeError(f"no GPU program is registered for {type(material).__name__}")


#: Animatable material properties -> (uniform, how the uniform derives from the value):
#: ``"max_1e-4"``: ``max(value, 1e-4)``; ``"environment"``: as is where the material reflects
#: a cube, else 0; ``""``: as is. Keyed by the uniform family ("phong" for Phong and the
#: cartoon texture, "standard", "toon"); tests check it against the functions below.
ANIMATED_UNIFORMS = {
    "phong": {
        "ambient": ("u_material.ambient", ""),
        "diffuse": ("u_material.diffuse", ""),
        "specular": ("u_material.specular", ""),
        "shininess": ("u_material.shininess", "max_1e-4"),
        "steps": ("u_steps", ""),
        "alpha_cutoff": ("u_alpha_cutoff", ""),
        "emissive": ("u_emissive", ""),
        "normal_scale": ("u_normal_scale", ""),
        "reflectivity": ("u_reflectivity", "environment"),
        "opacity": ("u_opacity", ""),
    },
    "standard": {
        "base_color": ("u_material.base_color", ""),
        "metallic": ("u_material.metallic", ""),
        "roughness": ("u_material.roughness", ""),
        "occlusion_strength": ("u_material.occlusion_strength", ""),
        "normal_scale": ("u_normal_scale", ""),
        "emissive": ("u_emissive", ""),
        "alpha_cutoff": ("u_standard_alpha_cutoff", ""),
        "opacity": ("u_opacity", ""),
    },
    "toon": {
        "color": ("u_toon.color", ""),
        "ambient": ("u_toon.ambient", ""),
        "specular": ("u_toon.specular", ""),
        "shininess": ("u_toon.shininess", "max_1e-4"),
        "specular_threshold": ("u_toon.specular_threshold", ""),
        "shadow_level": ("u_toon.shadow_level", ""),
        "rim_threshold": ("u_rim_threshold", ""),
        "rim_color": ("u_rim_color", ""),
        "alpha_cutoff": ("u_alpha_cutoff", ""),
        "opacity": ("u_opacity", ""),
    },
}


def _phong_coefficients(out: MaterialUniforms, material: PhongMaterial) -> None:
    """The ``u_material`` struct of ``phong_material.glsl``."""
    out.values["u_material.ambient"] = material._ambient
    out.values["u_material.diffuse"] = material._diffuse
    out.values["u_material.specular"] = material._specular
    out.values["u_material.shininess"] = max(material._shininess, 1e-4)


def _diffuse_map(out: MaterialUniforms, material) -> None:
    """``u_diffuse_map``, its mapping and ``u_alpha_cutoff`` (-1: no cut-out)."""
    out.bind_texture("u_diffuse_map", material.texture, "diffuse_map")
    cutoff = material.alpha_cutoff
    out.values["u_alpha_cutoff"] = -1.0 if cutoff is None else float(cutoff)


def diffuse_map_uniforms(material) -> MaterialUniforms:
    """Only the diffuse map and its cut-out (what the data pass of an alpha-cut material
    reads)."""
    out = MaterialUniforms()
    _diffuse_map(out, material)
    return out


def phong_uniforms(material: PhongMaterial, environment=None) -> MaterialUniforms:
    """Every uniform and texture of ``phong.frag`` the material's variant reads."""
    out = MaterialUniforms()
    _phong_coefficients(out, material)
    if material._texture is not None:
        _diffuse_map(out, material)
    if material._normal_map is not None:
        out.bind_texture("u_normal_map", material._normal_map, "normal_map", data=True)
        out.values["u_normal_scale"] = float(material._normal_scale)
    if material._specular_map is not None:
        out.bind_texture("u_specular_map", material._specular_map, "specular_map")
    out.values["u_emissive"] = material._emissive
    if material._emissive_map is not None:
        out.bind_texture("u_emissive_map", material._emissive_map, "emissive_map")
    if material._reflectivity > 0.0:
        cube = material._environment or environment
        unit = TEXTURE_UNITS["environment"]
        if cube is not None:
            out.cubes.append(CubeBinding(cube, unit))
        out.values["u_environment"] = unit
        out.values["u_reflectivity"] = float(material._reflectivity) if cube is not None else 0.0
    out.values["u_opacity"] = float(material._opacity)
    return out


def cartoon_uniforms(material: CartoonTextureMaterial, environment=None) -> MaterialUniforms:
    """``cartoon_texture.frag``: Phong coefficients, the diffuse map, the posterize steps."""
    out = MaterialUniforms()
    _phong_coefficients(out, material)
    _diffuse_map(out, material)
    out.values["u_steps"] = float(material.steps)
    out.values["u_opacity"] = float(material._opacity)
    return out


def toon_uniforms(material: ToonMaterial, environment=None) -> MaterialUniforms:
    """``toon.frag``: the bands, the ramp, the rim and an optional diffuse map."""
    out = MaterialUniforms()
    values = out.values
    values["u_toon.color"] = material.color
    values["u_toon.ambient"] = material.ambient
    values["u_toon.specular"] = material.specular
    values["u_toon.shininess"] = max(material.shininess, 1e-4)
    values["u_toon.specular_threshold"] = material.specular_threshold
    thresholds, levels = material.thresholds, material.levels
    values["u_toon.band_count"] = len(thresholds)
    values["u_toon.thresholds"] = _padded(thresholds)
    values["u_toon.levels"] = _padded(levels)
    values["u_toon.shadow_level"] = material.shadow_level
    values["u_toon.use_ramp"] = material.ramp is not None
    if material.ramp is not None:
        out.bind_texture("u_toon_ramp", material.ramp, "toon_ramp")
    values["u_use_texture"] = material.texture is not None
    if material.texture is not None:
        _diffuse_map(out, material)
    values["u_rim"] = material.rim
    values["u_rim_threshold"] = material.rim_threshold
    values["u_rim_color"] = material.rim_color
    values["u_opacity"] = float(material._opacity)
    return out


def standard_uniforms(material: StandardMaterial, environment=None) -> MaterialUniforms:
    """Every uniform and texture of ``standard.frag`` the material's variant reads."""
    out = MaterialUniforms()
    values = out.values
    values["u_material.base_color"] = material._base_color
    values["u_material.metallic"] = float(material._metallic)
    values["u_material.roughness"] = float(material._roughness)
    values["u_material.occlusion_strength"] = float(material._occlusion_strength)
    if material._base_color_map is not None:
        out.bind_texture("u_diffuse_map", material._base_color_map, "diffuse_map")
        values["u_alpha_cutoff"] = -1.0  # the cut-out is standard.frag's own
    if material._metallic_roughness_map is not None:
        out.bind_texture("u_metallic_roughness_map", material._metallic_roughness_map,
                         "metallic_roughness_map", data=True)  # fmt: skip
    if material._normal_map is not None:
        out.bind_texture("u_normal_map", material._normal_map, "normal_map", data=True)
        values["u_normal_scale"] = float(material._normal_scale)
    if material._occlusion_map is not None:
        out.bind_texture("u_occlusion_map", material._occlusion_map, "occlusion_map", data=True)
    values["u_emissive"] = material._emissive
    if material._emissive_map is not None:
        out.bind_texture("u_emissive_map", material._emissive_map, "emissive_map")
    if material._alpha_cutoff is not None:
        values["u_standard_alpha_cutoff"] = float(material._alpha_cutoff)
    values["u_opacity"] = float(material._opacity)
    out.environment_light = material._environment or environment
    return out


def _padded(values) -> np.ndarray:
    out = np.zeros(MAX_TOON_BANDS)
    out[: len(values)] = values
    return out


register_material_uniforms(PhongMaterial, phong_uniforms)
register_material_uniforms(CartoonTextureMaterial, cartoon_uniforms)
register_material_uniforms(ToonMaterial, toon_uniforms)
register_material_uniforms(StandardMaterial, standard_uniforms)
