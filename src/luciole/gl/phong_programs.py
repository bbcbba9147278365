"""The Phong program variants and their uniforms: one fragment program, ``phong.frag``,
compiled with only the parts a material uses (textures, normal map, specular and emissive
maps, Blinn-Phong, environment, blending), so a plain material runs the plain shader.

Texture units: 1 the diffuse map (:mod:`luciole.gl.stylized_programs`), 8 the normal map,
9 the specular map, 10 the emissive map, 11 the environment cube (0 holds the light records,
3 the cluster cells).
"""

from __future__ import annotations

import functools

import moderngl
import numpy as np

from luciole.gl.material_programs import MaterialProgram, bind_phong_coefficients
from luciole.gl.uniforms import set_uniform
from luciole.materials import Material, PhongMaterial

NORMAL_MAP_UNIT = 8
SPECULAR_MAP_UNIT = 9
EMISSIVE_MAP_UNIT = 10
ENVIRONMENT_UNIT = 11


def phong_features(material: PhongMaterial) -> tuple[str, ...]:
    """The ``phong.frag`` defines a material needs (empty for a plain material)."""
    features = []
    if material._texture is not None:
        features.append("USE_DIFFUSE_MAP")
    if material._normal_map is not None:
        features.append("USE_NORMAL_MAP")
    if material._specular_map is not None:
        features.append("USE_SPECULAR_MAP")
    if material._shading == "blinn":
        features.append("BLINN_PHONG")
    if np.any(material._emissive > 0.0):  # black emits nothing, whatever the map
        features.append("USE_EMISSIVE")
        if material._emissive_map is not None:
            features.append("USE_EMISSIVE_MAP")
    if material._reflectivity > 0.0:  # the cube is the material's or the scene's
        features.append("USE_ENVIRONMENT")
    if material._opacity < 1.0:
        features.append("BLENDED")
    return tuple(features)


@functools.cache
def phong_variant(features: tuple[str, ...]) -> MaterialProgram:
    """The program of a set of features (one object per set, so batches group by it)."""
    return MaterialProgram(
        "surface.vert", "phong.frag", bind_phong, defines=tuple((f, 1) for f in features)
    )


def select_phong_program(material: PhongMaterial) -> MaterialProgram:
    return phong_variant(phong_features(material))


def blended(program: MaterialProgram, material: Material) -> MaterialProgram:
    """``program`` with the BLENDED define when the material's opacity is below 1."""
    if material._opacity >= 1.0:
        return program
    return _with_blending(program)


@functools.cache
def _with_blending(program: MaterialProgram) -> MaterialProgram:
    return MaterialProgram(
        program.vertex, program.fragment, program.bind, (*program.defines, ("BLENDED", 1))
    )


def bind_opacity(program: moderngl.Program, material: Material) -> None:
    set_uniform(program, "u_opacity", float(material._opacity))


def bind_phong(program: moderngl.Program, material: PhongMaterial, renderer) -> None:
    """Every uniform and texture of ``phong.frag`` the material's variant reads."""
    from luciole.gl.stylized_programs import bind_diffuse_map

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
