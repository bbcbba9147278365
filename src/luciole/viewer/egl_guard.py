"""Step a headless EGL context aside while the viewer's window context is in use.

``lc.render`` keeps a headless EGL context current on the calling thread. With Mesa, making a
GLX window context current on that thread then fails with an X error (``BadAccess`` on
``X_GLXMakeCurrent``) that ends the process. The viewer therefore releases the thread's
current EGL context before it opens its window and makes it current again after closing it,
so ``lc.render(...)``, ``lc.view(...)``, ``lc.render(...)`` works in one session.
"""

from __future__ import annotations

from collections.abc import Callable

from luciole.gl.context import current_egl_state, make_egl_current


def release_current_egl() -> Callable[[], None]:
    """Release this thread's current EGL context, if any; return a function restoring it."""
    state = current_egl_state()
    if state is None or not state[0]:
        return lambda: None
    display = state[0]
    make_egl_current((display, None, None, None))

    def restore() -> None:
        make_egl_current(state)

    return restore
