"""Helpers of the command-line tests: invoke ``luciole`` in-process, read rich's output."""

from __future__ import annotations

import textwrap
from pathlib import Path

from typer.testing import CliRunner, Result

from luciole.cli import app


def flat(text: str) -> str:
    """``text`` without rich's panel borders and line wrapping."""
    return " ".join(text.replace("\u2502", " ").split())


def run_cli(runner: CliRunner, *args) -> Result:
    """``luciole *args`` (each made a string); a traceback or a crash fails the test."""
    result = runner.invoke(app, [str(a) for a in args])
    assert "Traceback" not in result.output, result.output
    if result.exception is not None and not isinstance(result.exception, SystemExit):
        raise result.exception
    return result


def write_scene(folder: Path, name: str, toml: str) -> Path:
    """Write the (indented) scene text ``toml`` to ``folder / name``; returns the path."""
    path = folder / name
    path.write_text(textwrap.dedent(toml), encoding="utf-8")
    return path
