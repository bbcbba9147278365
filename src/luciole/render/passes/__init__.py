"""Render passes after the scene pass: outlines, fog, the underwater look, presenting.

:class:`~luciole.render.passes.chain.EffectChain` runs them in the order documented in
:mod:`luciole.effects.chain`; :func:`~luciole.render.passes.plan.plan_effects` decides,
without GL, which stages a frame needs.
"""

from luciole.render.passes.chain import EffectChain
from luciole.render.passes.plan import EffectPlan, active_fog, chain_settings, plan_effects

__all__ = ["EffectChain", "EffectPlan", "active_fog", "chain_settings", "plan_effects"]
