"""The image-based light of an environment cube as the desktop renderer computed it, read back
for the web page (:mod:`luciole.render.environment_light`): the prefiltered cube's levels
(half floats, as the GPU stores them), the 9 SH irradiance coefficients and the split-sum BRDF
table. The page samples the very numbers the desktop samples, so the two images differ only
by their rasterizers. Importing this module registers it as the provider.
"""

from __future__ import annotations

import numpy as np

from luciole.gl.environment_maps import attach_cube_face, brdf_table
from luciole.render.environment_light import (
    EnvironmentLightData,
    register_environment_light_provider,
)


def desktop_environment_light(cube, colorspace: str = "linear") -> EnvironmentLightData:
    """What ``image_based_light.glsl`` reads for ``cube`` in a frame of output ``colorspace``,
    prefiltered by the shared headless renderer of that colorspace (``lc.render``'s) and read
    back level by level.

    Raises
    ------
    ContextError
        Where no OpenGL context can be made.
    """
    from luciole.gl.shared_renderers import shared_renderer

    renderer = shared_renderer(colorspace=colorspace)
    with renderer._lock, renderer._current():
        entry = renderer.environment_maps.get(cube)
        ctx = renderer.ctx
        edge = entry.texture.size[0]
        levels = []
        placeholder = ctx.texture((edge, edge), 4, dtype="f2")
        framebuffer = ctx.framebuffer(color_attachments=[placeholder])
        try:
            for level in range(entry.levels):
                size = max(edge >> level, 1)
                faces = []
                for face in range(6):
                    attach_cube_face(framebuffer, entry.texture, face, level)
                    raw = framebuffer.read(viewport=(0, 0, size, size), components=4,
                                           dtype="f2")  # fmt: skip
                    faces.append(np.frombuffer(raw, np.float16).reshape(size, size, 4))
                levels.append(np.stack(faces))
        finally:
            framebuffer.release()
            placeholder.release()
        sh = np.asarray(entry.sh, np.float32).copy()
    return EnvironmentLightData(tuple(levels), sh, np.asarray(brdf_table(), np.float32))


register_environment_light_provider(desktop_environment_light)
