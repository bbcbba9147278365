"""EmitterLights: a small point light carried by each live particle of an emitter."""

from __future__ import annotations

import numpy as np

from luciole.errors import ValidationError
from luciole.scene.emitter import ParticleEmitter
from luciole.scene.lights import PointLight
from luciole.scene.node import Node


class EmitterLights(Node):
    """A group of :class:`~luciole.PointLight` children that follow ``emitter``'s particles.

    Light ``s`` carries the live particle ``k`` with ``k mod count == s`` (``count`` is the
    emitter's :attr:`~luciole.ParticleEmitter.capacity`, so no two live particles share a
    light); it sits at the particle's position and its ambient, diffuse and specular terms
    are those given times the particle's opacity, so lights fade with their particle. A light
    with no particle is disabled. Like the emitter, the lights at time ``t`` depend on ``t``
    alone: they are placed when a frame is evaluated (``render(..., time=t)``).

    Parameters
    ----------
    emitter : ParticleEmitter
        Its ``max_particles`` bounds the lights (required when ``rate * lifetime`` is large:
        more than 256 lights is refused).
    diffuse, specular, ambient, constant, linear, quadratic, range
        As :class:`~luciole.PointLight` (a small ``range`` keeps clustered lighting cheap).
    """

    MAX_LIGHTS = 256

    def __init__(self, emitter: ParticleEmitter, *, diffuse=1.0, specular=0.0, ambient=0.0,
                 constant=1.0, linear=0.0, quadratic=1.0, range=None, **node_kwargs):  # fmt: skip
        super().__init__(**node_kwargs)
        if not isinstance(emitter, ParticleEmitter):
            raise ValidationError(
                f"EmitterLights: expected a ParticleEmitter, got {type(emitter).__name__}"
            )
        count = emitter.capacity
        if count > self.MAX_LIGHTS:
            raise ValidationError(
                f"EmitterLights: the emitter can hold {count} particles at once; give it "
                f"max_particles <= {self.MAX_LIGHTS}"
            )
        self._emitter = emitter
        self._terms = [np.broadcast_to(np.asarray(v, np.float64), 3).copy()
                       for v in (ambient, diffuse, specular)]  # fmt: skip
        self.lights = [
            PointLight(ambient=ambient, diffuse=diffuse, specular=specular, constant=constant,
                       linear=linear, quadratic=quadratic, range=range)
            for _ in np.arange(count)  # (`range` is the lights' range here)
        ]  # fmt: skip
        for light in self.lights:
            light.enabled = False  # until a frame gives it a particle
        self.add(*self.lights)

    @property
    def emitter(self) -> ParticleEmitter:
        return self._emitter

    def evaluate_animation(self, time: float) -> None:
        super().evaluate_animation(time)
        frame = self._emitter.frame_at(time)
        to_local = np.linalg.inv(self.world_matrix)
        local = frame.positions @ to_local[:3, :3].T + to_local[:3, 3]
        slots = frame.ids % len(self.lights)
        carried = np.full(len(self.lights), -1)
        carried[slots] = np.arange(frame.count)
        ambient, diffuse, specular = self._terms
        for light, row in zip(self.lights, carried.tolist(), strict=True):
            if row < 0:
                light.enabled = False
                continue
            alpha = float(frame.colors[row, 3])
            light.enabled = True
            light.translation = local[row]
            light.ambient = ambient * alpha
            light.diffuse = diffuse * alpha
            light.specular = specular * alpha
