"""Image-based light, HDR cubes and tone mapping as the web page draws them.

StandardMaterial's image-based light (``image_based_light.glsl``) reads a prefiltered cube,
9 SH coefficients and the split-sum BRDF table. The page does not compute them: it ships
those the desktop renderer computed (:mod:`luciole.render.environment_light`), as half floats
(RGBA16F and RG16F textures, which WebGL2 filters without an extension), so both sample the
same numbers. Float cubes (HDR skyboxes, :attr:`CubeTexture.is_hdr`) travel as half floats
too, never as 8-bit bytes. A frame with tone mapping or an exposure is drawn unclamped
(``HDR_OUTPUT``) into a float target and finished by ``output_tone_mapped.frag``, as on the
desktop (:meth:`luciole.Renderer.draw`).
"""

from __future__ import annotations

import numpy as np

from luciole.render.environment_light import environment_light_data
from luciole.render.layouts import cube_faces_in_gl_order
from luciole.web.programs import web_program

#: The largest value a half float holds: HDR texels above it are clamped (and reported).
HALF_MAX = 65504.0


def half_floats(array) -> tuple[np.ndarray, bool]:
    """``array`` as float16, and whether any value had to be clamped to fit."""
    values = np.asarray(array, np.float32)
    clamped = bool(np.any(np.abs(values) > HALF_MAX))
    return np.clip(values, -HALF_MAX, HALF_MAX).astype(np.float16), clamped


def hdr_cube_faces(cube) -> tuple[np.ndarray, bool]:
    """The faces of a float (HDR) cube in GL slot order, RGBA float16 (see
    :func:`luciole.render.layouts.cube_faces_in_gl_order`), and whether any was clamped."""
    size = int(cube.size)
    faces = np.frombuffer(cube_faces_in_gl_order(cube), np.float32).reshape(6, size, size, -1)
    if faces.shape[-1] == 3:
        faces = np.concatenate([faces, np.ones_like(faces[..., :1])], axis=-1)
    return half_floats(faces)


def environment_light_record(cube, colorspace: str, blob) -> tuple[dict, np.ndarray]:
    """The page's record of the image-based light of ``cube`` (the prefiltered levels: one
    blob of float16 RGBA, level after level, each six faces in GL slot order; the SH
    coefficients; the largest level of detail) and the BRDF table that goes with it."""
    data = environment_light_data(cube, colorspace)
    record = {
        "size": int(data.levels[0].shape[1]),
        "levels": len(data.levels),
        "faces": blob(np.concatenate([level.reshape(-1) for level in data.levels])),
        "sh": [float(v) for v in data.sh.ravel()],
        "max_lod": data.max_lod,
    }
    return record, data.lut


def brdf_lut_record(lut, blob) -> dict:
    """The split-sum table (rows roughness, columns N.V) as an RG16F texture."""
    table, _ = half_floats(lut)
    return {"size": int(table.shape[0]), "data": blob(np.ascontiguousarray(table))}


def output_program(tone_mapping: str | None, colorspace: str) -> dict:
    """``output_tone_mapped.frag`` for the page's operator and output, as the desktop's
    :func:`luciole.gl.passes.present.tone_map` compiles it."""
    defines = {"SRGB_OUTPUT": 1} if colorspace == "srgb" else {}
    if tone_mapping is not None:
        defines[f"TONE_MAPPING_{tone_mapping.upper()}"] = 1
    return web_program("fullscreen.vert", "output_tone_mapped.frag", defines)


def frame_is_hdr(tone_mapping: str | None, camera) -> bool:
    """Whether the page draws unclamped and tone maps: an operator, or an exposure that is
    not 0 at some time (the desktop decides per frame; at exposure 0 without an operator
    both give the same clamp)."""
    if tone_mapping is not None or float(getattr(camera, "exposure", 0.0)) != 0.0:
        return True
    return any(len(t) and t.property_name == "exposure" for t in getattr(camera, "tracks", ()))
