"""Overlay text as RGBA images (Pillow), for the help, the status line and error messages.

The overlay is drawn without Dear ImGui so that help and errors show in every setup, with
or without the panel. Text is rendered once per change into an image the window blits.
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw, ImageFont

_MONOSPACE_CANDIDATES = (
    "/usr/share/fonts/truetype/dejavu/DejaVuSansMono.ttf",
    "/usr/share/fonts/TTF/DejaVuSansMono.ttf",
    "/Library/Fonts/Menlo.ttc",
    "C:/Windows/Fonts/consola.ttf",
)


@lru_cache(maxsize=8)
def overlay_font(size: int = 14) -> ImageFont.ImageFont:
    """A monospace font if one is installed (help columns line up), else Pillow's default."""
    candidates = list(_MONOSPACE_CANDIDATES)
    try:  # imgui-bundle ships an OFL monospace font
        import imgui_bundle

        candidates.insert(
            0, str(Path(imgui_bundle.__file__).parent / "assets/fonts/Inconsolata-Medium.ttf")
        )
    except ImportError:
        pass
    for path in candidates:
        if Path(path).is_file():
            try:
                return ImageFont.truetype(path, size)
            except OSError:
                continue
    return ImageFont.load_default(size=size)


def text_image(
    lines: list[str],
    *,
    colour=(255, 255, 255, 255),
    background=(0, 0, 0, 170),
    size: int = 14,
    padding: int = 8,
    max_width: int | None = None,
) -> np.ndarray:
    """``lines`` drawn on a translucent box: an (H, W, 4) uint8 RGBA image, row 0 at the top.

    ``colour`` and ``background`` are RGBA 0-255. Lines longer than ``max_width`` pixels are
    wrapped at spaces (or cut) so error messages stay inside the window.
    """
    font = overlay_font(size)
    wrapped: list[str] = []
    for line in lines:
        wrapped.extend(_wrap(line, font, max_width - 2 * padding) if max_width else [line])
    ascent, descent = font.getmetrics()
    line_height = ascent + descent + 2
    width = max((int(np.ceil(font.getlength(s))) for s in wrapped), default=0) + 2 * padding
    height = line_height * len(wrapped) + 2 * padding
    image = Image.new("RGBA", (max(width, 1), max(height, 1)), tuple(background))
    draw = ImageDraw.Draw(image)
    for i, line in enumerate(wrapped):
        draw.text((padding, padding + i * line_height), line, font=font, fill=tuple(colour))
    return np.asarray(image, dtype=np.uint8)


def _wrap(line: str, font, width: int) -> list[str]:
    if width <= 0 or font.getlength(line) <= width:
        return [line]
    out, current = [], ""
    for word in line.split(" "):
        candidate = f"{current} {word}" if current else word
        if font.getlength(candidate) <= width:
            current = candidate
            continue
        if current:
            out.append(current)
        while font.getlength(word) > width and len(word) > 1:  # a word wider than the box
            cut = max(1, int(len(word) * width / font.getlength(word)))
            out.append(word[:cut])
            word = word[cut:]
        current = word
    out.append(current)
    return out


def fitted_text_image(lines: list[str], max_width: int, max_height: int, **style) -> np.ndarray:
    """Like :func:`text_image`, shrinking the font (14 to 9 px) and splitting the lines into
    two columns as needed to fit ``max_width`` x ``max_height`` pixels (the best try is
    returned if nothing fits)."""
    best = None
    for size in (14, 12, 11, 10, 9):
        for columns in (1, 2):
            per = -(-len(lines) // columns)
            parts = [text_image(lines[i * per : (i + 1) * per], size=size, **style)
                     for i in range(columns)]  # fmt: skip
            height = max(p.shape[0] for p in parts)
            parts = [
                np.pad(p, ((0, height - p.shape[0]), (0, 0), (0, 0)), mode="edge") for p in parts
            ]
            image = np.concatenate(parts, axis=1)
            best = image
            if image.shape[0] <= max_height and image.shape[1] <= max_width:
                return image
    return best
