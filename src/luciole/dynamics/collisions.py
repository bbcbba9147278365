"""Collisions of a :class:`~luciole.dynamics.DynamicSystem`, applied after each Euler step.

Each collision ``resolve(x, v, inverse_mass, radius)`` corrects the positions and velocities
in place: penetrating particles are moved out along the contact normal, and the normal part
of an approaching velocity is reversed and scaled by the restitution ``e`` (1: elastic,
0: the particle stops along the normal).
"""

from __future__ import annotations

import numpy as np

from luciole.dynamics.contacts import overlapping_pairs
from luciole.errors import ValidationError
from luciole.math.vectors import as_finite_scalar, as_finite_vector, normalize


def _restitution(value, owner: str) -> float:
    e = as_finite_scalar(value, f"{owner}.restitution")
    if not 0.0 <= e <= 1.0:
        raise ValidationError(f"{owner}.restitution: expected a number in [0, 1], got {e}")
    return e


class Collision:
    """Base class: ``resolve(x, v, inverse_mass, radius)`` corrects ``x`` and ``v`` in place."""

    def resolve(self, x, v, inverse_mass, radius) -> None:  # pragma: no cover
        raise NotImplementedError


class PlaneCollision(Collision):
    """A particle of radius ``r`` stays on the ``normal`` side of the plane through ``point``.

    With the signed distance ``s = (x - point) . n - r``: where ``s < 0`` the particle moves to
    ``x - s n``, and if it approaches (``v . n < 0``) its velocity becomes
    ``v - (1 + e) (v . n) n`` with the tangential part scaled by ``1 - friction``.

    Parameters
    ----------
    point : 3 numbers
        A point of the plane (local space of the system).
    normal : 3 numbers
        The side particles stay on (normalized).
    restitution : float in [0, 1], default 1
    friction : float in [0, 1], default 0
        Fraction of the tangential velocity lost at each contact.
    """

    def __init__(self, point=(0.0, 0.0, 0.0), normal=(0.0, 1.0, 0.0), restitution=1.0,
                 friction=0.0):  # fmt: skip
        self.point = as_finite_vector(point, 3, "PlaneCollision.point")
        self.normal = normalize(as_finite_vector(normal, 3, "PlaneCollision.normal"),
                                "PlaneCollision.normal")  # fmt: skip
        self.restitution = _restitution(restitution, "PlaneCollision")
        self.friction = as_finite_scalar(friction, "PlaneCollision.friction")
        if not 0.0 <= self.friction <= 1.0:
            raise ValidationError(
                f"PlaneCollision.friction: expected a number in [0, 1], got {self.friction}"
            )

    def resolve(self, x, v, inverse_mass, radius):
        n = self.normal
        s = (x - self.point) @ n - radius
        hit = np.flatnonzero((s < 0) & (inverse_mass > 0))
        if hit.size == 0:
            return
        x[hit] -= s[hit, None] * n
        vh = v[hit]
        vn = vh @ n
        approaching = vn < 0
        normal_part = vn[:, None] * n
        tangential = vh - normal_part
        bounced = tangential * (1.0 - self.friction) - self.restitution * normal_part
        v[hit] = np.where(approaching[:, None], bounced, vh)


class ParticleCollision(Collision):
    """Spheres of the system bounce off each other.

    For each overlapping pair (``|x_i - x_j| < r_i + r_j``, normal ``n = (x_i - x_j) / |...|``,
    penetration ``p``, inverse masses ``w``): the pair is separated along ``n`` in proportion
    to the inverse masses (``x_i += p n w_i / (w_i + w_j)``, ``x_j -= p n w_j / (w_i + w_j)``),
    and if it approaches (``u = (v_i - v_j) . n < 0``) the impulse
    ``J = -(1 + e) u / (w_i + w_j)`` is applied (``v_i += J w_i n``, ``v_j -= J w_j n``),
    which conserves momentum and keeps ``e`` of the normal relative speed. All pairs of a step
    are resolved together from the same positions.

    Parameters
    ----------
    restitution : float in [0, 1], default 1
    """

    def __init__(self, restitution=1.0):
        self.restitution = _restitution(restitution, "ParticleCollision")

    def resolve(self, x, v, inverse_mass, radius):
        i, j = overlapping_pairs(x, radius)
        if i.size == 0:
            return
        wi, wj = inverse_mass[i], inverse_mass[j]
        w = wi + wj
        live = w > 0
        i, j, wi, wj, w = i[live], j[live], wi[live], wj[live], w[live]
        d = x[i] - x[j]
        distance = np.sqrt(np.einsum("ij,ij->i", d, d))
        n = d / np.maximum(distance, 1e-12)[:, None]
        n[distance < 1e-12] = (0.0, 1.0, 0.0)  # coincident centres: part them vertically
        depth = radius[i] + radius[j] - distance
        closing = np.einsum("ij,ij->i", v[i] - v[j], n)
        impulse = np.where(closing < 0, -(1.0 + self.restitution) * closing / w, 0.0)
        push = (depth / w)[:, None] * n
        kick = impulse[:, None] * n
        count = len(x)
        for axis in range(3):
            x[:, axis] += np.bincount(i, push[:, axis] * wi, count)
            x[:, axis] -= np.bincount(j, push[:, axis] * wj, count)
            v[:, axis] += np.bincount(i, kick[:, axis] * wi, count)
            v[:, axis] -= np.bincount(j, kick[:, axis] * wj, count)
