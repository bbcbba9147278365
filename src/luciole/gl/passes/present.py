"""Presenting the chain's last image, the sRGB encode, and reading textures back (for tests and
tools)."""

from __future__ import annotations

import moderngl
import numpy as np

from luciole.gl.uniforms import set_uniform


def present(ctx: moderngl.Context, source: moderngl.Framebuffer,
            destination: moderngl.Framebuffer) -> None:  # fmt: skip
    """Copy the first colour attachment of ``source`` into ``destination`` (same size).

    Only colour is copied: ``source`` has no depth buffer, so the blit leaves the
    destination's depth as it was.
    """
    ctx.copy_framebuffer(destination, source)


def read_texture(texture: moderngl.Texture, components: int | None = None) -> np.ndarray:
    """A float or uint8 texture as (H, W[, C]) NumPy, row 0 at the *bottom* (GL order)."""
    width, height = texture.size
    dtype = {"f1": np.uint8, "f2": np.float16, "f4": np.float32}[texture.dtype]
    components = components or texture.components
    data = np.frombuffer(texture.read(), dtype)
    if texture.depth:
        return data.reshape(height, width).astype(np.float32)
    image = data.reshape(height, width, texture.components)[..., :components]
    return image[..., 0] if components == 1 else image


def encode_srgb(fullscreen, target) -> None:
    """Encode the target's linear float colour to sRGB into its 8-bit image
    (``output_srgb.frag``); ``fullscreen`` is the effect chain's full-screen triangle."""
    program = fullscreen.program("output_srgb.frag")
    target.color.use(0)
    set_uniform(program, "u_color", 0)
    fullscreen.draw(program, target.encoded)


def tone_map(fullscreen, target, tone_mapping: str | None, exposure: float, srgb: bool,
             background=(0.0, 0.0, 0.0)) -> None:  # fmt: skip
    """Expose and tone map the target's unclamped float colour into its 8-bit image, encoded
    to sRGB when ``srgb`` (``output_tone_mapped.frag``; reference:
    :func:`luciole.reference.tone_mapping.tone_map`). The target was cleared to alpha 0:
    ``background`` (linear, the clear colour) is laid under what covers each pixel, neither
    exposed nor tone mapped (as three.js treats its clear colour)."""
    defines = {"SRGB_OUTPUT": 1} if srgb else {}
    if tone_mapping is not None:
        defines[f"TONE_MAPPING_{tone_mapping.upper()}"] = 1
    program = fullscreen.program("output_tone_mapped.frag", defines)
    target.color.use(0)
    set_uniform(program, "u_color", 0)
    set_uniform(program, "u_exposure_scale", float(2.0**exposure))
    set_uniform(program, "u_background", np.asarray(background, np.float32))
    fullscreen.draw(program, target.encoded)
