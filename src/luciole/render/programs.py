"""Which GLSL program draws each material, as hashable data (no GL).

A :class:`ProgramSpec` names a program's vertex and fragment files and its defines. Material
kinds register how they choose one (:func:`register_program`, looked up along the class's
MRO); the frame plan groups batches by spec, the GL executor compiles and binds it
(:mod:`luciole.gl.material_binders`), the web page translates the same files.

Phong is one fragment program, ``phong.frag``, compiled with only the parts a material uses
(textures, normal map, specular and emissive maps, Blinn-Phong, environment, blending), so a
plain material runs the plain shader.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from luciole.materials import Material, PhongMaterial
from luciole.materials_standard import StandardMaterial
from luciole.materials_stylized import MAX_TOON_BANDS, CartoonTextureMaterial, ToonMaterial


@dataclass(frozen=True)
class ProgramSpec:
    """The program files of a material kind and its ``(name, value)`` defines."""

    vertex: str
    fragment: str
    defines: tuple = ()


Selector = Callable[[Material], ProgramSpec]
_REGISTRY: dict[type, ProgramSpec | Selector] = {}


def register_program(material_type: type, program: ProgramSpec | Selector) -> None:
    """``program``: a ProgramSpec, or a function choosing one per material instance."""
    _REGISTRY[material_type] = program


def material_program(material: Material) -> ProgramSpec:
    """The program that draws ``material`` (the most derived registered class wins)."""
    for cls in type(material).__mro__:
        if cls in _REGISTRY:
            entry = _REGISTRY[cls]
            return entry if isinstance(entry, ProgramSpec) else entry(material)
    raise TypeError(f"no GPU program is registered for {type(material).__name__}")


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
def phong_variant(features: tuple[str, ...]) -> ProgramSpec:
    """The program of a set of features (one object per set)."""
    return ProgramSpec("surface.vert", "phong.frag", defines=tuple((f, 1) for f in features))


@functools.cache
def per_instance_variant(spec: ProgramSpec) -> ProgramSpec:
    """``spec`` reading ``Ka``, ``Kd``, ``Ks`` and ``s`` per instance (a batch of several
    materials, see :func:`luciole.render.batching.shares_rows`) instead of from
    ``u_material``."""
    return ProgramSpec(spec.vertex, spec.fragment, (*spec.defines, ("MATERIAL_PER_INSTANCE", 1)))


def select_phong_program(material: PhongMaterial) -> ProgramSpec:
    return phong_variant(phong_features(material))


def blended(program: ProgramSpec, material: Material) -> ProgramSpec:
    """``program`` with the BLENDED define when the material's opacity is below 1."""
    if material._opacity >= 1.0:
        return program
    return _with_blending(program)


@functools.cache
def _with_blending(program: ProgramSpec) -> ProgramSpec:
    return ProgramSpec(program.vertex, program.fragment, (*program.defines, ("BLENDED", 1)))


def standard_features(material: StandardMaterial) -> tuple[str, ...]:
    """The ``standard.frag`` defines a material needs (empty for a plain material)."""
    features = []
    if material._base_color_map is not None:
        features.append("USE_DIFFUSE_MAP")
    if material._metallic_roughness_map is not None:
        features.append("USE_METALLIC_ROUGHNESS_MAP")
    if material._normal_map is not None:
        features.append("USE_NORMAL_MAP")
    if material._occlusion_map is not None:
        features.append("USE_OCCLUSION_MAP")
    if np.any(material._emissive > 0.0):
        features.append("USE_EMISSIVE")
        if material._emissive_map is not None:
            features.append("USE_EMISSIVE_MAP")
    if material._alpha_cutoff is not None:
        features.append("USE_ALPHA_CUTOFF")
    if material._opacity < 1.0:
        features.append("BLENDED")
    if material._environment is not None:
        features.append("USE_ENVIRONMENT")
    return tuple(features)


@functools.cache
def standard_variant(features: tuple[str, ...]) -> ProgramSpec:
    """The StandardMaterial program of a set of features (one object per set)."""
    return ProgramSpec("surface.vert", "standard.frag", defines=tuple((f, 1) for f in features))


def select_standard_program(material: StandardMaterial) -> ProgramSpec:
    return standard_variant(standard_features(material))


def with_scene_environment(spec: ProgramSpec, environment) -> ProgramSpec:
    """``spec`` in a frame whose ``scene.environment`` is ``environment``: a StandardMaterial's
    program lit by it (the USE_ENVIRONMENT variant); every other program unchanged."""
    if environment is None or spec.fragment != "standard.frag":
        return spec
    if ("USE_ENVIRONMENT", 1) in spec.defines:
        return spec
    return standard_variant((*(name for name, _ in spec.defines), "USE_ENVIRONMENT"))


def frame_environments(batches, environment) -> list:
    """The cubes the StandardMaterials of ``batches`` take image-based light from (their own,
    else ``environment``, the scene's), each once."""
    cubes = {}
    for batch in batches:
        material = batch.material
        if isinstance(material, StandardMaterial):
            cube = material._environment or environment
            if cube is not None:
                cubes[cube.id] = cube
    return list(cubes.values())


CARTOON_TEXTURE = ProgramSpec("surface.vert", "cartoon_texture.frag")
TOON = ProgramSpec("surface.vert", "toon.frag", defines=(("MAX_TOON_BANDS", MAX_TOON_BANDS),))

register_program(PhongMaterial, select_phong_program)
register_program(StandardMaterial, select_standard_program)
register_program(CartoonTextureMaterial, lambda m: blended(CARTOON_TEXTURE, m))
register_program(ToonMaterial, lambda m: blended(TOON, m))
