"""The size of an image to render, validated (no GL: the page and the renderer share it)."""

from __future__ import annotations

from luciole.errors import ValidationError


def check_size(width, height) -> tuple[int, int]:
    """Validate a render size in pixels: positive whole numbers.

    How large a size may be is the driver's to say (``GL_MAX_TEXTURE_SIZE``,
    ``GL_MAX_RENDERBUFFER_SIZE``, ``GL_MAX_VIEWPORT_DIMS``, and memory on a software
    renderer): :func:`luciole.gl.context.check_target`, asked wherever a target is made.
    """
    try:
        w, h = int(width), int(height)
    except (TypeError, ValueError):
        raise ValidationError(
            f"render size: expected integers, got {width!r} x {height!r}"
        ) from None
    if w != width or h != height or w <= 0 or h <= 0:
        raise ValidationError(
            f"render size: expected positive whole pixels, got {width} x {height}"
        )
    return w, h
