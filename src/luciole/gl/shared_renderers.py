"""``lc.render``: one call, one image, with a renderer per setting kept between calls."""

from __future__ import annotations

import threading

import numpy as np

from luciole.errors import ContextError
from luciole.gl import environment_export  # noqa: F401 - the page's image-based light provider
from luciole.gl.context import check_target, target_failure
from luciole.gl.renderer import Renderer
from luciole.render.image_size import check_size
from luciole.scene.camera import Camera
from luciole.scene.scene import Scene

_shared: dict[tuple[int, str, int | None, str | None], Renderer] = {}
_shared_lock = threading.Lock()  # guards _shared; each renderer has its own lock


def render(
    scene: Scene,
    camera: Camera | None = None,
    width: int = 640,
    height: int = 480,
    *,
    time: float | None = None,
    samples: int = 0,
    colorspace: str = "linear",
    outputs=None,
    device: int | None = None,
    tone_mapping: str | None = None,
) -> np.ndarray | dict:
    """Render ``scene`` once, headless, to an (H, W, 3) uint8 array (row 0 at the top).

    ``samples`` and ``colorspace`` are as for :class:`Renderer`; ``outputs`` (e.g.
    ``("color", "depth", "normal", "id")``) returns a dict of arrays, as
    :meth:`Renderer.render` does; ``device`` picks the EGL device and ``tone_mapping`` the
    operator (see :class:`Renderer`). A renderer per combination of samples, colorspace,
    device and tone mapping is kept and reused between calls, so repeated calls do not
    recreate the context or recompile shaders. Safe from any
    thread: calls from several threads share that renderer one at a time (resize and render
    together), each getting its own image.
    """
    width, height = check_size(width, height)
    renderer = shared_renderer(samples, colorspace, device, tone_mapping, (width, height))
    with renderer._lock:  # resize and draw as one step: no other thread's size in between
        if (width, height) != renderer.size:
            check_target(renderer.ctx, width, height, renderer.samples)
            try:
                renderer.resize(width, height)
            except ContextError as exc:
                raise target_failure(renderer.ctx, exc, width, height, renderer.samples) from None
        return renderer.render(scene, camera, time=time, outputs=outputs)


def shared_renderer(samples: int = 0, colorspace: str = "linear", device: int | None = None,
                    tone_mapping: str | None = None, size=(64, 64)) -> Renderer:  # fmt: skip
    """The renderer :func:`render` keeps for these settings (made at ``size`` if there is
    none yet); take its ``_lock`` around any use."""
    with _shared_lock:
        key = (samples, colorspace, device, tone_mapping)
        renderer = _shared.get(key)
        if renderer is None or renderer.released:
            renderer = Renderer(*size, samples=samples, colorspace=colorspace, device=device,
                                tone_mapping=tone_mapping)  # fmt: skip
            _shared[key] = renderer
    return renderer
