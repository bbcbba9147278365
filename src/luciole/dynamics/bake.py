"""The bake: every step's positions from time 0, so a frame never depends on render order.

A simulation carries state, so the positions at time ``t`` are those after
``floor(t / dt)`` steps from the initial state, whatever was asked before. The cache keeps
the positions of every step simulated so far (float32, 12 bytes per particle and step, as
Blender's point caches do), the full state (float64 positions and velocities) every
:data:`CHECKPOINT_STEPS` steps to resume from after a change, and the last state to continue
from. :class:`DynamicsBake` is the shippable part (the farm's workers and the web page).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Steps between the full states kept to resume from (after a ControlledForce change).
CHECKPOINT_STEPS = 64


@dataclass(frozen=True)
class DynamicsBake:
    """Positions of a simulation at every step ``0..steps``, plus the state after the last.

    Attributes
    ----------
    dt : float
        Seconds per step.
    positions : (steps + 1, N, 3) float32
        Local-space positions after each step (row 0: the initial positions).
    velocities : (N, 3) float64
        Velocities after the last step (to continue the simulation from).
    last_positions : (N, 3) float64
        Positions after the last step, at full precision.
    """

    dt: float
    positions: np.ndarray
    velocities: np.ndarray
    last_positions: np.ndarray

    @property
    def steps(self) -> int:
        return len(self.positions) - 1

    @property
    def duration(self) -> float:
        return self.steps * self.dt


class StepCache:
    """Positions per step from the initial state, extended on demand by ``advance``."""

    def __init__(self, x0: np.ndarray, v0: np.ndarray):
        self._positions = [x0.astype(np.float32)]
        self._checkpoints = {0: (x0.copy(), v0.copy())}
        self.x = x0.copy()
        self.v = v0.copy()

    @classmethod
    def from_bake(cls, bake: DynamicsBake) -> StepCache:
        cache = cls.__new__(cls)
        cache._positions = list(bake.positions)
        cache._checkpoints = {}
        cache.x = bake.last_positions.copy()
        cache.v = bake.velocities.copy()
        return cache

    @property
    def last_step(self) -> int:
        return len(self._positions) - 1

    def positions(self, step: int) -> np.ndarray:
        return self._positions[step]

    def advance(self, step: int, stepper) -> None:
        """Simulate until ``step`` is cached; ``stepper(x, v, n)`` makes step n -> n + 1."""
        while self.last_step < step:
            n = self.last_step
            stepper(self.x, self.v, n)
            self._positions.append(self.x.astype(np.float32))
            if (n + 1) % CHECKPOINT_STEPS == 0:
                self._checkpoints[n + 1] = (self.x.copy(), self.v.copy())

    def rewind(self, step: int) -> bool:
        """Forget the steps after the last checkpoint at or before ``step``; False if no
        checkpoint is left (a cache loaded from a bake: start again from the initial state)."""
        if step >= self.last_step:
            return True
        usable = [s for s in self._checkpoints if s <= step]
        if not usable:
            return False
        keep = max(usable)
        self._checkpoints = {s: c for s, c in self._checkpoints.items() if s <= keep}
        del self._positions[keep + 1 :]
        x, v = self._checkpoints[keep]
        self.x, self.v = x.copy(), v.copy()
        return True

    def bake(self, dt: float) -> DynamicsBake:
        return DynamicsBake(dt, np.stack(self._positions), self.v.copy(), self.x.copy())
