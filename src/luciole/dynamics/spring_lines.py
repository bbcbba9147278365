"""SpringLines: the springs of a DynamicSystem drawn as line segments that follow it."""

from __future__ import annotations

import numpy as np

from luciole.dynamics.forces import Spring
from luciole.errors import ValidationError
from luciole.scene.lines import Lines


class SpringLines(Lines):
    """Every :class:`~luciole.dynamics.Spring` of ``system`` as a segment between its two
    particles at the frame's time (add it as a child of the system: the same local space).

    Parameters
    ----------
    system : DynamicSystem
    colors : one linear RGB, default light grey
    width : float > 0, pixels
    """

    def __init__(self, system, colors=(0.8, 0.8, 0.8), width: float = 1.0, **node_kwargs):
        from luciole.dynamics.system import DynamicSystem

        if not isinstance(system, DynamicSystem):
            raise ValidationError(
                f"SpringLines: expected a DynamicSystem, got {type(system).__name__}"
            )
        springs = [f for f in system.forces if isinstance(f, Spring)]
        if not springs:
            raise ValidationError("SpringLines: the system has no springs (add them first)")
        self._system = system
        self._ends = np.stack(
            [np.concatenate([s.i for s in springs]), np.concatenate([s.j for s in springs])], axis=1
        ).ravel()
        super().__init__(self._positions_at(0.0), colors, width, segments=True, **node_kwargs)

    def _positions_at(self, time: float) -> np.ndarray:
        return self._system.positions_at(time)[self._ends]

    def evaluate_animation(self, time: float) -> None:
        super().evaluate_animation(time)
        self.points = self._positions_at(time)
