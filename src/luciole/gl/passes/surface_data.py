"""The surface data pass: the world position, normal, uv and draw item of every pixel, as
float32.

Rendered with the same vertex program, batches, culling and rasterization as the lit
image, single-sampled (each value is the surface at the pixel's centre, never an average). Two
users:

* the parity tests shade them on the CPU (:mod:`luciole.gl.debug_targets`,
  :func:`luciole.reference.debug_shading.shade_debug_targets`) and must reproduce the GPU's lit
  pixels: this is how the shaders are checked against the NumPy reference;
* the renderer's data outputs (``render(..., outputs=("depth", "normal", "id"))``, ``pick``)
  are derived from them by :mod:`luciole.render.surface_outputs`.
"""

from __future__ import annotations

import moderngl
import numpy as np

from luciole.gl.material_binders import apply_material_uniforms
from luciole.gl.passes.node_data import draw_node_items
from luciole.gl.uniforms import matrix_bytes
from luciole.render.frame_state import FrameState
from luciole.render.material_uniforms import diffuse_map_uniforms
from luciole.render.node_items import NodeItems, plan_node_items
from luciole.render.surface_outputs import Pick, check_pixel, data_outputs, pick_result
from luciole.render.surface_variants import deformation_defines

#: the float32 RGBA attachments of the data pass, in location order (debug_surface.frag)
ATTACHMENTS = ("position", "normal", "uv")


class SurfaceDataTarget:
    """The float32 framebuffer of the data pass, kept by a renderer between frames.

    ``position`` holds the world position and, in ``w``, the draw-item index (-1 where no
    surface is); ``normal`` the unit world-space normal the lit programs shade (facing the
    camera on back faces); ``uv`` the texture coordinates. Where no surface is, every
    attachment holds (0, 0, 0, -1).
    """

    def __init__(self, ctx: moderngl.Context, width: int, height: int):
        self.ctx = ctx
        self.size = (width, height)
        self.textures = [ctx.texture((width, height), 4, dtype="f4") for _ in ATTACHMENTS]
        self.depth = ctx.depth_texture((width, height))
        self.fbo = ctx.framebuffer(color_attachments=self.textures, depth_attachment=self.depth)

    def draw(self, renderer, frame: FrameState, pixel: tuple[int, int] | None = None,
             extras: NodeItems | None = None) -> None:  # fmt: skip
        """Draw ``frame``'s batches, then ``extras`` (its points and lines, items after the
        meshes'); only the pixel ``(x, y)`` (GL's origin, bottom-left) when given (a pick),
        the whole target otherwise."""
        ctx = self.ctx
        width, height = self.size
        plain = renderer.programs.get("surface.vert", "debug_surface.frag")
        view_projection = matrix_bytes(frame.view_projection)
        prepared: set[int] = set()

        def program_for(batch) -> moderngl.Program:
            vertex = () if batch.deformed is None else deformation_defines(batch.deformed)
            vertex += renderer.surfaces.vertex_defines(batch)
            if not cuts_out(batch.material) and not vertex:
                return plain
            defines = dict(vertex) | ({"ALPHA_CUTOUT": 1} if cuts_out(batch.material) else {})
            return renderer.programs.get("surface.vert", "debug_surface.frag", defines)

        def before(program: moderngl.Program, batch) -> None:
            if program.glo not in prepared:
                prepared.add(program.glo)
                program["u_view_projection"].write(view_projection)
            if program is not plain and cuts_out(batch.material):
                uniforms = diffuse_map_uniforms(batch.material)
                apply_material_uniforms(program, uniforms, renderer.textures, None)

        self.fbo.use()
        ctx.viewport = (0, 0, width, height)
        ctx.enable_only(moderngl.DEPTH_TEST)
        ctx.depth_func = "<"
        region = None if pixel is None else (pixel[0], pixel[1], 1, 1)
        try:
            self.fbo.scissor = region
            self.fbo.clear(0.0, 0.0, 0.0, -1.0, depth=1.0, viewport=region)
            renderer.surfaces.draw(frame.batches, program_for, before)
            if extras is not None and extras.nodes:
                draw_node_items(renderer, frame, extras, len(frame.draw_items), self.size)
        finally:
            self.fbo.scissor = None

    def read(self, name: str, region: tuple[int, int, int, int] | None = None) -> np.ndarray:
        """Attachment ``name`` as (H, W, 4) float32, row 0 at the top (``region``: x, y,
        width, height in GL's bottom-left convention)."""
        x, y, width, height = region or (0, 0, *self.size)
        data = self.fbo.read(viewport=(x, y, width, height), components=4,
                             attachment=ATTACHMENTS.index(name), dtype="f4")  # fmt: skip
        return np.frombuffer(data, np.float32).reshape(height, width, 4)[::-1]

    def release(self) -> None:
        self.fbo.release()
        for texture in self.textures:
            texture.release()
        self.depth.release()


def cuts_out(material) -> bool:
    """Whether ``material`` discards texels of its diffuse map (``alpha_cutoff``): the data
    pass discards the same ones, so cut-out holes are background there too."""
    return (getattr(material, "texture", None) is not None
            and getattr(material, "alpha_cutoff", None) is not None)  # fmt: skip


def node_items(frame: FrameState) -> NodeItems | None:
    """The frame's points and lines for the data pass (None when it has none)."""
    if not frame.other_nodes:
        return None
    return plan_node_items(frame.other_nodes, frame.view)


class SurfaceDataPass:
    """A renderer's data pass: its :class:`SurfaceDataTarget` (made on first use, at the
    renderer's size, kept between frames) and what is derived from it."""

    def __init__(self, renderer):
        self.renderer = renderer
        self._target: SurfaceDataTarget | None = None

    def target(self) -> SurfaceDataTarget:
        """The target at the renderer's current size."""
        size = self.renderer.size
        if self._target is None or self._target.size != size:
            self.release()
            self._target = SurfaceDataTarget(self.renderer.ctx, *size)
        return self._target

    def outputs(self, frame: FrameState, names) -> dict:
        """The data outputs ``names`` (no ``color``) of ``frame`` (see :mod:`.surface_outputs`)."""
        target = self.target()
        extras = node_items(frame)
        target.draw(self.renderer, frame, extras=extras)
        return data_outputs(names, target.read("position"), target.read("normal"), frame,
                            extras)  # fmt: skip

    def pick(self, frame: FrameState, x, y) -> Pick | None:
        """What ``frame`` shows at column ``x``, row ``y`` from the top (one pixel drawn)."""
        target = self.target()
        width, height = target.size
        column, row = check_pixel(x, y, (width, height))
        gl_pixel = (column, height - 1 - row)  # GL counts rows from the bottom
        extras = node_items(frame)
        target.draw(self.renderer, frame, pixel=gl_pixel, extras=extras)
        region = (*gl_pixel, 1, 1)
        position, normal = target.read("position", region), target.read("normal", region)
        return pick_result(frame, (column, row), position[0, 0], normal[0, 0], extras)

    def release(self) -> None:
        if self._target is not None:
            self._target.release()
            self._target = None
