"""The arrow keys steer the scene's :class:`~luciole.dynamics.ControlledForce` objects.

Pure functions over the held keys (no window): with a controlled force in the scene, left
and right push along -x / +x and up and down along +y / -y (the system's local space), and
F5 restarts the simulation (the time goes back to 0 and the recorded steering is
forgotten). Each change of direction is recorded with its time, so what was steered replays
the same when the time is moved back.
"""

from __future__ import annotations

import numpy as np

STEER_KEYS: dict[str, tuple[float, float, float]] = {
    "left": (-1.0, 0.0, 0.0),
    "right": (1.0, 0.0, 0.0),
    "up": (0.0, 1.0, 0.0),
    "down": (0.0, -1.0, 0.0),
}


def controlled_forces(scene) -> list:
    """Every ControlledForce of the scene's dynamic systems."""
    from luciole.dynamics import ControlledForce, DynamicSystem

    found = []
    for node in scene.traverse():
        if isinstance(node, DynamicSystem):
            found += [f for f in node.forces if isinstance(f, ControlledForce)]
    return found


def steering_direction(held) -> np.ndarray:
    """The sum of the held arrow keys' directions (zero when none or opposite ones)."""
    total = np.zeros(3)
    for key in held:
        if key in STEER_KEYS:
            total += STEER_KEYS[key]
    return total


def steer(forces, time: float, held) -> None:
    """Set each force to ``strength * direction`` from ``time`` on, where it changes."""
    direction = steering_direction(held)
    for force in forces:
        force.steer(time, direction)


def restart(forces) -> None:
    """Forget the steering of every force (F5)."""
    for force in forces:
        force.clear()
