"""Render passes after the scene pass: outlines, fog, the underwater look, presenting.

:class:`~luciole.gl.passes.chain.EffectChain` runs them in the order documented in
:mod:`luciole.effects.chain`; :func:`~luciole.render.pass_plan.plan_effects` decides,
without GL, which stages a frame needs.
"""

from luciole.gl.passes.chain import EffectChain

__all__ = ["EffectChain"]
