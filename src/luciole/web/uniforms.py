"""Material uniforms for the page, taken from the desktop renderer's own binders.

Each material kind's GPU side is registered in :mod:`luciole.gl.material_binders` as a
function that sets uniforms on a program. Called here with a :class:`RecordingProgram` (and
a renderer whose texture cache only records), the same function gives the page exactly the
values the desktop renderer sets, with no second copy of that mapping; no GL context is
involved.
"""

from __future__ import annotations

import numpy as np

from luciole.gl.material_binders import bind_material
from luciole.render.programs import material_program
from luciole.textures import Texture

#: Animatable material properties -> (uniform, how the binder derives it from the value).
#: ``"max_1e-4"``: ``max(value, 1e-4)`` (shininess, as the binders do); ``"environment"``:
#: as is where the material reflects a cube, else 0 (as the binder does); ``""``: as is.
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


class _Recorded:
    def __init__(self, store: dict, name: str):
        self._store, self._name = store, name

    def write(self, data: bytes) -> None:
        self._store[self._name] = np.frombuffer(data, np.float32).astype(float).tolist()

    @property
    def value(self):
        return self._store.get(self._name)

    @value.setter
    def value(self, value) -> None:
        if isinstance(value, (bool, np.bool_)):
            value = int(bool(value))
        elif isinstance(value, (tuple, list, np.ndarray)):
            value = [float(v) for v in np.asarray(value, dtype=float).ravel()]
        elif isinstance(value, (int, np.integer)):
            value = int(value)
        else:
            value = float(value)
        self._store[self._name] = value


class RecordingProgram:
    """Stands in for a ``moderngl.Program``: every uniform exists and records what it is set
    to (floats written as bytes become lists; booleans become 0 or 1)."""

    def __init__(self):
        self.values: dict[str, object] = {}

    def get(self, name: str, default=None) -> _Recorded:
        return _Recorded(self.values, name)

    def __getitem__(self, name: str) -> _Recorded:
        return _Recorded(self.values, name)


class _RecordingTextures:
    """The texture cache's ``bind``, recording the sampler's texture instead of uploading."""

    def __init__(self, register):
        self._register = register

    def bind(self, program, name: str, texture: Texture, unit: int) -> None:
        from luciole.web.textures import texel_transform

        program[name].value = self._register(texture)
        program.values.setdefault("$samplers", []).append(name)
        mapping = (name[: -len("_map")] if name.endswith("_map") else name) + "_mapping"
        uv = np.concatenate([texture.uv_scale, texture.uv_offset])
        program[f"{mapping}.uv_transform"].value = uv
        program[f"{mapping}.texel_transform"].value = texel_transform(texture)
        program[f"{mapping}.mirror"].value = int(texture.wrap == "mirrored_repeat")


class _RecordingCubes:
    """The cube texture cache's ``use``: records which cube is bound to which unit."""

    def __init__(self, register, bound: dict):
        self._register, self._bound = register, bound

    def use(self, cube, unit: int) -> None:
        self._bound[int(unit)] = self._register(cube)


class _RecordingRenderer:
    def __init__(self, register, register_cube, environment, cubes_bound: dict):
        self.textures = _RecordingTextures(register)
        self.cube_textures = _RecordingCubes(register_cube, cubes_bound)
        self.frame_environment = environment  # the scene's, as the desktop renderer has it


def material_uniforms(material, register_texture, register_cube=None, environment=None):
    """The desktop program spec of ``material``, its uniform values, its 2D sampler uniforms
    and the cube textures it bound (texture unit -> page index).

    ``register_texture(texture) -> int`` gives the index of a texture in the page; a sampler
    uniform's recorded value is that index (the page assigns texture units itself). Cube
    samplers are set to a unit by the binder, which ``cubes`` maps to the cube bound there.

    Raises
    ------
    Exception
        Whatever the binder raises when it needs more of the renderer than a 2D texture
        cache (a cube map...): the caller reports the material as not drawn.
    """
    spec = material_program(material)
    recorder = RecordingProgram()
    cubes: dict[int, int] = {}
    renderer = _RecordingRenderer(register_texture, register_cube, environment, cubes)
    bind_material(recorder, material, renderer)
    samplers = recorder.values.pop("$samplers", [])
    return spec, recorder.values, samplers, cubes
