"""Reading texture images (PNG, JPEG, BMP, GIF, TGA, WebP... through Pillow) as RGBA8 arrays.

Every image becomes an (H, W, 4) uint8 array, row 0 at the top of the picture, alpha 255 where
the file has none. Pillow modes are handled as follows:

* ``RGBA``, ``RGB``, ``L``, ``LA``, ``1``, ``P``/``PA`` (palette, with its transparency),
  ``CMYK``, ``YCbCr``, ``RGBX``, ``La``/``RGBa`` (premultiplied): converted to RGBA by Pillow.
* ``I;16`` and its byte-order variants (16-bit grey): scaled to 8 bits (``value >> 8``).
* ``I`` (32-bit integer), ``F`` (32-bit float), ``LAB``, ``HSV`` and anything else: rejected
  with a :class:`~luciole.errors.ResourceError` naming the file and the mode, since their
  range or colour model has no single meaning as an 8-bit colour texture.

Animated images (GIF, APNG, WebP) give their first frame. Colour profiles are not applied:
pixel values are taken as they are stored; by default (``colorspace="auto"``) an image shows
as it was painted in the output the renderer writes (:func:`luciole.textures.effective_colorspace`).
"""

from __future__ import annotations

import re
import warnings
from pathlib import Path

import numpy as np

from luciole.errors import ResourceError

#: The largest texture image read, per side (GL drivers commonly allow 16384; the GPU's own
#: limit is checked again on upload) and in pixels (Pillow's decompression-bomb threshold,
#: 89.5 M pixels, about 358 MB as RGBA8): checked from the file's header, before decoding.
MAX_IMAGE_SIDE = 16384
MAX_IMAGE_PIXELS = 89_478_485

_CONVERTIBLE = frozenset(
    {"RGBA", "RGB", "RGBX", "RGBa", "L", "LA", "La", "1", "P", "PA", "CMYK", "YCbCr"}
)


def load_image(path) -> np.ndarray:
    """Read an image file as an (H, W, 4) uint8 RGBA array, row 0 at the top.

    Parameters
    ----------
    path : str or os.PathLike
        The image file.

    Returns
    -------
    numpy.ndarray
        (H, W, 4) uint8, C-contiguous.

    Raises
    ------
    ResourceError
        If the file is missing, is not an image Pillow can read, has an unsupported mode, or
        is larger than :data:`MAX_IMAGE_SIDE` / :data:`MAX_IMAGE_PIXELS` (a decompression
        bomb or an oversized photo, refused before it is decoded); the message names the path.
    """
    from PIL import Image, UnidentifiedImageError

    path = Path(path)
    if not path.is_file():
        where = "is a folder, not an image file" if path.is_dir() else "does not exist"
        raise ResourceError(f"texture image {str(path)!r} {where}")
    try:
        with warnings.catch_warnings():
            # the size is checked below, from the header; Pillow's own guard would only warn
            warnings.simplefilter("ignore", Image.DecompressionBombWarning)
            image = Image.open(path)
        with image:
            _check_size(path, *image.size)
            image.seek(0)
            image.load()
            return image_to_rgba(image, str(path))
    except Image.DecompressionBombError as error:  # refused by Pillow inside open()
        found = re.search(r"\((\d+) pixels\)", str(error))
        pixels = f"{int(found[1]) / 1e6:.0f} M pixels" if found else "too many pixels"
        raise ResourceError(_too_large(path, pixels)) from None
    except UnidentifiedImageError:
        raise ResourceError(
            f"texture image {str(path)!r}: not an image format Pillow can read "
            "(use PNG, JPEG, BMP, GIF, TGA or WebP)"
        ) from None
    except (OSError, SyntaxError, ValueError) as error:  # truncated or corrupt files
        raise ResourceError(f"texture image {str(path)!r} could not be read: {error}") from None


def _check_size(path: Path, width: int, height: int) -> None:
    if max(width, height) > MAX_IMAGE_SIDE or width * height > MAX_IMAGE_PIXELS:
        raise ResourceError(_too_large(path, f"{width} x {height} pixels"))


def _too_large(path: Path, size: str) -> str:
    return (
        f"texture image {str(path)!r} is {size}: larger than luciole reads "
        f"({MAX_IMAGE_SIDE} pixels on a side, {MAX_IMAGE_PIXELS / 1e6:.1f} M pixels in all; "
        "a guard against decompression bombs and images no GPU could hold); downscale it"
    )


def image_to_rgba(image, label: str = "image") -> np.ndarray:
    """A Pillow image as an (H, W, 4) uint8 RGBA array (see the module notes on modes).

    Raises
    ------
    ResourceError
        For modes that are rejected (``I``, ``F``, ``LAB``, ``HSV``...), naming ``label``.
    """
    mode = image.mode
    if mode.startswith("I;16"):
        grey = (np.asarray(image, dtype=np.uint16) >> 8).astype(np.uint8)
        alpha = np.full_like(grey, 255)
        return np.ascontiguousarray(np.stack([grey, grey, grey, alpha], axis=-1))
    if mode not in _CONVERTIBLE:
        raise ResourceError(
            f"texture {label!r}: unsupported image mode {mode!r} (32-bit integer, float and "
            "LAB/HSV images have no 8-bit colour meaning); save it as an 8-bit RGB or RGBA PNG"
        )
    if mode != "RGBA":
        image = image.convert("RGBA")
    return np.ascontiguousarray(np.asarray(image, dtype=np.uint8))
