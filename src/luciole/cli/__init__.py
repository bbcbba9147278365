"""The ``luciole`` command line: ``luciole render``, ``luciole info`` and friends.

Each command lives in its own module exposing ``register(app)``; to add one, write
``luciole/cli/NAME_cmd.py`` and add its module name to :data:`COMMANDS`. Commands stay thin:
they call the same public API a Python user would, and :func:`luciole.cli.common.reports_errors`
turns every :class:`~luciole.errors.LucioleError` into a red one-paragraph message on stderr
and exit status 1 (usage errors exit with 2), never a traceback.
"""

from __future__ import annotations

import importlib
from typing import Annotated

import typer

from luciole import __version__

# Command modules of this package, registered in this order (one line per command).
COMMANDS = (
    "render_cmd",
    "info_cmd",
    "view_cmd",
    "video_cmd",
    "web_cmd",
    "demo_cmd",
    "examples_cmd",
)

app = typer.Typer(
    name="luciole",
    help="Real-time Phong local illumination and stylized 3D rendering, headless or in a window.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)


def _show_version(value: bool) -> None:
    if value:
        typer.echo(f"luciole {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: Annotated[
        bool,
        typer.Option("--version", callback=_show_version, is_eager=True, help="Show the version."),
    ] = False,
) -> None:
    """Render scene files headless, inspect the OpenGL context, and more."""


for _name in COMMANDS:
    importlib.import_module(f"{__name__}.{_name}").register(app)


def main(argv: list[str] | None = None) -> None:
    """Entry point of the ``luciole`` script and of ``python -m luciole``."""
    from luciole.cli.signals import signals_as_interrupts

    with signals_as_interrupts():  # SIGTERM, SIGHUP: as Ctrl-C, exit status 143, 129
        app(args=argv, prog_name="luciole")
