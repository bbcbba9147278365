"""Forces of a :class:`~luciole.dynamics.DynamicSystem`, each summed over all particles at once.

Every force adds its contribution to an (N, 3) array of newtons in the system's local space,
from the positions ``x`` (N, 3), velocities ``v`` (N, 3) and masses ``m`` (N,) of one step and
the step's time ``t``. No force keeps state between steps.
"""

from __future__ import annotations

import bisect

import numpy as np

from luciole.errors import ValidationError
from luciole.math.vectors import as_finite_scalar, as_finite_vector, require_finite


class Force:
    """Base class: ``accumulate(x, v, m, t, out)`` adds the force on every particle to ``out``."""

    def accumulate(self, x, v, m, t: float, out: np.ndarray) -> None:  # pragma: no cover
        raise NotImplementedError

    def _revision(self) -> tuple[int, float]:
        """(change counter, earliest time a change affects): see :class:`ControlledForce`."""
        return 0, np.inf


class Gravity(Force):
    """Uniform gravity: ``F_i = m_i g``.

    Parameters
    ----------
    g : 3 numbers, default (0, -9.81, 0)
        Acceleration in m/s^2 (the system's local space).
    """

    def __init__(self, g=(0.0, -9.81, 0.0)):
        self.g = as_finite_vector(g, 3, "Gravity.g")

    def accumulate(self, x, v, m, t, out):
        out += m[:, None] * self.g


class Damping(Force):
    """Linear (viscous) damping: ``F_i = -k v_i``.

    Parameters
    ----------
    k : float >= 0
        Damping coefficient in kg/s; a free particle's speed decays as ``exp(-k t / m)``.
    """

    def __init__(self, k: float):
        self.k = as_finite_scalar(k, "Damping.k")
        if self.k < 0:
            raise ValidationError(f"Damping.k: expected >= 0, got {self.k}")

    def accumulate(self, x, v, m, t, out):
        out -= self.k * v


class Spring(Force):
    """Damped springs between particles ``i`` and ``j`` (one pair, or arrays of pairs).

    With ``d = x_i - x_j``, ``l = |d|`` and ``u = d / l``::

        F_i = -(stiffness (l - rest_length) + damping (v_i - v_j) . u) u,   F_j = -F_i

    Parameters
    ----------
    i, j : int or (S,) ints
        Particle indices (``add_particle``'s return values).
    stiffness : float or (S,) floats >= 0
        N/m. A mass ``m`` on a spring to a fixed particle oscillates with period
        ``2 pi sqrt(m / stiffness)``.
    rest_length : float, (S,) floats or None
        Metres; ``None``: each spring's length at time 0 (the particles' initial positions).
    damping : float or (S,) floats >= 0
        N s/m along the spring.
    """

    def __init__(self, i, j, stiffness: float, rest_length=None, damping=0.0):
        self.i = np.atleast_1d(np.asarray(i, dtype=np.int64))
        self.j = np.atleast_1d(np.asarray(j, dtype=np.int64))
        if self.i.ndim != 1 or self.i.shape != self.j.shape:
            raise ValidationError(
                f"Spring: i and j must be two indices or two equal-length index arrays, "
                f"got shapes {self.i.shape} and {self.j.shape}"
            )
        if np.any(self.i == self.j):
            raise ValidationError("Spring: a spring needs two different particles (i == j)")
        count = self.i.size
        self.stiffness = _per_spring(stiffness, count, "Spring.stiffness")
        self.damping = _per_spring(damping, count, "Spring.damping")
        self.rest_length = (
            None if rest_length is None else _per_spring(rest_length, count, "Spring.rest_length")
        )

    def accumulate(self, x, v, m, t, out):  # one group alone; the system merges all springs
        SpringSet([self], x).accumulate(x, v, m, t, out)


def _per_spring(value, count: int, name: str) -> np.ndarray:
    array = np.asarray(value, dtype=np.float64)
    if array.ndim == 0:
        array = np.full(count, float(array))
    if array.shape != (count,):
        raise ValidationError(f"{name}: expected one number or {count}, got shape {array.shape}")
    return require_finite(array, name, minimum=0)


class SpringSet(Force):
    """Every :class:`Spring` of a system as one set of arrays (one scatter per step)."""

    def __init__(self, springs: list[Spring], x0: np.ndarray):
        self.i = np.concatenate([s.i for s in springs])
        self.j = np.concatenate([s.j for s in springs])
        count = len(x0)
        if self.i.size and (min(self.i.min(), self.j.min()) < 0 or
                            max(self.i.max(), self.j.max()) >= count):  # fmt: skip
            raise ValidationError(f"Spring: a particle index is outside 0..{count - 1}")
        self.k = np.concatenate([s.stiffness for s in springs])
        self.c = np.concatenate([s.damping for s in springs])
        initial = np.linalg.norm(x0[self.i] - x0[self.j], axis=1)
        given = [np.full(s.i.size, np.nan) if s.rest_length is None else s.rest_length
                 for s in springs]  # fmt: skip
        self.rest = np.concatenate(given)
        unset = np.isnan(self.rest)
        self.rest[unset] = initial[unset]
        self.count = count

    def accumulate(self, x, v, m, t, out):
        d = x[self.i] - x[self.j]
        length = np.sqrt(np.einsum("ij,ij->i", d, d))
        u = d / np.maximum(length, 1e-12)[:, None]
        closing = np.einsum("ij,ij->i", v[self.i] - v[self.j], u)
        f = -(self.k * (length - self.rest) + self.c * closing)[:, None] * u
        for axis in range(3):
            out[:, axis] += np.bincount(self.i, f[:, axis], self.count)
            out[:, axis] -= np.bincount(self.j, f[:, axis], self.count)


class ControlledForce(Force):
    """A force the user steers (the viewer's arrow keys), held between changes.

    ``set(time, force)`` records that from ``time`` on the force is ``force``; its value at a
    step's time is the last recorded one at or before it (zero before the first). Because the
    changes are kept with their times, a frame still depends on its time alone: a system
    re-simulates from the change on and keeps what came before.

    Parameters
    ----------
    particles : int, ints or None
        The particles pushed (None: all).
    force : 3 numbers, default (0, 0, 0)
        The force from time 0, in newtons (the system's local space).
    strength : float >= 0, default 1
        Newtons per unit of :meth:`steer`'s direction (the viewer's arrow keys steer with
        directions of length 1: left/right along -x/+x, up/down along +y/-y).
    """

    def __init__(self, particles=None, force=(0.0, 0.0, 0.0), strength: float = 1.0):
        self.strength = as_finite_scalar(strength, "ControlledForce.strength")
        if self.strength < 0:
            raise ValidationError(f"ControlledForce.strength: expected >= 0, got {self.strength}")
        self.particles = None if particles is None else np.atleast_1d(
            np.asarray(particles, dtype=np.int64))  # fmt: skip
        self._times: list[float] = [0.0]
        self._values: list[np.ndarray] = [as_finite_vector(force, 3, "ControlledForce.force")]
        self._changes: list[tuple[int, float]] = []

    def set(self, time: float, force) -> None:
        """From ``time`` (seconds) on, push with ``force`` (3 numbers, newtons)."""
        time = max(0.0, as_finite_scalar(time, "ControlledForce.set time"))
        value = as_finite_vector(force, 3, "ControlledForce.set force")
        k = bisect.bisect_right(self._times, time)
        del self._times[k:], self._values[k:]  # a new course from `time` replaces what followed
        if self._times and self._times[-1] == time:
            self._values[-1] = value
        else:
            self._times.append(time)
            self._values.append(value)
        self._changes.append((len(self._changes) + 1, time))

    def steer(self, time: float, direction) -> None:
        """From ``time`` on, push with ``strength * direction`` (recorded only if it changes)."""
        value = self.strength * as_finite_vector(direction, 3, "ControlledForce.steer direction")
        if not np.array_equal(value, self.force_at(time)):
            self.set(time, value)

    def clear(self) -> None:
        """Forget every change since time 0 (the viewer's F5 restart): the initial force only."""
        if len(self._times) > 1:
            del self._times[1:], self._values[1:]
            self._changes.append((len(self._changes) + 1, 0.0))

    def force_at(self, time: float) -> np.ndarray:
        """The force applied at ``time`` (newtons)."""
        k = bisect.bisect_right(self._times, time) - 1
        return self._values[max(k, 0)].copy()

    def accumulate(self, x, v, m, t, out):
        force = self.force_at(t)
        if self.particles is None:
            out += force
        else:
            np.add.at(out, self.particles, force)

    def _revision(self) -> tuple[int, float]:
        return len(self._changes), min((t for _, t in self._changes), default=np.inf)

    def _earliest_change_after(self, revision: int) -> float:
        return min((t for r, t in self._changes if r > revision), default=np.inf)
