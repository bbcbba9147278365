"""Python scene scripts: a ``.py`` file that builds a scene, loaded like a scene file.

``luciole render``, ``video`` and ``view`` (and :func:`luciole.io.scene_file.load_scene`)
accept a Python file instead of TOML. It runs as a module named ``__luciole_scene__`` (so a
``if __name__ == "__main__":`` block does not run), with its own folder first on
``sys.path``, and must provide one of:

* a function ``build()`` or ``build_scene()`` returning ``(scene, camera)`` (or just the
  scene, whose ``scene.camera`` or first camera node is then used);
* module-level ``scene`` and optionally ``camera``.

Optional module-level settings, as the TOML ``[render]`` table: ``size = (width, height)``
(or ``"1280x720"``), ``samples`` and ``colorspace``. Running a script runs its code, exactly
as ``python SCRIPT.py`` would: only load scripts you trust.

Every failure becomes a :class:`~luciole.errors.SceneFileError` naming the file and the line
in it where the error happened, never a traceback.
"""

from __future__ import annotations

import contextlib
import os
import runpy
import sys
import traceback
from pathlib import Path
from typing import Any

from luciole.errors import LucioleError, SceneFileError
from luciole.scene import Camera, PerspectiveCamera, Scene

MODULE_NAME = "__luciole_scene__"
BUILDERS = ("build", "build_scene")


def load_script(path: str | os.PathLike):
    """Run the scene script at ``path`` and return its :class:`LoadedScene`.

    Raises
    ------
    SceneFileError
        If the file is missing, raises while it runs or builds, or provides no scene; the
        message names the file (and the line, for an exception).
    """
    from luciole.io.scene_file import DEFAULT_HEIGHT, DEFAULT_WIDTH, LoadedScene
    from luciole.io.scene_values import parse_size

    path = Path(path)
    name = os.fspath(path)
    if not path.is_file():
        raise SceneFileError(f"{name}: scene script not found")
    namespace = _run(path, lambda: runpy.run_path(name, run_name=MODULE_NAME))
    builder = next((namespace[b] for b in BUILDERS if callable(namespace.get(b))), None)
    if builder is not None:
        built = _run(path, builder)
        scene, camera = built if isinstance(built, tuple) and len(built) == 2 else (built, None)
        where = f"{builder.__name__}()"
    else:
        scene, camera, where = namespace.get("scene"), namespace.get("camera"), "the module"
    if not isinstance(scene, Scene):
        got = "nothing" if scene is None else f"{scene!r:.60} ({type(scene).__name__})"
        raise SceneFileError(
            f"{name}: {where} gave {got}; a scene script defines build() returning "
            "(scene, camera), or module-level scene and camera variables"
        )
    if camera is not None and not isinstance(camera, Camera):
        raise SceneFileError(f"{name}: the camera is a {type(camera).__name__}, not a Camera")
    if camera is None:
        cameras = scene.cameras()
        camera = scene.camera or (cameras[0] if cameras else PerspectiveCamera())
    size: Any = namespace.get("size", (DEFAULT_WIDTH, DEFAULT_HEIGHT))
    try:
        width, height = parse_size(size) if isinstance(size, str) else map(int, size)
    except (TypeError, ValueError) as exc:
        raise SceneFileError(f"{name}: size: expected (width, height), got {size!r}") from exc
    samples = namespace.get("samples", 0)
    colorspace = namespace.get("colorspace", "linear")
    tone_mapping = namespace.get("tone_mapping")
    if tone_mapping not in (None, "aces", "agx", "neutral"):
        raise SceneFileError(f"{name}: tone_mapping: expected None, 'aces', 'agx' or "
                             f"'neutral', got {tone_mapping!r}")  # fmt: skip
    return LoadedScene(scene, camera, width, height, samples, path, colorspace,
                       tone_mapping=tone_mapping)  # fmt: skip


def _run(path: Path, call):
    """``call()`` with the script's folder on ``sys.path``; exceptions as SceneFileError."""
    folder = str(path.resolve().parent)
    sys.path.insert(0, folder)
    try:
        return call()
    except SystemExit as exc:
        raise SceneFileError(f"{path}: the script exited (SystemExit {exc.code})") from None
    except Exception as exc:
        line = _line_in(path, exc)
        kind = "" if isinstance(exc, LucioleError) else f"{type(exc).__name__}: "
        raise SceneFileError(f"{path}{line}: {kind}{exc}") from exc
    finally:
        with contextlib.suppress(ValueError):
            sys.path.remove(folder)


def _line_in(path: Path, exc: BaseException) -> str:
    """``:LINE`` of the innermost frame of the traceback that is in the script, or ``""``."""
    target = path.resolve()
    line = ""
    for frame in traceback.extract_tb(exc.__traceback__):
        try:
            if Path(frame.filename).resolve() == target:
                line = f":{frame.lineno}"
        except OSError:
            continue
    if not line and isinstance(exc, SyntaxError) and exc.lineno:
        line = f":{exc.lineno}"
    return line
