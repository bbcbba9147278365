"""Static layers of the shadow atlas: a still light's map redrawn from a kept depth of its
still casters plus its moving ones (Unreal's shadow-map caching for movable lights).

:class:`StaticLayers` holds a second depth texture of the atlas's size, allocated the first
time a still light has a moving caster. For a view to redraw (its signature changed):

* the light moved (its volume differs from the one the square last held), or none or all
  of the view's casters are moving, or the depth copy is not available: the whole view is
  drawn, as before;
* otherwise the still casters are drawn into the view's square of the static texture if what
  it holds differs (:func:`~luciole.render.shadow_caching.static_signature`), that square is
  copied into the atlas, and the moving casters are drawn over it.

Which casters move comes from :class:`~luciole.render.shadow_caching.CasterMotion`. The
depth test keeps the nearest depth whatever the draw order and the copy is exact, so a
layered map is the full redraw's, bit for bit.
"""

from __future__ import annotations

import moderngl

from luciole.gl.depth_copy import copy_depth_square, depth_copy_available
from luciole.render.shadow_caching import CasterMotion, static_signature


class StaticLayers:
    """The static depth of each atlas square (see the module docstring).

    Attributes
    ----------
    stats : dict
        Of the last frame: ``shadow_layered_redraws`` (views redrawn as the static layer
        plus the moving casters), ``shadow_static_redraws`` (static layers drawn),
        ``shadow_moving_casters`` and ``shadow_static_casters`` (casters of the redrawn
        views of still lights, by class; a caster in several views counts once).
    """

    def __init__(self, ctx: moderngl.Context):
        self.ctx = ctx
        self.motion = CasterMotion()
        self._texture: moderngl.Texture | None = None
        self._framebuffer: moderngl.Framebuffer | None = None
        self._signatures: list[bytes] = []  # per atlas square: what its static layer holds
        self._view_keys: list[bytes] = []  # per atlas square: the volume it was last drawn for
        self.enabled = depth_copy_available()
        self.stats = _stats(0, 0, set(), set())
        self._frame: list = [0, 0, set(), set()]

    def reset(self, squares: int) -> None:
        """A new atlas allocation: nothing is held."""
        self._signatures = [b""] * squares
        self._view_keys = [b""] * squares
        if self._texture is not None:
            self._release()

    def invalidate(self) -> None:
        self._signatures = [b""] * len(self._signatures)
        self._view_keys = [b""] * len(self._view_keys)

    def begin_frame(self) -> None:
        self.motion.begin_frame()
        self._frame = [0, 0, set(), set()]

    def end_frame(self) -> None:
        self.stats = _stats(*self._frame)

    def redraw(self, square: int, planned, scene, rect, atlas: moderngl.Framebuffer,
               draw) -> None:  # fmt: skip
        """Redraw the view ``planned`` into ``rect`` = (x, y, side) of ``atlas``.

        ``draw(casters, slot)`` draws those casters' depth into the bound framebuffer and
        viewport (the shadow pass's :meth:`draw_depth` for this view)."""
        casters = planned.casters
        view_key = planned.view.key()
        still = self._view_keys[square] == view_key
        self._view_keys[square] = view_key
        # Every redrawn view's casters are observed, so a caster's first move is seen.
        moving = self.motion.moving(casters, scene) if self.enabled else None
        # A layer pays only with casters on both sides: all moving, the copy would be waste.
        if not still or moving is None or not moving.any() or moving.all():
            _clear_and_draw(self.ctx, atlas, rect, lambda: draw(casters, ("atlas",) + rect[:2]))
            return
        self._frame[2].update(casters[moving].tolist())
        self._frame[3].update(casters[~moving].tolist())
        signature = static_signature(view_key, casters, moving, scene)
        if self._signatures[square] != signature:
            layer = self._layer(atlas.size)
            static = casters[~moving]
            _clear_and_draw(self.ctx, layer, rect, lambda: draw(static, ("static",) + rect[:2]))
            self._signatures[square] = signature
            self._frame[1] += 1
        copy_depth_square(self._framebuffer, atlas, rect)
        self.ctx.viewport = (rect[0], rect[1], rect[2], rect[2])
        draw(casters[moving], ("moving",) + rect[:2])
        self._frame[0] += 1

    def memory(self) -> int:
        """Bytes of the static texture (0 until a layer is drawn)."""
        if self._texture is None:
            return 0
        width, height = self._texture.size
        return width * height * 4

    def _layer(self, size) -> moderngl.Framebuffer:
        if self._texture is None or self._texture.size != tuple(size):
            self._release()
            self._texture = self.ctx.depth_texture(tuple(size))
            self._framebuffer = self.ctx.framebuffer(depth_attachment=self._texture)
        return self._framebuffer

    def _release(self) -> None:
        if self._framebuffer is not None:
            self._framebuffer.release()
        if self._texture is not None:
            self._texture.release()
        self._framebuffer = self._texture = None
        self._signatures = [b""] * len(self._signatures)

    def release(self) -> None:
        self._release()


def _clear_and_draw(ctx, framebuffer: moderngl.Framebuffer, rect, draw) -> None:
    x, y, side = rect
    framebuffer.use()
    ctx.viewport = (x, y, side, side)
    framebuffer.clear(depth=1.0, viewport=(x, y, side, side))
    draw()


def _stats(layered: int, static: int, moving: set, still: set) -> dict:
    return {
        "shadow_layered_redraws": layered,
        "shadow_static_redraws": static,
        "shadow_moving_casters": len(moving),
        "shadow_static_casters": len(still),
    }
