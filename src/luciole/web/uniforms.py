"""Material uniforms for the page: the values and textures
:func:`luciole.render.material_uniforms.material_uniforms` gives the desktop renderer,
recorded as the page's JSON (no GL context, no second copy of that mapping)."""

from __future__ import annotations

import numpy as np

from luciole.render.layouts import texture_mapping
from luciole.render.material_uniforms import ANIMATED_UNIFORMS, material_uniforms
from luciole.render.programs import material_program, with_scene_environment

__all__ = ["ANIMATED_UNIFORMS", "page_material_uniforms"]


def _page_value(value):
    """A uniform value as the page's JSON holds it (float arrays as the float32 the desktop
    writes; booleans as 0 or 1)."""
    if isinstance(value, np.ndarray):
        return np.ravel(np.asarray(value, np.float32)).astype(float).tolist()
    if isinstance(value, (bool, np.bool_)):
        return int(bool(value))
    if isinstance(value, (tuple, list)):
        return [float(v) for v in np.asarray(value, dtype=float).ravel()]
    if isinstance(value, (int, np.integer)):
        return int(value)
    return float(value)


def page_material_uniforms(material, register_texture, register_cube=None, environment=None,
                           register_light=None):  # fmt: skip
    """The desktop program spec of ``material`` (in a scene whose environment is
    ``environment``), its uniform values, its 2D sampler uniforms, the cube textures it binds
    (texture unit -> page index) and the page index of the image-based light it reads (or
    None).

    ``register_texture(texture) -> int`` gives the index of a texture in the page; a sampler
    uniform's recorded value is that index (the page assigns texture units itself), with
    its ``TextureMapping``. A ``samplerCube`` uniform holds its texture unit, which ``cubes``
    maps to the cube bound there. ``register_light(cube) -> (index, record)`` gives the page's
    image-based light of a cube (``web.environment_data.environment_light_record``): its
    level count and SH coefficients become the program's uniforms, the page binds its
    textures.
    """
    spec = with_scene_environment(material_program(material), environment)
    uniforms = material_uniforms(material, environment)
    values = {name: _page_value(value) for name, value in uniforms.values.items()}
    samplers = []
    for binding in uniforms.textures:
        texture = binding.texture
        values[binding.uniform] = register_texture(texture, binding.data)
        samplers.append(binding.uniform)
        for field, value in texture_mapping(texture).items():
            values[f"{binding.mapping}.{field}"] = _page_value(value)
    cubes = {}
    if register_cube is not None:
        cubes = {int(b.unit): register_cube(b.cube) for b in uniforms.cubes}
    light = None
    reads_light = ("USE_ENVIRONMENT", 1) in spec.defines and spec.fragment == "standard.frag"
    if register_light is not None and reads_light and uniforms.environment_light is not None:
        light, record = register_light(uniforms.environment_light)
        values["u_prefiltered_max_lod"] = record["max_lod"]
        values["u_irradiance_sh"] = record["sh"]
    return spec, values, samplers, cubes, light
