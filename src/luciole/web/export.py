"""``export_html``: write a scene as one self-contained HTML page (see :mod:`luciole.web`)."""

from __future__ import annotations

import os
import warnings
from pathlib import Path

import numpy as np

from luciole.errors import ExportError, LucioleWarning, ValidationError
from luciole.render.image_size import check_size
from luciole.scene.camera import Camera
from luciole.scene.scene import Scene
from luciole.web.page import build_page
from luciole.web.scene_data import export_scene


class WebExportWarning(LucioleWarning):
    """Something of the scene that the exported page does not draw (listed in the page too)."""


#: The largest page size exported: the browser's driver is not there to ask at export time,
#: and 16384 is what desktop WebGL2 implementations commonly allow (MAX_TEXTURE_SIZE).
WEB_MAX_SIZE = 16384


def export_html(
    scene: Scene,
    camera: Camera | None,
    path,
    size: tuple[int, int] = (640, 360),
    *,
    samples: int = 4,
    colorspace: str = "linear",
    tone_mapping: str | None = None,
    title: str | None = None,
) -> list[str]:
    """Write ``scene`` seen by ``camera`` as one self-contained HTML page.

    The page draws the scene with WebGL2 in a ``<canvas id="luciole">`` of exactly
    ``size`` CSS pixels, shading it with luciole's own GLSL chunks translated to GLSL ES
    3.00, and plays its animation (play/pause and a time slider when it is animated). Drag
    to orbit, use the wheel to zoom. Nothing is loaded at view time: meshes, textures,
    programs and scripts are in the file. ``page.html?time=T&still=1`` draws the frame at
    ``T`` seconds once, paused, and sets ``document.body.dataset.ready = "1"`` when it is on
    screen (for screenshots).

    Parameters
    ----------
    scene : Scene
    camera : Camera or None
        The view; ``None`` takes ``scene.camera``. Its animation, if any, is played.
    path : str or Path
        The HTML file to write (its folder must exist).
    size : (width, height), default (640, 360)
        The canvas in CSS pixels. Its drawing buffer is that times the screen's
        ``devicePixelRatio`` (the same pixels at 1, sharp on a HiDPI screen; outline widths
        are CSS pixels).
    samples : int, default 4
        Multisampling of the page (capped at what the browser's WebGL offers).
    colorspace : {"linear", "srgb"}
        As for :class:`luciole.Renderer`.
    tone_mapping : {None, "aces", "agx", "neutral"}
        As for :class:`luciole.Renderer`: with an operator, or a camera exposure other than
        0 (``camera.exposure``, played when animated), the page draws unclamped into a float
        target and tone maps it as the desktop does. StandardMaterial's image-based light
        (``scene.environment``) is prefiltered here, by the desktop renderer, and shipped in
        the page as half floats (so making the page needs an OpenGL context then).
    title : str, optional
        The page's title (default: the file's name).

    Returns
    -------
    list of str
        What the page does not draw (a screen-space outline, a normal map...); each is also
        listed in the page and issued as a :class:`WebExportWarning`. Nothing is dropped
        silently.

    Raises
    ------
    ValidationError
        For a wrong scene, camera, size or colorspace.
    ExportError
        If the file cannot be written.
    """
    if not isinstance(scene, Scene):
        raise ValidationError(f"export_html: expected a luciole Scene, got {type(scene).__name__}")
    camera = camera if camera is not None else scene.camera
    if not isinstance(camera, Camera):
        raise ValidationError(
            "export_html: expected a Camera (or a scene with scene.camera), got "
            f"{type(camera).__name__}"
        )
    try:
        width, height = size
    except (TypeError, ValueError):
        raise ValidationError(f"export_html: size must be (width, height), got {size!r}") from None
    width, height = check_size(width, height)
    if max(width, height) > WEB_MAX_SIZE:  # no driver to ask: the page's is the browser's
        raise ValidationError(
            f"render size: at most {WEB_MAX_SIZE} x {WEB_MAX_SIZE} for a web page (what WebGL2 "
            f"browsers commonly allow), got {width} x {height}"
        )
    if colorspace not in ("linear", "srgb"):
        raise ValidationError(f"colorspace: expected 'linear' or 'srgb', got {colorspace!r}")
    if tone_mapping not in (None, "aces", "agx", "neutral"):
        raise ValidationError(
            f"tone_mapping: expected None, 'aces', 'agx' or 'neutral', got {tone_mapping!r}"
        )
    if int(samples) < 0:
        raise ValidationError(f"samples: expected 0 or more, got {samples!r}")
    path = Path(os.fspath(path))
    data = export_scene(scene, camera, (width, height), int(samples), colorspace, tone_mapping)
    data["pivot_distance"] = pivot_distance(scene, camera)
    text = build_page(data, title or path.stem)
    try:
        temporary = path.with_name(path.name + ".partial")
        temporary.write_text(text, encoding="utf-8")
        os.replace(temporary, path)
    except OSError as exc:
        raise ExportError(f"cannot write {path}: {exc.strerror or exc}") from None
    for message in data["warnings"]:
        warnings.warn(f"{path.name}: {message}", WebExportWarning, stacklevel=2)
    return list(data["warnings"])


def pivot_distance(scene: Scene, camera: Camera) -> float:
    """How far in front of the camera the orbit turns: to the middle of the visible meshes'
    bounding spheres along the view axis (5 units for an empty scene)."""
    centres = []
    for mesh in scene.meshes():
        centre, _ = mesh.geometry.bounding_sphere
        centres.append((mesh.geometry_world_matrix @ np.append(centre, 1.0))[:3])
    if not centres:
        return 5.0
    world = camera.world_matrix
    eye, back = world[:3, 3], world[:3, 2] / np.linalg.norm(world[:3, 2])
    depth = float(np.dot(np.mean(centres, axis=0) - eye, -back))
    return depth if depth > 10.0 * camera.near else max(float(np.linalg.norm(eye)), 1.0)
