"""``luciole demo``: the report's scene and its animated light, from the shipped examples."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from luciole.cli.common import reports_errors, size_option, stdout
from luciole.example_files import example_path


@reports_errors
def demo(
    output: Annotated[
        Path,
        typer.Option("--output", "-o", metavar="DIR", file_okay=False,
                     help="Folder to write into (created if needed)."),
    ] = Path("luciole-demo"),
    size: Annotated[
        str | None,
        typer.Option(callback=size_option, metavar="WxH",
                     help="Image and frame size. Default: the examples' (1280x720)."),
    ] = None,
    fps: Annotated[
        float, typer.Option(min=0.5, metavar="FPS", help="Frames per second of the video.")
    ] = 30.0,
) -> None:  # fmt: skip
    """Render the report's scene (DIR/practical6.png), then its exercise 5, the swept white
    light: a 4 s MP4 (DIR/exercise5.mp4) and a poster frame at 0.5 s (DIR/exercise5.png).

    The same as `luciole render example:practical6 -o DIR/practical6.png`,
    `luciole video example:exercise5 -o DIR/exercise5.mp4 --fps FPS` and
    `luciole render example:exercise5 -o DIR/exercise5.png --time 0.5`.
    """
    from luciole.cli.render_cmd import render
    from luciole.cli.video_cmd import video

    render(example_path("practical6"), output=output / "practical6.png", size=size)
    video(example_path("exercise5"), output=str(output / "exercise5.mp4"), size=size, fps=fps)
    render(example_path("exercise5"), output=output / "exercise5.png", size=size, time=0.5)
    stdout.print(f"the demo is in {output}/")


def register(app: typer.Typer) -> None:
    app.command("demo")(demo)
