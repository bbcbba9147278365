"""The Phong model of :mod:`luciole.scene.lights`, vectorized over surface points (float64).

Arrays of points are (..., 3); every function broadcasts. Names match the GLSL chunks.
"""

from __future__ import annotations

import numpy as np

from luciole.scene.lights import DirectionalLight, Light, PointLight, SpotLight, automatic_count


def _dot(a, b):
    return np.sum(a * b, axis=-1)


def _unit(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def attenuation(distance, constant, linear, quadratic):
    """``1 / (constant + linear*d + quadratic*d^2)``."""
    d = np.asarray(distance, np.float64)
    return 1.0 / (constant + linear * d + quadratic * d * d)


def range_factor(distance, light_range):
    """1 where ``distance < light_range``, else 0: beyond its range a light adds nothing."""
    return (np.asarray(distance, np.float64) < light_range).astype(np.float64)


def point_falloff(light: PointLight, distance, automatic_count: int | None = None):
    """The attenuation of a point or spot light, 0 from its effective range on (the automatic
    one among ``automatic_count`` lights; None: counted in the light's scene)."""
    falloff = attenuation(distance, light.constant, light.linear, light.quadratic)
    return falloff * range_factor(distance, _effective_range(light, automatic_count))


def _effective_range(light: PointLight, automatic_count: int | None) -> float:
    if automatic_count is None:
        return light.effective_range
    return light.effective_range_among(automatic_count)


def spot_factor(cos_theta, cos_inner, cos_outer):
    """``clamp((cos_theta - cos_outer) / (cos_inner - cos_outer), 0, 1)``; hard when equal."""
    cos_theta = np.asarray(cos_theta, np.float64)
    width = cos_inner - cos_outer
    if width <= 0.0:
        return (cos_theta >= cos_outer).astype(np.float64)
    return np.clip((cos_theta - cos_outer) / width, 0.0, 1.0)


def diffuse_factor(normal, to_light):
    """``max(N . L, 0)``."""
    return np.maximum(_dot(normal, to_light), 0.0)


def specular_factor(normal, to_light, to_camera, shininess):
    """``pow(clamp(V . reflect(-L, N), 0, 1), s)`` (classic Phong)."""
    incident = -to_light
    reflected = incident - 2.0 * _dot(normal, incident)[..., None] * normal
    return np.clip(_dot(to_camera, reflected), 0.0, 1.0) ** max(shininess, 1e-4)


def blinn_specular_factor(normal, to_light, to_camera, shininess):
    """Blinn-Phong: ``pow(clamp(N . H, 0, 1), s)`` with ``H = normalize(L + V)``, 0 where
    ``N . L <= 0`` (the light behind the surface)."""
    half = _unit(np.asarray(to_light, np.float64) + np.asarray(to_camera, np.float64))
    lit = _dot(normal, to_light) > 0.0
    return np.where(lit, np.clip(_dot(normal, half), 0.0, 1.0) ** max(shininess, 1e-4), 0.0)


def _contribution(light: Light, material, normal, to_light, to_camera, spot):
    ka, kd, ks = (
        np.asarray(c, np.float64) for c in (material.ambient, material.diffuse, material.specular)
    )
    ambient = light.ambient * ka
    diffuse = diffuse_factor(normal, to_light)[..., None] * light.diffuse * kd
    highlight = (
        blinn_specular_factor
        if getattr(material, "shading", "phong") == "blinn"
        else (specular_factor)
    )
    specular = (
        highlight(normal, to_light, to_camera, material.shininess)[..., None] * light.specular * ks
    )
    return ambient + np.asarray(spot)[..., None] * (diffuse + specular)


def shade_directional_light(
    light: DirectionalLight, material, position, normal, to_camera, visibility=1.0
):
    """One directional light; ``visibility`` (0 shadowed .. 1 lit, broadcasting over the
    points) scales its diffuse and specular terms, never its ambient one."""
    direction = light.world_direction
    to_light = np.broadcast_to(-direction, np.shape(position))
    lit = np.broadcast_to(np.asarray(visibility, np.float64), np.shape(position)[:-1])
    return _contribution(light, material, normal, to_light, to_camera, lit)


def _point_terms(light: PointLight, position):
    offset = light.world_position - position
    distance = np.linalg.norm(offset, axis=-1)
    return offset / distance[..., None], distance


def shade_point_light(light: PointLight, material, position, normal, to_camera, visibility=1.0,
                      automatic_count: int | None = None):  # fmt: skip
    """One point light; ``visibility`` as for :func:`shade_directional_light`,
    ``automatic_count`` as for :func:`point_falloff`."""
    to_light, distance = _point_terms(light, position)
    falloff = point_falloff(light, distance, automatic_count)
    lit = np.broadcast_to(np.asarray(visibility, np.float64), np.shape(position)[:-1])
    return falloff[..., None] * _contribution(light, material, normal, to_light, to_camera, lit)


def shade_spot_light(light: SpotLight, material, position, normal, to_camera, visibility=1.0,
                     automatic_count: int | None = None):  # fmt: skip
    """One spot light; ``visibility`` multiplies the cone factor (diffuse and specular)."""
    to_light, distance = _point_terms(light, position)
    falloff = point_falloff(light, distance, automatic_count)
    cos_theta = _dot(to_light, -light.world_direction)
    spot = spot_factor(
        cos_theta, np.cos(np.radians(light.inner_angle)), np.cos(np.radians(light.outer_angle))
    )
    spot = spot * np.asarray(visibility, np.float64)
    return falloff[..., None] * _contribution(light, material, normal, to_light, to_camera, spot)


def _reaches_any(light: PointLight, position, automatic_count: int) -> bool:
    distance = np.linalg.norm(light.world_position - position.reshape(-1, 3), axis=-1)
    reach = light.effective_range_among(automatic_count)
    return bool(distance.size) and float(distance.min()) < reach


def shade_surface(
    lights, material, position, normal, camera_position, *, clamp=True, visibility=None
):
    """Sum of every light on surface points (linear RGB), clamped to [0, 1] by default.

    ``position`` and ``normal`` are world-space (..., 3) arrays; normals are renormalized.
    ``visibility``, if given, has one entry per light: the fraction of that light reaching
    each point (0 in its shadow, 1 lit; a scalar or an array over the points), which scales
    the light's diffuse and specular terms and leaves its ambient term alone. Automatic
    ranges count the automatic-range lights of ``lights`` (the scene's, as the renderer).
    """
    position = np.asarray(position, np.float64)
    normal = _unit(np.asarray(normal, np.float64))
    to_camera = _unit(np.asarray(camera_position, np.float64) - position)
    lights = list(lights)
    visibility = [1.0] * len(lights) if visibility is None else list(visibility)
    if len(visibility) != len(lights):
        raise ValueError(f"visibility: {len(visibility)} entries for {len(lights)} lights")
    color = np.zeros(position.shape, np.float64)
    count = automatic_count(lights)
    for light, lit in zip(lights, visibility, strict=True):
        if isinstance(light, PointLight) and not _reaches_any(light, position, count):
            continue  # adds exactly nothing: skipping it only saves time
        if isinstance(light, SpotLight):
            color += shade_spot_light(light, material, position, normal, to_camera, lit, count)
        elif isinstance(light, PointLight):
            color += shade_point_light(light, material, position, normal, to_camera, lit, count)
        elif isinstance(light, DirectionalLight):
            color += shade_directional_light(light, material, position, normal, to_camera, lit)
        else:
            raise TypeError(f"no reference for {type(light).__name__}")
    return np.clip(color, 0.0, 1.0) if clamp else color


def to_unorm8(color) -> np.ndarray:
    """Linear [0, 1] floats to 8-bit like the GPU's unorm conversion (round to nearest)."""
    return np.round(np.clip(color, 0.0, 1.0) * 255.0).astype(np.uint8)
