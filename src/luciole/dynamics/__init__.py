"""Physics-based animation (the framework's practical 5): particles, forces, collisions.

>>> from luciole.dynamics import DynamicSystem, Gravity, Damping, Spring, PlaneCollision
"""

from luciole.dynamics.bake import DynamicsBake
from luciole.dynamics.collisions import Collision, ParticleCollision, PlaneCollision
from luciole.dynamics.forces import ControlledForce, Damping, Force, Gravity, Spring
from luciole.dynamics.spring_lines import SpringLines
from luciole.dynamics.system import DynamicSystem

__all__ = [
    "Collision",
    "ControlledForce",
    "Damping",
    "DynamicSystem",
    "DynamicsBake",
    "Force",
    "Gravity",
    "ParticleCollision",
    "PlaneCollision",
    "Spring",
    "SpringLines",
]
