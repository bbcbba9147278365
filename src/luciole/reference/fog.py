"""NumPy reference of the fog and underwater post pass (``shaders/chunks/fog_equations.glsl``).

Same names and equations as the GLSL; float64 here, float32 on the GPU.
"""

from __future__ import annotations

import numpy as np

FOG_MODE_CODES = {"linear": 1, "exp": 2, "exp2": 3}


def linearize_depth(depth, near: float, far: float, perspective: bool = True) -> np.ndarray:
    """View-space depth ``z`` (distance along the view axis, > 0) from window depth in [0, 1].

    For OpenGL's projections (clip z in [-1, 1], depth range [0, 1]), with
    ``z_ndc = 2 depth - 1``::

        perspective:  z = 2 near far / (far + near - z_ndc (far - near))
        orthographic: z = near + depth (far - near)
    """
    d = np.asarray(depth, dtype=np.float64)
    if perspective:
        z_ndc = 2.0 * d - 1.0
        return 2.0 * near * far / (far + near - z_ndc * (far - near))
    return near + d * (far - near)


def view_ray_scale(ndc_x, ndc_y, projection, perspective: bool = True) -> np.ndarray:
    """Ray length per unit of view depth through a pixel: ``distance = z * scale``.

    For a symmetric perspective frustum the view position is
    ``(ndc_x z / P[0,0], ndc_y z / P[1,1], -z)``, so
    ``scale = sqrt((ndc_x / P[0,0])^2 + (ndc_y / P[1,1])^2 + 1)``; orthographic rays are
    parallel to the view axis (``scale = 1``).
    """
    x = np.asarray(ndc_x, dtype=np.float64)
    y = np.asarray(ndc_y, dtype=np.float64)
    if not perspective:
        return np.ones(np.broadcast(x, y).shape)
    p = np.asarray(projection, dtype=np.float64)
    return np.sqrt((x / p[0, 0]) ** 2 + (y / p[1, 1]) ** 2 + 1.0)


def fog_factor(z, mode: str, near: float, far: float, density: float) -> np.ndarray:
    """Fraction of the surface colour kept at view depth ``z``::

    linear: clamp((far - z) / (far - near), 0, 1); exp: exp(-density z);
    exp2: exp(-(density z)^2)
    """
    z = np.asarray(z, dtype=np.float64)
    if mode == "linear":
        return np.clip((far - z) / (far - near), 0.0, 1.0)
    if mode == "exp":
        return np.exp(-density * z)
    if mode == "exp2":
        return np.exp(-((density * z) ** 2))
    raise ValueError(f"unknown fog mode {mode!r}")


def apply_fog(colour, fog_colour, f) -> np.ndarray:
    """``mix(fog_colour, colour, f)``: ``f`` (broadcast over RGB) keeps the surface colour."""
    f = np.asarray(f, dtype=np.float64)[..., None]
    return f * np.asarray(colour, np.float64) + (1.0 - f) * np.asarray(fog_colour, np.float64)


def underwater_color(colour, distance, absorption, scatter_color, density) -> np.ndarray:
    """``s T colour + (1 - s) scatter`` with ``T = exp(-absorption d)`` per channel and
    ``s = exp(-density d)``; ``distance`` has the image's shape, ``colour`` one more axis."""
    d = np.asarray(distance, dtype=np.float64)[..., None]
    transmittance = np.exp(-np.asarray(absorption, np.float64) * d)
    kept = np.exp(-float(density) * d)
    scatter = np.asarray(scatter_color, np.float64)
    return kept * transmittance * np.asarray(colour, np.float64) + (1.0 - kept) * scatter


def fog_image(colour, depth, fog, near: float, far: float, projection) -> np.ndarray:
    """What the fog pass makes of a whole image.

    Parameters
    ----------
    colour : (H, W, 3) float in [0, 1]
        The image before fog, row 0 at the *bottom* (GL order, as read from a texture).
    depth : (H, W) float
        Window depth in [0, 1], same order; 1 is the background.
    fog : Fog or UnderwaterFog
        The fog that is active (the caller decides underwater or not). Read by its values
        only: one with ``absorption`` and ``scatter_color`` is the underwater look, else
        ``mode``, ``color``, ``near``, ``far``, ``density`` and ``fog_background`` are used;
        the oracle imports nothing of the effects it checks.
    near, far : float
        The camera's clip planes.
    projection : (4, 4) array
        The camera's projection matrix (perspective when ``projection[3, 3] == 0``).

    Returns
    -------
    (H, W, 3) float64, not quantized.
    """
    colour = np.asarray(colour, np.float64)
    depth = np.asarray(depth, np.float64)
    perspective = bool(projection[3, 3] == 0.0)
    background = depth >= 1.0
    z = linearize_depth(np.where(background, 0.5, depth), near, far, perspective)
    if _is_underwater(fog):
        height, width = depth.shape
        ndc_x = (np.arange(width) + 0.5) / width * 2.0 - 1.0
        ndc_y = (np.arange(height) + 0.5) / height * 2.0 - 1.0
        scale = view_ray_scale(ndc_x[None, :], ndc_y[:, None], projection, perspective)
        out = underwater_color(colour, z * scale, fog.absorption, fog.scatter_color, fog.density)
        out[background] = fog.scatter_color
        return out
    f = fog_factor(z, fog.mode, fog.near, fog.far, fog.density)
    out = apply_fog(colour, fog.color, f)
    out[background] = fog.color if fog.fog_background else colour[background]
    return out


def _is_underwater(fog) -> bool:
    """The underwater look is the fog with an absorption and a scatter colour."""
    return hasattr(fog, "absorption") and hasattr(fog, "scatter_color")
