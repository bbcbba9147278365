"""Keyframe animation: interpolation, tracks and the mixin that animatable objects share.

Pure data and NumPy; see :mod:`luciole.animation.interpolation` for the time rules and the
interpolation equations.
"""

from luciole.animation.animatable import Animatable
from luciole.animation.evaluate import (
    animatables,
    animation_duration,
    evaluate_frame,
    evaluate_scene,
    scene_time,
)
from luciole.animation.interpolation import INTERPOLATIONS, LOOPS
from luciole.animation.track import Track

__all__ = [
    "INTERPOLATIONS",
    "LOOPS",
    "Animatable",
    "Track",
    "animatables",
    "animation_duration",
    "evaluate_frame",
    "evaluate_scene",
    "scene_time",
]
