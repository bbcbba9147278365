"""Shading of ray-cast hits with luciole's lights and materials, shadows included.

A light is blocked at a surface point when the segment from the point to the light (point
and spot lights) or the ray from the point against the light's direction (directional
lights) meets a shape that casts shadows; a blocked light loses its diffuse and specular
terms at that point and keeps its ambient term (see :func:`~.phong.shade_surface`). Shadows
are hard (visibility 0 or 1), the exact geometry that a filtered shadow map approximates,
except for lights whose ``shadow.filter`` is ``"pcss"``: those are extended emitters of
``shadow.light_size`` and light a point to the visible fraction of their disk
(:func:`area_visibility`), the penumbra that PCSS estimates.
"""

from __future__ import annotations

import numpy as np

from luciole.reference.color import linear_to_srgb
from luciole.reference.phong import to_unorm8
from luciole.reference.raycast import Hits, occluded, pixel_hits
from luciole.reference.stylized import shade_material_surface
from luciole.scene.lights import DirectionalLight, PointLight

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


def visibility(shapes, light, position, normal, area_samples: int = 64) -> np.ndarray:
    """The fraction of ``light`` reaching surface points: 0 or 1 (:func:`blocked`), or for a
    light whose ``shadow.filter`` is ``"pcss"`` the visible fraction of its extended emitter
    of ``shadow.light_size`` (:func:`area_visibility`, ``area_samples`` rays per point)."""
    settings = getattr(light, "shadow", None)
    if settings is not None and getattr(settings, "filter", None) == "pcss":
        return area_visibility(shapes, light, position, normal, settings.light_size, area_samples)
    return 1.0 - blocked(shapes, light, position, normal)


def shade_hits(
    shapes, lights, hits: Hits, camera_position, *, shadows=None, background=0.0,
    area_samples: int = 64,
):  # fmt: skip
    """Linear RGB colour of every hit (the background colour elsewhere), (..., 3) float64.

    Each hit is shaded with its shape's material and all enabled ``lights``; a light shadows
    when :func:`light_is_shadowing` says so and the shape receives shadows, to the fraction
    :func:`visibility` gives (hard, or an extended emitter for PCSS lights). Alpha cut-outs
    of textured materials are not modelled (the hit is shaded as if kept).
    """
    lights = [light for light in lights if getattr(light, "enabled", True)]
    color = np.empty(hits.index.shape + (3,), np.float64)
    color[:] = np.clip(np.asarray(background, np.float64), 0.0, 1.0)
    for k, item in enumerate(shapes):
        mine = hits.index == k
        if not mine.any():
            continue
        position, normal = hits.position[mine], hits.normal[mine]
        lit = [
            visibility(shapes, light, position, normal, area_samples)
            if item.receive_shadow and light_is_shadowing(light, shadows)
            else 1.0
            for light in lights
        ]
        color[mine], _ = shade_material_surface(
            item.material, lights, position, normal, camera_position, hits.uv[mine], lit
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
    area_samples: int = 64,
) -> np.ndarray:
    """The (H, W, 3) uint8 image a renderer of ``width`` x ``height`` should produce of
    ``shapes`` under ``lights`` seen by ``camera`` (without antialiasing; ``colorspace``
    ``"srgb"`` encodes like a renderer with that colorspace). ``shadows``: None follows each
    light's ``cast_shadow``; True or False forces shadows for all lights or none; PCSS lights
    shadow as extended emitters (``area_samples`` rays per pixel, see :func:`visibility`)."""
    hits = pixel_hits(shapes, camera, width, height)
    color = shade_hits(
        shapes, lights, hits, camera.world_position, shadows=shadows, background=background,
        area_samples=area_samples,
    )  # fmt: skip
    return to_unorm8(linear_to_srgb(color) if colorspace == "srgb" else color)


def _disk_pattern(samples: int) -> np.ndarray:
    """``samples`` points spread evenly over the unit disk (a golden-angle spiral), (K, 2)."""
    k = np.arange(samples) + 0.5
    radius = np.sqrt(k / samples)
    angle = k * np.pi * (3.0 - np.sqrt(5.0))
    return np.stack([radius * np.cos(angle), radius * np.sin(angle)], axis=-1)


def _basis(axis):
    """Two unit vectors perpendicular to the unit ``axis`` (..., 3) and to each other."""
    helper = np.where(np.abs(axis[..., :1]) < 0.9, [1.0, 0.0, 0.0], [0.0, 1.0, 0.0])
    u = np.cross(axis, helper)
    u /= np.linalg.norm(u, axis=-1, keepdims=True)
    return u, np.cross(axis, u)


def area_visibility(shapes, light, position, normal, size: float, samples: int = 64):
    """The fraction of an extended light visible from surface points, (...,) in [0, 1].

    The light is a disk facing each point: for point and spot lights of diameter ``size``
    (scene units) around the light's position (a spherical lamp's outline), for directional
    lights of angular diameter ``size`` (degrees) around its direction (the sun is about
    0.53). ``samples`` points spread evenly over the disk are tested like :func:`blocked`;
    this is what percentage-closer soft shadows (PCSS) approximate.
    """
    position = np.asarray(position, np.float64)
    scale = 1.0 + np.max(np.abs(position), axis=-1, keepdims=True)
    start = position + SHADOW_RAY_OFFSET * scale * np.asarray(normal, np.float64)
    disk = _disk_pattern(samples)
    if isinstance(light, PointLight):
        offset = light.world_position - start
        axis = offset / np.linalg.norm(offset, axis=-1, keepdims=True)
        u, v = _basis(axis)
        radius = size / 2.0
        targets = (light.world_position + radius * (disk[:, 0, None] * u[..., None, :]
                   + disk[:, 1, None] * v[..., None, :]))  # fmt: skip
        toward, t_max = targets - start[..., None, :], 1.0
    elif isinstance(light, DirectionalLight):
        axis = np.broadcast_to(-light.world_direction, start.shape)
        u, v = _basis(axis)
        spread = np.tan(np.radians(size) / 2.0)
        toward = axis[..., None, :] + spread * (disk[:, 0, None] * u[..., None, :]
                                                + disk[:, 1, None] * v[..., None, :])  # fmt: skip
        t_max = np.inf
    else:
        raise TypeError(f"no shadow reference for {type(light).__name__}")
    origins = np.broadcast_to(start[..., None, :], toward.shape)
    return 1.0 - occluded(shapes, origins, toward, t_max).mean(axis=-1)
