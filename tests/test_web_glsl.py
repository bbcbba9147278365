"""The web page's programs: luciole's chunks translated to GLSL ES 3.00 (no browser needed;
tests/test_web_browser.py compiles them in Chromium)."""

from __future__ import annotations

import re

import pytest

from luciole.errors import ShaderError
from luciole.shaders.compose import CHUNK_DIR, GENERATED_CHUNKS, compose
from luciole.web.glsl_es import to_glsl_es
from luciole.web.programs import PASS_PROGRAMS, desktop_program_files, web_program
from luciole.web.scene_data import export_scene

_INCLUDE = re.compile(r'^\s*#include\s+"(\w+)"', re.M)


def _includes(text: str) -> set[str]:
    return set(_INCLUDE.findall(text))


def _desktop_chunks() -> set[str]:
    """Every chunk a desktop program includes, directly or through another chunk."""
    from luciole.shaders.compose import PROGRAM_DIR

    found: set[str] = set()
    pending = set()
    for name in desktop_program_files():
        pending |= _includes((PROGRAM_DIR / name).read_text())
    while pending:
        chunk = pending.pop()
        found.add(chunk)
        path = CHUNK_DIR / f"{chunk}.glsl"
        text = path.read_text() if path.is_file() else GENERATED_CHUNKS[chunk]()
        pending |= _includes(text) - found
    return found


@pytest.mark.parametrize("program_file", desktop_program_files())
def test_every_desktop_program_translates(program_file):
    """Each desktop program (hence each chunk it uses) has a GLSL ES counterpart."""
    defines = {"LIGHTS_IN_TEXTURE": 1, "MAX_TOON_BANDS": 8}
    text = to_glsl_es(compose(program_file, defines))
    lines = text.splitlines()
    assert lines[0] == "#version 300 es"
    assert "precision highp float;" in lines
    assert "#version 330" not in text
    for sampler in set(re.findall(r"\b[iu]?sampler2D\b", text)):
        assert f"precision highp {sampler};" in lines, sampler


def _page(extra=()) -> dict:
    """The data of a page showing every material kind (and ``extra`` materials)."""
    import luciole as lc

    scene = lc.Scene()
    texture = lc.textures.checker(2, 4)
    materials = [
        lc.PhongMaterial(),
        lc.PhongMaterial(texture=texture),
        lc.CartoonTextureMaterial(texture=texture),
        lc.ToonMaterial(),
        *extra,
    ]
    for material in materials:
        scene.add(lc.Mesh(lc.geometry.box(1, 1, 1), material))
    return export_scene(scene, lc.PerspectiveCamera(), (64, 36))


def _page_programs() -> dict:
    return _page()["programs"]


def test_every_chunk_the_desktop_uses_has_a_web_counterpart():
    """The chunks of the desktop programs all reach the page: each appears, translated, in
    a program of the page, or translates on its own (a new chunk, from any helper, passes
    without a web copy; one that ES cannot express fails here, named)."""
    chunks = _desktop_chunks()
    assert {"light_loop", "phong_terms", "fog_equations", "outline_extrude"} <= chunks
    page_sources = "".join(
        program["vertex"] + program["fragment"] for program in _page_programs().values()
    )
    for chunk in sorted(chunks):
        path = CHUNK_DIR / f"{chunk}.glsl"
        if not path.is_file():
            continue  # generated (light_record): checked through the programs
        label = f"src/luciole/shaders/chunks/{chunk}.glsl"
        if label in page_sources:
            continue
        # Not used by the page's programs yet: it must still translate.
        to_glsl_es(f"#version 330 core\n#line 1 0\n{path.read_text()}", [label])


def test_each_material_is_drawn_with_its_desktop_program():
    from luciole.render.programs import material_program
    from luciole.web.programs import material_program_key

    data = _page()
    programs = data["programs"]
    assert set(PASS_PROGRAMS) <= set(programs)
    names = [material["program"] for material in data["materials"]]
    assert len(set(names)) == 4  # phong, textured phong, cartoon, toon: four programs
    for name in names:
        assert programs[name]["fragment"].startswith("#version 300 es")
    toon = programs[names[3]]["fragment"]
    assert "#define MAX_TOON_BANDS 8" in toon and "#define LIGHT_BLOCK_CAPACITY 170" in toon
    assert "LightResponse light_response(ToonMaterial" in toon
    assert programs[names[0]]["attributes"] == ["a_normal", "a_position", "a_uv"]
    assert web_program(*PASS_PROGRAMS["outline_hull"])["attributes"] == [
        "a_position",
        "a_smooth_normal",
    ]
    import luciole as lc

    spec = material_program(lc.ToonMaterial())
    assert material_program_key(spec.vertex, spec.fragment, spec.defines)[0] == names[3]


def test_vertex_attributes_follow_the_programs_defines():
    from luciole.web.programs import vertex_attributes

    text = "in vec3 a_position;\n#ifdef USE_X\nin vec4 a_tangent;\n#else\nin vec2 a_uv;\n#endif\n"
    assert vertex_attributes(text, {}) == ["a_position", "a_uv"]
    assert vertex_attributes(text, {"USE_X": 1}) == ["a_position", "a_tangent"]
    nested = "#if defined(A) && !defined(B)\nin float a_k;\n#endif\n"
    assert vertex_attributes(nested, {"A": 1}) == ["a_k"]
    assert vertex_attributes(nested, {"A": 1, "B": 1}) == []


def test_unsupported_constructs_are_refused_naming_file_and_line():
    source = "#version 330 core\n#line 1 0\nfloat a;\ndouble b;\n"
    with pytest.raises(ShaderError, match=r"chunks/x\.glsl:2: double precision"):
        to_glsl_es(source, ["chunks/x.glsl"])
    with pytest.raises(ShaderError, match="#version"):
        to_glsl_es("float a;\n")


def test_noperspective_is_rewritten():
    text = to_glsl_es("#version 330 core\nnoperspective out vec2 v_st;\n")
    assert "noperspective" not in text and "out vec2 v_st;" in text


def test_marked_loops_are_written_out_for_the_given_counts():
    from luciole.web.unroll import unroll_loops

    text = (
        "void f() {\n    int n = 0;\n    // @unroll u_count\n"
        "    for (int i = first; i < first + u_count; ++i) {\n"
        "        if (i > 0) {\n            n += i;\n        }\n    }\n    // @unroll u_other\n"
        "    for (int j = 0; j < u_other; ++j) {\n        n -= j;\n    }\n}\n"
    )
    out = unroll_loops(text, {"u_count": 2})
    assert "for (int i" not in out and "for (int j = 0; j < u_other; ++j) {" in out
    assert out.count("int i = (first) + 0;") == 1 and out.count("int i = (first) + 1;") == 1
    assert out.count("n += i;") == 2 and out.count("{") == out.count("}")
    none_and_three = unroll_loops(text, {"u_count": 0, "u_other": 3})
    assert "for (int" not in none_and_three and "n += i;" not in none_and_three
    assert none_and_three.count("n -= j;") == 3
    assert unroll_loops(text, {}) == text


def test_a_marker_without_its_loop_is_refused():
    from luciole.errors import ShaderError
    from luciole.web.unroll import unroll_loops

    with pytest.raises(ShaderError, match="@unroll u_count"):
        unroll_loops("// @unroll u_count\nint i = 0;\n", {"u_count": 1})


def test_the_light_loops_of_every_material_program_are_marked():
    """The page writes out all three light loops of the block variant (none is left)."""
    data = _page()
    assert data["unrolled_light_counts"] == [0, 0, 0]
    for material in data["materials"]:
        program = data["programs"][material["program"]]
        bounds = ("i < DIRECTIONAL_LOOP_COUNT", "i < first_spot", "first_spot + SPOT_LOOP_COUNT")
        for bound in bounds:
            assert bound in program["fragment"] and bound not in program["unrolled"]
        assert "#define LIGHT_POINT_COUNT 0" in program["unrolled"]
