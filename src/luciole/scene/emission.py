"""The particle emitter's closed form: the particles alive at time t, from t alone.

Particle ``k = 0, 1, 2, ...`` is born at ``b_k = start + k / rate`` and lives while
``0 <= a < lifetime`` (age ``a = t - b_k``); with ``max_particles`` only the newest that
many are kept. Its random draws are ``u_s(k) = hash(seed, 4 k + s) / 2^24`` in [0, 1), a
counter-based hash of 32-bit integers (``lowbias32``), so every frame, process and the web
page draw the same numbers for particle ``k``. Its motion::

    p(a) = p_0 + v a + g a^2 / 2

with ``p_0`` the emitter's world position at ``b_k`` (plus a point drawn uniformly in a ball
of ``emit_radius``) and ``v`` a direction drawn uniformly in the cone of half-angle
``spread`` around ``velocity`` (rotated by the emitter's world rotation at ``b_k``), of length
``|velocity| (1 + speed_spread (2 u - 1))``. Size, colour and opacity go linearly from their
start to their end values over the life: ``x(a) = x_0 + (x_1 - x_0) a / lifetime``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

_EPSILON = 1e-9  # of a particle interval: a birth at exactly t counts as born


def lowbias32(x: np.ndarray) -> np.ndarray:
    """Chris Wellons's 32-bit integer hash (uint32 in, uint32 out; wraps like C)."""
    x = np.asarray(x, dtype=np.uint32).copy()
    x ^= x >> np.uint32(16)
    x *= np.uint32(0x7FEB352D)
    x ^= x >> np.uint32(15)
    x *= np.uint32(0x846CA68B)
    x ^= x >> np.uint32(16)
    return x


def uniforms(seed: int, k: np.ndarray, stream: int) -> np.ndarray:
    """``u_stream(k)`` in [0, 1): 24 random bits of particle ``k`` (float64, exact)."""
    mixed = lowbias32(np.uint32(seed & 0xFFFFFFFF))
    index = (np.asarray(k, dtype=np.int64) * 8 + stream) & 0xFFFFFFFF
    bits = lowbias32(index.astype(np.uint32) ^ mixed)
    return (bits >> np.uint32(8)).astype(np.float64) / float(1 << 24)


def alive_range(time: float, rate: float, lifetime: float, start: float = 0.0,
                max_particles: int | None = None) -> tuple[int, int]:  # fmt: skip
    """``(first, stop)``: the particles ``first <= k < stop`` alive at ``time``."""
    if time < start:
        return 0, 0
    stop = math.floor((time - start) * rate + _EPSILON) + 1
    first = max(0, math.floor((time - lifetime - start) * rate + _EPSILON) + 1)
    if max_particles is not None:
        first = max(first, stop - max_particles)
    return first, max(first, stop)


def cone_directions(axis: np.ndarray, spread_deg: float, u_cos, u_phi) -> np.ndarray:
    """Unit vectors uniform on the spherical cap of half-angle ``spread_deg`` about ``axis``."""
    cos_spread = math.cos(math.radians(spread_deg))
    cos_t = 1.0 - u_cos * (1.0 - cos_spread)
    sin_t = np.sqrt(np.maximum(0.0, 1.0 - cos_t * cos_t))
    phi = 2.0 * math.pi * u_phi
    helper = np.array([0.0, 1.0, 0.0]) if abs(axis[1]) < 0.9 else np.array([1.0, 0.0, 0.0])
    e1 = np.cross(axis, helper)
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(axis, e1)
    return (cos_t[:, None] * axis + (sin_t * np.cos(phi))[:, None] * e1
            + (sin_t * np.sin(phi))[:, None] * e2)  # fmt: skip


def ball_offsets(radius: float, u_r, u_z, u_phi) -> np.ndarray:
    """Points uniform in the ball of ``radius`` (centred on 0)."""
    r = radius * np.cbrt(u_r)
    z = 2.0 * u_z - 1.0
    s = np.sqrt(np.maximum(0.0, 1.0 - z * z))
    phi = 2.0 * math.pi * u_phi
    return r[:, None] * np.stack([s * np.cos(phi), s * np.sin(phi), z], axis=1)


@dataclass(frozen=True)
class EmitterFrame:
    """The particles of an emitter at one time, oldest first.

    Attributes
    ----------
    ids : (M,) int64
        Particle numbers ``k``.
    ages : (M,) float64
        Seconds since birth.
    positions : (M, 3) float64
        World-space positions.
    sizes : (M,) float64
        Diameters (pixels or world units, as the emitter's ``size_space``).
    colors : (M, 4) float64
        Linear RGBA (alpha = opacity).
    """

    ids: np.ndarray
    ages: np.ndarray
    positions: np.ndarray
    sizes: np.ndarray
    colors: np.ndarray

    @property
    def count(self) -> int:
        return len(self.ids)
