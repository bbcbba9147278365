"""``luciole info``: the OpenGL context luciole renders with, and the versions in use."""

from __future__ import annotations

import json
import platform
from typing import Annotated

import typer
from rich.table import Table

from luciole.cli.common import reports_errors, stdout

_LABELS = (
    ("renderer", "OpenGL renderer"),
    ("version", "OpenGL version"),
    ("vendor", "OpenGL vendor"),
    ("glsl", "GLSL version"),
    ("backend", "context backend"),
    ("device", "context device"),
)


def gather() -> dict:
    """Versions of luciole, Python and moderngl, the headless context's details, and the
    EGL devices (``devices``: index, renderer, version, DRM node, software or GPU)."""
    import moderngl

    from luciole import __version__
    from luciole.gl.devices import list_devices
    from luciole.gl.renderer import Renderer

    with Renderer(16, 16) as renderer:
        gl = renderer.info()
    info = {"luciole": __version__, "python": platform.python_version(),
            "moderngl": moderngl.__version__}  # fmt: skip
    info |= {key: str(gl.get(key, "unknown")) for key, _ in _LABELS}
    return info | {"devices": [_device_record(device) for device in list_devices()]}


def _device_record(device) -> dict:
    return {"index": device.index, "renderer": device.renderer, "version": device.version,
            "drm_node": device.drm_node, "software": device.software}  # fmt: skip


@reports_errors
def info(
    as_json: Annotated[bool, typer.Option("--json", help="Print one JSON object.")] = False,
) -> None:
    """Print the OpenGL renderer, version, vendor, GLSL version and backend in use, and the
    EGL devices that --device N chooses from."""
    details = gather()
    if as_json:
        stdout.print_json(json.dumps(details))
        return
    labels = dict(_LABELS)
    table = Table(show_header=False, box=None, pad_edge=False)
    table.add_column(style="bold")
    table.add_column()
    devices = details.pop("devices")
    for key, value in details.items():
        table.add_row(labels.get(key, key), value)
    for device in devices:
        kind = "software" if device["software"] else device["drm_node"] or "GPU"
        table.add_row(f"EGL device {device['index']}", f"{device['renderer']} ({kind})")
    if not devices:
        table.add_row("EGL devices", "none listed (EGL_EXT_device_enumeration is missing)")
    stdout.print(table)


def register(app: typer.Typer) -> None:
    app.command("info")(info)
