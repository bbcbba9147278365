"""Shade the GPU's debug targets on the CPU with the NumPy reference."""

from __future__ import annotations

import numpy as np

from luciole.reference.color import linear_to_srgb
from luciole.reference.phong import shade_surface, to_unorm8


def shade_debug_targets(targets, colorspace: str = "linear") -> np.ndarray:
    """The expected lit image (H, W, 3) uint8 of some
    :class:`~luciole.gl.debug_targets.DebugTargets`.

    Each pixel covered by draw item ``i`` is shaded with that item's Phong material and all
    the frame's lights; background pixels get the scene background. ``colorspace="srgb"``
    encodes the linear colour like a renderer with that colorspace.
    """
    frame = targets.frame
    height, width = targets.item.shape
    image = np.empty((height, width, 3), np.float64)
    image[:] = np.clip(frame.background, 0.0, 1.0)
    for index, item in enumerate(frame.draw_items):
        mask = targets.item == index
        if not mask.any():
            continue
        image[mask] = shade_surface(
            frame.light_objects,
            item.mesh.material,
            targets.position[mask].astype(np.float64),
            targets.normal[mask].astype(np.float64),
            frame.camera_position,
        )
    return to_unorm8(linear_to_srgb(image) if colorspace == "srgb" else image)
