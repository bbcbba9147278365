"""What the window draws over the scene: text boxes and light gizmos (moderngl).

The scene itself is always drawn by :class:`luciole.gl.renderer.Renderer`; this module only
adds the viewer's own marks on top, after the scene picture has been copied to the screen.
"""

from __future__ import annotations

import moderngl
import numpy as np

from luciole.viewer.gizmos import Gizmos

_IMAGE_VERTEX = """
#version 330 core
uniform vec4 u_rect;  // x0, y0, x1, y1 in clip space
in vec2 a_corner;     // (0, 0) top left ... (1, 1) bottom right
out vec2 v_uv;
void main() {
    v_uv = a_corner;
    gl_Position = vec4(mix(u_rect.xy, u_rect.zw, a_corner), 0.0, 1.0);
}
"""

_IMAGE_FRAGMENT = """
#version 330 core
uniform sampler2D u_image;
in vec2 v_uv;
out vec4 f_colour;
void main() {
    f_colour = texture(u_image, v_uv);
}
"""

_GIZMO_VERTEX = """
#version 330 core
uniform mat4 u_view_projection;
uniform float u_point_size;
in vec3 a_position;
in vec3 a_colour;
out vec3 v_colour;
void main() {
    v_colour = a_colour;
    gl_Position = u_view_projection * vec4(a_position, 1.0);
    gl_PointSize = u_point_size;
}
"""

_GIZMO_FRAGMENT = """
#version 330 core
uniform bool u_round;
in vec3 v_colour;
out vec4 f_colour;
void main() {
    if (u_round) {
        // A disc with a dark rim, readable on light and dark backgrounds.
        float r = length(gl_PointCoord - vec2(0.5)) * 2.0;
        if (r > 1.0) discard;
        f_colour = vec4(r > 0.7 ? vec3(0.05) : v_colour, 1.0);
    } else {
        f_colour = vec4(v_colour, 1.0);
    }
}
"""


class OverlayPainter:
    """Draws RGBA images at pixel positions and light gizmos over a framebuffer."""

    def __init__(self, ctx: moderngl.Context):
        self.ctx = ctx
        self._image_program = ctx.program(
            vertex_shader=_IMAGE_VERTEX, fragment_shader=_IMAGE_FRAGMENT
        )
        corners = np.array([0, 0, 1, 0, 0, 1, 1, 1], dtype=np.float32)
        self._corners = ctx.buffer(corners.tobytes())
        self._image_vao = ctx.vertex_array(self._image_program, [(self._corners, "2f", "a_corner")])
        self._textures: dict[str, moderngl.Texture] = {}
        self._gizmo_program = ctx.program(
            vertex_shader=_GIZMO_VERTEX, fragment_shader=_GIZMO_FRAGMENT
        )
        self._gizmo_buffer = ctx.buffer(reserve=4096, dynamic=True)
        self._gizmo_vao = ctx.vertex_array(
            self._gizmo_program, [(self._gizmo_buffer, "3f 3f", "a_position", "a_colour")]
        )

    def set_image(self, key: str, image: np.ndarray | None) -> None:
        """Upload ``image`` ((H, W, 4) uint8 RGBA, row 0 at the top) into slot ``key``
        (None empties the slot). Call it when the content changes, not every frame."""
        old = self._textures.pop(key, None)
        if old is not None:
            old.release()
        if image is None:
            return
        h, w = image.shape[:2]
        texture = self.ctx.texture((w, h), 4, np.ascontiguousarray(image, np.uint8).tobytes())
        texture.filter = (moderngl.NEAREST, moderngl.NEAREST)
        self._textures[key] = texture

    def image_size(self, key: str) -> tuple[int, int] | None:
        texture = self._textures.get(key)
        return None if texture is None else texture.size

    def draw_image(self, framebuffer, key: str, x: int, y: int) -> None:
        """Blend slot ``key``'s image with its top-left corner at pixel ``(x, y)`` (y down)."""
        texture = self._textures.get(key)
        if texture is None:
            return
        w, h = texture.size
        fw, fh = framebuffer.size
        x0, y0 = 2.0 * x / fw - 1.0, 1.0 - 2.0 * y / fh
        x1, y1 = 2.0 * (x + w) / fw - 1.0, 1.0 - 2.0 * (y + h) / fh
        framebuffer.use()
        self.ctx.viewport = (0, 0, fw, fh)
        self.ctx.enable_only(moderngl.BLEND)
        self.ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA
        texture.use(0)
        self._image_program["u_image"].value = 0
        self._image_program["u_rect"].value = (x0, y0, x1, y1)
        self._image_vao.render(moderngl.TRIANGLE_STRIP)
        self.ctx.disable(moderngl.BLEND)

    def gizmos(self, framebuffer, gizmos: Gizmos, view_projection: np.ndarray) -> None:
        """Draw the light markers (always on top of the scene)."""
        if len(gizmos.points) == 0:
            return
        fw, fh = framebuffer.size
        framebuffer.use()
        self.ctx.viewport = (0, 0, fw, fh)
        self.ctx.enable_only(moderngl.PROGRAM_POINT_SIZE)
        self._gizmo_program["u_view_projection"].write(
            np.ascontiguousarray(view_projection.T, np.float32).tobytes()
        )
        lines = np.hstack([gizmos.lines, gizmos.line_colours]).astype(np.float32)
        points = np.hstack([gizmos.points, gizmos.point_colours]).astype(np.float32)
        data = np.concatenate([lines, points]).tobytes()
        if len(data) > self._gizmo_buffer.size:
            self._gizmo_buffer.orphan(len(data) * 2)
        self._gizmo_buffer.write(data)
        self._gizmo_program["u_round"].value = False
        if len(lines):
            self._gizmo_vao.render(moderngl.LINES, vertices=len(lines))
        self._gizmo_program["u_round"].value = True
        self._gizmo_program["u_point_size"].value = 14.0
        self._gizmo_vao.render(moderngl.POINTS, vertices=len(points), first=len(lines))
        self.ctx.disable(moderngl.PROGRAM_POINT_SIZE)

    def release(self) -> None:
        for texture in self._textures.values():
            texture.release()
        self._textures.clear()
        for obj in (self._image_vao, self._corners, self._image_program, self._gizmo_vao,
                    self._gizmo_buffer, self._gizmo_program):  # fmt: skip
            obj.release()
