"""One step of the framework's solver: semi-implicit (symplectic) Euler with a fixed ``dt``.

::

    F   = sum of the forces at (x_n, v_n, t_n)
    v'  = v_n + dt F / m          (fixed particles: 1 / m = 0)
    x'  = x_n + dt v'
    (x_{n+1}, v_{n+1}) = the collisions applied to (x', v'), in the order they were added

For a free fall this gives ``x_n = x_0 + n dt v_0 + g dt^2 n (n + 1) / 2`` exactly; for a mass
on a spring it oscillates at ``theta = arccos(1 - (omega dt)^2 / 2)`` per step
(``omega = sqrt(k / m)``), stable for ``omega dt < 2``.
"""

from __future__ import annotations

import numpy as np


def euler_step(x, v, mass, inverse_mass, radius, forces, collisions, time: float, dt: float):
    """Advance ``x`` and ``v`` (float64 (N, 3), modified in place) by one step from ``time``."""
    total = np.zeros_like(x)
    for force in forces:
        force.accumulate(x, v, mass, time, total)
    v += (dt * inverse_mass)[:, None] * total
    x += dt * v
    for collision in collisions:
        collision.resolve(x, v, inverse_mass, radius)
