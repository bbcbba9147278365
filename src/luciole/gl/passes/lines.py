"""Draws a frame's :class:`~luciole.Lines` (opaque, depth tested and written)."""

from __future__ import annotations

import weakref

import moderngl
import numpy as np

from luciole.gl.programs import ProgramCache
from luciole.gl.uniforms import matrix_bytes, set_uniform
from luciole.scene.lines import Lines

_RECORD = np.dtype([("start", "f4", 3), ("end", "f4", 3), ("start_color", "f4", 4),
                    ("end_color", "f4", 4)])  # fmt: skip
_LAYOUT = ("3f 3f 4f 4f/i", "a_start", "a_end", "a_start_color", "a_end_color")


def line_records(node: Lines) -> np.ndarray:
    """One record per segment of ``node``: its two ends and their colours."""
    starts, ends = node.segment_ends()
    records = np.empty(len(starts), _RECORD)
    records["start"] = node._points[starts]
    records["end"] = node._points[ends]
    records["start_color"] = node._colors[starts]
    records["end_color"] = node._colors[ends]
    return records


class LinesPass:
    """One instanced draw per Lines node; its buffer is written again when it changes."""

    def __init__(self, ctx: moderngl.Context, programs: ProgramCache):
        self.ctx = ctx
        self.programs = programs
        self._entries: dict[int, tuple] = {}  # id -> (owner ref, version, buffer, vao, glo)
        self._seen: set[int] = set()

    def draw(self, nodes, frame) -> int:
        lines = [n for n in nodes if isinstance(n, Lines) and len(n._points) > 1]
        if not lines:
            return 0
        program = self.programs.get("lines.vert", "lines.frag")
        viewport = self.ctx.viewport[2:]
        set_uniform(program, "u_viewport", (float(viewport[0]), float(viewport[1])))
        self.ctx.enable_only(moderngl.DEPTH_TEST)
        view_projection = frame.view_projection
        for node in lines:
            mvp = view_projection @ node.world_matrix
            program["u_model_view_projection"].write(matrix_bytes(mvp))
            set_uniform(program, "u_width", float(node.width))
            vao, count = self._vao(node, program)
            vao.render(moderngl.TRIANGLE_STRIP, vertices=4, instances=count)
        return len(lines)

    def _vao(self, node: Lines, program: moderngl.Program):
        key = id(node)
        self._seen.add(key)
        entry = self._entries.get(key)
        if entry is not None and entry[0]() is node and entry[1] == node.version and \
                entry[4] == program.glo:  # fmt: skip
            return entry[3], entry[5]
        if entry is not None:
            entry[3].release()
            entry[2].release()
        records = line_records(node)
        buffer = self.ctx.buffer(records.tobytes())
        vao = self.ctx.vertex_array(program, [(buffer, *_LAYOUT)])
        self._entries[key] = (weakref.ref(node), node.version, buffer, vao, program.glo,
                              len(records))  # fmt: skip
        return vao, len(records)

    def end_frame(self) -> None:
        for key in [k for k in self._entries if k not in self._seen]:
            entry = self._entries.pop(key)
            entry[3].release()
            entry[2].release()
        self._seen = set()

    def release(self) -> None:
        for entry in self._entries.values():
            entry[3].release()
            entry[2].release()
        self._entries.clear()
