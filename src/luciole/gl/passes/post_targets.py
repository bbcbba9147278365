"""The textures post passes read from and write to, created lazily at the render size."""

from __future__ import annotations

import moderngl


def nearest(texture: moderngl.Texture) -> moderngl.Texture:
    """Nearest filtering, no wrapping surprises: post passes read texels with texelFetch."""
    texture.filter = (moderngl.NEAREST, moderngl.NEAREST)
    texture.repeat_x = texture.repeat_y = False
    return texture


class PostTargets:
    """Two images to ping-pong between (RGBA8, or RGBA16F for a float scene target), plus
    an R32F depth the outline pass writes.

    ``first`` has two attachments (colour A, depth copy) so the screen-outline pass can hand
    the fog pass the depth of the lines it drew; ``second`` has colour B; ``first_color`` is
    colour A alone (to present it: blits need matching attachments).
    """

    def __init__(self, ctx: moderngl.Context, size: tuple[int, int], dtype: str = "f1"):
        self.size = size
        self.dtype = dtype
        self.color_a = nearest(ctx.texture(size, 4, dtype=dtype))
        self.color_b = nearest(ctx.texture(size, 4, dtype=dtype))
        self.depth = nearest(ctx.texture(size, 1, dtype="f4"))
        self.first = ctx.framebuffer(color_attachments=[self.color_a, self.depth])
        self.second = ctx.framebuffer(color_attachments=[self.color_b])
        self.first_color = ctx.framebuffer(color_attachments=[self.color_a])

    def release(self) -> None:
        for obj in (
            self.first,
            self.second,
            self.first_color,
            self.color_a,
            self.color_b,
            self.depth,
        ):
            obj.release()


class SurfaceTargets:
    """Per-frame surface buffers of the screen-outline pass (single-sampled).

    ``normal`` RGBA16F (view-space normal), ``depth_id`` RGBA32F (linear depth, object id,
    window depth), their depth buffer, and ``edges`` (R8, inner-edge pixels).
    """

    def __init__(self, ctx: moderngl.Context, size: tuple[int, int]):
        self.size = size
        self.normal = nearest(ctx.texture(size, 4, dtype="f2"))
        self.depth_id = nearest(ctx.texture(size, 4, dtype="f4"))
        self._depth = ctx.depth_renderbuffer(size)
        self.surfaces = ctx.framebuffer(
            color_attachments=[self.normal, self.depth_id], depth_attachment=self._depth
        )
        self.edges = nearest(ctx.texture(size, 1))
        self.edge_buffer = ctx.framebuffer(color_attachments=[self.edges])

    def release(self) -> None:
        for obj in (self.surfaces, self.edge_buffer, self.normal, self.depth_id, self._depth,
                    self.edges):  # fmt: skip
            obj.release()
