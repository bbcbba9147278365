"""GPU programs of the textured Phong, cartoon texture and toon materials, and their uniforms.

Registered in :mod:`luciole.gl.material_programs` (which imports this module). Texture
units: 1 holds a material's diffuse map, 2 a toon ramp (0 holds the light records).
"""

from __future__ import annotations

import moderngl
import numpy as np

from luciole.gl.material_programs import MaterialProgram, bind_phong_coefficients
from luciole.gl.uniforms import set_uniform
from luciole.materials import PhongMaterial
from luciole.materials_stylized import MAX_TOON_BANDS, CartoonTextureMaterial, ToonMaterial

DIFFUSE_MAP_UNIT = 1
RAMP_UNIT = 2


def _textures(renderer):
    if renderer.textures is None:
        raise RuntimeError("this renderer has no texture cache (renderer.textures is None)")
    return renderer.textures


def bind_diffuse_map(program: moderngl.Program, material, renderer) -> None:
    """``u_diffuse_map``, its mapping and ``u_alpha_cutoff`` (-1: no cut-out)."""
    _textures(renderer).bind(program, "u_diffuse_map", material.texture, DIFFUSE_MAP_UNIT)
    cutoff = material.alpha_cutoff
    set_uniform(program, "u_alpha_cutoff", -1.0 if cutoff is None else float(cutoff))


def _bind_textured_phong(program: moderngl.Program, material: PhongMaterial, renderer) -> None:
    bind_phong_coefficients(program, material)
    bind_diffuse_map(program, material, renderer)


def _bind_cartoon(program: moderngl.Program, material: CartoonTextureMaterial, renderer) -> None:
    bind_phong_coefficients(program, material)
    bind_diffuse_map(program, material, renderer)
    set_uniform(program, "u_steps", float(material.steps))


def _bind_toon(program: moderngl.Program, material: ToonMaterial, renderer) -> None:
    set_uniform(program, "u_toon.color", material.color)
    set_uniform(program, "u_toon.ambient", material.ambient)
    set_uniform(program, "u_toon.specular", material.specular)
    set_uniform(program, "u_toon.shininess", max(material.shininess, 1e-4))
    set_uniform(program, "u_toon.specular_threshold", material.specular_threshold)
    thresholds, levels = material.thresholds, material.levels
    count = len(thresholds)
    set_uniform(program, "u_toon.band_count", count)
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


def _padded(values) -> np.ndarray:
    out = np.zeros(MAX_TOON_BANDS)
    out[: len(values)] = values
    return out


TEXTURED_PHONG = MaterialProgram("surface.vert", "phong_textured.frag", _bind_textured_phong)
CARTOON_TEXTURE = MaterialProgram("surface.vert", "cartoon_texture.frag", _bind_cartoon)
TOON = MaterialProgram(
    "surface.vert", "toon.frag", _bind_toon, defines=(("MAX_TOON_BANDS", MAX_TOON_BANDS),)
)


def register(register_material_program, phong_program: MaterialProgram) -> None:
    """Register the stylized programs; PhongMaterial gets its textured variant when textured."""

    def phong_or_textured(material: PhongMaterial) -> MaterialProgram:
        return phong_program if material.texture is None else TEXTURED_PHONG

    register_material_program(PhongMaterial, phong_or_textured)
    register_material_program(CartoonTextureMaterial, CARTOON_TEXTURE)
    register_material_program(ToonMaterial, TOON)
