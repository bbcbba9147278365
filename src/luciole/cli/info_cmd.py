"""``luciole info``: the OpenGL context luciole renders with, and the versions in use."""

from __future__ import annotations

import json
import platform
from typing import Annotated

import typer
from rich.table import Table

from luciole.cli.common import reports_errors, stdout

_LABELS = (
    ("renderer", "OpenGL renderer"),
    ("version", "OpenGL version"),
    ("vendor", "OpenGL vendor"),
    ("glsl", "GLSL version"),
    ("backend", "context backend"),
)


def gather() -> dict[str, str]:
    """Versions of luciole, Python and moderngl, and the headless context's details."""
    import moderngl

    from luciole import __version__
    from luciole.gl.renderer import Renderer

    with Renderer(16, 16) as renderer:
        gl = renderer.info()
    info = {"luciole": __version__, "python": platform.python_version(),
            "moderngl": moderngl.__version__}  # fmt: skip
    return info | {key: str(gl.get(key, "unknown")) for key, _ in _LABELS}


@reports_errors
def info(
    as_json: Annotated[bool, typer.Option("--json", help="Print one JSON object.")] = False,
) -> None:
    """Print the OpenGL renderer, version, vendor, GLSL version and backend in use."""
    details = gather()
    if as_json:
        stdout.print_json(json.dumps(details))
        return
    labels = dict(_LABELS)
    table = Table(show_header=False, box=None, pad_edge=False)
    table.add_column(style="bold")
    table.add_column()
    for key, value in details.items():
        table.add_row(labels.get(key, key), value)
    stdout.print(table)


def register(app: typer.Typer) -> None:
    app.command("info")(info)
