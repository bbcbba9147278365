"""Step a headless EGL context aside while the viewer's window context is in use.

``lc.render`` keeps a headless EGL context current on the calling thread. With Mesa, making a
GLX window context current on that thread then fails with an X error (``BadAccess`` on
``X_GLXMakeCurrent``) that ends the process. The viewer therefore releases the thread's
current EGL context before it opens its window and makes it current again after closing it,
so ``lc.render(...)``, ``lc.view(...)``, ``lc.render(...)`` works in one session.
"""

from __future__ import annotations

import ctypes
import ctypes.util
from collections.abc import Callable

_EGL_DRAW = 0x3059
_EGL_READ = 0x305A


def _load_egl():
    name = ctypes.util.find_library("EGL")
    if name is None:
        return None
    try:
        egl = ctypes.CDLL(name)
    except OSError:
        return None
    for fn in ("eglGetCurrentDisplay", "eglGetCurrentContext", "eglGetCurrentSurface"):
        getattr(egl, fn).restype = ctypes.c_void_p
    egl.eglGetCurrentSurface.argtypes = [ctypes.c_int32]
    egl.eglMakeCurrent.argtypes = [ctypes.c_void_p] * 4
    egl.eglMakeCurrent.restype = ctypes.c_uint32
    return egl


def release_current_egl() -> Callable[[], None]:
    """Release this thread's current EGL context, if any; return a function restoring it."""
    egl = _load_egl()
    if egl is None:
        return lambda: None
    display, context = egl.eglGetCurrentDisplay(), egl.eglGetCurrentContext()
    if not display or not context:
        return lambda: None
    draw, read = egl.eglGetCurrentSurface(_EGL_DRAW), egl.eglGetCurrentSurface(_EGL_READ)
    egl.eglMakeCurrent(display, None, None, None)

    def restore() -> None:
        egl.eglMakeCurrent(display, draw, read, context)

    return restore
