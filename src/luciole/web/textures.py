"""Texture images as the page uploads them: the desktop texture cache's layout (rows
flipped so v = 0 is the bottom, a one-texel border ring for clamp-to-border)."""

from __future__ import annotations

import numpy as np

from luciole.gl.texture_cache import linear_to_srgb
from luciole.textures import Texture


def texel_transform(texture: Texture) -> np.ndarray:
    """Scale and offset from ``st`` to the stored image (the border ring), as on the desktop."""
    if texture.wrap != "clamp_to_border":
        return np.array([1.0, 1.0, 0.0, 0.0])
    width, height = texture.size
    return np.array([width / (width + 2), height / (height + 2), 1 / (width + 2), 1 / (height + 2)])


def stored_pixels(texture: Texture) -> np.ndarray:
    """(h, w, 4) uint8 texels in upload order (bottom row first), with the border ring."""
    pixels = texture.image[::-1]
    if texture.wrap == "clamp_to_border":
        height, width = pixels.shape[:2]
        ring = texture.border_color
        if texture.colorspace == "srgb":  # border_color is linear: stored encoded
            ring = np.append(linear_to_srgb(ring[:3]), ring[3])
        framed = np.empty((height + 2, width + 2, 4), np.uint8)
        framed[:] = np.round(ring * 255.0).astype(np.uint8)
        framed[1:-1, 1:-1] = pixels
        pixels = framed
    return np.ascontiguousarray(pixels, np.uint8)


def texture_record(texture: Texture, blob) -> dict:
    """What the page needs to upload and sample ``texture``; ``blob(array) -> str``."""
    pixels = stored_pixels(texture)
    return {
        "width": int(pixels.shape[1]),
        "height": int(pixels.shape[0]),
        "pixels": blob(pixels),
        "srgb": texture.colorspace == "srgb",
        "filter": texture.filter,
        "repeat": texture.wrap == "repeat",
    }
