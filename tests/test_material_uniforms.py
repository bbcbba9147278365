"""Material uniforms as data (render/material_uniforms.py): what each material kind's program
reads, the animated-property table the page uses, and the program specs (no GL)."""

from __future__ import annotations

import numpy as np
import pytest

import luciole as lc
from luciole.render.layouts import TEXTURE_UNITS
from luciole.render.material_uniforms import ANIMATED_UNIFORMS, material_uniforms
from luciole.render.programs import ProgramSpec, material_program, phong_variant

CHECKER = lc.textures.checker()


def _materials():
    sky = lc.cube_textures.sky(size=8)
    return {
        "phong": lc.PhongMaterial(texture=CHECKER, alpha_cutoff=0.3, normal_map=CHECKER,
                                  emissive=(0.1, 0.2, 0.3), reflectivity=0.5, environment=sky),
        "cartoon": lc.CartoonTextureMaterial(texture=CHECKER, alpha_cutoff=0.25),
        "toon": lc.ToonMaterial(texture=CHECKER, alpha_cutoff=0.2, rim=True),
    }  # fmt: skip


#: the animatable properties each kind's program reads (the cartoon texture inherits Phong's
#: emissive, normal scale and reflectivity, which cartoon_texture.frag does not read)
READ_BY = {
    "phong": {"ambient", "diffuse", "specular", "shininess", "alpha_cutoff", "emissive",
              "normal_scale", "reflectivity", "opacity"},
    "cartoon": {"ambient", "diffuse", "specular", "shininess", "steps", "alpha_cutoff",
                "opacity"},
    "toon": set(ANIMATED_UNIFORMS["toon"]),
}  # fmt: skip


def _derived(value, how):
    if how == "max_1e-4":
        return max(value, 1e-4)
    return value


@pytest.mark.parametrize("kind", ["phong", "cartoon", "toon"])
def test_each_animated_property_sets_the_uniform_the_table_names(kind):
    """The page writes a material track's value into the uniform ANIMATED_UNIFORMS names:
    the same value the desktop's description gives for it."""
    material = _materials()[kind]
    table = ANIMATED_UNIFORMS["toon" if kind == "toon" else "phong"]
    checked = 0
    for prop, (uniform, how) in table.items():
        if prop not in READ_BY[kind]:
            continue
        current = np.asarray(getattr(material, prop), float)
        if current.ndim:
            setattr(material, prop, np.clip(current * 0.5 + 0.05, 0.0, 0.95))
        else:
            setattr(material, prop, float(current) * 0.5 + 0.01)
        values = material_uniforms(material).values
        assert uniform in values, (kind, prop)
        expected = _derived(np.asarray(getattr(material, prop)), how)
        np.testing.assert_allclose(values[uniform], expected)
        checked += 1
    assert checked == len(READ_BY[kind])


def test_textures_and_cubes_are_bound_on_the_shared_units():
    material = _materials()["phong"]
    described = material_uniforms(material)
    units = {b.uniform: b.unit for b in described.textures}
    assert units == {"u_diffuse_map": TEXTURE_UNITS["diffuse_map"],
                     "u_normal_map": TEXTURE_UNITS["normal_map"]}  # fmt: skip
    assert [b.mapping for b in described.textures] == ["u_diffuse_mapping", "u_normal_mapping"]
    assert [(c.cube, c.unit) for c in described.cubes] == [
        (material.environment, TEXTURE_UNITS["environment"])
    ]
    assert described.values["u_environment"] == TEXTURE_UNITS["environment"]


def test_reflectivity_is_zero_without_any_cube():
    material = lc.PhongMaterial(reflectivity=0.7)
    assert material_uniforms(material).values["u_reflectivity"] == 0.0
    sky = lc.cube_textures.sky(size=8)
    assert material_uniforms(material, environment=sky).values["u_reflectivity"] == 0.7


def test_program_specs_are_hashable_values_shared_per_variant():
    plain, blended = lc.PhongMaterial(), lc.PhongMaterial(opacity=0.5)
    assert material_program(plain) is phong_variant(())
    assert material_program(blended) == ProgramSpec("surface.vert", "phong.frag",
                                                    (("BLENDED", 1),))  # fmt: skip
    assert len({material_program(m) for m in _materials().values()}) == 3


def test_a_material_kind_without_a_program_is_named():
    class Odd(lc.Material):
        pass

    with pytest.raises(TypeError, match="Odd"):
        material_uniforms(Odd())
