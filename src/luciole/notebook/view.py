"""``lc.show``: a scene as a notebook output (interactive page, still image or looping video).

Jupyter shows the value of a cell's last line through its ``_repr_*_`` methods; :func:`show`
returns a :class:`SceneView` that holds everything already rendered, so a saved notebook
shows the same output without a kernel, and errors are raised by the call, not by display.
"""

from __future__ import annotations

import base64
import functools
import html
import math
import os
import re
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from luciole.errors import ValidationError
from luciole.notebook import media

#: Below the canvas of an animated scene, the exported page has its play/pause button and
#: time slider.
CONTROLS_HEIGHT = 40


@dataclass(frozen=True, repr=False)
class SceneView:
    """What :func:`luciole.show` returns: a rendered scene that notebooks display.

    Attributes
    ----------
    image : (H, W, 3) uint8 array
        The still frame (the PNG fallback, the video's poster).
    size : (width, height)
        In pixels (CSS pixels for the interactive page).
    time : float or None
        The animation time of :attr:`image`, in seconds.
    page : str or None
        The interactive web page (``lc.export_html``'s HTML), when there is one.
    mp4 : bytes or None
        The looping video, for ``show(..., duration=...)``.
    """

    image: np.ndarray
    size: tuple[int, int]
    time: float | None = None
    page: str | None = None
    mp4: bytes | None = None
    label: str = "scene"

    @functools.cached_property
    def png(self) -> bytes:
        """:attr:`image` as PNG file bytes (encoded once)."""
        return media.png_bytes(self.image)

    @property
    def html(self) -> str:
        """The HTML output: the video, else the page over the still image, else the image."""
        width, height = self.size
        if self.mp4 is not None:
            return media.video_tag(self.mp4, self.png, width, height)
        if self.page is not None:
            page_height = _page_height(self.page, width, height)
            return media.page_over_image(self.page, self.png, width, height, page_height,
                                         self.label)  # fmt: skip
        return media.image_tag(self.png, width, height, self.label)

    def _repr_png_(self) -> bytes:
        return self.png

    def _repr_html_(self) -> str | None:
        # None (no HTML output) for a still: Jupyter then shows the PNG alone.
        return self.html if self.page is not None or self.mp4 is not None else None

    def _repr_mimebundle_(self, include=None, exclude=None) -> dict:
        """``image/png`` always (for GitHub, nbviewer's static views, PDF), ``text/html``
        for the interactive page or the video, and ``text/plain``."""
        bundle = {"image/png": base64.b64encode(self.png).decode("ascii"), "text/plain": repr(self)}
        html = self._repr_html_()
        if html is not None:
            bundle["text/html"] = html
        return bundle

    def save(self, path: str | os.PathLike) -> Path:
        """Write the view to ``path``: ``.png`` (the still), ``.mp4`` (the video) or
        ``.html`` (the interactive page, or the HTML output when there is none)."""
        path = Path(path)
        suffix = path.suffix.lower()
        if suffix == ".png":
            path.write_bytes(self.png)
        elif suffix == ".mp4" and self.mp4 is not None:
            path.write_bytes(self.mp4)
        elif suffix in (".html", ".htm"):
            path.write_text(self.page if self.page is not None else self.html, encoding="utf-8")
        else:
            kinds = ".png, .html" + (", .mp4" if self.mp4 is not None else "")
            raise ValidationError(f"{path}: a SceneView saves as {kinds}")
        return path

    def __repr__(self) -> str:
        width, height = self.size
        kind = "video" if self.mp4 is not None else "page" if self.page is not None else "image"
        at = f" at t = {self.time:g} s" if self.time is not None else ""
        return f"<luciole {kind} of {self.label}, {width} x {height}{at}>"


def show(
    scene,
    camera=None,
    size=(640, 360),
    *,
    time: float | None = None,
    interactive: bool = True,
    duration: float | None = None,
    fps: float = 30.0,
    samples: int = 4,
    tone_mapping: str | None = None,
) -> SceneView:
    """Show ``scene`` in a notebook: an interactive page, a still image or a looping video.

    Put it on a cell's last line (or pass it to ``IPython.display.display``). The output
    holds the scene's web page (``lc.export_html``: orbit with the mouse, play/pause and a
    time slider for animations) in an iframe, over a PNG of the same view; renderers that
    run no scripts (GitHub, nbviewer's static view, PDF export) show the PNG. Everything is
    embedded: the saved notebook needs no kernel and no network to show it.

    Parameters
    ----------
    scene : Scene, LoadedScene or path
        A scene, what :func:`luciole.load_scene` returned, or a scene file's path.
    camera : Camera, optional
        None: a loaded scene file's own camera; for a :class:`~luciole.Scene`, a 45-degree
        perspective camera framing everything the scene draws
        (:func:`luciole.scene.framing.frame_scene`; over the whole animation for animated
        scenes).
    size : (width, height), default (640, 360)
        Pixels of the image (CSS pixels of the page's canvas).
    time : float, optional
        Seconds: the time of the still image (default 0 for animated scenes), where the
        interactive page starts playing, and where a video starts.
    interactive : bool, default True
        False: the still image only (a smaller notebook).
    duration : float, optional
        Seconds: show a looping, muted MP4 of the animation from ``time`` (default 0)
        instead of the page, rendered here at ``fps``. Width and height must be even.
    fps : float, default 30
        Frames per second of the video.
    samples : int, default 4
        MSAA samples of the still and the video (a loaded file's ``[render] samples`` wins).
    tone_mapping : {None, "aces", "agx", "neutral"}
        Of the still and the page (as for :class:`luciole.Renderer`); None: a loaded file's
        (``[render] tone_mapping``, a glTF's viewer set-up), else none.

    Returns
    -------
    SceneView
        Displayed by Jupyter; also ``.image``, ``.png``, ``.html``, ``.save(path)``.

    Raises
    ------
    ValidationError
        A bad size, time, duration or fps, or an odd size for a video.
    SceneFileError
        A scene file path that does not load.
    """
    from luciole.io.scene_file import LoadedScene, load_scene

    width, height = _check_size(size)
    colorspace = "linear"
    if isinstance(scene, (str, os.PathLike)):
        scene = load_scene(scene)
    if isinstance(scene, LoadedScene):
        loaded = scene
        scene, colorspace, samples = loaded.scene, loaded.colorspace, loaded.samples or samples
        tone_mapping = tone_mapping or loaded.tone_mapping  # a glTF's viewer set-up
        camera = camera if camera is not None else loaded.camera
    label = f"Scene {scene.name!r}" if getattr(scene, "name", None) else type(scene).__name__
    animated = _animated(scene)
    still_time = _check_time(time, "time") if time is not None else (0.0 if animated else None)
    if camera is None:
        from luciole.scene.framing import animation_samples, frame_scene

        camera = frame_scene(scene, width / height, times=animation_samples(scene))
    from luciole.gl.shared_renderers import render

    image = render(scene, camera, width, height, time=still_time, samples=samples,
                   colorspace=colorspace, tone_mapping=tone_mapping)  # fmt: skip
    if duration is not None:
        seconds = _check_time(duration, "duration")
        if width % 2 or height % 2:
            raise ValidationError(
                f"show: a video (duration=) needs an even width and height (H.264), got "
                f"{width} x {height}; use e.g. size=({width + width % 2}, {height + height % 2})"
            )
        mp4 = media.mp4_bytes(scene, camera, width, height, duration=seconds, fps=fps,
                              start=still_time or 0.0, samples=samples,
                              colorspace=colorspace, tone_mapping=tone_mapping)  # fmt: skip
        return SceneView(image, (width, height), still_time, mp4=mp4, label=label)
    page = None
    if interactive:
        page = _web_page(scene, camera, width, height, samples=samples, colorspace=colorspace,
                         start=None if time is None else still_time,
                         tone_mapping=tone_mapping)  # fmt: skip
    return SceneView(image, (width, height), still_time, page=page, label=label)


def _web_page(scene, camera, width: int, height: int, *, samples: int, colorspace: str,
              start: float | None, tone_mapping: str | None = None) -> str:  # fmt: skip
    """``lc.export_html``'s page, made to sit in an iframe: no margin, starting at ``start``.

    What the page cannot draw is issued as :class:`luciole.web.export.WebExportWarning`
    (shown under the cell) and listed in the page.
    """
    import tempfile

    from luciole.web.export import export_html

    with tempfile.TemporaryDirectory(prefix="luciole-show-") as folder:
        path = Path(folder) / "view.html"
        with warnings.catch_warnings(record=True) as missing:
            warnings.simplefilter("always")
            export_html(scene, camera, path, size=(width, height), samples=samples,
                        colorspace=colorspace, tone_mapping=tone_mapping)  # fmt: skip
        page = path.read_text(encoding="utf-8")
    for warning in missing:  # said again from the caller's line, without the temporary name
        what = str(warning.message).removeprefix(f"{path.name}: ")
        warnings.warn(f"lc.show: the interactive view: {what} (the still image under it has "
                      "everything)", warning.category, stacklevel=3)  # fmt: skip
    inline = "<style>body { margin: 0; padding: 0; background: transparent; }</style>"
    if start is not None:
        # The page reads its start time from ?time=; an iframe's srcdoc has no query, and
        # about:srcdoc may take one through replaceState (same document, nothing loaded).
        inline += f'<script>history.replaceState(null, "", "about:srcdoc?time={start!r}");</script>'
    return page.replace("</head>", inline + "</head>", 1)


def _page_height(page: str, width: int, height: int) -> int:
    """CSS pixels of the page in the iframe: the canvas, the time bar and the list of what
    the page does not draw (its lines estimated at 7.5 px a character, 20 px a line)."""
    extra = CONTROLS_HEIGHT if 'id="luciole-play"' in page else 0
    items = re.findall(r"<li>(.*?)</li>", page)
    if items:
        per_line = max(20, int((width - 18) / 7.5))
        extra += 16 + 20 * sum(-(-len(html.unescape(text)) // per_line) for text in items)
    return height + extra


def _animated(scene) -> bool:
    from luciole.animation import animation_duration

    return bool(animation_duration(scene))


def _check_size(size) -> tuple[int, int]:
    from luciole.render.image_size import check_size

    try:
        width, height = size
    except (TypeError, ValueError):
        raise ValidationError(f"show: size must be (width, height), got {size!r}") from None
    return check_size(width, height)


def _check_time(value, name: str) -> float:
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ValidationError(f"show: {name} must be a number of seconds, got {value!r}") from None
    if not math.isfinite(number) or (name == "duration" and number <= 0):
        expected = "> 0" if name == "duration" else "finite"
        raise ValidationError(f"show: {name} must be {expected} seconds, got {value!r}")
    return number
