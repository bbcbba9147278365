"""Screen-space outlines: edges found in per-frame surface buffers, drawn as lines.

Three steps, each one program:

1. ``outline_surface.frag`` draws every visible mesh (outlined or not: occluders count) into
   :class:`SurfaceTargets`: view-space normal, linear view depth ``z``, object id (draw item
   index + 1; 0 is the background) and window depth.
2. ``outline_edges.frag`` marks inner-edge pixels ``q`` of outlined objects: a 4-neighbour of
   the same object whose normal differs by more than the crease angle while ``q`` is not
   farther (creases), or an inverse-depth ridge ``2/z_q - 1/z_l - 1/z_r > t / z_q`` across
   both neighbours of one axis (a nearer part of the object over a farther part). ``1/z`` is
   affine in screen space on any plane, so flat faces never ridge, however steep.
3. ``outline_screen.frag`` paints pixel ``p`` with the colour of the nearest outlined object
   ``a`` that reaches it: a silhouette (``p`` not in ``a``, not clearly nearer than a pixel
   ``q`` of ``a`` with ``|p - q| <= width(a)``: ``z_q < z_p (1 + t)``, so the line where an
   object stands on a floor is drawn too), or an inner edge (``q`` an edge pixel of ``a``,
   ``|p - q| <= (width(a) - 1) / 2``, ``p`` not in front of ``q``). It also writes the depth
   of ``q`` for the fog pass.

The NumPy reference is :mod:`luciole.reference.outline`.
"""

from __future__ import annotations

import math

import moderngl
import numpy as np

from luciole.effects import Outline, PostChain
from luciole.gl.passes.fullscreen import FullscreenTriangle
from luciole.gl.passes.post_targets import SurfaceTargets, nearest
from luciole.gl.programs import ProgramCache
from luciole.gl.surface_draws import SurfaceDraws
from luciole.gl.uniforms import matrix_bytes
from luciole.render.frame_state import FrameState
from luciole.render.surface_variants import deformation_defines

TABLE_COLUMNS = 256  # outline table texels per row (ids beyond wrap to further rows)
SURFACE_VERTEX = "surface.vert"
SURFACE_FRAGMENT = "outline_surface.frag"

# texture units of the passes (post passes own every unit; no light records are bound)
COLOR_UNIT, DEPTH_UNIT, NORMAL_UNIT, DEPTH_ID_UNIT, TABLE_UNIT, EDGE_UNIT = range(6)


def outline_table(count: int, outlines: dict[int, Outline]) -> np.ndarray:
    """(rows, 256, 4) float32: texel ``id`` = (colour rgb, width px) of draw item ``id - 1``."""
    rows = (count + 1 + TABLE_COLUMNS - 1) // TABLE_COLUMNS
    table = np.zeros((rows * TABLE_COLUMNS, 4), np.float32)
    for index, outline in outlines.items():
        table[index + 1, :3] = outline.color
        table[index + 1, 3] = outline.width
    return table.reshape(rows, TABLE_COLUMNS, 4)


class ScreenOutlines:
    """The three steps above, their targets and the outline table texture."""

    def __init__(self, ctx: moderngl.Context, programs: ProgramCache,
                 surfaces: SurfaceDraws, fullscreen: FullscreenTriangle):  # fmt: skip
        self.ctx = ctx
        self.programs = programs
        self.surfaces = surfaces
        self.fullscreen = fullscreen
        self.targets: SurfaceTargets | None = None
        self._table: moderngl.Texture | None = None
        self._table_bytes: bytes | None = None

    def apply(self, frame: FrameState, outlines: dict[int, Outline], chain: PostChain,
              color: moderngl.Texture, depth: moderngl.Texture,
              destination: moderngl.Framebuffer) -> None:  # fmt: skip
        """Draw the outlines over ``color``; write colour and depth into ``destination``."""
        size = color.size
        if self.targets is None or self.targets.size != size:
            if self.targets is not None:
                self.targets.release()
            self.targets = SurfaceTargets(self.ctx, size)
        self._draw_surfaces(frame)
        self._upload_table(len(frame.draw_items), outlines)
        targets = self.targets
        crease_cos = math.cos(math.radians(chain.crease_angle))

        edges = self.fullscreen.program("outline_edges.frag")
        self._bind_buffers(edges)
        edges["u_depth_threshold"].value = float(chain.depth_threshold)
        edges["u_crease_cos"].value = crease_cos
        self.fullscreen.draw(edges, targets.edge_buffer)

        composite = self.fullscreen.program("outline_screen.frag")
        self._bind_buffers(composite)
        color.use(COLOR_UNIT)
        depth.use(DEPTH_UNIT)
        targets.edges.use(EDGE_UNIT)
        composite["u_color"].value = COLOR_UNIT
        composite["u_depth"].value = DEPTH_UNIT
        composite["u_edges"].value = EDGE_UNIT
        composite["u_radius"].value = int(math.ceil(max(o.width for o in outlines.values())))
        composite["u_depth_threshold"].value = float(chain.depth_threshold)
        self.fullscreen.draw(composite, destination)

    def _bind_buffers(self, program: moderngl.Program) -> None:
        targets = self.targets
        targets.normal.use(NORMAL_UNIT)
        targets.depth_id.use(DEPTH_ID_UNIT)
        self._table.use(TABLE_UNIT)
        for name, unit in (("u_surface_normal", NORMAL_UNIT),
                           ("u_surface_depth_id", DEPTH_ID_UNIT),
                           ("u_outline_table", TABLE_UNIT)):  # fmt: skip
            uniform = program.get(name, None)
            if uniform is not None:
                uniform.value = unit

    def _draw_surfaces(self, frame: FrameState) -> None:
        ctx = self.ctx
        framebuffer = self.targets.surfaces
        framebuffer.use()
        ctx.viewport = (0, 0, *framebuffer.size)
        framebuffer.clear(0.0, 0.0, 0.0, 0.0, depth=1.0)
        ctx.enable_only(moderngl.DEPTH_TEST)
        ctx.depth_func = "<"
        prepared: dict[tuple, moderngl.Program] = {}

        def program_for(batch) -> moderngl.Program:
            defines = () if batch.deformed is None else deformation_defines(batch.deformed)
            defines += self.surfaces.vertex_defines(batch)
            program = prepared.get(defines)
            if program is None:
                program = self.programs.get(SURFACE_VERTEX, SURFACE_FRAGMENT, dict(defines))
                program["u_view_projection"].write(matrix_bytes(frame.view_projection))
                program["u_view"].write(matrix_bytes(frame.view))
                prepared[defines] = program
            return program

        self.surfaces.draw(frame.batches, program_for)

    def _upload_table(self, count: int, outlines: dict[int, Outline]) -> None:
        table = outline_table(count, outlines)
        rows = table.shape[0]
        if self._table is None or self._table.size != (TABLE_COLUMNS, rows):
            if self._table is not None:
                self._table.release()
            self._table = nearest(self.ctx.texture((TABLE_COLUMNS, rows), 4, dtype="f4"))
            self._table_bytes = None
        data = table.tobytes()
        if data != self._table_bytes:
            self._table.write(data)
            self._table_bytes = data

    def release(self) -> None:
        if self.targets is not None:
            self.targets.release()
            self.targets = None
        if self._table is not None:
            self._table.release()
            self._table = None
