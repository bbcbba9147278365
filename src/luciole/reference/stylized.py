"""NumPy reference of the texture sampling, cartoon texture and toon shaders (float64).

Names match the GLSL chunks (``texture_sampling``, ``posterize``, ``toon_response``). Texture
sampling reproduces OpenGL at the base mipmap level: ``"mipmap"`` textures are sampled like
``"linear"`` ones, which is what the GPU does when a texture is magnified.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from luciole.reference.color import srgb_to_linear
from luciole.reference.phong import (
    _dot,
    _unit,
    diffuse_factor,
    point_falloff,
    shade_surface,
    specular_factor,
    spot_factor,
)
from luciole.scene.lights import DirectionalLight, PointLight, SpotLight


# -- colour ---------------------------------------------------------------------------------
def posterize(value, steps):
    """``floor(value * steps) / steps``."""
    return np.floor(np.asarray(value, np.float64) * steps) / steps


def cartoon_texture_color(texel, steps):
    """``texel * posterize(sqrt(length(texel)), steps)``, with the length of the RGBA vector."""
    texel = np.asarray(texel, np.float64)
    brightness = np.sqrt(np.linalg.norm(texel, axis=-1, keepdims=True))
    return texel * posterize(brightness, steps)


# -- texture sampling -----------------------------------------------------------------------
def texture_texels(texture, output: str = "linear", data: bool = False) -> np.ndarray:
    """The texture's texels as linear float RGBA, row 0 at ``v = 0`` (the bottom), read as a
    renderer writing ``output`` reads them (``data``: a normal map)."""
    texels = np.asarray(texture.image, np.float64)[::-1] / 255.0
    if texture.effective_colorspace(output, data) == "srgb":
        texels = np.concatenate([srgb_to_linear(texels[..., :3]), texels[..., 3:]], axis=-1)
    return texels


def wrap_texel_index(index, count: int, wrap: str):
    """Integer texel indices wrapped like OpenGL; -1 marks a border texel."""
    index = np.asarray(index, np.int64)
    if wrap == "repeat":
        return np.mod(index, count)
    if wrap == "mirrored_repeat":
        folded = np.mod(index, 2 * count)
        return np.where(folded >= count, 2 * count - 1 - folded, folded)
    if wrap == "clamp_to_edge":
        return np.clip(index, 0, count - 1)
    if wrap == "clamp_to_border":
        return np.where((index < 0) | (index >= count), -1, index)
    raise ValueError(f"unknown wrap mode {wrap!r}")


def _fetch(texels, border, i, j):
    height, width = texels.shape[:2]
    outside = (i < 0) | (j < 0)
    values = texels[np.clip(j, 0, height - 1), np.clip(i, 0, width - 1)]
    return np.where(outside[..., None], border, values)


def sample_texture(texture, uv, *, filter: str | None = None) -> np.ndarray:
    """The texture's linear RGBA at texture coordinates ``uv`` (..., 2), base level.

    ``st = R(uv_rotation) (uv * uv_scale) + uv_offset``; nearest reads texel
    ``floor(st * size)``; linear blends the four texels around ``st * size - 0.5``; both
    wrap indices as OpenGL does, each axis with its own mode (``wrap_s``, ``wrap_t``).
    ``uv`` may be a pair ``(uvs, uvs1)`` of the surface's two coordinate sets: the
    texture's ``uv_set`` picks one (``uvs`` when ``uvs1`` is None), as the shader does.
    """
    if isinstance(uv, tuple):
        uv = uv[1] if texture.uv_set == 1 and uv[1] is not None else uv[0]
    filter = filter or texture.filter
    texels = texture_texels(texture)
    height, width = texels.shape[:2]
    border = np.asarray(texture.border_color, np.float64)
    scaled = np.asarray(uv, np.float64) * texture.uv_scale
    angle = float(texture.uv_rotation)
    if angle:
        c, s = np.cos(angle), np.sin(angle)
        scaled = np.stack([c * scaled[..., 0] - s * scaled[..., 1],
                           s * scaled[..., 0] + c * scaled[..., 1]], axis=-1)  # fmt: skip
    st = scaled + texture.uv_offset
    x, y = st[..., 0] * width, st[..., 1] * height
    wrap_s, wrap_t = texture.wrap_s, texture.wrap_t
    if filter == "nearest":
        i = wrap_texel_index(np.floor(x), width, wrap_s)
        j = wrap_texel_index(np.floor(y), height, wrap_t)
        return _fetch(texels, border, i, j)
    x, y = x - 0.5, y - 0.5
    i0, j0 = np.floor(x), np.floor(y)
    a, b = (x - i0)[..., None], (y - j0)[..., None]
    i = [wrap_texel_index(i0 + k, width, wrap_s) for k in (0, 1)]
    j = [wrap_texel_index(j0 + k, height, wrap_t) for k in (0, 1)]
    bottom = (1 - a) * _fetch(texels, border, i[0], j[0]) + a * _fetch(texels, border, i[1], j[0])
    top = (1 - a) * _fetch(texels, border, i[0], j[1]) + a * _fetch(texels, border, i[1], j[1])
    return (1 - b) * bottom + b * top


# -- textured Phong and the cartoon texture shader -----------------------------------------
def textured_phong_material(material, texel):
    """The per-point Phong coefficients of a textured material: ``Ka*T``, ``Kd*T``, ``Ks``."""
    tint = np.asarray(texel, np.float64)[..., :3]
    return SimpleNamespace(
        ambient=np.asarray(material.ambient) * tint,
        diffuse=np.asarray(material.diffuse) * tint,
        specular=np.asarray(material.specular),
        shininess=material.shininess,
        shading=getattr(material, "shading", "phong"),
    )


def kept_by_cutoff(texel, alpha_cutoff) -> np.ndarray:
    """Which points survive the alpha cut-out (``alpha >= cutoff``; all when None)."""
    alpha = np.asarray(texel, np.float64)[..., 3]
    if alpha_cutoff is None:
        return np.ones(alpha.shape, bool)
    return alpha >= alpha_cutoff


def shade_textured_phong(
    lights, material, position, normal, camera_position, texel, visibility=None
):
    """Textured Phong colour (clamped) at points whose texture colour is ``texel``
    (``visibility`` per light as for :func:`~luciole.reference.phong.shade_surface`)."""
    per_point = textured_phong_material(material, texel)
    return shade_surface(
        lights, per_point, position, normal, camera_position, visibility=visibility
    )


def shade_cartoon_texture(
    lights, material, position, normal, camera_position, texel, visibility=None
):
    """The report's cartoon texture colour: ``clamp(cartoon(tex).rgb * light, 0, 1)``."""
    light = shade_surface(
        lights, material, position, normal, camera_position, clamp=False, visibility=visibility
    )
    return np.clip(cartoon_texture_color(texel, material.steps)[..., :3] * light, 0.0, 1.0)


# -- toon -----------------------------------------------------------------------------------
def toon_diffuse_level(material, n_dot_l):
    """Band level (..., 3) for ``max(N.L, 0)``: first ``threshold`` exceeded, or the ramp."""
    d = np.asarray(n_dot_l, np.float64)
    if material.ramp is not None:
        uv = np.stack([d, np.full_like(d, 0.5)], axis=-1)
        return sample_texture(material.ramp, uv)[..., :3]
    level = np.full(d.shape, material.shadow_level)
    for threshold, value in zip(material.thresholds[::-1], material.levels[::-1], strict=True):
        level = np.where(d > threshold, value, level)  # later (higher) bands win
    return np.repeat(level[..., None], 3, axis=-1)


def toon_specular_level(material, normal, to_light, to_camera):
    """1 where ``pow(clamp(R.V, 0, 1), shininess) > specular_threshold``, else 0."""
    phong = specular_factor(normal, to_light, to_camera, material.shininess)
    return (phong > material.specular_threshold).astype(np.float64)


def toon_contribution(light, material, normal, to_light, to_camera, spot, tint=1.0):
    """``Ia*Ka*T + spot*(level*Id*Kd*T + highlight*Is*Ks)`` for one light (no attenuation)."""
    tint = np.asarray(tint, np.float64)
    ambient = light.ambient * material.ambient * tint
    level = toon_diffuse_level(material, diffuse_factor(normal, to_light))
    diffuse = level * light.diffuse * material.color * tint
    highlight = toon_specular_level(material, normal, to_light, to_camera)[..., None]
    specular = highlight * light.specular * material.specular
    return ambient + np.asarray(spot)[..., None] * (diffuse + specular)


def shade_toon_light(light, material, position, normal, to_camera, tint=1.0, visibility=1.0):
    """One light of any kind on a toon surface, with attenuation and the spot cone;
    ``visibility`` (0 shadowed .. 1 lit) scales the banded diffuse and the highlight."""
    shape = np.shape(position)[:-1]
    lit = np.broadcast_to(np.asarray(visibility, np.float64), shape)
    if isinstance(light, (PointLight, SpotLight)):
        offset = light.world_position - position
        distance = np.linalg.norm(offset, axis=-1)
        to_light = offset / distance[..., None]
        falloff = point_falloff(light, distance)
        spot = lit
        if isinstance(light, SpotLight):
            spot = lit * spot_factor(
                _dot(to_light, -light.world_direction),
                np.cos(np.radians(light.inner_angle)),
                np.cos(np.radians(light.outer_angle)),
            )
        contribution = toon_contribution(light, material, normal, to_light, to_camera, spot, tint)
        return falloff[..., None] * contribution
    if isinstance(light, DirectionalLight):
        to_light = np.broadcast_to(-light.world_direction, np.shape(position))
        return toon_contribution(light, material, normal, to_light, to_camera, lit, tint)
    raise TypeError(f"no reference for {type(light).__name__}")


def rim_mask(normal, to_camera, threshold) -> np.ndarray:
    """The course's silhouette: True where ``V.N <= threshold``."""
    return _dot(normal, to_camera) <= threshold


def shade_toon_surface(
    lights, material, position, normal, camera_position, texel=None, visibility=None
):
    """Toon colour (clamped) over every light, then the rim colour where the rim applies.

    ``texel`` (..., 4) is the diffuse map's colour at each point, when the material has one;
    ``visibility`` per light as for :func:`~luciole.reference.phong.shade_surface`.
    """
    position = np.asarray(position, np.float64)
    normal = _unit(np.asarray(normal, np.float64))
    to_camera = _unit(np.asarray(camera_position, np.float64) - position)
    tint = 1.0 if texel is None else np.asarray(texel, np.float64)[..., :3]
    lights = list(lights)
    visibility = [1.0] * len(lights) if visibility is None else list(visibility)
    color = np.zeros(position.shape, np.float64)
    for light, lit in zip(lights, visibility, strict=True):
        color += shade_toon_light(light, material, position, normal, to_camera, tint, lit)
    if material.rim:
        rim = rim_mask(normal, to_camera, material.rim_threshold)
        color[rim] = material.rim_color
    return np.clip(color, 0.0, 1.0)


# -- any material ---------------------------------------------------------------------------
def shade_material_surface(
    material,
    lights,
    position,
    normal,
    camera_position,
    uv,
    visibility=None,
    environment=None,
    vertex_color=None,
):
    """Colour (clamped, linear) and kept mask of points of any luciole surface material.

    ``uv`` (..., 2) are the points' texture coordinates. Points the material's alpha cut-out
    discards are False in the mask (what is behind them shows). ``visibility``: one entry per
    light, the fraction of it reaching each point (see
    :func:`~luciole.reference.phong.shade_surface`); ``None`` lights every point fully.
    ``environment``: the scene's cube (for Phong materials that reflect and have none).
    ``vertex_color`` (..., 4): the points' interpolated vertex colours (RGBA), multiplying
    the base colour of every kind (:mod:`luciole.reference.vertex_colors`).
    """
    from luciole.materials import PhongMaterial
    from luciole.materials_standard import StandardMaterial
    from luciole.materials_stylized import CartoonTextureMaterial, ToonMaterial

    if isinstance(material, StandardMaterial):
        from luciole.reference.standard import shade_standard_material

        color, _, kept = shade_standard_material(lights, material, position, normal,
                                                 camera_position, uv, visibility,
                                                 vertex_color=vertex_color)  # fmt: skip
        return color, kept
    texture = getattr(material, "texture", None)
    texel = None if texture is None else sample_texture(texture, uv)
    kept = np.ones(np.shape(position)[:-1], bool)
    if texel is not None:
        kept = kept_by_cutoff(texel, material.alpha_cutoff)
    args = (lights, material, position, normal, camera_position)
    if vertex_color is not None and isinstance(material, (CartoonTextureMaterial, ToonMaterial)):
        base = np.ones(np.shape(position)[:-1] + (4,)) if texel is None else texel
        texel = base * np.asarray(vertex_color, np.float64)  # the base colour times c
    if isinstance(material, CartoonTextureMaterial):
        color = shade_cartoon_texture(*args, texel, visibility)
    elif isinstance(material, ToonMaterial):
        color = shade_toon_surface(*args, texel, visibility)
    elif isinstance(material, PhongMaterial):
        from luciole.reference.surface import shade_phong_material

        color, _, kept = shade_phong_material(*args, uv, environment, visibility, vertex_color)
    else:
        raise TypeError(f"no reference for {type(material).__name__}")
    return color, kept
