"""Loops over a known count written out, for the web page's GLSL ES (three.js unrolls its
light loops the same way).

On SwiftShader, the CPU WebGL2 of a browser with no GPU, a loop costs far more than its
body: practical-6's four lights in three loops took about 2.8x the CPU time of the same
four bodies written out (Chromium 156; with constant loop bounds no better). The page knows
its light counts when it is exported, so it compiles them in.

A chunk marks such a loop with a comment on the line before it, naming the uniform that
holds its trip count::

    // @unroll u_point_count
    for (int i = first_point; i < first_spot; ++i) {
        ...
    }

:func:`unroll_loops` replaces the loop with ``count`` copies of its body, each in its own
braces with ``int i = (first_point) + k;``, given ``{"u_point_count": count}``. The loop's
bound must be its start plus that count (the chunk's contract; the desktop, which ignores
the comment, runs the loop itself). A marker whose uniform is not given leaves the loop as
it is.
"""

from __future__ import annotations

import re

from luciole.errors import ShaderError

_MARK = re.compile(r"^\s*//\s*@unroll\s+(\w+)\s*$")
_FOR = re.compile(
    r"^(?P<indent>\s*)for\s*\(\s*int\s+(?P<var>\w+)\s*=\s*(?P<start>[^;]+?)\s*;"
    r"[^;]*;\s*(?:\+\+\s*(?P=var)|(?P=var)\s*\+\+)\s*\)\s*\{\s*$"
)


def _braces(line: str) -> int:
    code = line.split("//", 1)[0]
    return code.count("{") - code.count("}")


def unroll_loops(text: str, counts: dict[str, int]) -> str:
    """``text`` with every ``// @unroll NAME`` loop whose NAME is in ``counts`` written out
    ``counts[NAME]`` times (see the module docstring).

    Raises
    ------
    ShaderError
        If a marker is not followed by a ``for (int i = start; ...; ++i) {`` line, or the
        loop's closing brace is not on a line of its own.
    """
    lines = text.splitlines()
    out: list[str] = []
    index = 0
    while index < len(lines):
        mark = _MARK.match(lines[index])
        if not mark or mark.group(1) not in counts:
            out.append(lines[index])
            index += 1
            continue
        header = lines[index + 1] if index + 1 < len(lines) else ""
        loop = _FOR.match(header)
        if loop is None:
            raise ShaderError(
                f"@unroll {mark.group(1)}: expected 'for (int i = start; ...; ++i) {{' on the "
                f"next line, got: {header.strip()}"
            )
        depth, end = 1, index + 2
        while end < len(lines):
            depth += _braces(lines[end])
            if depth == 0:
                break
            end += 1
        if end >= len(lines) or lines[end].strip() != "}":
            raise ShaderError(f"@unroll {mark.group(1)}: the loop's closing brace is not alone")
        body = lines[index + 2 : end]
        indent, var, start = loop.group("indent"), loop.group("var"), loop.group("start")
        for k in range(int(counts[mark.group(1)])):
            out.append(f"{indent}{{  // {var} = {start} + {k}")
            out.append(f"{indent}    int {var} = ({start}) + {k};")
            out.extend(body)
            out.append(f"{indent}}}")
        index = end + 1
    return "\n".join(out) + ("\n" if text.endswith("\n") else "")
