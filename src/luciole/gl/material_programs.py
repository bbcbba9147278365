"""Which GLSL program draws each material type, and how its uniforms are set.

Material classes stay pure data; this registry is the only place that knows their GPU side.
New material kinds register here (looked up along the class's MRO).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import moderngl

from luciole.gl.uniforms import set_uniform
from luciole.materials import Material, PhongMaterial

Binder = Callable[[moderngl.Program, Material, object], None]
Selector = Callable[[Material], "MaterialProgram"]


@dataclass(frozen=True)
class MaterialProgram:
    """The program files of a material kind and the function that sets its uniforms.

    ``bind(program, material, renderer)`` is called before each draw; it may use the
    renderer's caches (textures) and must only touch texture units >= 1 (0 holds lights).
    """

    vertex: str
    fragment: str
    bind: Binder
    defines: tuple = ()


_REGISTRY: dict[type, MaterialProgram | Selector] = {}


def register_material_program(material_type: type, program: MaterialProgram | Selector) -> None:
    """``program``: a MaterialProgram, or a function choosing one per material instance."""
    _REGISTRY[material_type] = program


def material_program(material: Material) -> MaterialProgram:
    for cls in type(material).__mro__:
        if cls in _REGISTRY:
            entry = _REGISTRY[cls]
            return entry if isinstance(entry, MaterialProgram) else entry(material)
    raise TypeError(f"no GPU program is registered for {type(material).__name__}")


def bind_phong_coefficients(program: moderngl.Program, material: PhongMaterial) -> None:
    """The ``u_material`` struct of ``phong_material.glsl``."""
    set_uniform(program, "u_material.ambient", material._ambient)
    set_uniform(program, "u_material.diffuse", material._diffuse)
    set_uniform(program, "u_material.specular", material._specular)
    set_uniform(program, "u_material.shininess", max(material._shininess, 1e-4))


# Phong's variants, cartoon texture and toon: their own modules, which use the names above.
from luciole.gl import phong_programs, stylized_programs  # noqa: E402

register_material_program(PhongMaterial, phong_programs.select_phong_program)
stylized_programs.register(register_material_program)
