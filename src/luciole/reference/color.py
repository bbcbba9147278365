"""Colour transfer functions, named like their GLSL counterparts (``srgb.glsl``)."""

from __future__ import annotations

import numpy as np


def linear_to_srgb(linear) -> np.ndarray:
    """IEC 61966-2-1: ``12.92 c`` below 0.0031308, else ``1.055 c^(1/2.4) - 0.055``."""
    c = np.clip(np.asarray(linear, np.float64), 0.0, 1.0)
    return np.where(c < 0.0031308, 12.92 * c, 1.055 * np.power(c, 1.0 / 2.4) - 0.055)


def srgb_to_linear(value) -> np.ndarray:
    """sRGB decoding (IEC 61966-2-1).

    ``c / 12.92`` for ``c <= 0.04045``, else ``((c + 0.055) / 1.055) ** 2.4``.
    """
    c = np.asarray(value, np.float64)
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)
