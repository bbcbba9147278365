"""Image-based light of :class:`luciole.StandardMaterial` in NumPy (float64): the split sum.

Names match ``image_based_light.glsl`` and ``prefilter_environment.frag``. With ``N`` the
normal, ``V`` the unit vector to the camera, ``R = reflect(-V, N)``, the environment's
radiance ``L`` (linear) and ``k = scene.environment_intensity``::

    diffuse  = c_diff * irradiance(N)                     irradiance: (1/pi) int L(w) max(N.w, 0) dw
    specular = prefiltered(R, roughness) * (F0 * A + B)    A, B = brdf_lut(N.V, roughness)
    light    = k * occlusion * (diffuse + specular)

``irradiance`` is evaluated from 9 spherical-harmonic coefficients (Ramamoorthi and
Hanrahan 2001); ``prefiltered`` is the GGX-weighted mean of the environment around ``R``
(Karis 2013, with ``N = V = R``); ``brdf_lut`` the split-sum integrals of the specular BRDF
(Karis 2013) with the height-correlated Smith visibility of :mod:`.standard`. These are
the exact integrals (sums over every texel), slow but independent of the GPU's sampling.
"""

from __future__ import annotations

import numpy as np

from luciole.cube_panorama import face_directions
from luciole.reference.cube import sample_cube_linear
from luciole.reference.standard import (
    distribution_ggx,
    roughness_alpha,
    visibility_smith_ggx,
)


def texel_solid_angles(size: int) -> np.ndarray:
    """(size, size) solid angle of each texel of a cube face: ``d^2 / (1 + a^2 + b^2)^1.5``."""
    centres = (np.arange(size) + 0.5) / size * 2.0 - 1.0
    a, b = np.meshgrid(centres, centres)
    return (2.0 / size) ** 2 / (1.0 + a * a + b * b) ** 1.5


def cube_texels(faces) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Every texel of six (S, S, >=3) linear faces: directions (N, 3), radiance (N, 3),
    solid angles (N,)."""
    size = faces[0].shape[0]
    directions = np.concatenate([face_directions(k, size).reshape(-1, 3) for k in range(6)])
    radiance = np.concatenate([np.asarray(f, np.float64)[..., :3].reshape(-1, 3) for f in faces])
    weights = np.tile(texel_solid_angles(size).ravel(), 6)
    return directions, radiance, weights


# -- diffuse: spherical harmonics ---------------------------------------------------------
#: per-band cosine convolution divided by pi (A_l / pi: 1, 2/3, 1/4)
_BAND = np.array([1.0, 2 / 3, 2 / 3, 2 / 3, 0.25, 0.25, 0.25, 0.25, 0.25])


def sh_basis(direction) -> np.ndarray:
    """The 9 real SH basis functions up to l = 2 at unit directions (..., 3) -> (..., 9)."""
    d = np.asarray(direction, np.float64)
    x, y, z = d[..., 0], d[..., 1], d[..., 2]
    return np.stack([
        np.full_like(x, 0.282095),
        0.488603 * y, 0.488603 * z, 0.488603 * x,
        1.092548 * x * y, 1.092548 * y * z, 0.315392 * (3 * z * z - 1),
        1.092548 * x * z, 0.546274 * (x * x - y * y),
    ], axis=-1)  # fmt: skip


def irradiance_sh(faces) -> np.ndarray:
    """(9, 3) coefficients such that ``sh_irradiance(coefficients, N)`` is the irradiance
    over pi: the projection of ``L`` on :func:`sh_basis`, times ``A_l / pi``."""
    directions, radiance, weights = cube_texels(faces)
    projection = (sh_basis(directions) * weights[:, None]).T @ radiance
    return projection * _BAND[:, None]


def sh_irradiance(coefficients, normal) -> np.ndarray:
    """Irradiance over pi at unit normals (..., 3) from :func:`irradiance_sh`."""
    return sh_basis(normal) @ np.asarray(coefficients, np.float64)


def irradiance(faces, normal) -> np.ndarray:
    """The exact ``(1/pi) sum L max(N.w, 0) dw`` over every texel, at normals (..., 3)."""
    directions, radiance, weights = cube_texels(faces)
    n = np.asarray(normal, np.float64).reshape(-1, 3)
    cosines = np.maximum(n @ directions.T, 0.0) * weights
    return (cosines @ radiance / np.pi).reshape(np.shape(normal))


# -- specular: prefiltered radiance and the BRDF table ------------------------------------
def prefiltered_radiance(faces, direction, roughness) -> np.ndarray:
    """The GGX-weighted mean of ``L`` around unit ``direction`` (..., 3) (``N = V = R``)::

        sum L(l) D(N.H) max(N.L, 0) dw / sum D(N.H) max(N.L, 0) dw,  H = normalize(L + V)

    For roughness 0 it is the environment along ``direction`` (bilinear, as the GPU reads
    its level 0).
    """
    r = np.asarray(direction, np.float64).reshape(-1, 3)
    if roughness <= 0.0:
        return sample_cube_linear(faces, r).reshape(np.shape(direction))
    directions, radiance, weights = cube_texels(faces)
    alpha = float(roughness_alpha(roughness))
    n_dot_l = r @ directions.T
    half = directions[None, :, :] + r[:, None, :]
    n_dot_h = np.einsum("ij,ikj->ik", r, half) / np.linalg.norm(half, axis=-1)
    w = distribution_ggx(n_dot_h, alpha) * np.maximum(n_dot_l, 0.0) * weights
    return ((w @ radiance) / w.sum(axis=1, keepdims=True)).reshape(np.shape(direction))


def hammersley(count: int) -> np.ndarray:
    """(count, 2) points ``(i / count, radical_inverse_2(i))``."""
    i = np.arange(count, dtype=np.uint32)
    bits = i.copy()
    bits = ((bits << 16) | (bits >> 16)) & 0xFFFFFFFF
    bits = ((bits & 0x55555555) << 1) | ((bits & 0xAAAAAAAA) >> 1)
    bits = ((bits & 0x33333333) << 2) | ((bits & 0xCCCCCCCC) >> 2)
    bits = ((bits & 0x0F0F0F0F) << 4) | ((bits & 0xF0F0F0F0) >> 4)
    bits = ((bits & 0x00FF00FF) << 8) | ((bits & 0xFF00FF00) >> 8)
    return np.stack([i / count, bits.astype(np.float64) * 2.0**-32], axis=-1)


def brdf_lut(n_dot_v, roughness, samples: int = 1024) -> np.ndarray:
    """The split-sum scale and bias ``(A, B)`` (..., 2) of the specular BRDF (Karis 2013)::

        A = mean((1 - Fc) G_vis),  B = mean(Fc G_vis),  Fc = (1 - V.H)^5,
        G_vis = V_smith(N.L, N.V) 4 N.L V.H / N.H

    over GGX-distributed half vectors (``samples`` Hammersley points), so that
    ``int f_specular(L) max(N.L, 0) dL = F0 A + B`` for a white environment.
    """
    nv = np.clip(np.asarray(n_dot_v, np.float64), 1e-4, 1.0)
    alpha = roughness_alpha(roughness)
    nv, alpha = np.broadcast_arrays(nv, alpha)
    xi = hammersley(samples)
    a2 = alpha[..., None] ** 2
    phi = 2.0 * np.pi * xi[:, 0]
    cos_theta = np.sqrt((1.0 - xi[:, 1]) / (1.0 + (a2 - 1.0) * xi[:, 1]))
    sin_theta = np.sqrt(1.0 - cos_theta**2)
    hx, hz = sin_theta * np.cos(phi), cos_theta  # V in the xz plane: hy does not matter
    vx, vz = np.sqrt(1.0 - nv**2)[..., None], nv[..., None]
    v_dot_h = vx * hx + vz * hz
    n_dot_l = 2.0 * v_dot_h * hz - vz
    ok = n_dot_l > 0.0
    vis = visibility_smith_ggx(n_dot_l, vz, alpha[..., None])
    g = np.where(ok, vis * 4.0 * n_dot_l * v_dot_h / np.maximum(hz, 1e-8), 0.0)
    fc = (1.0 - np.clip(v_dot_h, 0.0, 1.0)) ** 5
    return np.stack([((1.0 - fc) * g).mean(axis=-1), (fc * g).mean(axis=-1)], axis=-1)


def brdf_lut_table(size: int = 32, samples: int = 512) -> np.ndarray:
    """(size, size, 2) float32: row ``j`` is roughness ``(j + 0.5) / size``, column ``i`` is
    ``N.V = (i + 0.5) / size`` (the texture the GPU samples)."""
    centres = (np.arange(size) + 0.5) / size
    nv, roughness = np.meshgrid(centres, centres)
    return brdf_lut(nv, roughness, samples).astype(np.float32)


def environment_light(faces, diffuse_color, specular_color, roughness, normal, to_camera,
                      intensity=1.0, occlusion=1.0, *, sh=None) -> np.ndarray:  # fmt: skip
    """``k * occlusion * (c_diff * irradiance + prefiltered * (F0 A + B))`` at points (..., 3).

    ``roughness`` is one value (the prefiltered radiance is integrated for it); the
    irradiance comes from the SH coefficients (``sh``, default :func:`irradiance_sh`).
    """
    n = np.asarray(normal, np.float64)
    v = np.asarray(to_camera, np.float64)
    n_dot_v = np.sum(n * v, axis=-1)
    r = 2.0 * n_dot_v[..., None] * n - v
    sh = irradiance_sh(faces) if sh is None else sh
    diffuse = np.asarray(diffuse_color, np.float64) * sh_irradiance(sh, n)
    ab = brdf_lut(n_dot_v, roughness, 256)
    specular = prefiltered_radiance(faces, r, roughness) * (
        np.asarray(specular_color, np.float64) * ab[..., :1] + ab[..., 1:]
    )
    return intensity * np.asarray(occlusion, np.float64)[..., None] * (diffuse + specular)
