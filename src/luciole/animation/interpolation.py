"""Keyframe interpolation between sorted keys: loop modes, vectors and rotations.

Every function here is pure: it maps key arrays and a time to a value, with no state, so an
animation evaluated at time ``t`` never depends on what was evaluated before.

Time rules (``t_0 < t_1 < ... < t_n`` are the key times)
---------------------------------------------------------
* before the first key the value is the first key's, whatever the loop mode;
* between keys the interpolation below applies, and a key time gives that key's value exactly;
* after the last key: ``"hold"`` keeps the last value, ``"repeat"`` maps ``t`` to
  ``t_0 + (t - t_0) mod (t_n - t_0)``, ``"pingpong"`` runs the keys forwards then backwards
  (a triangle wave of period ``2 (t_n - t_0)``);
* one key gives a constant; zero keys give no value (the property is left alone).

Vector and scalar interpolation (``u = (t - t_i) / (t_{i+1} - t_i)`` in [0, 1))
-------------------------------------------------------------------------------
* ``"linear"``: ``p_i + u (p_{i+1} - p_i)``;
* ``"step"``: ``p_i`` until the next key time;
* ``"smooth"`` (alias ``"cubic"``): cubic Hermite ``h00 p_i + h10 dt m_i + h01 p_{i+1} +
  h11 dt m_{i+1}`` with ``dt = t_{i+1} - t_i``, ``h00 = 2u^3 - 3u^2 + 1``,
  ``h10 = u^3 - 2u^2 + u``, ``h01 = -2u^3 + 3u^2``, ``h11 = u^3 - u^2`` and Catmull-Rom
  tangents ``m_i = (p_{i+1} - p_{i-1}) / (t_{i+1} - t_{i-1})``. End-point rule: the first and
  last tangents are the one-sided differences ``(p_1 - p_0) / (t_1 - t_0)`` and
  ``(p_n - p_{n-1}) / (t_n - t_{n-1})``, so a two-key cubic track equals the linear one. A cubic
  may overshoot the keys (a colour could dip below 0); the property's setter then rejects it.

Rotation interpolation (unit quaternions ``(x, y, z, w)``)
----------------------------------------------------------
The keys are first aligned (a key is negated when its dot product with the previous one is
negative: ``q`` and ``-q`` are the same rotation), so every segment takes the shorter arc.

* ``"linear"``: slerp ``sin((1-u) theta) / sin(theta) q_i + sin(u theta) / sin(theta) q_{i+1}``;
* ``"step"``: ``q_i`` until the next key time;
* ``"smooth"`` / ``"cubic"``: Shoemake's squad,
  ``slerp(slerp(q_i, q_{i+1}, u), slerp(s_i, s_{i+1}, u), 2u(1-u))`` with control points
  ``s_i = q_i exp(-(log(q_i^-1 q_{i+1}) + log(q_i^-1 q_{i-1})) / 4)``; end-point rule
  ``s_0 = q_0`` and ``s_n = q_n``. Squad is C1 for evenly spaced keys; it ignores the key
  spacing, so unevenly spaced keys get an angular-speed jump at the key (never a jump in
  orientation).

Splines with given tangents (``"cubicspline"``, glTF's CUBICSPLINE)
-------------------------------------------------------------------
Each key ``k`` carries a value ``p_k``, an in-tangent ``a_k`` and an out-tangent ``b_k``
(derivatives per second); between keys ``i`` and ``i + 1`` the value is the cubic Hermite
``h00 p_i + h10 dt b_i + h01 p_{i+1} + h11 dt a_{i+1}`` (the formula above, with the given
tangents instead of Catmull-Rom's). Rotations use the same formula on the quaternion's four
components, then divide by the length (glTF 2.0, Appendix C); the keys are not aligned,
since their tangents are relative to them as stored.
"""

from __future__ import annotations

import numpy as np

INTERPOLATIONS = ("linear", "step", "smooth", "cubic")
#: interpolations whose keys carry their own in- and out-tangents (Track(tangents=...))
TANGENT_INTERPOLATIONS = ("cubicspline",)
LOOPS = ("hold", "repeat", "pingpong")


def loop_time(times: np.ndarray, time: float, loop: str) -> float:
    """Map ``time`` into ``[t_0, t_n]`` by the loop mode (only times after the last key move)."""
    first, last = float(times[0]), float(times[-1])
    if time <= last or loop == "hold" or last == first:
        return time
    span = last - first
    if loop == "repeat":
        return first + (time - first) % span
    if loop == "pingpong":
        phase = (time - first) % (2.0 * span)
        return first + (phase if phase <= span else 2.0 * span - phase)
    raise ValueError(f"unknown loop mode {loop!r}")


def find_segment(times: np.ndarray, time: float) -> tuple[int, float] | None:
    """Index ``i`` and fraction ``u`` in [0, 1) with ``t_i <= time < t_{i+1}``.

    Returns None when ``time`` is at or outside the ends, where the end key applies as is.
    """
    if time <= times[0] or time >= times[-1]:
        return None
    i = int(np.searchsorted(times, time, side="right")) - 1
    return i, float((time - times[i]) / (times[i + 1] - times[i]))


def end_key_index(times: np.ndarray, time: float) -> int:
    """The key whose value applies as is at or outside the ends: 0 or the last."""
    return 0 if time <= times[0] else len(times) - 1


# -- vectors and scalars ---------------------------------------------------------------------
def catmull_rom_tangents(times: np.ndarray, values: np.ndarray) -> np.ndarray:
    """Tangents ``dp/dt`` at each key (central differences, one-sided at the two ends)."""
    n = len(times)
    tangents = np.zeros_like(values)
    if n < 2:
        return tangents
    tangents[0] = (values[1] - values[0]) / (times[1] - times[0])
    tangents[-1] = (values[-1] - values[-2]) / (times[-1] - times[-2])
    if n > 2:
        spans = (times[2:] - times[:-2])[:, None]
        tangents[1:-1] = (values[2:] - values[:-2]) / spans
    return tangents


def hermite(p0, p1, m0, m1, dt: float, u: float) -> np.ndarray:
    """Cubic Hermite value at ``u`` in [0, 1] between ``p0`` and ``p1`` with tangents ``m``."""
    u2, u3 = u * u, u * u * u
    h00 = 2.0 * u3 - 3.0 * u2 + 1.0
    h10 = u3 - 2.0 * u2 + u
    h01 = -2.0 * u3 + 3.0 * u2
    h11 = u3 - u2
    return h00 * p0 + h10 * dt * m0 + h01 * p1 + h11 * dt * m1


def sample_vectors(
    times: np.ndarray,
    values: np.ndarray,
    time: float,
    interpolation: str,
    tangents: np.ndarray | None = None,
) -> np.ndarray:
    """Value at ``time`` (already looped) of vector keys ``values`` of shape (n, d)."""
    segment = find_segment(times, time)
    if segment is None:
        return values[end_key_index(times, time)].copy()
    i, u = segment
    if u == 0.0 or interpolation == "step":
        return values[i].copy()
    if interpolation == "linear":
        return values[i] + u * (values[i + 1] - values[i])
    if tangents is None:
        tangents = catmull_rom_tangents(times, values)
    dt = float(times[i + 1] - times[i])
    return hermite(values[i], values[i + 1], tangents[i], tangents[i + 1], dt, u)


def sample_spline(
    times: np.ndarray,
    values: np.ndarray,
    in_tangents: np.ndarray,
    out_tangents: np.ndarray,
    time: float,
    unit: bool = False,
) -> np.ndarray:
    """Value at ``time`` (already looped) of keys with given tangents (``"cubicspline"``);
    ``unit`` divides the result by its length (quaternions)."""
    segment = find_segment(times, time)
    if segment is None:
        value = values[end_key_index(times, time)].copy()
    else:
        i, u = segment
        dt = float(times[i + 1] - times[i])
        value = hermite(values[i], values[i + 1], out_tangents[i], in_tangents[i + 1], dt, u)
    if unit:
        length = float(np.linalg.norm(value))
        value = value / length if length > 1e-300 else values[segment[0] if segment else 0]
    return value


# -- rotations -------------------------------------------------------------------------------
def align_quaternions(quaternions: np.ndarray) -> np.ndarray:
    """Copies of unit keys, each negated if needed to lie within 90 deg of the previous one."""
    q = np.array(quaternions, dtype=np.float64)
    for i in range(1, len(q)):
        if np.dot(q[i - 1], q[i]) < 0.0:
            q[i] = -q[i]
    return q


def _conjugate(q: np.ndarray) -> np.ndarray:
    return np.array([-q[0], -q[1], -q[2], q[3]])


def _multiply(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    av, aw, bv, bw = a[:3], a[3], b[:3], b[3]
    return np.concatenate([aw * bv + bw * av + np.cross(av, bv), [aw * bw - np.dot(av, bv)]])


def _log(q: np.ndarray) -> np.ndarray:
    """Pure-vector logarithm of a unit quaternion: axis times half-angle."""
    norm = float(np.linalg.norm(q[:3]))
    if norm < 1e-15:
        return np.zeros(3)
    return q[:3] / norm * np.arctan2(norm, q[3])


def _exp(v: np.ndarray) -> np.ndarray:
    angle = float(np.linalg.norm(v))
    if angle < 1e-15:
        return np.array([0.0, 0.0, 0.0, 1.0])
    return np.concatenate([v / angle * np.sin(angle), [np.cos(angle)]])


def slerp_arc(a: np.ndarray, b: np.ndarray, u: float) -> np.ndarray:
    """Slerp from unit ``a`` to unit ``b`` along the arc between them (no sign flip)."""
    # 2 atan2(|a - b|, |a + b|) is the angle between a and b, accurate even when tiny.
    theta = 2.0 * np.arctan2(np.linalg.norm(a - b), np.linalg.norm(a + b))
    sin_theta = np.sin(theta)
    if sin_theta < 1e-12:  # a == b (or antipodal, which aligned keys never are)
        return a.copy()
    q = (np.sin((1.0 - u) * theta) * a + np.sin(u * theta) * b) / sin_theta
    return q / np.linalg.norm(q)


def squad_controls(aligned: np.ndarray) -> np.ndarray:
    """Shoemake's inner control points ``s_i`` (the end keys are their own controls)."""
    controls = aligned.copy()
    for i in range(1, len(aligned) - 1):
        inverse = _conjugate(aligned[i])
        ahead = _log(_multiply(inverse, aligned[i + 1]))
        behind = _log(_multiply(inverse, aligned[i - 1]))
        controls[i] = _multiply(aligned[i], _exp(-(ahead + behind) / 4.0))
    return controls


def sample_rotations(
    times: np.ndarray,
    aligned: np.ndarray,
    time: float,
    interpolation: str,
    controls: np.ndarray | None = None,
) -> np.ndarray:
    """Unit quaternion at ``time`` (already looped) from aligned keys (see the module doc)."""
    segment = find_segment(times, time)
    if segment is None:
        return aligned[end_key_index(times, time)].copy()
    i, u = segment
    if u == 0.0 or interpolation == "step":
        return aligned[i].copy()
    if interpolation == "linear":
        return slerp_arc(aligned[i], aligned[i + 1], u)
    if controls is None:
        controls = squad_controls(aligned)
    outer = slerp_arc(aligned[i], aligned[i + 1], u)
    inner = slerp_arc(controls[i], controls[i + 1], u)
    return slerp_arc(outer, inner, 2.0 * u * (1.0 - u))
