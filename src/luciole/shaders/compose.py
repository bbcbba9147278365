"""Assemble GLSL programs from named chunks, strictly, keeping a line map for errors.

``#include "name"`` (alone on a line) is replaced by ``chunks/name.glsl`` or by a chunk
generated in Python (see :data:`GENERATED_CHUNKS`); an unknown name is an error, and each
chunk is included at most once per program. Every piece is preceded by a ``#line`` directive
whose source-string number indexes :attr:`ComposedSource.files`, so a compiler message
``0:12(5): error`` can be mapped back to the .glsl file and line.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from luciole.errors import ShaderError

SHADER_DIR = Path(__file__).resolve().parent
CHUNK_DIR = SHADER_DIR / "chunks"
PROGRAM_DIR = SHADER_DIR / "programs"

_INCLUDE = re.compile(r'^\s*#include\s+"([A-Za-z0-9_]+)"\s*$')
_VERSION = re.compile(r"^\s*#version\b")

# name -> function returning GLSL source; for chunks derived from Python data layouts.
GENERATED_CHUNKS: dict[str, Callable[[], str]] = {}


@dataclass
class ComposedSource:
    """GLSL text ready to compile, with the files its source-string numbers refer to."""

    text: str
    files: list[str] = field(default_factory=list)

    def locate(self, source_index: int, line: int) -> str:
        if 0 <= source_index < len(self.files):
            return f"{self.files[source_index]}:{line}"
        return f"<source {source_index}>:{line}"


def compose(program_file: str | Path, defines: dict[str, object] | None = None) -> ComposedSource:
    """Read ``programs/<program_file>`` and resolve its includes.

    ``defines`` are inserted as ``#define NAME VALUE`` right after ``#version``.
    """
    path = Path(program_file)
    if not path.is_absolute():
        path = PROGRAM_DIR / path
    if not path.is_file():
        raise ShaderError(f"shader program not found: {path}")
    files: list[str] = []
    included: set[str] = set()
    out: list[str] = []

    def emit(text: str, label: str) -> None:
        index = len(files)
        files.append(label)
        lines = text.splitlines()
        start = 0
        if lines and _VERSION.match(lines[0]):
            out.append(lines[0])
            for name, value in (defines or {}).items():
                out.append(f"#define {name} {value}")
            start = 1
        out.append(f"#line {start + 1} {index}")
        for number, line in enumerate(lines[start:], start=start + 1):
            match = _INCLUDE.match(line)
            if not match:
                out.append(line)
                continue
            name = match.group(1)
            if name not in included:
                included.add(name)
                chunk_text, chunk_label = _chunk_source(name, label, number)
                emit(chunk_text, chunk_label)
            out.append(f"#line {number + 1} {index}")

    emit(path.read_text(encoding="utf-8"), _display(path))
    return ComposedSource("\n".join(out) + "\n", files)


def _chunk_source(name: str, includer: str, line: int) -> tuple[str, str]:
    if name in GENERATED_CHUNKS:
        return GENERATED_CHUNKS[name](), f"<generated {name}.glsl>"
    path = CHUNK_DIR / f"{name}.glsl"
    if not path.is_file():
        known = sorted([p.stem for p in CHUNK_DIR.glob("*.glsl")] + list(GENERATED_CHUNKS))
        raise ShaderError(
            f"{includer}:{line}: unknown shader chunk {name!r}; known chunks: {', '.join(known)}"
        )
    return path.read_text(encoding="utf-8"), _display(path)


def _display(path: Path) -> str:
    try:
        return str(path.relative_to(SHADER_DIR.parent.parent))
    except ValueError:
        return str(path)


# Mesa: "0:12(5): error: ..."; NVIDIA: "0(12) : error ..."; ANGLE/Apple: "ERROR: 0:12: ...".
_MESSAGE_PATTERNS = (
    re.compile(r"^(?P<src>\d+):(?P<line>\d+)\(\d+\):\s*(?P<msg>.*)$"),
    re.compile(r"^(?P<src>\d+)\((?P<line>\d+)\)\s*:\s*(?P<msg>.*)$"),
    re.compile(r"^(?:ERROR|WARNING):\s*(?P<src>\d+):(?P<line>\d+):\s*(?P<msg>.*)$"),
)


def explain_compiler_log(log: str, sources: list[ComposedSource]) -> str:
    """Rewrite a GLSL compiler log so each message names the .glsl file and line.

    ``sources`` are the stages that were compiled together; a message is mapped with the first
    stage that has its source-string number (all stages start numbering at 0, so with several
    stages every candidate is listed).
    """
    lines = []
    for raw in log.strip().splitlines():
        raw = raw.strip()
        for pattern in _MESSAGE_PATTERNS:
            match = pattern.match(raw)
            if match:
                src, line = int(match["src"]), int(match["line"])
                places = sorted({s.locate(src, line) for s in sources if src < len(s.files)})
                where = " or ".join(places) if places else f"<source {src}>:{line}"
                lines.append(f"{where}: {match['msg']}")
                break
        else:
            if raw:
                lines.append(raw)
    return "\n".join(lines)
