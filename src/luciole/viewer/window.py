"""Opening the viewer's window: display checks, GLFW through moderngl-window, key names.

GLFW is the backend: its wheel bundles libglfw for X11 and Wayland, it gives an OpenGL 3.3
core context under Xvfb with Mesa, and it reports keys by their position on a US keyboard
(so WASD is where it should be on any layout).
"""

from __future__ import annotations

import os
import sys

from luciole.errors import ContextError

HEADLESS_HINT = (
    "To render without a window use `luciole render SCENE.toml -o image.png` (or "
    "`luciole video SCENE.toml -o film.mp4`); to run the viewer on a machine with no screen, "
    "start it under a virtual X server: `xvfb-run -a luciole view SCENE.toml`."
)


def check_display() -> None:
    """Raise :class:`ContextError` with a headless hint when no display can exist."""
    if sys.platform.startswith(("linux", "freebsd")) and not (
        os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")
    ):
        raise ContextError(
            "luciole view needs a display, and none is available (neither DISPLAY nor "
            "WAYLAND_DISPLAY is set). " + HEADLESS_HINT
        )


def create_window(size, title: str, vsync: bool):
    check_display()
    try:
        import glfw
        import moderngl_window as mglw
    except ImportError as exc:
        raise ContextError(
            f"luciole view needs the optional viewer packages ({exc.name} is missing): "
            "pip install 'luciole[viewer]'. " + HEADLESS_HINT
        ) from None
    reasons: list[str] = []
    glfw.set_error_callback(lambda code, text: reasons.append(text.decode(errors="replace")))
    window_cls = mglw.get_local_window_cls("glfw")
    try:
        window = window_cls(title=title, size=tuple(size), resizable=True, vsync=vsync,
                            gl_version=(3, 3), samples=0, cursor=True)  # fmt: skip
    except Exception as exc:  # GLFW and the driver report failures as bare exceptions
        reason = "; ".join(reasons) or str(exc)
        raise ContextError(
            f"luciole view could not open an OpenGL 3.3 window ({reason}). " + HEADLESS_HINT
        ) from None
    window.exit_key = None  # Escape is the viewer's own quit key
    return window


def key_names(window) -> dict[int, str]:
    """Backend key codes to the state machine's key names."""
    names = {}
    keys = window.keys
    for attr in dir(keys):
        if attr.isupper() and not attr.startswith("ACTION"):
            value = getattr(keys, attr)
            name = attr.lower()
            if name.startswith("number_"):
                name = name[len("number_") :]
            elif name.startswith("numpad_"):
                name = "kp_" + name[len("numpad_") :]
            names[value] = name
    try:
        import glfw

        names[glfw.KEY_KP_ADD], names[glfw.KEY_KP_SUBTRACT] = "kp_add", "kp_subtract"
    except ImportError:
        pass
    return names
