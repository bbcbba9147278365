"""Draw Dear ImGui (imgui-bundle >= 1.92) with moderngl, and feed it the window's input.

moderngl-window ships an imgui-bundle integration, but (as of moderngl-window 3.1) it still
uses the font-atlas API that Dear ImGui 1.92 removed (``ImFontAtlas.get_tex_data_as_rgba32``):
with any imgui-bundle >= 1.92 it fails with an ``AttributeError`` on start. This module
implements the 1.92 protocol instead: the renderer declares ``RendererHasTextures`` and creates,
updates and destroys the textures ImGui asks for each frame (``platform_io.textures``), which
is how the dynamic font atlas reaches the GPU.
"""

from __future__ import annotations

import ctypes

import moderngl
import numpy as np
from imgui_bundle import imgui

_VERTEX = """
#version 330 core
uniform mat4 u_projection;
in vec2 a_position;
in vec2 a_uv;
in vec4 a_colour;
out vec2 v_uv;
out vec4 v_colour;
void main() {
    v_uv = a_uv;
    v_colour = a_colour;
    gl_Position = u_projection * vec4(a_position, 0.0, 1.0);
}
"""

_FRAGMENT = """
#version 330 core
uniform sampler2D u_texture;
in vec2 v_uv;
in vec4 v_colour;
out vec4 f_colour;
void main() {
    f_colour = v_colour * texture(u_texture, v_uv);
}
"""


class ImGuiRenderer:
    """Owns an ImGui context and draws its frames into a moderngl context's current target.

    Call :meth:`new_frame` (with the window size and elapsed seconds), build the UI with
    ``imgui.*`` calls, then :meth:`render`.
    """

    def __init__(self, ctx: moderngl.Context):
        self.ctx = ctx
        self.imgui_ctx = imgui.create_context()
        imgui.set_current_context(self.imgui_ctx)
        self.io = imgui.get_io()
        self.io.set_ini_filename("")  # no imgui.ini next to the user's scene
        self.io.backend_flags |= imgui.BackendFlags_.renderer_has_textures
        max_size = ctx.info.get("GL_MAX_TEXTURE_SIZE", 4096)
        platform = imgui.get_platform_io()
        platform.renderer_texture_max_width = max_size
        platform.renderer_texture_max_height = max_size
        self._textures: dict[int, moderngl.Texture] = {}
        self._program = ctx.program(vertex_shader=_VERTEX, fragment_shader=_FRAGMENT)
        self._program["u_texture"].value = 0
        self._vbo = ctx.buffer(reserve=imgui.VERTEX_SIZE * 4096, dynamic=True)
        self._ibo = ctx.buffer(reserve=imgui.INDEX_SIZE * 8192, dynamic=True)
        self._vao = ctx.vertex_array(
            self._program,
            [(self._vbo, "2f 2f 4f1", "a_position", "a_uv", "a_colour")],
            index_buffer=self._ibo,
            index_element_size=imgui.INDEX_SIZE,
        )

    # -- frames ------------------------------------------------------------------------------
    def new_frame(self, width: int, height: int, dt: float) -> None:
        imgui.set_current_context(self.imgui_ctx)
        self.io.display_size = imgui.ImVec2(float(width), float(height))
        self.io.display_framebuffer_scale = imgui.ImVec2(1.0, 1.0)
        self.io.delta_time = max(float(dt), 1e-4)
        imgui.new_frame()

    def render(self, framebuffer: moderngl.Framebuffer) -> None:
        """Finish the ImGui frame and draw it over ``framebuffer``."""
        imgui.render()
        draw_data = imgui.get_draw_data()
        self._update_textures()
        width, height = (int(v) for v in self.io.display_size)
        if width <= 0 or height <= 0:
            return
        ctx = self.ctx
        framebuffer.use()
        ctx.viewport = (0, 0, width, height)
        ctx.enable_only(moderngl.BLEND)
        ctx.blend_equation = moderngl.FUNC_ADD
        ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA
        ctx.wireframe = False
        self._program["u_projection"].write(_ortho(width, height))
        for commands in draw_data.cmd_lists:
            self._upload(self._vbo, commands.vtx_buffer, imgui.VERTEX_SIZE)
            self._upload(self._ibo, commands.idx_buffer, imgui.INDEX_SIZE)
            for command in commands.cmd_buffer:
                texture = self._textures.get(command.tex_ref.get_tex_id())
                if texture is None or command.elem_count == 0:
                    continue
                texture.use(0)
                x0, y0, x1, y1 = command.clip_rect
                x0, y0 = max(int(x0), 0), max(int(y0), 0)
                x1, y1 = min(int(x1), width), min(int(y1), height)
                if x1 <= x0 or y1 <= y0:
                    continue
                ctx.scissor = (x0, height - y1, x1 - x0, y1 - y0)
                self._vao.render(
                    moderngl.TRIANGLES, vertices=command.elem_count, first=command.idx_offset
                )
        ctx.scissor = None
        ctx.disable(moderngl.BLEND)

    @staticmethod
    def _upload(buffer: moderngl.Buffer, vector, item_size: int) -> None:
        size = vector.size() * item_size
        if size > buffer.size:
            buffer.orphan(max(size, buffer.size * 2))
        data = (ctypes.c_byte * size).from_address(vector.data_address())
        buffer.write(data)

    # -- the 1.92 texture protocol -----------------------------------------------------------
    def _update_textures(self) -> None:
        for tex in imgui.get_platform_io().textures:
            if tex.status != imgui.ImTextureStatus.ok:
                self._update_texture(tex)

    def _update_texture(self, tex) -> None:
        status = tex.status
        if status == imgui.ImTextureStatus.want_create:
            texture = self.ctx.texture((tex.width, tex.height), 4, _pixels(tex).tobytes())
            texture.filter = (moderngl.LINEAR, moderngl.LINEAR)
            texture.repeat_x = texture.repeat_y = False
            self._textures[texture.glo] = texture
            tex.set_tex_id(texture.glo)
            tex.status = imgui.ImTextureStatus.ok
        elif status == imgui.ImTextureStatus.want_updates:
            texture = self._textures[tex.tex_id]
            pixels = _pixels(tex)
            for r in tex.updates:
                block = np.ascontiguousarray(pixels[r.y : r.y + r.h, r.x : r.x + r.w])
                texture.write(block.tobytes(), viewport=(r.x, r.y, r.w, r.h))
            tex.status = imgui.ImTextureStatus.ok
        elif status == imgui.ImTextureStatus.want_destroy:
            texture = self._textures.pop(tex.tex_id, None)
            if texture is not None:
                texture.release()
            tex.set_tex_id(0)
            tex.status = imgui.ImTextureStatus.destroyed

    def release(self) -> None:
        for texture in self._textures.values():
            texture.release()
        self._textures.clear()
        for obj in (self._vao, self._vbo, self._ibo, self._program):
            obj.release()
        imgui.destroy_context(self.imgui_ctx)

    # -- input (window coordinates, y down) ---------------------------------------------------
    @property
    def wants_mouse(self) -> bool:
        return bool(self.io.want_capture_mouse)

    @property
    def wants_keyboard(self) -> bool:
        return bool(self.io.want_capture_keyboard)

    def mouse_position(self, x: float, y: float) -> None:
        self.io.add_mouse_pos_event(float(x), float(y))

    def mouse_button(self, button: str, down: bool) -> None:
        index = {"left": 0, "right": 1, "middle": 2}.get(button)
        if index is not None:
            self.io.add_mouse_button_event(index, bool(down))

    def mouse_wheel(self, dx: float, dy: float) -> None:
        self.io.add_mouse_wheel_event(float(dx), float(dy))

    def key(self, name: str, down: bool) -> None:
        key = _KEYS.get(name)
        if key is not None:
            self.io.add_key_event(key, bool(down))

    def modifiers(self, shift: bool, ctrl: bool, alt: bool) -> None:
        self.io.add_key_event(imgui.Key.mod_shift, bool(shift))
        self.io.add_key_event(imgui.Key.mod_ctrl, bool(ctrl))
        self.io.add_key_event(imgui.Key.mod_alt, bool(alt))

    def text(self, char: str) -> None:
        for c in char:
            self.io.add_input_character(ord(c))


def _pixels(tex) -> np.ndarray:
    """The texture's RGBA8 pixels as an (H, W, 4) array (a view, no copy)."""
    return np.asarray(tex.get_pixels_array()).reshape(tex.height, tex.width, 4)


def _ortho(width: int, height: int) -> bytes:
    # Pixels (y down) to clip space, column-major.
    m = np.array(
        [
            [2.0 / width, 0.0, 0.0, -1.0],
            [0.0, -2.0 / height, 0.0, 1.0],
            [0.0, 0.0, -1.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
        ],
        dtype=np.float32,
    )
    return np.ascontiguousarray(m.T).tobytes()


_KEYS = {
    "tab": imgui.Key.tab,
    "left": imgui.Key.left_arrow,
    "right": imgui.Key.right_arrow,
    "up": imgui.Key.up_arrow,
    "down": imgui.Key.down_arrow,
    "page_up": imgui.Key.page_up,
    "page_down": imgui.Key.page_down,
    "home": imgui.Key.home,
    "end": imgui.Key.end,
    "delete": imgui.Key.delete,
    "backspace": imgui.Key.backspace,
    "space": imgui.Key.space,
    "enter": imgui.Key.enter,
    "escape": imgui.Key.escape,
    "minus": imgui.Key.minus,
    "period": imgui.Key.period,
    "a": imgui.Key.a,
    "c": imgui.Key.c,
    "v": imgui.Key.v,
    "x": imgui.Key.x,
    "z": imgui.Key.z,
}
