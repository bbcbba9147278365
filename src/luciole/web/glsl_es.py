"""Desktop GLSL 3.30 core, as composed from the chunks, translated to GLSL ES 3.00 for WebGL2.

The translation is mechanical and generic, so a chunk added to ``shaders/chunks`` needs no
web copy of its own:

* ``#version 330 core`` becomes ``#version 300 es``, followed (after the program's defines) by
  ``highp`` default precisions for ``float``, ``int`` and every sampler type the source uses
  (ES gives ``sampler2D`` a *lowp* default, which would round light records read from a float
  texture, and gives most other sampler types no default at all);
* qualifiers ES 3.00 does not have are rewritten where an equivalent exists
  (``noperspective`` is dropped: the interpolation is then perspective-correct, which is
  exact for everything luciole interpolates), and refused, naming the chunk and line,
  where none does (:data:`UNSUPPORTED`).

Everything else is the same language; a browser compiles the result in the tests.
"""

from __future__ import annotations

import re

from luciole.errors import ShaderError
from luciole.shaders.compose import ComposedSource

ES_VERSION = "#version 300 es"
_VERSION = re.compile(r"^\s*#version\s+\d+(\s+\w+)?\s*$")
_LINE = re.compile(r"^\s*#line\s+(\d+)\s+(\d+)\s*$")
_SAMPLER = re.compile(r"\b([iu]?sampler(?:2D|3D|Cube|2DArray)(?:Shadow)?)\b")
_REWRITES = ((re.compile(r"\bnoperspective\s+"), ""),)

#: Desktop constructs with no GLSL ES 3.00 equivalent: (pattern, what to say).
UNSUPPORTED = (
    (re.compile(r"\bdouble\b|\bdvec[234]\b|\bdmat[234]\b"), "double precision"),
    (re.compile(r"\bsampler(?:1D|2DRect|Buffer|2DMS|CubeArray)\w*"), "this sampler type"),
    (re.compile(r"\bgl_ClipDistance\b"), "gl_ClipDistance"),
    (re.compile(r"\bgl_PrimitiveID\b"), "gl_PrimitiveID"),
    (re.compile(r"\btexture(?:1D|2D|3D|Cube)\w*\s*\("), "GLSL 1.x texture functions"),
    (re.compile(r"\blayout\s*\([^)]*\bbinding\b"), "layout(binding=...)"),
    (re.compile(r"^\s*#extension\b"), "#extension directives"),
)


def to_glsl_es(source: ComposedSource | str, files: list[str] | None = None) -> str:
    """GLSL ES 3.00 text of a composed desktop program (see the module docstring).

    Raises
    ------
    ShaderError
        Naming the .glsl file and line of a construct GLSL ES 3.00 cannot express.
    """
    if isinstance(source, ComposedSource):
        text, files = source.text, source.files
    else:
        text, files = source, files or []
    lines = text.splitlines()
    if not lines or not _VERSION.match(lines[0]):
        raise ShaderError("GLSL ES translation: the program must start with a #version line")
    samplers = sorted(set(_SAMPLER.findall(text)))
    out = [ES_VERSION]
    body = lines[1:]
    defines = 0
    while defines < len(body) and body[defines].lstrip().startswith("#define"):
        defines += 1
    out.extend(body[:defines])
    out.append("precision highp float;")
    out.append("precision highp int;")
    out.extend(f"precision highp {sampler};" for sampler in samplers)
    place = ["<program>", 0]  # file label and line of the desktop source, for messages
    for line in body[defines:]:
        mark = _LINE.match(line)
        if mark:
            number, index = int(mark.group(1)), int(mark.group(2))
            label = files[index] if index < len(files) else f"<source {index}>"
            place = [label, number - 1]
            out.append(line)
            continue
        place[1] += 1
        for pattern, what in UNSUPPORTED:
            if pattern.search(line):
                raise ShaderError(
                    f"{place[0]}:{place[1]}: {what} has no GLSL ES 3.00 (WebGL2) equivalent; "
                    f"the web page cannot use this chunk: {line.strip()}"
                )
        for pattern, replacement in _REWRITES:
            line = pattern.sub(replacement, line)
        out.append(line)
    return "\n".join(out) + "\n"
