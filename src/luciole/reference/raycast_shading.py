"""Shading of ray-cast hits with luciole's lights and materials, shadows included.

A light is blocked at a surface point when the segment from the point to the light (point
and spot lights) or the ray from the point against the light's direction (directional
lights) meets a shape that casts shadows; a blocked light loses its diffuse and specular
terms at that point and keeps its ambient term (see :func:`~.phong.shade_surface`). Shadows
are hard (visibility 0 or 1): the exact geometry that a shadow map approximates.
"""

from __future__ import annotations

import numpy as np

from luciole.lights import DirectionalLight, PointLight
from luciole.reference.color import linear_to_srgb
from luciole.reference.phong import to_unorm8
from luciole.reference.raycast import Hits, occluded, pixel_hits
from luciole.reference.stylized import shade_material_surface

#: Shadow rays start this far (relative to the scene's scale at the point) off the surface,
#: along its normal, so that the surface does not block its own light by rounding.
SHADOW_RAY_OFFSET = 1e-7


def light_is_shadowing(light, shadows: bool | None) -> bool:
    """Whether ``light`` casts shadows: ``shadows`` if given, else its ``cast_shadow``."""
    return bool(getattr(light, "cast_shadow", False)) if shadows is None else bool(shadows)


def blocked(shapes, light, position, normal) -> np.ndarray:
    """True where ``light`` is blocked at surface points by a shadow-casting shape.

    ``position`` and ``normal`` are world-space (..., 3); the normal is the side the point is
    seen from (it only chooses which side the shadow ray leaves from).
    """
    position = np.asarray(position, np.float64)
    scale = 1.0 + np.max(np.abs(position), axis=-1, keepdims=True)
    start = position + SHADOW_RAY_OFFSET * scale * np.asarray(normal, np.float64)
    if isinstance(light, PointLight):  # spot lights too
        return occluded(shapes, start, light.world_position - start, 1.0)
    if isinstance(light, DirectionalLight):
        toward = np.broadcast_to(-light.world_direction, start.shape)
        return occluded(shapes, start, toward, np.inf)
    raise TypeError(f"no shadow reference for {type(light).__name__}")


def shadowed(shapes, light, hits: Hits) -> np.ndarray:
    """True at hits on shapes that receive shadows where ``light`` is blocked (any light,
    whatever its ``cast_shadow``); False on the background."""
    result = np.zeros(hits.index.shape, bool)
    receives = np.array([s.receive_shadow for s in shapes] + [False])  # index -1: background
    mask = receives[hits.index]
    if mask.any():
        result[mask] = blocked(shapes, light, hits.position[mask], hits.normal[mask])
    return result


def shade_hits(shapes, lights, hits: Hits, camera_position, *, shadows=None, background=0.0):
    """Linear RGB colour of every hit (the background colour elsewhere), (..., 3) float64.

    Each hit is shaded with its shape's material and all enabled ``lights``; a light shadows
    when :func:`light_is_shadowing` says so and the shape receives shadows. Alpha cut-outs of
    textured materials are not modelled (the hit is shaded as if kept).
    """
    lights = [light for light in lights if getattr(light, "enabled", True)]
    color = np.empty(hits.index.shape + (3,), np.float64)
    color[:] = np.clip(np.asarray(background, np.float64), 0.0, 1.0)
    for k, item in enumerate(shapes):
        mine = hits.index == k
        if not mine.any():
            continue
        position, normal = hits.position[mine], hits.normal[mine]
        visibility = [
            1.0 - blocked(shapes, light, position, normal)
            if item.receive_shadow and light_is_shadowing(light, shadows)
            else 1.0
            for light in lights
        ]
        color[mine], _ = shade_material_surface(
            item.material, lights, position, normal, camera_position, hits.uv[mine], visibility
        )
    return color


def raycast_image(
    shapes,
    lights,
    camera,
    width: int,
    height: int,
    *,
    shadows: bool | None = None,
    background=0.0,
    colorspace: str = "linear",
) -> np.ndarray:
    """The (H, W, 3) uint8 image a renderer of ``width`` x ``height`` should produce of
    ``shapes`` under ``lights`` seen by ``camera`` (without antialiasing; ``colorspace``
    ``"srgb"`` encodes like a renderer with that colorspace). ``shadows``: None follows each
    light's ``cast_shadow``; True or False forces shadows for all lights or none."""
    hits = pixel_hits(shapes, camera, width, height)
    color = shade_hits(
        shapes, lights, hits, camera.world_position, shadows=shadows, background=background
    )
    return to_unorm8(linear_to_srgb(color) if colorspace == "srgb" else color)
