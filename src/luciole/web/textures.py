"""Texture images as the page uploads them, in the desktop texture cache's layout
(:func:`luciole.render.layouts.stored_texels`)."""

from __future__ import annotations

from luciole.render.layouts import stored_texels
from luciole.textures import Texture


def texture_record(texture: Texture, blob, output: str = "linear", data: bool = False) -> dict:
    """What the page needs to upload and sample ``texture``; ``blob(array) -> str``; read as
    for a page writing ``output`` (``data``: a normal map)."""
    colorspace = texture.effective_colorspace(output, data)
    pixels = stored_texels(texture, colorspace)
    return {
        "width": int(pixels.shape[1]),
        "height": int(pixels.shape[0]),
        "pixels": blob(pixels),
        "srgb": colorspace == "srgb",
        "filter": texture.filter,
        "repeat": [texture.wrap_s == "repeat", texture.wrap_t == "repeat"],
    }
