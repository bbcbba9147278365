"""Points, emitters, sprites and lines in the data targets (``depth``, ``normal``, ``id``,
``position``, ``instance``; ``pick``): :mod:`luciole.render.node_items` says what they write.

Drawn after the meshes into the bound data framebuffer, depth tested and written, always as
quads (they cover the pixels ``GL_POINTS`` covers), unsorted and unblended: the nearest
element under a pixel's centre is the one kept, translucent or additive alike, as the data
pass keeps transparent meshes. The buffers are written for the draw and released after it
(outputs and picks are occasional; the colour passes keep theirs).
"""

from __future__ import annotations

import moderngl
import numpy as np

from luciole.gl.passes.lines import line_records
from luciole.gl.passes.points import SPRITE_UNIT
from luciole.gl.uniforms import matrix_bytes, set_uniform
from luciole.render.node_items import NodeItems

_POINT_RECORD = np.dtype([("position", "f4", 3), ("color", "f4", 4), ("size", "f4")])
_POINT_LAYOUT = ("3f 4f 1f/i", "a_position", "a_color", "a_size")
_LINE_LAYOUT = ("3f 3f 4f 4f/i", "a_start", "a_end", "a_start_color", "a_end_color")


def draw_node_items(renderer, frame, items: NodeItems, first_item: int,
                    viewport: tuple[int, int]) -> None:  # fmt: skip
    """Draw ``items`` (item ``first_item + k`` for node ``k``) with ``frame``'s camera."""
    ctx = renderer.ctx
    view_projection = np.asarray(frame.view_projection, np.float64)
    inverse = matrix_bytes(np.linalg.inv(view_projection))
    toward_camera = tuple(float(v) for v in np.asarray(frame.view, np.float64)[2, :3])
    world_to_pixels = float(frame.projection[1, 1]) * viewport[1] / 2.0
    ctx.enable_only(moderngl.DEPTH_TEST)
    item = first_item
    for draw in items.points:
        style = draw.source
        defines = {"POINT_QUADS": 1, "DATA_OUTPUT": 1}
        if style.size_space == "world":
            defines["WORLD_SIZE"] = 1
        if style.shape == "circle":
            defines["CIRCLE"] = 1
        if style.sprite is not None:
            defines["SPRITE"] = 1
            renderer.textures.use(style.sprite, SPRITE_UNIT)
        program = renderer.programs.get("points.vert", "points_data.frag", defines)
        if style.sprite is not None:
            set_uniform(program, "u_sprite", SPRITE_UNIT)
        _common(program, view_projection @ draw.model, draw.model, inverse, viewport,
                toward_camera, item)  # fmt: skip
        set_uniform(program, "u_world_to_pixels", world_to_pixels)
        set_uniform(program, "u_aspect", float(draw.aspect))
        set_uniform(program, "u_opacity", float(draw.opacity))
        records = np.empty(draw.count, _POINT_RECORD)
        records["position"] = draw.positions
        records["color"] = draw.colors
        records["size"] = draw.sizes
        _render(ctx, program, records, _POINT_LAYOUT, draw.count)
        item += 1
    for node in items.lines:
        program = renderer.programs.get("lines.vert", "lines_data.frag", {"DATA_OUTPUT": 1})
        model = node.world_matrix
        _common(program, view_projection @ model, model, inverse, viewport, toward_camera,
                item)  # fmt: skip
        set_uniform(program, "u_width", float(node.width))
        records = line_records(node)
        _render(ctx, program, records, _LINE_LAYOUT, len(records))
        item += 1


def _common(program, mvp, model, inverse: bytes, viewport, toward_camera, item: int) -> None:
    program["u_model_view_projection"].write(matrix_bytes(mvp))
    program["u_model"].write(matrix_bytes(model))
    program["u_inverse_view_projection"].write(inverse)
    set_uniform(program, "u_viewport", (float(viewport[0]), float(viewport[1])))
    set_uniform(program, "u_toward_camera", toward_camera)
    set_uniform(program, "u_item", float(item))


def _render(ctx, program, records: np.ndarray, layout: tuple, count: int) -> None:
    buffer = ctx.buffer(records.tobytes())
    vao = ctx.vertex_array(program, [(buffer, *layout)], skip_errors=True)  # unread colours
    try:
        vao.render(moderngl.TRIANGLE_STRIP, vertices=4, instances=count)
    finally:
        vao.release()
        buffer.release()
