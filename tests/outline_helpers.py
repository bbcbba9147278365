"""Mask helpers for the outline tests: 4-connected dilation, erosion and flood fill (NumPy)."""

from __future__ import annotations

import numpy as np


def dilate(mask: np.ndarray, steps: int = 1) -> np.ndarray:
    """Grow ``mask`` by ``steps`` pixels (4-neighbourhood, so by Manhattan distance)."""
    out = mask.copy()
    for _ in range(steps):
        grown = out.copy()
        grown[1:] |= out[:-1]
        grown[:-1] |= out[1:]
        grown[:, 1:] |= out[:, :-1]
        grown[:, :-1] |= out[:, 1:]
        out = grown
    return out


def erode(mask: np.ndarray, steps: int = 1) -> np.ndarray:
    """Shrink ``mask`` by ``steps`` pixels (the image border counts as outside)."""
    return ~dilate(~mask, steps) & _inner(mask.shape, steps)


def _inner(shape, steps: int) -> np.ndarray:
    inner = np.zeros(shape, bool)
    inner[steps : shape[0] - steps, steps : shape[1] - steps] = True
    return inner


def flood_from_border(passable: np.ndarray) -> np.ndarray:
    """Pixels reachable from the image border through ``passable`` pixels (4-connected)."""
    reached = np.zeros_like(passable)
    reached[0], reached[-1], reached[:, 0], reached[:, -1] = (
        passable[0],
        passable[-1],
        passable[:, 0],
        passable[:, -1],
    )
    while True:
        grown = dilate(reached) & passable
        if np.array_equal(grown, reached):
            return reached
        reached = grown
