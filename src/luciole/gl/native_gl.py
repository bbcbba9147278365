"""GL entry points moderngl does not wrap, taken from the system's libOpenGL or libGL."""

from __future__ import annotations

import ctypes
import ctypes.util
import functools


@functools.cache
def gl_function(name: str, argtypes: tuple):
    """The C function ``name`` (returning void) with ``argtypes``, or None if no GL library
    here has it. It acts on the context current on the calling thread."""
    for library_name in ("OpenGL", "GL"):
        path = ctypes.util.find_library(library_name)
        candidates = [path] if path else []
        candidates += [f"lib{library_name}.so.0", f"lib{library_name}.so.1"]
        for candidate in candidates:
            try:
                function = getattr(ctypes.CDLL(candidate), name)
            except (OSError, AttributeError):
                continue
            function.argtypes = list(argtypes)
            function.restype = None
            return function
    return None
