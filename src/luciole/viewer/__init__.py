"""The interactive viewer: a window drawn by the same Renderer as headless images.

>>> import luciole as lc
>>> lc.view(scene, camera)  # doctest: +SKIP

The camera controllers (:mod:`.controllers`), the key/time state machine (:mod:`.state`) and
the file watcher (:mod:`.watch`) are pure Python and importable without a display; the window
itself (:mod:`.app`, moderngl-window with GLFW) is imported only by :func:`view`. Keys and
controls are listed in ``docs/viewer.md`` and by F1 in the window.
"""

from __future__ import annotations

from luciole.viewer.controllers import (
    CONTROLLER_NAMES,
    FirstPersonController,
    FlyController,
    Movement,
    OrbitController,
)
from luciole.viewer.state import KEY_BINDINGS, Command, ViewerState, handle_key


def view(
    scene,
    camera=None,
    *,
    size: tuple[int, int] = (1280, 720),
    scene_path=None,
    samples: int = 0,
    colorspace: str = "linear",
    time: float = 0.0,
    paused: bool = False,
    panel: bool = True,
) -> None:
    """Open a window showing ``scene`` and return when it is closed.

    Parameters
    ----------
    scene : Scene
    camera : Camera, optional
        The starting view; default ``scene.camera``, else the scene's first camera, else a
        perspective camera at (0, 0, 5) looking at the origin. The viewer moves its own copy:
        ``camera`` itself is never modified.
    size : (width, height)
        Window size in pixels (default 1280 x 720); the window can be resized.
    scene_path : path, optional
        The scene file ``scene`` came from. When given, the file and the shaders are watched
        and reloaded on change (the current view is kept if you moved the camera).
    samples : int
        MSAA samples of the renderer (0 = off, default).
    colorspace : {"linear", "srgb"}
        Of the picture, as for :class:`luciole.Renderer` (default linear).
    time : float
        Starting animation time in seconds (default 0).
    paused : bool
        Start paused (default False: the animation plays).
    panel : bool
        Show the Dear ImGui panel (default True; Tab toggles it).

    Raises
    ------
    ContextError
        If no display is available (the message says how to render headless instead) or no
        OpenGL 3.3 window can be opened.
    """
    from luciole.viewer.app import ViewerApp

    state = ViewerState(time=float(time), playing=not paused)
    app = ViewerApp(scene, camera, size=size, scene_path=scene_path, samples=samples,
                    colorspace=colorspace, state=state, panel=panel)  # fmt: skip
    app.run()


__all__ = [
    "CONTROLLER_NAMES",
    "KEY_BINDINGS",
    "Command",
    "FirstPersonController",
    "FlyController",
    "Movement",
    "OrbitController",
    "ViewerState",
    "handle_key",
    "view",
]
