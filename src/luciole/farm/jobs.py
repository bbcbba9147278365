"""``RenderJob``: one image to render (scene, camera, time, size, samples, overrides)."""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from typing import Any

from luciole.errors import ValidationError
from luciole.farm.overrides import check_overrides
from luciole.farm.scenes import check_scene_argument

COLORSPACES = ("linear", "srgb")


@dataclass(frozen=True, eq=False)
class RenderJob:
    """One frame for :func:`luciole.render_batch`.

    Parameters
    ----------
    scene : str, path or Scene
        A scene file (``.toml`` or ``.py`` script), loaded by each worker once, or a Scene
        built in Python, sent to the workers pickled (see :mod:`luciole.farm.scenes`).
    camera : Camera, optional
        The camera to render with; default the scene's (the scene file's ``[camera]``).
        A camera node of the job's own Scene object stays that node on the workers.
    time : float, optional
        Animation time in seconds; default none (the scene as it is, or as loaded).
    size : (width, height) or "WIDTHxHEIGHT", optional
        Image size in pixels; default the scene file's ``[render]`` size (640 x 480 for a
        Scene object).
    samples : int, optional
        MSAA samples; default the scene file's (0 for a Scene object).
    overrides : dict, optional
        Property path -> value, set for this job only (``{"node[lamp].diffuse": (1, .5, 0)}``;
        the path syntax is in :mod:`luciole.farm.overrides`). Paths are checked here; the
        nodes and values when the job renders.
    colorspace : {"linear", "srgb"}, optional
        Default the scene file's (``"linear"`` for a Scene object).
    outputs : names, optional
        ``("color", "depth", "normal", "id", "position")`` or some of them (or one string
        ``"depth,normal"``): the job's result is then the dict of arrays
        :meth:`luciole.Renderer.render` returns for them, instead of the colour image.
    device : int, optional
        The EGL device the worker renders on; default: the worker's ``LUCIOLE_DEVICE``
        environment variable, else ``LocalCluster`` workers take the machine's GPUs
        round-robin, else device 0 (:func:`luciole.farm.worker.default_device`).
    name : str, optional
        Free text naming the job in messages and in ``out=`` file names (``{name}``).

    Notes
    -----
    Jobs are compared by identity; they are small and picklable (the scene travels apart).
    """

    scene: Any
    camera: Any = None
    time: float | None = None
    size: tuple[int, int] | None = None
    samples: int | None = None
    overrides: dict = field(default_factory=dict)
    colorspace: str | None = None
    outputs: tuple[str, ...] | None = None
    device: int | None = None
    name: str | None = None

    def __post_init__(self) -> None:
        check_scene_argument(self.scene)
        if isinstance(self.scene, os.PathLike):
            object.__setattr__(self, "scene", os.fspath(self.scene))
        from luciole.scene import Camera

        if self.camera is not None and not isinstance(self.camera, Camera):
            raise ValidationError(
                f"camera: expected a luciole Camera or None, got {type(self.camera).__name__}"
            )
        if self.time is not None:
            try:
                time = float(self.time)
            except (TypeError, ValueError):
                raise ValidationError(f"time: expected seconds, got {self.time!r}") from None
            if not math.isfinite(time):
                raise ValidationError(f"time: expected a finite number, got {self.time!r}")
            object.__setattr__(self, "time", time)
        object.__setattr__(self, "size", _size(self.size))
        if self.samples is not None and (
            isinstance(self.samples, bool) or not isinstance(self.samples, int) or self.samples < 0
        ):
            raise ValidationError(f"samples: expected an integer >= 0, got {self.samples!r}")
        if self.colorspace is not None and self.colorspace not in COLORSPACES:
            raise ValidationError(
                f"colorspace: expected one of {', '.join(COLORSPACES)}, got {self.colorspace!r}"
            )
        object.__setattr__(self, "overrides", check_overrides(self.overrides))
        if self.outputs is not None:
            from luciole.render.surface_outputs import check_outputs

            object.__setattr__(self, "outputs", check_outputs(self.outputs))
        if self.device is not None and (
            isinstance(self.device, bool) or not isinstance(self.device, int) or self.device < 0
        ):
            raise ValidationError(
                f"device: expected a device index 0, 1, 2..., got {self.device!r}"
            )


def _size(size) -> tuple[int, int] | None:
    if size is None:
        return None
    if isinstance(size, str):
        from luciole.io.scene_values import parse_size

        try:
            return parse_size(size)
        except ValueError as exc:
            raise ValidationError(f"size: {exc}") from None
    try:
        width, height = size
        if int(width) != width or int(height) != height or width < 1 or height < 1:
            raise ValueError
        return int(width), int(height)
    except (TypeError, ValueError):
        raise ValidationError(
            f"size: expected (width, height) in whole pixels >= 1 or 'WIDTHxHEIGHT', got {size!r}"
        ) from None


@dataclass(frozen=True)
class RenderSettings:
    """What a renderer needs, shared by the frames of a task; None: the scene file's value
    (the worker's default for ``device``). With ``outputs`` a frame is a dict of arrays.
    ``png_level`` (0..9): the worker sends the frame as the bytes of its PNG file (and each
    data output as its file's bytes) instead of arrays: encoded in parallel on the workers,
    3 to 10 times fewer bytes to send, the same bytes a serial export writes."""

    width: int | None = None
    height: int | None = None
    samples: int | None = None
    colorspace: str | None = None
    outputs: tuple[str, ...] | None = None
    device: int | None = None
    png_level: int | None = None


@dataclass(frozen=True)
class FrameItem:
    """One frame of a task: its index (frame number or job number), the label messages use
    (``"frame 12 (t = 0.4 s)"``), the time, the camera and the overrides.

    ``camera`` is None (the scene's), a Camera object, or a tuple of child indices naming a
    camera node of the scene (:func:`luciole.farm.scenes.node_path`).
    """

    index: int
    label: str
    time: float | None = None
    camera: Any = None
    overrides: dict = field(default_factory=dict)
