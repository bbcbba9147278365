"""Keyframe animation: interpolation, tracks and the mixin that animatable objects share."""

from luciole.animation.animatable import Animatable

__all__ = ["Animatable"]
