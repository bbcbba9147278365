"""Applying a material's uniforms and textures (:mod:`luciole.render.material_uniforms`, plain
data) to its GL program, through the renderer's texture caches."""

from __future__ import annotations

import moderngl

from luciole.gl.uniforms import set_uniform
from luciole.render.material_uniforms import MaterialUniforms


def apply_material_uniforms(program: moderngl.Program, uniforms: MaterialUniforms,
                            textures, cube_textures, environment_maps=None) -> None:  # fmt: skip
    """Set ``uniforms`` on ``program``: values as they are, each 2D texture bound to its unit
    with its mapping (:meth:`luciole.gl.texture_cache.TextureCache.bind`), each cube bound to
    its unit (``cube_textures.use``), and the image-based light of
    ``uniforms.environment_light`` where the program reads it
    (:meth:`luciole.gl.environment_maps.EnvironmentMaps.bind`)."""
    for name, value in uniforms.values.items():
        set_uniform(program, name, value)
    if uniforms.textures and textures is None:
        raise RuntimeError("this renderer has no texture cache (renderer.textures is None)")
    for binding in uniforms.textures:
        textures.bind(program, binding.uniform, binding.texture, binding.unit, binding.data)
    for binding in uniforms.cubes:
        cube_textures.use(binding.cube, binding.unit)
    light = uniforms.environment_light
    reads_light = program.get("u_prefiltered_environment", None) is not None
    if light is not None and environment_maps is not None and reads_light:
        environment_maps.bind(program, light)
