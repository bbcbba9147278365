"""The metallic-roughness model of :class:`luciole.StandardMaterial` in NumPy (float64).

Names match ``standard_brdf.glsl`` and ``standard_response.glsl``; arrays of points are
(..., 3) and every function broadcasts. The lights' attenuation, range and cone are those of
the Phong model (:mod:`luciole.reference.phong`), applied the same way: attenuation scales
ambient and direct light, the cone and ``visibility`` (shadows) the direct light only.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from luciole.reference.phong import point_falloff, spot_factor
from luciole.scene.lights import DirectionalLight, PointLight, SpotLight

#: The smallest roughness the shaders use (``alpha = 0.03^2``): a mirror's D is a Dirac.
MIN_ROUGHNESS = 0.03
#: Dot products that divide (N.L, N.V in the visibility term) are at least this.
MIN_DOT = 1e-4
DIELECTRIC_F0 = 0.04


def _dot(a, b):
    return np.sum(np.asarray(a, np.float64) * np.asarray(b, np.float64), axis=-1)


def _unit(v):
    v = np.asarray(v, np.float64)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def roughness_alpha(roughness):
    """``alpha = max(roughness, 0.03)^2``."""
    return np.maximum(np.asarray(roughness, np.float64), MIN_ROUGHNESS) ** 2


def distribution_ggx(n_dot_h, alpha):
    """Trowbridge-Reitz / GGX: ``alpha^2 / (pi ((N.H)^2 (alpha^2 - 1) + 1)^2)``."""
    a2 = np.asarray(alpha, np.float64) ** 2
    n_dot_h = np.clip(n_dot_h, 0.0, 1.0)
    denominator = n_dot_h * n_dot_h * (a2 - 1.0) + 1.0
    return a2 / (np.pi * denominator * denominator)


def visibility_smith_ggx(n_dot_l, n_dot_v, alpha):
    """Height-correlated Smith visibility (the ``G / (4 N.L N.V)`` of the glTF spec)::

        0.5 / (N.L sqrt((N.V)^2 (1 - a^2) + a^2) + N.V sqrt((N.L)^2 (1 - a^2) + a^2))

    with ``N.L`` and ``N.V`` clamped to [1e-4, 1].
    """
    a2 = np.asarray(alpha, np.float64) ** 2
    nl = np.clip(n_dot_l, MIN_DOT, 1.0)
    nv = np.clip(n_dot_v, MIN_DOT, 1.0)
    ggx_v = nl * np.sqrt(nv * nv * (1.0 - a2) + a2)
    ggx_l = nv * np.sqrt(nl * nl * (1.0 - a2) + a2)
    return 0.5 / (ggx_v + ggx_l)


def fresnel_schlick(f0, v_dot_h):
    """``F0 + (1 - F0) (1 - V.H)^5`` (``V.H`` clamped to [0, 1]); ``f0`` (..., 3)."""
    weight = (1.0 - np.clip(np.asarray(v_dot_h, np.float64), 0.0, 1.0)) ** 5
    f0 = np.asarray(f0, np.float64)
    return f0 + (1.0 - f0) * weight[..., None]


def specular_color(base, metallic):
    """``F0 = mix(0.04, base, metallic)``."""
    metallic = np.asarray(metallic, np.float64)[..., None]
    return DIELECTRIC_F0 * (1.0 - metallic) + np.asarray(base, np.float64) * metallic


def diffuse_color(base, metallic):
    """``c_diff = mix(base, 0, metallic)``."""
    return np.asarray(base, np.float64) * (1.0 - np.asarray(metallic, np.float64))[..., None]


def standard_brdf(base, metallic, roughness, normal, to_light, to_camera):
    """``pi max(N.L, 0) (f_diffuse + f_specular)`` (..., 3): what one unit of ``Ld`` gives."""
    normal, to_light, to_camera = (np.asarray(v, np.float64) for v in (normal, to_light, to_camera))
    half = _unit(to_light + to_camera)
    alpha = roughness_alpha(roughness)
    n_dot_l = _dot(normal, to_light)
    n_dot_v = _dot(normal, to_camera)
    f = fresnel_schlick(specular_color(base, metallic), _dot(to_camera, half))
    d = distribution_ggx(_dot(normal, half), alpha)
    v = visibility_smith_ggx(n_dot_l, n_dot_v, alpha)
    f_diffuse = (1.0 - f) * diffuse_color(base, metallic) / np.pi
    f_specular = f * (d * v)[..., None]
    return (np.pi * np.maximum(n_dot_l, 0.0))[..., None] * (f_diffuse + f_specular)


def _light_terms(light, position):
    """Unit vectors to the light, attenuation, direct factor (attenuation x cone)."""
    shape = np.shape(position)[:-1]
    if isinstance(light, DirectionalLight):
        to_light = np.broadcast_to(-light.world_direction, np.shape(position))
        ones = np.ones(shape)
        return to_light, ones, ones
    offset = light.world_position - position
    distance = np.linalg.norm(offset, axis=-1)
    to_light = offset / distance[..., None]
    falloff = point_falloff(light, distance)
    direct = falloff
    if isinstance(light, SpotLight):
        cos_theta = _dot(to_light, -light.world_direction)
        direct = falloff * spot_factor(cos_theta, np.cos(np.radians(light.inner_angle)),
                                       np.cos(np.radians(light.outer_angle)))  # fmt: skip
    return to_light, falloff, direct


def shade_standard_surface(lights, material, position, normal, camera_position, *,
                           clamp=True, visibility=None, occlusion=1.0):  # fmt: skip
    """Sum over ``lights`` of ``La c_diff occlusion`` (attenuated) and the direct light
    ``Ld standard_brdf(...)`` (attenuated, cone, ``visibility``), plus the emissive colour.

    ``material`` has ``base_color``, ``metallic``, ``roughness`` and ``emissive`` (values or
    per-point arrays: maps already applied, see :func:`shade_standard_material`).
    ``visibility`` has one entry per light (0 in its shadow .. 1 lit), as for
    :func:`luciole.reference.phong.shade_surface`.
    """
    position = np.asarray(position, np.float64)
    normal = _unit(normal)
    to_camera = _unit(np.asarray(camera_position, np.float64) - position)
    shape = position.shape[:-1]
    base = np.broadcast_to(np.asarray(material.base_color, np.float64), shape + (3,))
    metallic = np.broadcast_to(np.asarray(material.metallic, np.float64), shape)
    roughness = np.broadcast_to(np.asarray(material.roughness, np.float64), shape)
    ambient_weight = diffuse_color(base, metallic) * np.asarray(occlusion, np.float64)[..., None]
    lights = list(lights)
    visibility = [1.0] * len(lights) if visibility is None else list(visibility)
    if len(visibility) != len(lights):
        raise ValueError(f"visibility: {len(visibility)} entries for {len(lights)} lights")
    color = np.zeros(position.shape, np.float64)
    for light, lit in zip(lights, visibility, strict=True):
        if not isinstance(light, DirectionalLight | PointLight):
            raise TypeError(f"no reference for {type(light).__name__}")
        to_light, falloff, direct = _light_terms(light, position)
        direct = direct * np.asarray(lit, np.float64)
        brdf = standard_brdf(base, metallic, roughness, normal, to_light, to_camera)
        color += falloff[..., None] * light.ambient * ambient_weight
        color += direct[..., None] * light.diffuse * brdf
    color = color + np.asarray(material.emissive, np.float64)
    return np.clip(color, 0.0, 1.0) if clamp else color


def shade_standard_material(lights, material, position, normal, camera_position, uv=None,
                            visibility=None, clamp=True, *, environment=None,
                            environment_intensity=1.0, vertex_color=None):  # fmt: skip
    """Colour (linear), alpha and kept mask of a StandardMaterial's points, maps included.

    ``normal`` is the shading normal (perturbed already where there is a normal map, see
    :func:`luciole.reference.surface.perturbed_normal`); maps are sampled at ``uv`` as the
    GPU does (:func:`luciole.reference.stylized.sample_texture`). ``environment``: the
    scene's cube, used when the material has none, for the image-based light
    (:func:`luciole.reference.environment.environment_light`, slow: keep cubes small).
    ``vertex_color`` (..., 4): the points' vertex colours, multiplying the base colour and
    the alpha after the base colour map.
    """
    from luciole.reference.stylized import sample_texture

    shape = np.shape(position)[:-1]
    base = np.asarray(material.base_color, np.float64) * np.ones(shape + (3,))
    metallic = np.full(shape, float(material.metallic))
    roughness = np.full(shape, float(material.roughness))
    occlusion = np.ones(shape)
    emissive = np.asarray(material.emissive, np.float64) * np.ones(shape + (3,))
    alpha = np.full(shape, float(material.opacity))
    if material.base_color_map is not None:
        texel = sample_texture(material.base_color_map, uv)
        base = base * texel[..., :3]
        alpha = alpha * texel[..., 3]
    if vertex_color is not None:  # Geometry.colors, after the map (standard.frag)
        vertex_color = np.asarray(vertex_color, np.float64)
        base = base * vertex_color[..., :3]
        alpha = alpha * vertex_color[..., 3]
    if material.metallic_roughness_map is not None:
        texel = sample_texture(material.metallic_roughness_map, uv)
        roughness = roughness * texel[..., 1]
        metallic = metallic * texel[..., 2]
    if material.occlusion_map is not None:
        ao = sample_texture(material.occlusion_map, uv)[..., 0]
        occlusion = 1.0 + material.occlusion_strength * (ao - 1.0)
    if material.emissive_map is not None:
        emissive = emissive * sample_texture(material.emissive_map, uv)[..., :3]
    kept = np.ones(shape, bool)
    if material.alpha_cutoff is not None:
        kept = alpha >= material.alpha_cutoff
    per_point = SimpleNamespace(base_color=base, metallic=metallic, roughness=roughness,
                                emissive=emissive)  # fmt: skip
    color = shade_standard_surface(lights, per_point, position, normal, camera_position,
                                   clamp=False, visibility=visibility,
                                   occlusion=occlusion)  # fmt: skip
    cube = material.environment if material.environment is not None else environment
    if cube is not None:
        color = color + _environment_term(cube, base, metallic, roughness, position, normal,
                                          camera_position, occlusion,
                                          environment_intensity)  # fmt: skip
    return (np.clip(color, 0.0, 1.0) if clamp else color), alpha, kept


def _environment_term(cube, base, metallic, roughness, position, normal, camera_position,
                      occlusion, intensity):  # fmt: skip
    from luciole.reference.environment import environment_light, irradiance_sh
    from luciole.reference.surface import cube_faces_linear

    faces = cube_faces_linear(cube)
    sh = irradiance_sh(faces)
    normal = _unit(normal)
    to_camera = _unit(np.asarray(camera_position, np.float64) - position)
    light = np.zeros(np.shape(position), np.float64)
    for value in np.unique(roughness):  # the prefiltered radiance is per roughness
        at = roughness == value
        light[at] = environment_light(
            faces, diffuse_color(base[at], metallic[at]), specular_color(base[at], metallic[at]),
            float(np.clip(value, 0.0, 1.0)), normal[at], to_camera[at], intensity,
            occlusion[at], sh=sh,
        )  # fmt: skip
    return light
