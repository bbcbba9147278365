"""``luciole render SCENE.toml -o out.png``: render a scene file headless to a PNG."""

from __future__ import annotations

import time as clock
from pathlib import Path
from typing import Annotated

import typer

from luciole.cli.common import (
    ColorspaceOption,
    DeviceOption,
    OutputsOption,
    QuietOption,
    SamplesOption,
    SceneArgument,
    check_not_input,
    finite_option,
    reports_errors,
    size_option_type,
    stdout,
)
from luciole.errors import ExportError

ImageSizeOption = size_option_type("Image size")


def _png_path(value: Path | None) -> Path | None:
    if value is not None and value.suffix.lower() != ".png":
        raise typer.BadParameter(f"expected a file name ending in .png, got '{value}'")
    return value


@reports_errors
def render(
    scene_file: SceneArgument,
    output: Annotated[
        Path | None,
        typer.Option(
            "--output", "-o", callback=_png_path, metavar="FILE.png",
            help="PNG to write; its folder is created if needed. Default: SCENE.png here.",
        ),
    ] = None,
    size: ImageSizeOption = None,
    samples: SamplesOption = None,
    colorspace: ColorspaceOption = None,
    outputs: OutputsOption = None,
    device: DeviceOption = None,
    time: Annotated[
        float | None,
        typer.Option("--time", "-t", callback=finite_option, metavar="SECONDS",
                     help="Animation time in seconds. Default: no animation evaluated."),
    ] = None,
    quiet: QuietOption = False,
) -> None:  # fmt: skip
    """Render SCENE (a .toml scene file, .py scene script or .gltf/.glb) headless and write a PNG.

    With --outputs, NAME_depth.npy, NAME_normal.npy, NAME_id.png (16-bit) and
    NAME_position.npy are written beside NAME.png.
    """
    from luciole.io.frame_outputs import check_ids_fit, output_path, write_frame_outputs
    from luciole.io.images import write_png_atomic
    from luciole.io.scene_file import load_scene

    start = clock.perf_counter()
    output = output or Path(scene_file.stem + ".png")
    check_not_input(output, scene_file)
    for name in outputs or ():
        check_not_input(output_path(output, name), scene_file)
    loaded = load_scene(scene_file)
    if outputs and "id" in outputs:
        check_ids_fit(loaded.scene)
    width, height = size or (loaded.width, loaded.height)
    given = size or (None, None)  # None: the file's, so errors name its [render] key
    result = loaded.render(
        *given, time=time, samples=samples, colorspace=colorspace and colorspace.value,
        outputs=("color", *outputs) if outputs else None, device=device,
    )  # fmt: skip
    image = result["color"] if outputs else result
    try:
        output.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ExportError(f"cannot create the folder {output.parent}: {exc.strerror}") from None
    extra = write_frame_outputs(output, result) if outputs else []
    write_png_atomic(output, image)
    if not quiet:
        seconds = clock.perf_counter() - start
        also = f" and {', '.join(p.name for p in extra)}" if extra else ""
        stdout.print(f"wrote {output}{also} ({width}x{height}, {seconds:.2f} s)")


def register(app: typer.Typer) -> None:
    app.command("render")(render)
