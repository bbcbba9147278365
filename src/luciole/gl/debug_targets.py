"""Debug targets: the data pass's world position, normal, uv and draw item of every pixel as
arrays, for the parity tests that shade them on the CPU
(:func:`luciole.reference.debug_shading.shade_debug_targets`) and must reproduce the GPU's lit
pixels: this is how the shaders are checked against the NumPy reference."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from luciole.gl.passes.surface_data import ATTACHMENTS
from luciole.render.frame_state import FrameState


@dataclass
class DebugTargets:
    """``position`` and ``normal`` are (H, W, 3) float32 world space, ``uv`` (H, W, 2) the
    interpolated texture coordinates; ``item`` is (H, W) int (index into
    ``frame.draw_items``, -1 for background). Row 0 is the top."""

    position: np.ndarray
    normal: np.ndarray
    uv: np.ndarray
    item: np.ndarray
    frame: FrameState


def render_debug_targets(renderer, scene, camera=None, *, time=None) -> DebugTargets:
    """Draw the debug targets of ``scene`` with ``renderer`` (no multisampling)."""
    if time is not None:
        from luciole.animation import evaluate_frame

        evaluate_frame(scene, camera, time)
    frame = renderer.frame_state(scene, camera)
    target = renderer.surface_data.target()
    target.draw(renderer, frame)
    pos, nor, tex = (target.read(name) for name in ATTACHMENTS)
    item = np.rint(pos[..., 3]).astype(np.int64)
    return DebugTargets(pos[..., :3].copy(), nor[..., :3].copy(), tex[..., :2].copy(), item, frame)
