"""Exposure and tone mapping in NumPy, named like ``tone_mapping.glsl`` (float64).

Colours are linear sRGB (..., 3); every operator returns linear values in [0, 1] (the sRGB
encode, when the renderer's colorspace asks for it, comes afterwards).
"""

from __future__ import annotations

import numpy as np

TONE_MAPPINGS = ("aces", "agx", "neutral")


def exposure_scale(stops) -> float:
    """``2^stops``: +1 doubles the light, -1 halves it."""
    return float(2.0 ** float(stops))


# ACES fitted (Stephen Hill's fit of the RRT + sRGB ODT, as three.js's ACESFilmicToneMapping,
# with its 1 / 0.6 brightening): rows act on column vectors (M @ c).
ACES_INPUT = np.array([[0.59719, 0.35458, 0.04823],
                       [0.07600, 0.90834, 0.01566],
                       [0.02840, 0.13383, 0.83777]])  # fmt: skip
ACES_OUTPUT = np.array([[1.60475, -0.53108, -0.07367],
                        [-0.10208, 1.10813, -0.00605],
                        [-0.00327, -0.07276, 1.07602]])  # fmt: skip


def _apply(matrix, color):
    return np.einsum("ij,...j->...i", matrix, color)


def rrt_and_odt_fit(v):
    """The fitted curve ``(v (v + 0.0245786) - 0.000090537) / (v (0.983729 v + 0.432951)
    + 0.238081)``."""
    a = v * (v + 0.0245786) - 0.000090537
    b = v * (0.983729 * v + 0.4329510) + 0.238081
    return a / b


def aces_tone_mapping(color):
    """ACES fitted: ``clamp(OUT (fit(IN (c / 0.6))), 0, 1)``."""
    c = _apply(ACES_INPUT, np.asarray(color, np.float64) / 0.6)
    return np.clip(_apply(ACES_OUTPUT, rrt_and_odt_fit(c)), 0.0, 1.0)


# AgX (Troy Sobotka's, as Blender 4 and Filament: Rec. 2020 primaries, log2 encoding between
# -12.47393 and 4.026069 EV, Iolite's polynomial sigmoid, no look).
REC2020_TO_SRGB = np.array([[1.6605, -0.5876, -0.0728],
                            [-0.1246, 1.1329, -0.0083],
                            [-0.0182, -0.1006, 1.1187]])  # fmt: skip
SRGB_TO_REC2020 = np.linalg.inv(REC2020_TO_SRGB)
AGX_INSET = np.array([[0.856627153315983, 0.0951212405381588, 0.0482516061458583],
                      [0.137318972929847, 0.761241990602591, 0.101439036467562],
                      [0.11189821299995, 0.0767994186031903, 0.811302368396859]])  # fmt: skip
AGX_OUTSET = np.linalg.inv(
    np.array([[0.899796955911611, 0.0871996192028351, 0.013003424885555],
              [0.11142098895748, 0.875575586156966, 0.0130034248855548],
              [0.11142098895748, 0.0871996192028349, 0.801379391839686]])
)  # fmt: skip
AGX_MIN_EV = -12.47393
AGX_MAX_EV = 4.026069


def agx_contrast(x):
    """The sigmoid, a polynomial fit (mean squared error 3.7e-6)."""
    x2 = x * x
    x4 = x2 * x2
    return (15.5 * x4 * x2 - 40.14 * x4 * x + 31.96 * x4 - 6.868 * x2 * x + 0.4298 * x2
            + 0.1191 * x - 0.00232)  # fmt: skip


def agx_tone_mapping(color):
    """AgX: to Rec. 2020, inset, log2 encode to [0, 1], sigmoid, outset, power 2.2, back to
    sRGB primaries, clamped to [0, 1]."""
    v = np.maximum(_apply(SRGB_TO_REC2020, np.asarray(color, np.float64)), 0.0)
    v = _apply(AGX_INSET, v)
    v = np.log2(np.maximum(v, 1e-10))
    v = np.clip((v - AGX_MIN_EV) / (AGX_MAX_EV - AGX_MIN_EV), 0.0, 1.0)
    v = _apply(AGX_OUTSET, agx_contrast(v))
    v = np.maximum(v, 0.0) ** 2.2
    return np.clip(_apply(REC2020_TO_SRGB, v), 0.0, 1.0)


def neutral_tone_mapping(color):
    """Khronos PBR Neutral (2024): colours whose peak stays below 0.76 pass unchanged (but for
    the small offset that keeps dark colours' hue), brighter ones are compressed toward 1 and
    desaturated by 0.15 of the compression."""
    c = np.asarray(color, np.float64)
    start, desaturation = 0.8 - 0.04, 0.15
    x = c.min(axis=-1, keepdims=True)
    offset = np.where(x < 0.08, x - 6.25 * x * x, 0.04)
    c = c - offset
    peak = c.max(axis=-1, keepdims=True)
    d = 1.0 - start
    new_peak = 1.0 - d * d / (peak + d - start)
    with np.errstate(divide="ignore", invalid="ignore"):
        compressed = c * (new_peak / peak)
    g = 1.0 - 1.0 / (desaturation * (peak - new_peak) + 1.0)
    compressed = compressed * (1.0 - g) + new_peak * g
    return np.where(peak < start, c, compressed)


def tone_map(color, tone_mapping: str | None, exposure: float = 0.0):
    """``operator(max(c, 0) 2^exposure)``, or ``clamp(c 2^exposure, 0, 1)`` for ``None``."""
    c = np.maximum(np.asarray(color, np.float64), 0.0) * exposure_scale(exposure)
    if tone_mapping is None:
        return np.clip(c, 0.0, 1.0)
    operators = {"aces": aces_tone_mapping, "agx": agx_tone_mapping,
                 "neutral": neutral_tone_mapping}  # fmt: skip
    return np.clip(operators[tone_mapping](c), 0.0, 1.0)
