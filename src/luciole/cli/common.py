"""Helpers shared by the CLI commands: error reporting and option parsing."""

from __future__ import annotations

import enum
import fnmatch
import functools
import math
import re
import warnings
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from rich.text import Text

from luciole.errors import LucioleError, LucioleWarning, ValidationError
from luciole.io.scene_values import parse_size

# soft_wrap: never break a long path or key in the middle when the terminal is narrow.
stdout = Console(highlight=False, soft_wrap=True)
stderr = Console(stderr=True, highlight=False, soft_wrap=True)


def report_error(message: str) -> None:
    """Print ``message`` in red on stderr, as plain text (no rich markup is interpreted)."""
    stderr.print(Text("error: ", style="bold red") + Text(message, style="red"))


def report_warning(message, category, *_args, **_kwargs) -> None:
    """Print a warning in yellow on stderr, one paragraph (no file and line of luciole's code)."""
    label = "warning: " if issubclass(category, LucioleWarning) else f"{category.__name__}: "
    stderr.print(Text(label, style="bold yellow") + Text(str(message), style="yellow"))


def reports_errors(command):
    """Decorate a command so a LucioleError ends it with a message and exit status 1, and
    warnings are printed as one yellow paragraph each."""

    @functools.wraps(command)
    def wrapper(*args, **kwargs):
        try:
            with warnings.catch_warnings():
                warnings.showwarning = report_warning
                return command(*args, **kwargs)
        except LucioleError as exc:
            report_error(str(exc))
            raise typer.Exit(1) from None
        except KeyboardInterrupt as interrupt:  # also SIGTERM and SIGHUP (cli/signals.py)
            from luciole.cli.signals import describe, exit_status

            report_error(describe(interrupt))
            raise typer.Exit(exit_status(interrupt)) from None

    return wrapper


def check_not_input(output, scene_file) -> None:
    """Refuse to write ``output`` (a file, or a frame pattern) over the scene file being read.

    Compared by resolved path, whatever the extensions: ``luciole render scene.png -o
    scene.png`` (a TOML file under a .png name) must not destroy its own input.
    """
    source, target = Path(scene_file).resolve(), Path(output).resolve()
    same = source == target
    if "%" in target.name and source.parent == target.parent:  # frame pattern
        same = fnmatch.fnmatch(source.name, re.sub(r"%0?\d*d", "*", target.name))
    if same:
        raise ValidationError(
            f"output {output}: that is the scene file being read ({scene_file}); "
            "choose another output name"
        )


def scene_argument(value: Path) -> Path:
    """Callback of a SCENE argument: ``example:NAME`` names a shipped example
    (``luciole examples`` lists them); anything else is a path, as given."""
    from luciole.example_files import resolve_scene_argument

    try:
        return resolve_scene_argument(value)
    except LucioleError as exc:
        raise typer.BadParameter(str(exc)) from None


SceneArgument = Annotated[
    Path,
    typer.Argument(metavar="SCENE", show_default=False, callback=scene_argument,
                   help="Scene file: .toml, .py scene script, .gltf or .glb; or example:NAME "
                        "(a shipped example: luciole examples lists them)."),
]  # fmt: skip
"""The SCENE argument of the commands that read a scene file."""


def size_option(value: str | None) -> tuple[int, int] | None:
    """Callback of a ``--size WxH`` option: ``"1280x720"`` -> ``(1280, 720)``."""
    if value is None:
        return None
    try:
        return parse_size(value)
    except ValueError as exc:
        raise typer.BadParameter(str(exc)) from None


def finite_option(value: float | None) -> float | None:
    """Callback of a float option that must be finite (``nan`` and ``inf`` rejected)."""
    if value is not None and not math.isfinite(value):
        raise typer.BadParameter(f"expected a finite number, got {value}")
    return value


SamplesOption = Annotated[
    int | None,
    typer.Option(
        min=0, metavar="N", help="MSAA samples (0 = off). Default: the scene file's samples."
    ),
]
"""``--samples``, shared by the commands that render a scene file."""


class Colorspace(str, enum.Enum):
    """Choices of ``--colorspace``."""

    linear = "linear"
    srgb = "srgb"


ColorspaceOption = Annotated[
    Colorspace | None,
    typer.Option(help="Colorspace of the output image. Default: the scene file's (linear)."),
]
"""``--colorspace``, shared by the commands that write images."""


def outputs_option(value: str | None) -> tuple[str, ...] | None:
    """Callback of ``--outputs depth,normal,id``: the data output names, checked."""
    if value is None:
        return None
    from luciole.io.frame_outputs import data_names

    try:
        names = data_names(value)
    except ValidationError as exc:
        raise typer.BadParameter(str(exc).removeprefix("outputs: ")) from None
    if not names:
        raise typer.BadParameter("name at least one of depth, normal, id, position")
    return names


OutputsOption = Annotated[
    str | None,
    typer.Option(
        callback=outputs_option, metavar="NAMES",
        help="Data outputs written beside each image, comma-separated: depth (NAME_depth.npy, "
             "float32 view-axis distance, inf on the background), normal (NAME_normal.npy, "
             "float32 world-space unit normals), id (NAME_id.png, 16-bit object ids, 0 on the "
             "background), position (NAME_position.npy).",
    ),
]  # fmt: skip
"""``--outputs``, shared by the commands that write images."""

DeviceOption = Annotated[
    int | None,
    typer.Option(min=0, metavar="N",
                 help="Render on the Nth EGL device (GPU), as listed by `luciole info`. "
                      "Default: device 0."),
]  # fmt: skip
"""``--device``, shared by the headless commands."""

QuietOption = Annotated[bool, typer.Option("--quiet", "-q", help="Print nothing on success.")]


def size_option_type(what: str, default: str = "Default: the scene file's size."):
    """The ``--size WxH`` option of a command, ``what`` saying what is sized."""
    return Annotated[
        str | None,
        typer.Option(callback=size_option, metavar="WxH", help=f"{what}, e.g. 1280x720. {default}"),
    ]
