"""A square of depth copied from one framebuffer to another, texel for texel.

moderngl's ``copy_framebuffer`` blits colour only, so the depth blit goes through ctypes
(``glBlitFramebuffer`` with ``GL_DEPTH_BUFFER_BIT``, OpenGL 3.0), from the same libraries as
:mod:`luciole.gl.environment_maps`. A nearest blit between rects of one size copies the stored
values unchanged, so a copied depth is the drawn one bit for bit.
"""

from __future__ import annotations

import ctypes

import moderngl

from luciole.gl.native_gl import gl_function

_GL_READ_FRAMEBUFFER = 0x8CA8
_GL_DRAW_FRAMEBUFFER = 0x8CA9
_GL_DEPTH_BUFFER_BIT = 0x00000100
_GL_NEAREST = 0x2600


def _gl_functions():
    blit = gl_function("glBlitFramebuffer", (ctypes.c_int,) * 8 + (ctypes.c_uint, ctypes.c_uint))
    bind = gl_function("glBindFramebuffer", (ctypes.c_uint, ctypes.c_uint))
    return (blit, bind) if blit is not None and bind is not None else None


def depth_copy_available() -> bool:
    """Whether :func:`copy_depth_square` can run here (the GL library was found)."""
    return _gl_functions() is not None


def copy_depth_square(source: moderngl.Framebuffer, target: moderngl.Framebuffer,
                      rect: tuple[int, int, int]) -> None:  # fmt: skip
    """Copy the depth of the square ``rect`` = (x, y, side) of ``source`` into the same
    square of ``target`` (framebuffers of one size with depth attachments); ``target`` is
    bound afterwards."""
    blit, bind = _gl_functions()
    x, y, side = rect
    bind(_GL_READ_FRAMEBUFFER, source.glo)
    bind(_GL_DRAW_FRAMEBUFFER, target.glo)
    blit(x, y, x + side, y + side, x, y, x + side, y + side, _GL_DEPTH_BUFFER_BIT, _GL_NEAREST)
    target.use()  # both bindings back to what moderngl believes is bound
