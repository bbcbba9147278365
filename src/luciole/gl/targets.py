"""Offscreen render targets: colour + depth textures, with optional multisampling."""

from __future__ import annotations

import contextlib

import moderngl
import numpy as np

from luciole.errors import RendererReleasedError, ValidationError


class SceneTarget:
    """Where the scene pass draws: a colour texture and a depth texture.

    With ``samples > 1`` drawing goes to multisampled renderbuffers that :meth:`resolve`
    blits into the textures. The colour is RGBA8 linear; with ``srgb_output`` it is RGBA16F
    (so effects work on linear values without 8-bit banding) and the renderer encodes the
    final image into ``encoded`` (RGBA8 sRGB). With ``hdr`` the colour is RGBA16F too, holds
    values above 1, and the renderer writes the exposed, tone-mapped (and possibly encoded)
    image into ``encoded``. :attr:`final` is what is read back.
    """

    def __init__(self, ctx: moderngl.Context, width: int, height: int, samples: int = 0,
                 srgb_output: bool = False, hdr: bool = False):  # fmt: skip
        self.ctx = ctx
        self.size = (width, height)
        self.samples = samples
        self.hdr = hdr  # unclamped RGBA16F, exposed and tone mapped into ``encoded``
        srgb_output = srgb_output or hdr
        dtype = "f2" if srgb_output else "f1"
        self.color = ctx.texture((width, height), 4, dtype=dtype)
        self.depth = ctx.depth_texture((width, height))
        self.resolved = ctx.framebuffer(color_attachments=[self.color], depth_attachment=self.depth)
        self.encoded_color = self.encoded = None
        if srgb_output:
            self.encoded_color = ctx.texture((width, height), 4)
            self.encoded = ctx.framebuffer(color_attachments=[self.encoded_color])
        self._ms_color = self._ms_depth = None
        if samples > 1:
            self._ms_color = ctx.renderbuffer((width, height), 4, samples=samples, dtype=dtype)
            self._ms_depth = ctx.depth_renderbuffer((width, height), samples=samples)
            self.draw = ctx.framebuffer(
                color_attachments=[self._ms_color], depth_attachment=self._ms_depth
            )
        else:
            self.draw = self.resolved
        self._pack_buffers: list = []  # two pixel-pack buffers for read_rgb_async
        self._pack_tickets = [0, 0]
        self._pack_owners: list[PendingRead | None] = [None, None]  # untaken reads per buffer

    @property
    def final(self) -> moderngl.Framebuffer:
        """The framebuffer holding the finished RGBA8 image (read back, copied to windows)."""
        return self.encoded if self.encoded is not None else self.resolved

    def resolve(self) -> None:
        if self.draw is not self.resolved:
            self.ctx.copy_framebuffer(self.resolved, self.draw)

    def read_rgb(self) -> np.ndarray:
        """The final colour as (H, W, 3) uint8, row 0 at the top."""
        width, height = self.size
        data = self.final.read(components=3, alignment=1)
        return np.frombuffer(data, np.uint8).reshape(height, width, 3)[::-1].copy()

    def read_rgb_async(self) -> PendingRead:
        """Start copying the resolved colour into a pixel-pack buffer; returns a handle.

        Two buffers alternate (double buffering): draw the next frame, then call
        ``result()`` on this handle while the copy of that frame proceeds. Results may be
        taken in any order and any number of reads may be pending: a read whose buffer is
        needed again before its result was taken is fetched into memory first (then that
        read waited for its copy, as :meth:`read_rgb` does).
        """
        width, height = self.size
        if not self._pack_buffers:
            self._pack_buffers = [self.ctx.buffer(reserve=width * height * 3) for _ in range(2)]
        slot = self._pack_tickets.index(min(self._pack_tickets))
        owner = self._pack_owners[slot]
        if owner is not None:
            owner._keep()  # its result not taken yet: moved out of the buffer reused here
        self._pack_tickets[slot] = max(self._pack_tickets) + 1
        self.final.read_into(self._pack_buffers[slot], components=3, alignment=1)
        handle = PendingRead(self, slot, self._pack_tickets[slot])
        self._pack_owners[slot] = handle
        return handle

    def release(self) -> None:
        for buffer in self._pack_buffers:
            buffer.release()
        self._pack_buffers = []
        self._pack_owners = [None, None]
        if self.draw is not self.resolved:
            self.draw.release()
            self._ms_color.release()
            self._ms_depth.release()
        if self.encoded is not None:
            self.encoded.release()
            self.encoded_color.release()
        self.resolved.release()
        self.color.release()
        self.depth.release()


class PendingRead:
    """An image being copied into a pixel-pack buffer by :meth:`SceneTarget.read_rgb_async`."""

    def __init__(self, target: SceneTarget, slot: int, ticket: int):
        self._target, self._slot, self._ticket = target, slot, ticket
        self._data: bytes | None = None  # the pixels, once out of the buffer
        self.current = contextlib.nullcontext  # set by the Renderer: makes its context current

    def result(self) -> np.ndarray:
        """The image as (H, W, 3) uint8, row 0 at the top; waits for the copy to finish.

        Any number of times, in any order of the handles.

        Raises
        ------
        RendererReleasedError
            If the renderer was resized or released before the result was taken.
        """
        if self._data is None:
            with self.current():
                self._keep()
        width, height = self._target.size
        return np.frombuffer(self._data, np.uint8).reshape(height, width, 3)[::-1].copy()

    def _keep(self) -> None:
        """Move the pixels out of the pack buffer (the context is current)."""
        target = self._target
        if self._data is not None:
            return
        if target._pack_owners[self._slot] is not self:
            raise RendererReleasedError(
                "read_async(): the renderer was resized or released before this read's "
                "result() was taken; take each result before resizing or releasing"
            )
        self._data = target._pack_buffers[self._slot].read()
        target._pack_owners[self._slot] = None


def check_samples(ctx: moderngl.Context, samples) -> int:
    """Validate a multisample count: 0 or 1 (off) or a power of two up to the driver's max."""
    try:
        s = int(samples)
    except (TypeError, ValueError):
        raise ValidationError(f"samples: expected an integer, got {samples!r}") from None
    if s < 0 or s != samples or (s > 1 and s & (s - 1)):
        raise ValidationError(f"samples: expected 0, 1, 2, 4, 8 or 16, got {samples!r}")
    if s > ctx.max_samples:
        raise ValidationError(f"samples: this OpenGL driver supports at most {ctx.max_samples}")
    return s
