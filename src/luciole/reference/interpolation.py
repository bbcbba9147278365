"""NumPy reference for keyframe interpolation, written independently of luciole.animation.

The tests compare :mod:`luciole.animation` with these functions. They follow the equations in
:mod:`luciole.animation.interpolation` by other routes: ``np.interp`` for linear keys, the
Hermite basis matrix for cubic keys, the exponential map ``q0 (q0^-1 q1)^u`` for slerp, and a
floor-based triangle wave for the loop modes. Vectorized over the evaluation times where it is
natural; clarity first, speed does not matter.
"""

from __future__ import annotations

import numpy as np

_HERMITE_BASIS = np.array(
    [
        [2.0, -2.0, 1.0, 1.0],  # u^3 coefficients for p0, p1, dt m0, dt m1
        [-3.0, 3.0, -2.0, -1.0],  # u^2
        [0.0, 0.0, 1.0, 0.0],  # u^1
        [1.0, 0.0, 0.0, 0.0],  # u^0
    ]
)


def loop_time(times, t, loop: str):
    """Looped time(s): unchanged up to the last key; after it hold, repeat or ping-pong."""
    times = np.asarray(times, dtype=np.float64)
    t = np.asarray(t, dtype=np.float64)
    first, last = times[0], times[-1]
    span = last - first
    if loop == "hold" or span == 0:
        return t
    offset = t - first
    if loop == "repeat":
        wrapped = first + offset - span * np.floor(offset / span)
    else:  # pingpong: a triangle wave rising from t0 to tn and back, period 2 span
        phase = offset - 2 * span * np.floor(offset / (2 * span))
        wrapped = first + span - np.abs(phase - span)
    return np.where(t > last, wrapped, t)


def linear(times, values, t):
    """Piecewise linear keys, constant outside the key range (per component ``np.interp``)."""
    values = np.asarray(values, dtype=np.float64).reshape(len(times), -1)
    t = np.atleast_1d(np.asarray(t, dtype=np.float64))
    return np.stack([np.interp(t, times, values[:, k]) for k in range(values.shape[1])], axis=-1)


def step(times, values, t):
    """The value of the last key at or before ``t`` (the first key before it)."""
    values = np.asarray(values, dtype=np.float64).reshape(len(times), -1)
    t = np.atleast_1d(np.asarray(t, dtype=np.float64))
    index = np.clip(np.searchsorted(times, t, side="right") - 1, 0, len(times) - 1)
    return values[index]


def catmull_rom_tangents(times, values):
    """Central-difference tangents, one-sided at the two ends."""
    times = np.asarray(times, dtype=np.float64)
    p = np.asarray(values, dtype=np.float64).reshape(len(times), -1)
    padded_p = np.concatenate([p[:1], p, p[-1:]])
    padded_t = np.concatenate([times[:1], times, times[-1:]])
    return (padded_p[2:] - padded_p[:-2]) / (padded_t[2:] - padded_t[:-2])[:, None]


def cubic(times, values, t):
    """Cubic Hermite with Catmull-Rom tangents, constant outside the key range."""
    times = np.asarray(times, dtype=np.float64)
    p = np.asarray(values, dtype=np.float64).reshape(len(times), -1)
    m = catmull_rom_tangents(times, p)
    out = []
    for ti in np.atleast_1d(np.asarray(t, dtype=np.float64)):
        if ti <= times[0] or ti >= times[-1] or len(times) == 1:
            out.append(p[0] if ti <= times[0] else p[-1])
            continue
        i = np.flatnonzero(times <= ti)[-1]
        dt = times[i + 1] - times[i]
        u = (ti - times[i]) / dt
        powers = np.array([u**3, u**2, u, 1.0])
        control = np.stack([p[i], p[i + 1], dt * m[i], dt * m[i + 1]])
        out.append(powers @ _HERMITE_BASIS @ control)
    return np.array(out)


# -- quaternions (x, y, z, w) ----------------------------------------------------------------
def quat_mul(a, b):
    """Hamilton product, written out component by component."""
    x1, y1, z1, w1 = a
    x2, y2, z2, w2 = b
    return np.array(
        [
            w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
            w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
        ]
    )


def quat_inv(q):
    return np.array([-q[0], -q[1], -q[2], q[3]]) / np.dot(q, q)


def quat_pow(q, u):
    """``q^u`` of a unit quaternion through its axis and half-angle."""
    half = np.arctan2(np.linalg.norm(q[:3]), q[3])
    if abs(np.sin(half)) < 1e-300:
        return np.array([0.0, 0.0, 0.0, 1.0])
    axis = q[:3] / np.sin(half)
    return np.concatenate([axis * np.sin(u * half), [np.cos(u * half)]])


def quat_log(q):
    half = np.arctan2(np.linalg.norm(q[:3]), q[3])
    s = np.linalg.norm(q[:3])
    return np.zeros(3) if s == 0 else q[:3] / s * half


def quat_exp(v):
    a = np.linalg.norm(v)
    return np.array([0, 0, 0, 1.0]) if a == 0 else np.concatenate([v / a * np.sin(a), [np.cos(a)]])


def slerp(q0, q1, u, shortest: bool = True):
    """``q0 (q0^-1 q1)^u``; with ``shortest`` the relative rotation is taken with w >= 0."""
    q0 = np.asarray(q0, float) / np.linalg.norm(q0)
    q1 = np.asarray(q1, float) / np.linalg.norm(q1)
    relative = quat_mul(quat_inv(q0), q1)
    if shortest and relative[3] < 0:
        relative = -relative
    return quat_mul(q0, quat_pow(relative, u))


def same_rotation(a, b, atol: float = 1e-9) -> bool:
    """True when the quaternions ``a`` and ``b`` denote the same rotation (q ~ -q)."""
    a = np.asarray(a, float) / np.linalg.norm(a)
    b = np.asarray(b, float) / np.linalg.norm(b)
    return bool(abs(abs(np.dot(a, b)) - 1.0) <= atol)


def _aligned(quats):
    q = [np.asarray(k, float) / np.linalg.norm(k) for k in quats]
    for i in range(1, len(q)):
        q[i] = q[i] if np.dot(q[i - 1], q[i]) >= 0 else -q[i]
    return q


def rotation_keys(times, quats, t, interpolation: str):
    """Rotation at each time in ``t``: "step", "linear" (slerp) or "smooth" (squad)."""
    times = np.asarray(times, dtype=np.float64)
    q = _aligned(quats)
    n = len(q)
    controls = list(q)
    for i in range(1, n - 1):
        inv = quat_inv(q[i])
        tangent = quat_log(quat_mul(inv, q[i + 1])) + quat_log(quat_mul(inv, q[i - 1]))
        controls[i] = quat_mul(q[i], quat_exp(-tangent / 4))
    out = []
    for ti in np.atleast_1d(np.asarray(t, dtype=np.float64)):
        if n == 1 or ti <= times[0] or ti >= times[-1]:
            out.append(q[0] if ti <= times[0] else q[-1])
            continue
        i = np.flatnonzero(times <= ti)[-1]
        u = (ti - times[i]) / (times[i + 1] - times[i])
        if interpolation == "step":
            out.append(q[i])
        elif interpolation == "linear":
            out.append(slerp(q[i], q[i + 1], u, shortest=False))
        else:
            a = slerp(q[i], q[i + 1], u, shortest=False)
            b = slerp(controls[i], controls[i + 1], u, shortest=False)
            out.append(slerp(a, b, 2 * u * (1 - u), shortest=False))
    return np.array(out)


def track_value(times, values, t, interpolation: str = "linear", loop: str = "hold"):
    """Vector keys evaluated at times ``t`` with the loop mode applied first."""
    local = loop_time(times, t, loop)
    if interpolation == "step":
        return step(times, values, local)
    if interpolation in ("smooth", "cubic"):
        return cubic(times, values, local)
    return linear(times, values, local)
