"""``luciole video SCENE.toml -o out.mp4``: render an animation to MP4, GIF or PNG frames.

Frame ``k`` shows the scene at ``start + k / fps`` s, for ``k = 0 .. N - 1`` with
``N = round(duration * fps)``; the end time is excluded, so a 4 s loop at 30 frames/s gives
120 frames and loops seamlessly. The format follows from ``-o``: ``NAME.mp4``, ``NAME.gif``,
a folder (``frames/`` -> ``frames/frame_00000.png``...) or a pattern
(``frames/shot_%04d.png``). A PNG-sequence export that is interrupted resumes when the same
command runs again.
"""

from __future__ import annotations

import hashlib
import math
from pathlib import Path
from typing import Annotated

import typer
from rich.progress import (
    BarColumn,
    MofNCompleteColumn,
    Progress,
    ProgressColumn,
    TextColumn,
    TimeRemainingColumn,
)
from rich.text import Text

from luciole.cli.common import (
    ColorspaceOption,
    DeviceOption,
    OutputsOption,
    SamplesOption,
    SceneArgument,
    check_not_input,
    finite_option,
    report_error,
    reports_errors,
    size_option,
    stderr,
    stdout,
)
from luciole.errors import FarmError, LucioleError


class _FramesPerSecond(ProgressColumn):
    """Rendering speed of the task, frames per second (rich's moving estimate)."""

    def render(self, task) -> Text:
        speed = task.finished_speed or task.speed
        return Text("  ?  fps" if speed is None else f"{speed:5.1f} fps", style="cyan")


def _progress_bar(total_label: str):
    """A rich progress display and a ``progress(done, total)`` callback driving it."""
    display = Progress(
        TextColumn(total_label),
        BarColumn(),
        MofNCompleteColumn(),
        _FramesPerSecond(),
        TextColumn("ETA"),
        TimeRemainingColumn(),
        console=stderr,
        transient=True,
    )
    task = display.add_task("frames", total=None, start=False)
    started = []

    def progress(done: int, total: int) -> None:
        if not started:  # frames resumed from disk must not count towards the speed
            display.reset(task, total=total, completed=done, start=True)
            started.append(True)
        else:
            display.update(task, completed=done)

    return display, progress


def _positive(value: float | None) -> float | None:
    """Callback of an option that must be a finite number > 0 (``nan``, ``inf``, 0 rejected)."""
    if value is not None and not (math.isfinite(value) and value > 0):
        raise typer.BadParameter(f"expected a finite number > 0, got {value}")
    return value


@reports_errors
def video(
    scene_file: SceneArgument,
    output: Annotated[
        str | None,  # a str, not a Path: "take.2/" keeps the slash that makes it a folder
        typer.Option("--output", "-o", metavar="OUT",
                     help="NAME.mp4, NAME.gif, a folder DIR/ or DIR/NAME_%05d.png for numbered "
                          "PNG frames; folders are created. Default: SCENE.mp4 here."),
    ] = None,
    fps: Annotated[
        float, typer.Option(callback=_positive, metavar="FPS", help="Frames per second (> 0).")
    ] = 30.0,
    duration: Annotated[
        float | None,
        typer.Option(callback=_positive, metavar="SECONDS",
                     help="Length of the video in seconds. Default: the scene's loop duration, "
                          "else its last key time."),
    ] = None,
    start: Annotated[
        float,
        typer.Option(callback=finite_option, metavar="SECONDS",
                     help="Animation time of the first frame, in seconds."),
    ] = 0.0,
    size: Annotated[
        str | None,
        typer.Option(callback=size_option, metavar="WxH",
                     help="Frame size, e.g. 1280x720 (even for MP4). Default: the scene "
                          "file's size."),
    ] = None,
    samples: SamplesOption = None,
    colorspace: ColorspaceOption = None,
    outputs: OutputsOption = None,
    device: DeviceOption = None,
    overwrite: Annotated[
        bool,
        typer.Option("--overwrite",
                     help="PNG frames: render every frame again instead of resuming."),
    ] = False,
    quiet: Annotated[
        bool, typer.Option("--quiet", "-q", help="No progress bar and no summary.")
    ] = False,
    workers: Annotated[
        int | None,
        typer.Option(min=1, metavar="N",
                     help="Render on N local worker processes (a Dask LocalCluster; needs "
                          "luciole[farm]). The files are the same as without."),
    ] = None,
    scheduler: Annotated[
        str | None,
        typer.Option(metavar="ADDRESS",
                     help="Render on the running Dask cluster at ADDRESS "
                          "(tcp://host:8786; needs luciole[farm]); every worker must read "
                          "SCENE at the same path. See docs/farm.md."),
    ] = None,
) -> None:  # fmt: skip
    """Render SCENE's animation (.toml or .py) to a video, a GIF or numbered PNG frames.

    With --outputs, each PNG frame gets its data files beside it (frame_00012_depth.npy,
    frame_00012_normal.npy, frame_00012_id.png...); for NAME.mp4 or NAME.gif they go to
    the folder NAME_outputs/.
    """
    from luciole.io.export import default_duration, export_video, frame_count
    from luciole.io.scene_file import load_scene
    from luciole.io.video import parse_output, partial_path

    if workers is not None and scheduler is not None:
        raise typer.BadParameter("give --workers or --scheduler, not both")
    farm = workers is not None or scheduler is not None
    if farm:
        from luciole.farm.cluster import require_dask

        require_dask("--workers" if workers is not None else "--scheduler")
    output = output or scene_file.stem + ".mp4"
    spec = parse_output(output)  # an unknown extension is reported before the scene loads
    check_not_input(spec.path, scene_file)

    loaded = load_scene(scene_file)
    width, height = size or (loaded.width, loaded.height)
    duration = duration if duration is not None else default_duration(loaded.scene)
    frame_count(fps, duration)  # refused before anything starts when there are too many
    fingerprint = hashlib.sha256(Path(scene_file).read_bytes()).hexdigest()
    show = not quiet and stderr.is_terminal
    display, progress = _progress_bar(f"{spec.path.name}") if show else (None, None)
    try:
        if display is not None:
            display.start()
        options = dict(
            fps=fps, duration=duration, start=start, width=width, height=height,
            samples=loaded.samples if samples is None else samples,
            colorspace=colorspace.value if colorspace else loaded.colorspace,
            progress=progress, overwrite=overwrite, fingerprint=fingerprint,
            outputs=outputs, device=device,
        )  # fmt: skip
        if farm:
            from luciole.farm.video import export_video as export_on_farm

            result = export_on_farm(scene_file, spec.path, workers=workers,
                                    scheduler=scheduler, loaded=loaded, **options)  # fmt: skip
        else:
            result = export_video(loaded.scene, loaded.camera, spec.path,
                                  tone_mapping=loaded.tone_mapping, **options)  # fmt: skip
    except FarmError:
        raise
    except LucioleError as exc:
        from_file = {"samples": samples is None, "size": size is None}
        raise loaded.attribute(exc, from_file=from_file) from exc
    except KeyboardInterrupt as interrupt:  # Ctrl-C, SIGTERM, SIGHUP (cli/signals.py)
        from luciole.cli.signals import describe, exit_status

        if display is not None:
            display.stop()
        if spec.kind == "png":
            where = f"are in {spec.path}; run the same command again to resume"
        else:
            kept = partial_path(spec.path)
            before = "left as it was" if spec.path.exists() else "not written"
            where = f"are in {kept}" if kept.exists() else "were not kept"
            where += f" ({spec.path} was {before})"
        report_error(f"{describe(interrupt)}: the frames written so far {where}")
        raise typer.Exit(exit_status(interrupt)) from None
    finally:
        if display is not None:
            display.stop()
    if not quiet:
        resumed = f", {result.skipped} already complete" if result.skipped else ""
        stdout.print(
            f"wrote {result.path} ({result.frame_count} frames{resumed}, "
            f"{result.width}x{result.height} at {result.fps:g} fps, "
            f"{result.frame_count / result.fps:.2f} s) in {result.seconds:.1f} s "
            f"({result.frames_per_second:.1f} frames/s)"
        )


def register(app: typer.Typer) -> None:
    app.command("video")(video)
