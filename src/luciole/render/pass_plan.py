"""Which effect stages a frame runs, decided from pure data (no GL; testable on its own)."""

from __future__ import annotations

from dataclasses import dataclass, field

from luciole.effects import Fog, Outline, PostChain, UnderwaterFog
from luciole.errors import ValidationError
from luciole.render.frame_state import DrawItem, FrameState


@dataclass
class EffectPlan:
    """The effects of one frame.

    ``hull``: draw items with a visible hull outline, and the outline; ``screen``: draw item
    index -> visible screen outline; ``fog``: the Fog or UnderwaterFog to apply now, or None.
    """

    hull: list[tuple[DrawItem, Outline]] = field(default_factory=list)
    screen: dict[int, Outline] = field(default_factory=dict)
    fog: Fog | UnderwaterFog | None = None

    @property
    def stages(self) -> tuple[str, ...]:
        """The names of the stages that run (see :data:`luciole.effects.STAGES`)."""
        names = ["scene"]
        if self.hull:
            names.append("hull_outlines")
        if self.screen:
            names.append("screen_outlines")
        if self.fog is not None:
            names.append("fog")
        return tuple(names)

    @property
    def has_post(self) -> bool:
        """Whether any full-screen pass runs after the scene pass."""
        return bool(self.screen) or self.fog is not None


def chain_settings(scene, default: PostChain) -> PostChain:
    """``scene.effects`` when the scene has one, else the renderer's ``default``."""
    chain = getattr(scene, "effects", None)
    if chain is None:
        return default
    if not isinstance(chain, PostChain):
        raise ValidationError(
            f"Scene.effects: expected a luciole PostChain or None, got {type(chain).__name__}"
        )
    return chain


def active_fog(fog, camera_position) -> Fog | UnderwaterFog | None:
    """The fog that applies for a camera at world ``camera_position``.

    An :class:`UnderwaterFog` applies below its level; above it, its ``above`` fog (or none).

    Raises
    ------
    ValidationError
        If ``fog`` is not a Fog, an UnderwaterFog or None.
    """
    if fog is None or isinstance(fog, Fog):
        return fog
    if isinstance(fog, UnderwaterFog):
        return fog if fog.is_underwater(camera_position) else fog.above
    raise ValidationError(
        f"Scene.fog: expected a luciole Fog, UnderwaterFog or None, got {type(fog).__name__}"
    )


def plan_effects(frame: FrameState, chain: PostChain) -> EffectPlan:
    """Collect the outlines of the frame's draw items and the fog that applies.

    Raises
    ------
    ValidationError
        If a mesh's ``outline`` is not an Outline or None (naming the mesh), or
        ``scene.fog`` is not a fog.
    """
    plan = EffectPlan()
    if chain.outlines:
        indices = range(len(frame.draw_items)) if frame.outlined is None else frame.outlined
        for index in indices:  # the frame lists its outlined items: no loop over all meshes
            item = frame.draw_items[index]
            outline = getattr(item.mesh, "outline", None)
            if outline is None:
                continue
            if not isinstance(outline, Outline):
                label = item.mesh.name or type(item.mesh).__name__
                raise ValidationError(
                    f"{label}.outline: expected a luciole Outline or None, "
                    f"got {type(outline).__name__}"
                )
            if not outline.visible:
                continue
            if outline.method == "hull":
                plan.hull.append((item, outline))
            else:
                plan.screen[index] = outline
    fog = active_fog(getattr(frame.scene, "fog", None), frame.camera_position)
    if chain.fog:
        plan.fog = fog
    return plan
