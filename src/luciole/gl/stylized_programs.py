"""GPU programs of the cartoon texture and toon materials, their uniforms, and the diffuse
map binding they share with Phong (:mod:`luciole.gl.phong_programs`).

Registered in :mod:`luciole.gl.material_programs` (which imports this module). Texture
units: 1 holds a material's diffuse map, 2 a toon ramp (0 holds the light records).
"""

from __future__ import annotations

import moderngl
import numpy as np

from luciole.gl.material_programs import MaterialProgram, bind_phong_coefficients
from luciole.gl.phong_programs import bind_opacity, blended
from luciole.gl.uniforms import set_uniform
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


def _bind_cartoon(program: moderngl.Program, material: CartoonTextureMaterial, renderer) -> None:
    bind_phong_coefficients(program, material)
    bind_diffuse_map(program, material, renderer)
    set_uniform(program, "u_steps", float(material.steps))
    bind_opacity(program, material)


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
    bind_opacity(program, material)


def _padded(values) -> np.ndarray:
    out = np.zeros(MAX_TOON_BANDS)
    out[: len(values)] = values
    return out


CARTOON_TEXTURE = MaterialProgram("surface.vert", "cartoon_texture.frag", _bind_cartoon)
TOON = MaterialProgram(
    "surface.vert", "toon.frag", _bind_toon, defines=(("MAX_TOON_BANDS", MAX_TOON_BANDS),)
)


def register(register_material_program) -> None:
    """Register the stylized programs (each blended when its material's opacity is below 1)."""
    register_material_program(CartoonTextureMaterial, lambda m: blended(CARTOON_TEXTURE, m))
    register_material_program(ToonMaterial, lambda m: blended(TOON, m))
