"""``luciole examples``: the example scenes shipped with luciole, for ``example:NAME``."""

from __future__ import annotations

from typing import Annotated

import typer

from luciole.cli.common import reports_errors, stdout


def _summary(path) -> str:
    """The first line of an example's opening comment or docstring."""
    for line in path.read_text(encoding="utf-8").splitlines():
        text = line.strip().lstrip("#").strip().strip('"').strip()
        if text:
            return text
    return ""


@reports_errors
def examples(
    paths: Annotated[bool, typer.Option("--paths", help="Print each example's file path.")] = False,
) -> None:
    """List the shipped example scenes; render one with `luciole render example:NAME`."""
    from luciole.example_files import example_names, example_path

    for name in example_names():
        path = example_path(name)
        stdout.print(f"{name:<22} {path if paths else _summary(path)}")


def register(app: typer.Typer) -> None:
    app.command("examples")(examples)
