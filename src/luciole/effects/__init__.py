"""Stylized effects as pure data: outlines, fog, the underwater look, the post chain.

The renderer (:mod:`luciole.gl.passes`) turns them into GL passes; nothing here touches
the GPU. Every numeric parameter is keyframable through :class:`~luciole.animation.Animatable`.
"""

from luciole.effects.chain import STAGES, PostChain
from luciole.effects.fog import FOG_MODES, Fog
from luciole.effects.outline import MAX_OUTLINE_WIDTH, OUTLINE_METHODS, Outline
from luciole.effects.underwater import UnderwaterFog

__all__ = [
    "FOG_MODES",
    "MAX_OUTLINE_WIDTH",
    "OUTLINE_METHODS",
    "STAGES",
    "Fog",
    "Outline",
    "PostChain",
    "UnderwaterFog",
]
