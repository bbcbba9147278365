"""The size of an image to render, validated (no GL: the page and the renderer share it)."""

from __future__ import annotations

from luciole.errors import ValidationError


def check_size(width, height) -> tuple[int, int]:
    """Validate a render size in pixels."""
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
    if w > 16384 or h > 16384:
        raise ValidationError(f"render size: at most 16384 x 16384, got {w} x {h}")
    return w, h
