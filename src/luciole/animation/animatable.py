"""The mixin every animatable object (node, material, scene) inherits.

Placeholder until the animation issue lands: it only records that an object has no tracks.
"""

from __future__ import annotations


class Animatable:
    """An object whose numeric properties can be driven by keyframe tracks."""

    def evaluate_animation(self, time: float) -> None:
        """Write the value of every track of this object at ``time`` into its properties."""
