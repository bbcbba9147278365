"""NumPy reference of the Phong material's maps: normal, specular and emissive maps,
the reflected environment and blending (float64; names match the GLSL chunks).

Order of a Phong fragment (``phong.frag``)::

    N      = perturbed_normal(T, B, N_geometric, normal texel, normal_scale)   # normal map
    Ks'    = Ks * specular texel                                              # specular map
    lit    = Phong (or Blinn-Phong) of every light with N, Ka*T, Kd*T, Ks'
    lit   += emissive * emissive texel                                        # before the clamp
    colour = clamp(mix(lit, env(reflect(-V, N)), reflectivity), 0, 1)
    out    = alpha * colour + (1 - alpha) * behind,  alpha = opacity * diffuse texel alpha
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from luciole.reference.cube import environment_mix, mirror_direction, sample_cube_nearest
from luciole.reference.phong import shade_surface
from luciole.reference.stylized import sample_texture


def decode_normal_texel(texel) -> np.ndarray:
    """The tangent-space normal ``2c - 1`` of texel values ``c`` in [0, 1] (..., >= 3)."""
    return np.asarray(texel, np.float64)[..., :3] * 2.0 - 1.0


def perturbed_normal(tangent, bitangent, normal, texel, normal_scale=1.0) -> np.ndarray:
    """``normalize(n.x s T + n.y s B + n.z N)``, ``n`` the decoded texel, ``s`` the scale.

    ``T = dP/du`` (red), ``B = dP/dv`` (green), ``N`` the surface normal (blue), world space.
    """
    n = decode_normal_texel(texel)
    t, b, nn = (np.asarray(v, np.float64) for v in (tangent, bitangent, normal))
    mapped = (n[..., :1] * normal_scale * t + n[..., 1:2] * normal_scale * b
              + n[..., 2:3] * nn)  # fmt: skip
    return mapped / np.linalg.norm(mapped, axis=-1, keepdims=True)


def encode_normal(normal) -> np.ndarray:
    """Unit tangent-space normals as 8-bit texels ``round((n + 1) / 2 * 255)``."""
    n = np.asarray(normal, np.float64)
    return np.round((n + 1.0) / 2.0 * 255.0).astype(np.uint8)


def cube_faces_linear(cube, output: str = "linear") -> list[np.ndarray]:
    """The faces of a CubeTexture as linear float RGB, read as a renderer writing ``output``
    reads them (decoded from sRGB when they read as sRGB)."""
    from luciole.reference.color import srgb_to_linear

    if cube.faces[0].dtype == np.float32:  # an HDR cube: linear radiance already
        return [np.asarray(f, np.float64)[..., :3] for f in cube.faces]
    faces = [np.asarray(f, np.float64)[..., :3] / 255.0 for f in cube.faces]
    decode = cube.effective_colorspace(output) == "srgb"
    return [srgb_to_linear(f) for f in faces] if decode else faces


def shade_phong_material(lights, material, position, normal, camera_position, uv,
                         environment=None, visibility=None, vertex_color=None):  # fmt: skip
    """Colour (clamped, linear), alpha and kept mask of a PhongMaterial's points.

    ``normal`` is the shading normal (already perturbed by the normal map, see
    :func:`perturbed_normal`); ``environment`` the scene's cube, used when the material's
    own is None; the environment is sampled with nearest filtering. ``vertex_color``
    (..., 4): the points' interpolated vertex colours, which multiply ``Ka``, ``Kd`` and the
    alpha after the diffuse map (:mod:`luciole.reference.vertex_colors`).
    """
    shape = np.shape(position)[:-1]
    ambient = np.asarray(material.ambient, np.float64)
    diffuse = np.asarray(material.diffuse, np.float64)
    specular = np.asarray(material.specular, np.float64) * np.ones(shape + (3,))
    alpha = np.full(shape, float(material.opacity))
    kept = np.ones(shape, bool)
    if material.texture is not None:
        texel = sample_texture(material.texture, uv)
        ambient, diffuse = ambient * texel[..., :3], diffuse * texel[..., :3]
        alpha = alpha * texel[..., 3]
        if material.alpha_cutoff is not None:
            kept = texel[..., 3] >= material.alpha_cutoff
    if vertex_color is not None:
        vertex_color = np.asarray(vertex_color, np.float64)
        ambient, diffuse = ambient * vertex_color[..., :3], diffuse * vertex_color[..., :3]
        alpha = alpha * vertex_color[..., 3]
    if material.specular_map is not None:
        specular = specular * sample_texture(material.specular_map, uv)[..., :3]
    per_point = SimpleNamespace(ambient=ambient, diffuse=diffuse, specular=specular,
                                shininess=material.shininess, shading=material.shading)  # fmt: skip
    lit = shade_surface(lights, per_point, position, normal, camera_position, clamp=False,
                        visibility=visibility)  # fmt: skip
    emissive = np.asarray(material.emissive, np.float64)
    if material.emissive_map is not None:
        emissive = emissive * sample_texture(material.emissive_map, uv)[..., :3]
    lit = lit + emissive
    cube = material.environment if material.environment is not None else environment
    if cube is not None and material.reflectivity > 0.0:
        direction = mirror_direction(position, normal, camera_position)
        reflected = sample_cube_nearest(cube_faces_linear(cube), direction)
        lit = environment_mix(lit, reflected, material.reflectivity)
    return np.clip(lit, 0.0, 1.0), alpha, kept


def blend_over(behind, color, alpha) -> np.ndarray:
    """Premultiplied "over": ``alpha * colour + (1 - alpha) * behind``."""
    alpha = np.asarray(alpha, np.float64)[..., None]
    return alpha * np.asarray(color, np.float64) + (1.0 - alpha) * np.asarray(behind, np.float64)
