"""``luciole web SCENE -o page.html``: a scene as one self-contained WebGL2 page."""

from __future__ import annotations

import time as clock
from pathlib import Path
from typing import Annotated

import typer

from luciole.cli.common import (
    ColorspaceOption,
    QuietOption,
    SamplesOption,
    SceneArgument,
    check_not_input,
    reports_errors,
    size_option_type,
    stdout,
)
from luciole.errors import ExportError

CanvasSizeOption = size_option_type("Canvas size in CSS pixels")


def _html_path(value: Path | None) -> Path | None:
    if value is not None and value.suffix.lower() not in (".html", ".htm"):
        raise typer.BadParameter(f"expected a file name ending in .html, got '{value}'")
    return value


@reports_errors
def web(
    scene_file: SceneArgument,
    output: Annotated[
        Path | None,
        typer.Option("--output", "-o", callback=_html_path, metavar="FILE.html",
                     help="Page to write; its folder is created if needed. "
                          "Default: SCENE.html here."),
    ] = None,
    size: CanvasSizeOption = None,
    samples: SamplesOption = None,
    colorspace: ColorspaceOption = None,
    quiet: QuietOption = False,
) -> None:  # fmt: skip
    """Write SCENE as one self-contained HTML page (WebGL2, luciole's own shaders): orbit
    with the mouse, play/pause and a time slider; PAGE.html?time=T&still=1 shows one frame."""
    from luciole.io.scene_file import load_scene
    from luciole.web import export_html

    start = clock.perf_counter()
    output = output or Path(scene_file.stem + ".html")
    check_not_input(output, scene_file)
    loaded = load_scene(scene_file)
    width, height = size or (loaded.width, loaded.height)
    try:
        output.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ExportError(f"cannot create the folder {output.parent}: {exc.strerror}") from None
    export_html(
        loaded.scene, loaded.camera, output, size=(width, height),
        samples=loaded.samples if samples is None else samples,
        colorspace=colorspace.value if colorspace else loaded.colorspace,
        tone_mapping=loaded.tone_mapping, title=scene_file.stem,
    )  # fmt: skip
    if not quiet:
        seconds = clock.perf_counter() - start
        kib = output.stat().st_size / 1024
        stdout.print(f"wrote {output} ({width}x{height}, {kib:.0f} KiB, {seconds:.2f} s)")


def register(app: typer.Typer) -> None:
    app.command("web")(web)
