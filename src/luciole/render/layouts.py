"""Layouts both executors share: texture units, how images are stored (rows, the border ring)
and the cube face order. Declared once here: the GL side binds and uploads with them, the
page uploads the same texels and faces (its runtime assigns texture units of its own).

The light and shadow record layouts are declared next to their packing
(:data:`luciole.render.light_packing.LIGHT_LAYOUT`, :mod:`luciole.render.shadow_records`).
"""

from __future__ import annotations

import numpy as np

from luciole.reference.color import linear_to_srgb
from luciole.textures import Texture

#: Texture units of the lit surface programs on the desktop (0 holds the light records, 3 the
#: cluster cells, 5 and 6 the shadow atlas; the skybox samples its own unit).
TEXTURE_UNITS = {
    "lights": 0,
    "diffuse_map": 1,
    "toon_ramp": 2,
    "cluster_cells": 3,
    "shadow_compare": 5,
    "shadow_depth": 6,
    "shadow_mask_id": 7,  # the screen-space shadow mask (gl/passes/shadow_mask.py)
    "shadow_mask": 4,
    "normal_map": 8,
    "specular_map": 9,
    "emissive_map": 10,
    "metallic_roughness_map": 13,  # StandardMaterial
    "occlusion_map": 14,
    "brdf_lut": 15,  # the split-sum table of image-based light
    "environment": 11,
    "skybox": 12,
    "joint_matrices": 29,  # read by the vertex stage of skinned meshes (gl/deformation.py)
    "morph_deltas": 30,
}


def texture_mapping(texture: Texture) -> dict[str, object]:
    """The fields of the ``TextureMapping`` uniform (``texture_sampling.glsl``) of a texture:
    ``uv_transform`` (scale, offset), ``uv_rotation`` (cos, sin), ``texel_transform`` and
    ``mirror`` (per axis: 1 for mirrored repeat) and ``uv_set``, the same for both
    executors."""
    angle = float(texture.uv_rotation)
    return {
        "uv_transform": np.concatenate([texture.uv_scale, texture.uv_offset]),
        "uv_rotation": np.array([np.cos(angle), np.sin(angle)]),
        "texel_transform": texel_transform(texture),
        "mirror": (
            int(texture.wrap_s == "mirrored_repeat"),
            int(texture.wrap_t == "mirrored_repeat"),
        ),
        "uv_set": int(texture.uv_set),
    }


def texel_transform(texture: Texture) -> np.ndarray:
    """Scale and offset from ``st`` to the stored image's coordinates: identity, or the
    interior of the one-texel border ring of a ``clamp_to_border`` texture."""
    if texture.wrap != "clamp_to_border":
        return np.array([1.0, 1.0, 0.0, 0.0])
    width, height = texture.size
    return np.array([width / (width + 2), height / (height + 2), 1 / (width + 2), 1 / (height + 2)])


def stored_texels(texture: Texture, colorspace: str | None = None) -> np.ndarray:
    """(h, w, 4) uint8 texels in upload order: rows flipped so ``v = 0`` is the image's bottom
    row, framed by a one-texel ring of the border colour for ``clamp_to_border`` (encoded to
    sRGB for a texture read as sRGB, since ``border_color`` is linear). ``colorspace``: how
    the texels are read (:meth:`~luciole.Texture.effective_colorspace`; default: for the
    linear output)."""
    pixels = texture.image[::-1]
    if texture.wrap == "clamp_to_border":
        height, width = pixels.shape[:2]
        ring = texture.border_color
        if (colorspace or texture.effective_colorspace()) == "srgb":
            ring = np.append(linear_to_srgb(ring[:3]), ring[3])
        framed = np.empty((height + 2, width + 2, 4), np.uint8)
        framed[:] = np.round(ring * 255.0).astype(np.uint8)
        framed[1:-1, 1:-1] = pixels
        pixels = framed
    return np.ascontiguousarray(pixels, np.uint8)


def cube_faces_in_gl_order(cube) -> bytes:
    """The six faces of a :class:`~luciole.CubeTexture` in GL slot order (+X, -X, +Y, -Y,
    +Z, -Z) for the flipped lookup of ``environment.glsl`` (see docs/surfaces.md)."""
    px, nx, py, ny, pz, nz = cube.faces
    slots = (nx, px, py[::-1, ::-1], ny[::-1, ::-1], pz, nz)
    return b"".join(np.ascontiguousarray(face).tobytes() for face in slots)
