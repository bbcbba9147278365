"""Running the post-processing chain in its fixed order (see :mod:`luciole.effects.chain`).

The renderer calls, each frame::

    plan = chain.plan(frame, settings)          # pure data: which stages run
    ... scene pass: opaque meshes ...
    chain.draw_in_scene_pass(frame, plan)        # 2. hull outlines, same framebuffer
    ... resolve MSAA ...
    chain.post_process(frame, plan, target)      # 3. screen outlines, 4. fog, then present

Post passes ping-pong between two images of :class:`PostTargets`; the last one is copied
back into the scene target's colour texture ("present"), so :meth:`Renderer.read`,
``read_async`` and ``render_to`` always find the final image in the same place. The scene
target's depth texture is left as the scene pass wrote it. A frame with no effect runs no
extra pass at all: its image is byte-identical to the plain renderer's.
"""

from __future__ import annotations

import moderngl

from luciole.effects import PostChain
from luciole.gl.passes.fog_pass import FogPass
from luciole.gl.passes.fullscreen import FullscreenTriangle
from luciole.gl.passes.hull_outline import HullOutlines
from luciole.gl.passes.post_targets import PostTargets
from luciole.gl.passes.present import present
from luciole.gl.passes.screen_outline import ScreenOutlines
from luciole.gl.programs import ProgramCache
from luciole.gl.surface_draws import SurfaceDraws
from luciole.render.frame_state import FrameState
from luciole.render.pass_plan import EffectPlan, plan_effects


class EffectChain:
    """The GL side of outlines, fog and the underwater look for one renderer."""

    def __init__(self, ctx: moderngl.Context, programs: ProgramCache,
                 surfaces: SurfaceDraws):  # fmt: skip
        self.ctx = ctx
        self.fullscreen = FullscreenTriangle(ctx, programs)
        self.hull = HullOutlines(ctx, programs)
        self.screen = ScreenOutlines(ctx, programs, surfaces, self.fullscreen)
        self.fog = FogPass(self.fullscreen)
        self._targets: PostTargets | None = None
        self.last_plan: EffectPlan | None = None  # the plan of the last frame (for tools)

    @staticmethod
    def plan(frame: FrameState, settings: PostChain) -> EffectPlan:
        return plan_effects(frame, settings)

    def draw_in_scene_pass(self, frame: FrameState, plan: EffectPlan,
                           viewport: tuple[int, int]) -> None:  # fmt: skip
        """Stage 2, into the framebuffer the scene pass is drawing (still bound)."""
        if plan.hull:
            self.hull.draw(plan.hull, frame.view_projection, viewport)

    def post_process(self, frame: FrameState, plan: EffectPlan, target,
                     settings: PostChain) -> None:  # fmt: skip
        """Stages 3 and 4 from ``target`` (a resolved SceneTarget); the result goes back in it."""
        self.last_plan = plan
        if not plan.has_post:
            return
        targets = self._post_targets(target.size, target.color.dtype)
        color, depth = target.color, target.depth
        output = None
        if plan.screen:
            self.screen.apply(frame, plan.screen, settings, color, depth, targets.first)
            color, depth, output = targets.color_a, targets.depth, targets.first_color
        if plan.fog is not None:
            self.fog.apply(frame, plan.fog, color, depth, targets.second)
            output = targets.second
        present(self.ctx, output, target.resolved)

    def _post_targets(self, size: tuple[int, int], dtype: str) -> PostTargets:
        current = self._targets
        if current is None or (current.size, current.dtype) != (size, dtype):
            if current is not None:
                current.release()
            self._targets = PostTargets(self.ctx, size, dtype)
        return self._targets

    def collect_garbage(self) -> None:
        self.hull.collect_garbage()

    def forget_programs(self) -> None:
        """Drop vertex arrays after the programs were rebuilt (their ids may be reused)."""
        self.fullscreen.forget_programs()
        self.hull.forget_programs()

    def release(self) -> None:
        self.fullscreen.release()
        self.hull.release()
        self.screen.release()
        if self._targets is not None:
            self._targets.release()
            self._targets = None
