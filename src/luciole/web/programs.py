"""The GLSL programs of the web page: the desktop programs, composed from the same chunks
and translated to GLSL ES 3.00 (:mod:`luciole.web.glsl_es`) when a page is exported.

Material programs are whatever :mod:`luciole.gl.material_programs` registers for a
material (so a new material kind or chunk reaches the page with no change here), in the
variant reading light records from a data texture; the passes are fixed.
"""

from __future__ import annotations

import re
from functools import cache

import luciole.gl.light_packing  # noqa: F401 - registers the generated light_record chunk
from luciole.shaders.compose import PROGRAM_DIR, compose
from luciole.web.glsl_es import to_glsl_es

#: The page reads its light records from a float texture (no capacity to fit), unclustered.
LIGHT_DEFINES = {"LIGHTS_IN_TEXTURE": 1}

#: name -> (vertex file, fragment file, defines) of the passes the page runs.
PASS_PROGRAMS: dict[str, tuple[str, str, dict]] = {
    "outline_hull": ("outline_hull.vert", "outline_hull.frag", {}),
    "fog": ("fullscreen.vert", "fog.frag", {}),
    "output_srgb": ("fullscreen.vert", "output_srgb.frag", {}),
}

_ATTRIBUTE = re.compile(r"^\s*in\s+\w+\s+(a_\w+)\s*;", re.M)


@cache
def web_stage(program_file: str, defines: tuple = ()) -> str:
    """One stage (``programs/<program_file>``) composed and translated to GLSL ES 3.00."""
    return to_glsl_es(compose(program_file, dict(defines)))


def web_program(vertex: str, fragment: str, defines: dict | tuple = ()) -> dict:
    """``{"vertex", "fragment", "attributes"}``: the GLSL ES sources of a program and the
    per-vertex attributes (``a_*``) its vertex stage reads."""
    key = tuple(dict(defines).items())
    vertex_text = web_stage(vertex, key)
    return {
        "vertex": vertex_text,
        "fragment": web_stage(fragment, key),
        "attributes": sorted(set(_ATTRIBUTE.findall(vertex_text))),
    }


def material_program_key(vertex: str, fragment: str, defines: tuple) -> tuple[str, dict]:
    """The page's name of a material program and its defines (the light variant added)."""
    merged = {**dict(defines), **LIGHT_DEFINES}
    name = fragment.rsplit(".", 1)[0]
    extra = "".join(f",{k}={v}" for k, v in sorted(dict(defines).items()))
    return name + extra, merged


def desktop_program_files() -> list[str]:
    """Every program file of the desktop renderer (``shaders/programs``)."""
    return sorted(p.name for p in PROGRAM_DIR.iterdir() if p.suffix in (".vert", ".frag"))
