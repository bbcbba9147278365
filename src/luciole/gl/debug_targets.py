"""Debug targets: the world position, normal, uv and draw item of every pixel, as float32.

Rendered with the same vertex program, batches, culling and rasterization as the lit
image, so shading them on the CPU (:func:`luciole.reference.debug_shading.shade_debug_targets`)
must reproduce the GPU's lit pixels: this is how the tests check the shaders against the NumPy
reference.
"""

from __future__ import annotations

from dataclasses import dataclass

import moderngl
import numpy as np

from luciole.gl.frame_state import FrameState
from luciole.gl.uniforms import matrix_bytes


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
    ctx = renderer.ctx
    if time is not None:
        from luciole.animation import evaluate_frame

        evaluate_frame(scene, camera, time)
    width, height = renderer.size
    frame = renderer.frame_state(scene, camera)
    program = renderer.programs.get("surface.vert", "debug_surface.frag")
    position = ctx.texture((width, height), 4, dtype="f4")
    normal = ctx.texture((width, height), 4, dtype="f4")
    uv = ctx.texture((width, height), 4, dtype="f4")
    depth = ctx.depth_texture((width, height))
    fbo = ctx.framebuffer(color_attachments=[position, normal, uv], depth_attachment=depth)
    try:
        fbo.use()
        ctx.viewport = (0, 0, width, height)
        ctx.enable_only(moderngl.DEPTH_TEST)
        ctx.depth_func = "<"
        fbo.clear(0.0, 0.0, 0.0, -1.0, depth=1.0)
        program["u_view_projection"].write(matrix_bytes(frame.view_projection))
        renderer.surfaces.draw(frame.batches, lambda batch: program)
        pos = _read(fbo, 0, width, height)
        nor = _read(fbo, 1, width, height)
        tex = _read(fbo, 2, width, height)
    finally:
        fbo.release()
        position.release()
        normal.release()
        uv.release()
        depth.release()
    item = np.rint(pos[..., 3]).astype(np.int64)
    return DebugTargets(pos[..., :3].copy(), nor[..., :3].copy(), tex[..., :2].copy(), item, frame)


def _read(fbo: moderngl.Framebuffer, attachment: int, width: int, height: int) -> np.ndarray:
    data = fbo.read(components=4, attachment=attachment, dtype="f4")
    return np.frombuffer(data, np.float32).reshape(height, width, 4)[::-1]
