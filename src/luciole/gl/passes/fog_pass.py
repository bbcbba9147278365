"""The fog / underwater post pass: ``programs/fog.frag`` over the image and its depth."""

from __future__ import annotations

import moderngl
import numpy as np

from luciole.effects import Fog, UnderwaterFog
from luciole.gl.passes.fullscreen import FullscreenTriangle
from luciole.reference.fog import FOG_MODE_CODES
from luciole.render.frame_state import FrameState

FOG_UNDERWATER = 4
COLOR_UNIT, DEPTH_UNIT = 0, 1


class FogPass:
    """Distance fog (:class:`~luciole.effects.Fog`) or the underwater look.

    The depth is linearized with the camera's clip planes; a projection whose ``[3, 3]``
    element is 0 is perspective, else orthographic.
    """

    def __init__(self, fullscreen: FullscreenTriangle):
        self.fullscreen = fullscreen
        self.hdr = False  # set by the renderer: an unclamped frame keeps values above 1

    def apply(self, frame: FrameState, fog: Fog | UnderwaterFog, color: moderngl.Texture,
              depth: moderngl.Texture, destination: moderngl.Framebuffer) -> None:  # fmt: skip
        program = self.fullscreen.program("fog.frag", {"HDR_OUTPUT": 1} if self.hdr else None)
        if isinstance(depth, moderngl.Texture) and depth.depth:
            depth.compare_func = ""  # sample the depth values, not a shadow comparison
        color.use(COLOR_UNIT)
        depth.use(DEPTH_UNIT)
        values = {"u_color": COLOR_UNIT, "u_depth": DEPTH_UNIT}
        values |= fog_uniforms(frame, fog, color.size)
        for name, value in values.items():
            uniform = program.get(name, None)
            if uniform is not None:
                uniform.value = value
        self.fullscreen.draw(program, destination)


def fog_uniforms(frame: FrameState, fog: Fog | UnderwaterFog, size: tuple[int, int]) -> dict:
    """The uniforms of ``fog_equations`` and the depth linearization for ``frame`` (the fog
    pass's, and the fogged points' of :mod:`luciole.gl.passes.points`)."""
    projection = frame.projection
    camera = frame.camera
    values = {
        "u_viewport": tuple(float(v) for v in size),
        "u_camera_near": float(camera.near),
        "u_camera_far": float(camera.far),
        "u_perspective": bool(projection[3, 3] == 0.0),
        "u_inverse_focal": (1.0 / float(projection[0, 0]), 1.0 / float(projection[1, 1])),
    }
    if isinstance(fog, UnderwaterFog):
        values.update(
            u_mode=FOG_UNDERWATER,
            u_absorption=_vec3(fog.absorption),
            u_scatter_color=_vec3(fog.scatter_color),
            u_density=float(fog.density),
        )
    else:
        values.update(
            u_mode=FOG_MODE_CODES[fog.mode],
            u_fog_color=_vec3(fog.color),
            u_fog_near=float(fog.near),
            u_fog_far=float(fog.far),
            u_density=float(fog.density),
            u_fog_background=bool(fog.fog_background),
        )
    return values


def _vec3(value) -> tuple[float, float, float]:
    v = np.asarray(value, dtype=float)
    return float(v[0]), float(v[1]), float(v[2])
