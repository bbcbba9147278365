"""``luciole view SCENE.toml``: open the scene in the interactive viewer, with live reload."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from luciole.cli.common import (
    ColorspaceOption,
    SamplesOption,
    SceneArgument,
    finite_option,
    reports_errors,
    size_option_type,
)

WindowSizeOption = size_option_type("Window size", "[default: the file's [render] size]")


@reports_errors
def view(
    scene_file: SceneArgument,
    size: WindowSizeOption = None,
    samples: SamplesOption = None,
    colorspace: ColorspaceOption = None,
    time: Annotated[
        float, typer.Option("--time", "-t", callback=finite_option, metavar="SECONDS",
                            help="Animation time to start at.")
    ] = 0.0,
    paused: Annotated[bool, typer.Option("--paused", help="Start paused.")] = False,
    no_panel: Annotated[bool, typer.Option("--no-panel", help="Start without the panel.")] = False,
    screenshot_dir: Annotated[
        Path | None,
        typer.Option(metavar="DIR", help="Folder of the F2 screenshots. [default: current folder]"),
    ] = None,
    # Hooks for tests and scripts, hidden from --help.
    exit_after_frames: Annotated[int | None, typer.Option(min=1, hidden=True)] = None,
    screenshot: Annotated[Path | None, typer.Option(hidden=True)] = None,
    state_file: Annotated[Path | None, typer.Option(hidden=True)] = None,
    keys: Annotated[str | None, typer.Option(hidden=True)] = None,
    fixed_dt: Annotated[float | None, typer.Option(hidden=True)] = None,
) -> None:  # fmt: skip
    """Open SCENE (.toml or .py) in a window; it and the shaders reload when they change.

    Keys: F1 help, F2 screenshot, F3 reload shaders, Space/F4 play-pause, F5 reset time,
    C camera mode (orbit, first person, fly), G light gizmos, F6 wireframe, Tab panel,
    Esc quit. Without a display, render headless with `luciole render` instead.
    """
    from luciole.io.scene_file import load_scene
    from luciole.viewer.app import ViewerApp, check_display
    from luciole.viewer.state import ViewerState

    check_display()  # before loading: the advice matters more than a slow load
    loaded = load_scene(scene_file)
    width, height = size or (loaded.width, loaded.height)
    state = ViewerState(time=time, playing=not paused, show_panel=not no_panel)
    app = ViewerApp(loaded.scene, loaded.camera, size=(width, height), scene_path=scene_file,
                    samples=loaded.samples if samples is None else samples, state=state,
                    colorspace=colorspace.value if colorspace else loaded.colorspace,
                    fixed_dt=fixed_dt, screenshot_dir=screenshot_dir)  # fmt: skip
    for key in (keys or "").split(","):
        if key.strip():
            *mods, name = key.strip().split("+")
            app.press(name, mods)
    app.run(exit_after_frames=exit_after_frames, screenshot=screenshot, state_file=state_file)


def register(app: typer.Typer) -> None:
    app.command("view")(view)
