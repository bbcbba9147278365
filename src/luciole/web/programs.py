"""The GLSL programs of the web page: the desktop programs, composed from the same chunks
and translated to GLSL ES 3.00 (:mod:`luciole.web.glsl_es`) when a page is exported.

Material programs are whatever :mod:`luciole.render.programs` chooses for a
material (so a new material kind or chunk reaches the page with no change here), in the
variant reading light records from a data texture; the passes are fixed.
"""

from __future__ import annotations

import re
from functools import cache

from luciole.render.light_packing import LIGHT_RECORD_BYTES  # also registers light_record
from luciole.shaders.compose import PROGRAM_DIR, compose
from luciole.web.glsl_es import to_glsl_es
from luciole.web.unroll import unroll_loops

#: The page's light records: a std140 uniform block of this many records (16 KiB, what every
#: WebGL2 offers), looped over unclustered as the desktop does for its unclustered frames;
#: past it, the data texture (no capacity).
LIGHT_BLOCK_CAPACITY = 16384 // LIGHT_RECORD_BYTES
BLOCK_DEFINES = {"LIGHT_BLOCK_CAPACITY": LIGHT_BLOCK_CAPACITY}
TEXTURE_DEFINES = {"LIGHTS_IN_TEXTURE": 1}
#: Up to this many lights in all, a material program is also exported with its light loops
#: written out for the scene's counts (:mod:`luciole.web.unroll`), which the page uses
#: while the counts are those.
UNROLL_LIMIT = 32
#: Each kind's loop count (directional, point, spot), as light_loop.glsl marks its loops.
LOOP_COUNTS = ("DIRECTIONAL_LOOP_COUNT", "POINT_LOOP_COUNT", "SPOT_LOOP_COUNT")

#: name -> (vertex file, fragment file, defines) of the passes the page runs.
PASS_PROGRAMS: dict[str, tuple[str, str, dict]] = {
    "outline_hull": ("outline_hull.vert", "outline_hull.frag", {}),
    "outline_surface": ("surface.vert", "outline_surface.frag", {}),
    "outline_edges": ("fullscreen.vert", "outline_edges.frag", {}),
    "outline_screen": ("fullscreen.vert", "outline_screen.frag", {}),
    "fog": ("fullscreen.vert", "fog.frag", {}),
    "output_srgb": ("fullscreen.vert", "output_srgb.frag", {}),
    "copy_color": ("fullscreen.vert", "copy_color.frag", {}),
    "skybox": ("skybox.vert", "skybox.frag", {}),
}

_ATTRIBUTE = re.compile(r"^\s*in\s+\w+\s+(a_\w+)\s*;")
_CONDITION = re.compile(r"^\s*#\s*(ifdef|ifndef|if|elif|else|endif|define)\b\s*(.*)$")


def _defined(expression: str, names: set[str]) -> bool:
    """``#if`` expressions of ``defined(X)``, ``!``, ``&&``, ``||`` and 0 / 1."""
    python = re.sub(r"defined\s*\(\s*(\w+)\s*\)|defined\s+(\w+)",
                    lambda m: str((m.group(1) or m.group(2)) in names), expression)  # fmt: skip
    python = python.replace("&&", " and ").replace("||", " or ").replace("!", " not ")
    try:
        return bool(eval(python, {"__builtins__": {}}, {}))  # noqa: S307 - True/False/ints only
    except Exception:  # noqa: BLE001 - an expression we do not follow: keep its lines
        return True


def vertex_attributes(text: str, defines: dict) -> list[str]:
    """The ``a_*`` inputs a vertex stage declares in the branches its defines select."""
    names = set(defines)
    stack: list[tuple[bool, bool]] = []  # (this branch is active, some branch was taken)
    found = set()
    for line in text.splitlines():
        match = _CONDITION.match(line)
        active = all(branch for branch, _ in stack)
        if match:
            word, rest = match.groups()
            if word in ("ifdef", "ifndef", "if"):
                taken = {"ifdef": rest.split()[0] in names if rest.split() else False,
                         "ifndef": not rest.split() or rest.split()[0] not in names,
                         "if": _defined(rest, names)}[word]  # fmt: skip
                stack.append((taken, taken))
            elif word == "elif" and stack:
                taken = not stack[-1][1] and _defined(rest, names)
                stack[-1] = (taken, stack[-1][1] or taken)
            elif word == "else" and stack:
                stack[-1] = (not stack[-1][1], True)
            elif word == "endif" and stack:
                stack.pop()
            elif word == "define" and active and rest.split():
                names.add(rest.split()[0])
            continue
        attribute = _ATTRIBUTE.match(line)
        if attribute and active:
            found.add(attribute.group(1))
    return sorted(found)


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
        "attributes": vertex_attributes(vertex_text, dict(defines)),
    }


def unrolled_fragment(fragment: str, defines: dict, counts) -> str:
    """The fragment stage ``programs/<fragment>`` (with the page's ``defines``) with the light
    counts compiled in (``LIGHT_COUNTS``, as the desktop does for a few lights) and its light
    loops written out for them (:mod:`luciole.web.unroll`): ``counts`` is (directional,
    point, spot)."""
    directional, point, spot = (int(c) for c in counts)
    compiled = {**dict(defines), "LIGHT_COUNTS": 1, "LIGHT_DIRECTIONAL_COUNT": directional,
                "LIGHT_POINT_COUNT": point, "LIGHT_SPOT_COUNT": spot}  # fmt: skip
    text = web_stage(fragment, tuple(compiled.items()))
    return unroll_loops(text, dict(zip(LOOP_COUNTS, (directional, point, spot), strict=True)))


def material_program_key(
    vertex: str, fragment: str, defines: tuple, in_texture: bool = False
) -> tuple[str, dict]:
    """The page's name of a material program and its defines (the light storage added)."""
    merged = {**dict(defines), **(TEXTURE_DEFINES if in_texture else BLOCK_DEFINES)}
    name = fragment.rsplit(".", 1)[0]
    extra = "".join(f",{k}={v}" for k, v in sorted(dict(defines).items()))
    return name + extra, merged


def desktop_program_files() -> list[str]:
    """Every program file of the desktop renderer (``shaders/programs``)."""
    return sorted(p.name for p in PROGRAM_DIR.iterdir() if p.suffix in (".vert", ".frag"))
