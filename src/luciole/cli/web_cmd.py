"""``luciole web SCENE -o page.html``: a scene as one self-contained WebGL2 page."""

from __future__ import annotations

import time as clock
from pathlib import Path
from typing import Annotated

import typer

from luciole.cli.common import (
    ColorspaceOption,
    SamplesOption,
    check_not_input,
    reports_errors,
    scene_argument,
    size_option,
    stdout,
)
from luciole.errors import ExportError


def _html_path(value: Path | None) -> Path | None:
    if value is not None and value.suffix.lower() not in (".html", ".htm"):
        raise typer.BadParameter(f"expected a file name ending in .html, got '{value}'")
    return value


@reports_errors
def web(
    scene_file: Annotated[
        Path, typer.Argument(metavar="SCENE", show_default=False, callback=scene_argument,
                             help="Scene file (.toml), Python scene script (.py) or example:NAME.")
    ],
    output: Annotated[
        Path | None,
        typer.Option("--output", "-o", callback=_html_path, metavar="FILE.html",
                     help="Page to write; its folder is created if needed. "
                          "Default: SCENE.html here."),
    ] = None,
    size: Annotated[
        str | None,
        typer.Option(callback=size_option, metavar="WxH",
                     help="Canvas size in CSS pixels. Default: the scene file's size."),
    ] = None,
    samples: SamplesOption = None,
    colorspace: ColorspaceOption = None,
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="Print nothing on success.")] = False,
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
        title=scene_file.stem,
    )  # fmt: skip
    if not quiet:
        seconds = clock.perf_counter() - start
        kib = output.stat().st_size / 1024
        stdout.print(f"wrote {output} ({width}x{height}, {kib:.0f} KiB, {seconds:.2f} s)")


def register(app: typer.Typer) -> None:
    app.command("web")(web)
