"""Drawing a frame's batches: one instanced call per batch, with its face-culling state.

On a CPU driver a batch of a few heavy instances is drawn one instance a draw instead, its
instance records in uniforms (:func:`~luciole.render.batching.drawn_apart`); every pass
asks :meth:`SurfaceDraws.vertex_defines` for the batch's program, so all of them draw it
the same way.

Every pass that draws the scene's surfaces (the lit pass, debug targets, the screen-outline
buffers) goes through :class:`SurfaceDraws`, so they rasterize exactly the same fragments.
A batch of a skinned or morphed mesh (``batch.deformed``) gets its joint matrices and morph
weights bound here, for whichever program draws it (compiled with the mesh's
:func:`~luciole.render.surface_variants.deformation_defines`).
"""

from __future__ import annotations

from collections.abc import Callable

import moderngl

from luciole.gl.context import software_renderer
from luciole.gl.deformation import DeformationTextures
from luciole.gl.gpu_cache import GeometryCache
from luciole.gl.instances import InstanceBuffers
from luciole.render.batching import INSTANCE_UNIFORMS_DEFINE, MATERIAL_ROW, DrawBatch, drawn_apart

_ROW_UNIFORMS = (("u_material.ambient", 0, 3), ("u_material.diffuse", 3, 6),
                 ("u_material.specular", 6, 9), ("u_material.shininess", 9, 10))  # fmt: skip


class SurfaceDraws:
    """The geometry cache and the instance buffers of one context, and the draw loop.

    Attributes
    ----------
    draw_apart : bool
        Draw few heavy instances one a draw, their records in uniforms
        (:func:`~luciole.render.batching.drawn_apart`); True on a CPU driver (llvmpipe),
        where it is faster, False on a GPU. Never changes the image.
    """

    def __init__(self, ctx: moderngl.Context, geometries: GeometryCache):
        self.ctx = ctx
        self.draw_apart = software_renderer(ctx)
        self.geometries = geometries
        self.instances = InstanceBuffers(ctx, on_release=geometries.forget_instances)
        self.deformation = DeformationTextures(ctx)

    def apart(self, batch: DrawBatch) -> bool:
        """Whether ``batch`` is drawn one instance a draw this frame."""
        return self.draw_apart and drawn_apart(batch)

    def vertex_defines(self, batch: DrawBatch) -> tuple:
        """What the program of any pass drawing ``batch`` adds for how it is drawn:
        ``INSTANCE_UNIFORMS`` for a batch drawn apart, else nothing."""
        return (INSTANCE_UNIFORMS_DEFINE,) if self.apart(batch) else ()

    def draw(
        self,
        batches: list[DrawBatch],
        program_for: Callable[[DrawBatch], moderngl.Program],
        before: Callable[[moderngl.Program, DrawBatch], None] | None = None,
        blended: bool = False,
    ) -> int:
        """Draw ``batches`` in order into the bound framebuffer; returns the draw calls.

        ``program_for(batch)`` picks each batch's program, ``before(program, batch)`` sets
        its uniforms. Face culling and winding are set per batch and restored after
        (culling off, counter-clockwise front faces). ``blended``: the lit pass's blended
        phase, which draws a transparent InstancedMesh's instances back to front.
        """
        ctx = self.ctx
        culling = None
        calls = 0
        for batch in batches:
            program = program_for(batch)
            if before is not None:
                before(program, batch)
            if batch.deformed is not None:
                self.deformation.bind(program, batch.deformed)
            if batch.cull != culling:
                if batch.cull is None:
                    ctx.disable(moderngl.CULL_FACE)
                else:
                    if culling is None:
                        ctx.enable(moderngl.CULL_FACE)
                    ctx.cull_face = batch.cull
                culling = batch.cull
            # A mirroring matrix turns the winding over: its outward faces are clockwise.
            ctx.front_face = "cw" if batch.mirrored else "ccw"
            if batch.node is not None:
                calls += self._draw_streams(batch, program, blended)
                continue
            if self.apart(batch):
                calls += self._draw_apart(batch, program)
                continue
            instances = self.instances.buffer(batch.key, batch.instances)
            vao = self.geometries.vertex_array(batch.geometry, program, instances)
            vao.render(moderngl.TRIANGLES, instances=batch.count)
            calls += 1
        if culling is not None:
            ctx.disable(moderngl.CULL_FACE)
        ctx.front_face = "ccw"
        return calls

    def _draw_streams(self, batch: DrawBatch, program: moderngl.Program, blended: bool) -> int:
        """An InstancedMesh: a draw per run of visible blocks, its attributes moved to the
        run's first instance and ``u_instance_base`` set to it (the ``instance`` output);
        blended back to front, one draw of its sorted streams."""
        streams, runs, key = batch.instances, batch.runs, batch.key
        if blended and batch.sorted_instances is not None:
            streams, runs, key = batch.sorted_instances, None, (*key, "sorted")
        binding = self.instances.streams(key, streams, int(batch.items[0]))
        vao = self.geometries.vertex_array(batch.geometry, program, binding)
        runs = [(0, len(streams))] if runs is None else runs
        base = program.get("u_instance_base", None)
        for first, count in runs:
            binding[0].attach(vao, program, first)
            if base is not None:
                base.value = float(first)
            vao.render(moderngl.TRIANGLES, instances=count)
        if base is not None:
            base.value = 0.0
        return len(runs)

    def _draw_apart(self, batch: DrawBatch, program: moderngl.Program) -> int:
        """A draw per instance, its record in the ``INSTANCE_UNIFORMS`` uniforms (and its
        material row in ``u_material`` for a batch of several materials)."""
        vao = self.geometries.vertex_array(batch.geometry, program)
        records = batch.instances
        model, normal = program["i_model"], program.get("i_normal_matrix", None)
        item, base = program.get("i_item", None), program.get("u_instance_base", None)
        rows = []
        if batch.material_rows:
            rows = [(program[name], first, last) for name, first, last in _ROW_UNIFORMS
                    if name in program]  # fmt: skip
        for k in range(len(records)):
            record = records[k]
            model.write(record[:16].tobytes())
            if normal is not None:
                normal.write(record[16:25].tobytes())
            if item is not None:
                item.value = float(record[25])
            if base is not None:
                base.value = float(k)
            for uniform, first, last in rows:
                uniform.write(record[MATERIAL_ROW + first : MATERIAL_ROW + last].tobytes())
            vao.render(moderngl.TRIANGLES)
        if base is not None:
            base.value = 0.0
        return len(records)

    def end_frame(self) -> None:
        """Free what the last frames no longer use."""
        self.instances.end_frame()
        self.geometries.collect_garbage()
        self.deformation.collect_garbage()

    def release(self) -> None:
        self.instances.release()
        self.geometries.release()
        self.deformation.release()
