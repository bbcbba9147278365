"""The GLSL programs of the web page: the desktop programs, composed from the same chunks
and translated to GLSL ES 3.00 (:mod:`luciole.web.glsl_es`) when a page is exported."""

from __future__ import annotations

from functools import cache

import luciole.gl.light_packing  # noqa: F401 - registers the generated light_record chunk
from luciole.materials_stylized import MAX_TOON_BANDS
from luciole.shaders.compose import PROGRAM_DIR, compose
from luciole.web.glsl_es import to_glsl_es

#: The page reads its light records from a float texture (no capacity to fit), unclustered.
LIGHT_DEFINES = {"LIGHTS_IN_TEXTURE": 1}

#: name -> (vertex file, fragment file, defines): every program the page may draw with.
WEB_PROGRAMS: dict[str, tuple[str, str, dict]] = {
    "phong": ("surface.vert", "phong.frag", LIGHT_DEFINES),
    "phong_textured": ("surface.vert", "phong_textured.frag", LIGHT_DEFINES),
    "cartoon_texture": ("surface.vert", "cartoon_texture.frag", LIGHT_DEFINES),
    "toon": ("surface.vert", "toon.frag", {"MAX_TOON_BANDS": MAX_TOON_BANDS, **LIGHT_DEFINES}),
    "outline_hull": ("outline_hull.vert", "outline_hull.frag", {}),
    "fog": ("fullscreen.vert", "fog.frag", {}),
    "output_srgb": ("fullscreen.vert", "output_srgb.frag", {}),
}


@cache
def web_stage(program_file: str, defines: tuple = ()) -> str:
    """One stage (``programs/<program_file>``) composed and translated to GLSL ES 3.00."""
    return to_glsl_es(compose(program_file, dict(defines)))


def web_program(name: str) -> dict[str, str]:
    """``{"vertex": ..., "fragment": ...}`` GLSL ES sources of the page's program ``name``."""
    vertex, fragment, defines = WEB_PROGRAMS[name]
    key = tuple(defines.items())
    return {"vertex": web_stage(vertex, key), "fragment": web_stage(fragment, key)}


def desktop_program_files() -> list[str]:
    """Every program file of the desktop renderer (``shaders/programs``)."""
    return sorted(p.name for p in PROGRAM_DIR.iterdir() if p.suffix in (".vert", ".frag"))
