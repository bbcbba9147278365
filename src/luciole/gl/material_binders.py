"""How each material kind's uniforms and textures are set on its GL program.

The program a material needs is chosen without GL (:mod:`luciole.render.programs`); this
registry is the only place that knows the GPU side of the material classes (looked up along
the class's MRO). ``bind(program, material, renderer)`` is called before each draw; it may
use the renderer's caches (textures) and must only touch texture units >= 1 (0 holds lights).

Texture units: 1 a diffuse map, 2 a toon ramp, 8 the normal map, 9 the specular map,
10 the emissive map, 11 the environment cube (0 holds the light records, 3 the cluster cells).
"""

from __future__ import annotations

from collections.abc import Callable

import moderngl
import numpy as np

from luciole.gl.uniforms import set_uniform
from luciole.materials import Material, PhongMaterial
from luciole.materials_stylized import MAX_TOON_BANDS, CartoonTextureMaterial, ToonMaterial

DIFFUSE_MAP_UNIT = 1
RAMP_UNIT = 2
NORMAL_MAP_UNIT = 8
SPECULAR_MAP_UNIT = 9
EMISSIVE_MAP_UNIT = 10
ENVIRONMENT_UNIT = 11

Binder = Callable[[moderngl.Program, Material, object], None]
_BINDERS: dict[type, Binder] = {}


def register_binder(material_type: type, bind: Binder) -> None:
    """``bind(program, material, renderer)`` sets the uniforms of ``material_type``'s program."""
    _BINDERS[material_type] = bind


def bind_material(program: moderngl.Program, material: Material, renderer) -> None:
    """Set every uniform and texture ``material``'s program reads."""
    for cls in type(material).__mro__:
        if cls in _BINDERS:
            _BINDERS[cls](program, material, renderer)
            return
    raise TypeError(f"no GPU program is registered for {type(material).__name__}")


def bind_phong_coefficients(program: moderngl.Program, material: PhongMaterial) -> None:
    """The ``u_material`` struct of ``phong_material.glsl``."""
    set_uniform(program, "u_material.ambient", material._ambient)
    set_uniform(program, "u_material.diffuse", material._diffuse)
    set_uniform(program, "u_material.specular", material._specular)
    set_uniform(program, "u_material.shininess", max(material._shininess, 1e-4))


def bind_opacity(program: moderngl.Program, material: Material) -> None:
    set_uniform(program, "u_opacity", float(material._opacity))


def _textures(renderer):
    if renderer.textures is None:
        raise RuntimeError("this renderer has no texture cache (renderer.textures is None)")
    return renderer.textures


def bind_diffuse_map(program: moderngl.Program, material, renderer) -> None:
    """``u_diffuse_map``, its mapping and ``u_alpha_cutoff`` (-1: no cut-out)."""
    _textures(renderer).bind(program, "u_diffuse_map", material.texture, DIFFUSE_MAP_UNIT)
    cutoff = material.alpha_cutoff
    set_uniform(program, "u_alpha_cutoff", -1.0 if cutoff is None else float(cutoff))


def bind_phong(program: moderngl.Program, material: PhongMaterial, renderer) -> None:
    """Every uniform and texture of ``phong.frag`` the material's variant reads."""
    bind_phong_coefficients(program, material)
    textures = renderer.textures
    if material._texture is not None:
        bind_diffuse_map(program, material, renderer)
    if material._normal_map is not None:
        textures.bind(program, "u_normal_map", material._normal_map, NORMAL_MAP_UNIT)
        set_uniform(program, "u_normal_scale", float(material._normal_scale))
    if material._specular_map is not None:
        textures.bind(program, "u_specular_map", material._specular_map, SPECULAR_MAP_UNIT)
    set_uniform(program, "u_emissive", material._emissive)
    if material._emissive_map is not None:
        textures.bind(program, "u_emissive_map", material._emissive_map, EMISSIVE_MAP_UNIT)
    if material._reflectivity > 0.0:
        environment = material._environment or renderer.frame_environment
        reflectivity = material._reflectivity if environment is not None else 0.0
        if environment is not None:
            renderer.cube_textures.use(environment, ENVIRONMENT_UNIT)
        set_uniform(program, "u_environment", ENVIRONMENT_UNIT)
        set_uniform(program, "u_reflectivity", float(reflectivity))
    bind_opacity(program, material)


def bind_cartoon(program: moderngl.Program, material: CartoonTextureMaterial, renderer) -> None:
    bind_phong_coefficients(program, material)
    bind_diffuse_map(program, material, renderer)
    set_uniform(program, "u_steps", float(material.steps))
    bind_opacity(program, material)


def bind_toon(program: moderngl.Program, material: ToonMaterial, renderer) -> None:
    set_uniform(program, "u_toon.color", material.color)
    set_uniform(program, "u_toon.ambient", material.ambient)
    set_uniform(program, "u_toon.specular", material.specular)
    set_uniform(program, "u_toon.shininess", max(material.shininess, 1e-4))
    set_uniform(program, "u_toon.specular_threshold", material.specular_threshold)
    thresholds, levels = material.thresholds, material.levels
    set_uniform(program, "u_toon.band_count", len(thresholds))
    set_uniform(program, "u_toon.thresholds", _padded(thresholds))
    set_uniform(program, "u_toon.levels", _padded(levels))
    set_uniform(program, "u_toon.shadow_level", material.shadow_level)
    set_uniform(program, "u_toon.use_ramp", material.ramp is not None)
    if material.ramp is not None:
        _textures(renderer).bind(program, "u_toon_ramp", material.ramp, RAMP_UNIT)
    set_uniform(program, "u_use_texture", material.texture is not None)
    if material.texture is not None:
        bind_diffuse_map(program, material, renderer)
    set_uniform(program, "u_rim", material.rim)
    set_uniform(program, "u_rim_threshold", material.rim_threshold)
    set_uniform(program, "u_rim_color", material.rim_color)
    bind_opacity(program, material)


def _padded(values) -> np.ndarray:
    out = np.zeros(MAX_TOON_BANDS)
    out[: len(values)] = values
    return out


register_binder(PhongMaterial, bind_phong)
register_binder(CartoonTextureMaterial, bind_cartoon)
register_binder(ToonMaterial, bind_toon)
