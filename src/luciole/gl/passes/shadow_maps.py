"""The shadow pass: every shadow map of a frame drawn into one depth atlas, before the scene.

Per frame (:meth:`ShadowMaps.update`):

1. plan the maps of the shadow-casting lights (:mod:`~luciole.render.shadow_planning`);
2. place them in the atlas (:mod:`~luciole.render.shadow_atlas`); the atlas texture is
   reallocated (and every map redrawn) only when the list of map sizes changes;
3. fit each map's volume to its light and, for directional lights, to the view;
4. redraw a map only when its signature (volume, casters in reach, their matrices and
   geometry versions) differs from what its atlas square holds; a view with no caster in
   its frustum (a point light's face looking at the sky) is only cleared, once, and stays
   so while it is empty, however the light moves (Filament's empty-face skip); a still
   light whose casters partly move is redrawn from a kept depth of its still casters plus
   the moving ones (:mod:`~luciole.gl.passes.shadow_layers`);
5. write the view records (:mod:`~luciole.render.shadow_records`) to a uniform block and each
   light's first view and view count into its light record.

The lit programs read the atlas through two samplers: a comparison sampler (bilinear 2x2
comparison per tap) and a plain one for the PCSS blocker search (``shadow_sampling.glsl``).
"""

from __future__ import annotations

import moderngl
import numpy as np

from luciole.errors import ValidationError
from luciole.gl.instances import InstanceBuffers
from luciole.gl.passes.shadow_layers import StaticLayers
from luciole.gl.passes.shadow_mask import ShadowMask
from luciole.gl.surface_draws import SurfaceDraws
from luciole.gl.uniforms import matrix_bytes, set_uniform
from luciole.render import visibility
from luciole.render.batching import INSTANCE_UNIFORMS_DEFINE, heavy_and_few, instance_records
from luciole.render.instanced_items import instance_mirroring, instance_streams, visible_runs
from luciole.render.layouts import TEXTURE_UNITS
from luciole.render.light_packing import field_slice
from luciole.render.shadow_atlas import AtlasAllocation, allocate_atlas
from luciole.render.shadow_coverage import caster_rect
from luciole.render.shadow_planning import (
    FitCache,
    SceneMeshes,
    fit_views,
    light_size_value,
    shadow_requests,
)
from luciole.render.shadow_records import (
    SHADOW_MAX_RADIUS_TEXELS,
    SHADOW_RECORD_BYTES,
    pack_shadow_view,
)
from luciole.render.shadow_resolution import TEXELS_PER_PIXEL, SizeMemory, screen_plan
from luciole.render.surface_variants import (
    deformation_defines,
    deformation_signature,
    is_deformed,
)
from luciole.scene.instanced_mesh import InstancedMesh

SHADOW_COMPARE_UNIT = TEXTURE_UNITS["shadow_compare"]
SHADOW_DEPTH_UNIT = TEXTURE_UNITS["shadow_depth"]
SHADOW_BLOCK_BINDING = 1  # uniform-block binding (0: the light records)
MAX_ATLAS_SIDE = 8192
_BLOCK_CAP_BYTES = 65536
_BYTES_PER_TEXEL = 4  # DEPTH_COMPONENT24 is stored in 32 bits


class ShadowMaps:
    """The shadow atlas of one context, its depth programs and its cache of drawn maps.

    Attributes
    ----------
    active : bool
        Whether the last frame had any shadow map (the lit programs then use their
        shadowed variant).
    redraws : int
        Maps drawn since creation (``stats["shadow_redraws"]`` counts the last frame's).
    stats : dict
        Of the last frame: ``shadow_maps`` (views), ``shadow_redraws`` (views drawn),
        ``shadow_empty_views`` (views with no caster: not drawn), ``shadow_skipped_views``
        (views no pixel on screen reads: not drawn), ``shadow_skipped_lights`` (shadowed
        lights whose maps no pixel on screen reads: no map), ``shadow_map_sizes`` (the
        side of each view's map in texels, in view order: from the screen,
        :mod:`~luciole.render.shadow_resolution`), ``shadow_layered_redraws``,
        ``shadow_static_redraws``, ``shadow_moving_casters``, ``shadow_static_casters``
        (:class:`~luciole.gl.passes.shadow_layers.StaticLayers`), ``shadow_atlas`` ((width,
        height) or None), ``shadow_memory_bytes``, ``shadow_scale`` (how much the maps were
        shrunk to fit), ``shadow_ms``.

    Casters are drawn with the surfaces' geometry cache and joint matrices, and, like the
    surfaces, few heavy ones one a draw where ``surfaces.draw_apart`` says so
    (:class:`~luciole.gl.surface_draws.SurfaceDraws`).
    """

    def __init__(self, ctx: moderngl.Context, programs, surfaces: SurfaceDraws):
        self.ctx = ctx
        self._programs = programs
        self._surfaces = surfaces
        self._deformation = surfaces.deformation  # joint matrices and morph deltas
        self._geometries = geometries = surfaces.geometries
        self._instances = InstanceBuffers(ctx, on_release=geometries.forget_instances)
        limit = int(ctx.info.get("GL_MAX_UNIFORM_BLOCK_SIZE", 16384))
        self.capacity = min(limit, _BLOCK_CAP_BYTES) // SHADOW_RECORD_BYTES
        self._block = ctx.buffer(reserve=self.capacity * SHADOW_RECORD_BYTES)
        self._block_data = b""
        self._allocation: AtlasAllocation | None = None
        self._requested: tuple = ()
        self._texture: moderngl.Texture | None = None
        self._framebuffer: moderngl.Framebuffer | None = None
        self._compare = ctx.sampler(
            filter=(moderngl.LINEAR, moderngl.LINEAR), compare_func="<=", repeat_x=False,
            repeat_y=False,
        )  # fmt: skip
        self._depth = ctx.sampler(
            filter=(moderngl.NEAREST, moderngl.NEAREST), compare_func="", repeat_x=False,
            repeat_y=False,
        )  # fmt: skip
        self._signatures: list[bytes] = []  # per atlas square, what it holds
        #: per light, its last views and records and what they were made from (_plan_key)
        self._plans: dict[int, tuple] = {}
        self._fits = FitCache()
        self._layers = StaticLayers(ctx)  # still lights' maps with moving casters
        self.mask = ShadowMask(ctx)  # still lights' factors per pixel (the lit pass's)
        self.active = False
        self.redraws = 0
        self._sides = SizeMemory()
        #: texels per screen pixel across each map's shadowed region (None: every map at
        #: its ``Shadow.map_size``); see :mod:`~luciole.render.shadow_resolution`
        self.texels_per_pixel: float | None = TEXELS_PER_PIXEL
        #: leave undrawn the maps no pixel on screen reads (False: draw every map)
        self.skip_unseen = True
        #: leave out of a map the flat casters that shadow nothing in it (a floor with
        #: nothing beneath: :mod:`~luciole.render.caster_shapes`; False: every caster)
        self.leave_out_flat = True
        #: skip the filter's taps outside the rect of each map's casters, where they would
        #: all read the far depth (:mod:`~luciole.render.shadow_coverage`; False: always)
        self.gate_lookups = True
        #: keep a map's size while the screen rule wavers across a power of two (an
        #: interactive session); frames then depend on what this renderer drew before
        self.hysteresis = False
        self.stats: dict = _stats(0, 0, None, 0, 1, 0.0, 0, ())

    def update(self, frame, scene_meshes: SceneMeshes | None, viewport=None) -> None:
        """Plan, place, fit and redraw the frame's maps; fill the light records' shadow
        fields (before the lights are uploaded). ``viewport``: the frame's (width, height)
        in pixels, which sizes the maps (None: every map at its ``map_size``)."""
        import time

        start = time.perf_counter()
        packed = frame.lights
        plans = []
        if scene_meshes is not None:
            plans = shadow_requests(packed, scene_meshes, frame.view, frame.projection, self._fits)
        names = [(what, id(plan.light)) for plan in plans for what in ("range", "cascades")]
        self._fits.keep_only(names)
        self._sides.keep_only([plan.light for plan in plans])
        skipped_lights = 0
        self._sides.hysteresis = self.hysteresis
        if plans:
            plans, skipped_lights = screen_plan(
                plans, packed, scene_meshes, frame.view, frame.projection, viewport or (1, 1),
                self._sides, self._fits, self.texels_per_pixel if viewport else None,
                self.skip_unseen,
            )  # fmt: skip
        self.active = bool(plans)
        if not plans:
            self.stats = _stats(0, 0, self._size(), self._memory(), 1, 0.0, 0, ())
            self.stats["shadow_skipped_lights"] = skipped_lights
            return
        requested = tuple(size for plan in plans for size in plan.sizes)
        if requested != self._requested:
            self._reallocate(requested)
        allocation = self._allocation
        rects = allocation.rects
        width, height = allocation.width, allocation.height
        records, redrawn, empty, skipped, square = [], 0, 0, 0, 0
        self._layers.begin_frame()
        held = {}
        volatile = _volatile_key(scene_meshes)
        for plan in plans:
            count = len(plan.sizes)
            sizes = [rects[square + k][2] for k in range(count)]
            settings = plan.light.shadow
            key = _plan_key(plan, packed, sizes, rects[square : square + count], (width, height),
                            volatile, (self.leave_out_flat, self.gate_lookups))  # fmt: skip
            kept = self._plans.get(id(plan.light))
            if kept is not None and kept[0] is scene_meshes and kept[1] == key:
                plan.views, view_records = kept[2], kept[3]  # nothing it depends on changed
            else:
                fit_views(plan, packed, scene_meshes, frame.view, frame.projection, sizes,
                          self._fits, leave_out=self.leave_out_flat)  # fmt: skip
                view_records = None
            first = len(records)
            filter_reach = settings.softness
            if light_size_value(plan) > 0.0:  # PCSS: the blocker search's and the filter's
                filter_reach = max(filter_reach, SHADOW_MAX_RADIUS_TEXELS)
            for index, (planned, unseen) in enumerate(zip(plan.views, plan.skipped, strict=True)):
                x, y, side = rects[square]
                nothing = not len(planned.casters)  # cleared once, whatever the volume
                signature = _EMPTY_VIEW if nothing else planned.signature
                if unseen:  # no pixel reads it: left as it is (its signature says what)
                    skipped += 1
                elif self._signatures[square] != signature:
                    self._draw_view(square, planned, scene_meshes, (x, y, side), plan.kind != 0)
                    self._signatures[square] = signature
                    redrawn += not nothing
                empty += nothing and not unseen
                square += 1
                if view_records is not None:
                    records.append(view_records[index])
                    continue
                gate = None
                if self.gate_lookups:
                    lows, highs = scene_meshes.boxes()
                    gate = caster_rect(planned.view, lows[planned.casters],
                                       highs[planned.casters], filter_reach, side)  # fmt: skip
                records.append(
                    pack_shadow_view(
                        planned.view,
                        (x / width, y / height, side / width, side / height),
                        bias=settings.bias,
                        normal_bias=settings.normal_bias,
                        radius=settings.softness,
                        texel_uv=1.0 / width,
                        light_size=light_size_value(plan),
                        samples=settings.samples,
                        caster_rect=gate,
                    )
                )
            held[id(plan.light)] = (scene_meshes, key, plan.views, records[first:])
            packed.records[plan.row, field_slice("shadow_first")] = first
            packed.records[plan.row, field_slice("shadow_count")] = len(plan.views)
        self._plans = held
        if len(records) > self.capacity:
            raise ValidationError(
                f"shadows: {len(records)} shadow maps (point lights use 6, directional lights "
                f"up to 4) exceed this driver's {self.capacity}; turn cast_shadow off on some "
                "lights"
            )
        data = np.concatenate(records).tobytes()
        if data != self._block_data:
            self._block.write(data)
            self._block_data = data
        self.redraws += redrawn
        self._layers.end_frame()
        self.stats = (
            _stats(
                len(records),
                redrawn,
                self._size(),
                self._memory(),
                allocation.scale,
                (time.perf_counter() - start) * 1000.0,
                empty,
                tuple(rect[2] for rect in rects),
            )
            | self._layers.stats
        )
        self.stats["shadow_skipped_views"] = skipped
        self.stats["shadow_skipped_lights"] = skipped_lights

    def _size(self):
        return None if self._texture is None else self._texture.size

    def _memory(self) -> int:
        if self._texture is None:
            return 0
        width, height = self._texture.size
        return width * height * _BYTES_PER_TEXEL + self._layers.memory()

    def _reallocate(self, requested: tuple) -> None:
        max_side = min(MAX_ATLAS_SIDE, int(self.ctx.info.get("GL_MAX_TEXTURE_SIZE", 8192)))
        allocation = allocate_atlas(requested, max_side)
        self._requested = requested
        self._allocation = allocation
        self._signatures = [b""] * len(requested)
        self._layers.reset(len(requested))
        size = (allocation.width, allocation.height)
        if self._texture is None or self._texture.size != size:
            self._release_texture()
            self._texture = self.ctx.depth_texture(size)
            self._framebuffer = self.ctx.framebuffer(depth_attachment=self._texture)

    def _draw_view(self, square: int, planned, scene: SceneMeshes, rect,
                   distance_depth: bool) -> None:  # fmt: skip
        def draw(casters, slot):
            self.draw_depth(planned.view, casters, scene, distance_depth, slot)

        self._layers.redraw(square, planned, scene, rect, self._framebuffer, draw)

    def draw_depth(self, view, casters, scene: SceneMeshes, distance_depth: bool, slot) -> None:
        """Draw the depth of ``casters`` (indices into ``scene``) as ``view`` sees them into
        the bound framebuffer and viewport; ``slot`` names the instance buffers to reuse."""
        if not len(casters):
            return
        ctx = self.ctx
        ctx.enable_only(moderngl.DEPTH_TEST)
        ctx.depth_func = "<"
        defines = {"DISTANCE_DEPTH": 1} if distance_depth else {}
        programs: dict[tuple, moderngl.Program] = {}

        def program_for(deformed, apart: bool = False) -> moderngl.Program:
            extra = () if deformed is None else deformation_defines(deformed)
            extra += (INSTANCE_UNIFORMS_DEFINE,) if apart else ()
            program = programs.get(extra)
            if program is None:
                program = self._programs.get("shadow_depth.vert", "shadow_depth.frag",
                                             defines | dict(extra))  # fmt: skip
                program["u_light_view_projection"].write(matrix_bytes(view.view_projection))
                set_uniform(program, "u_light_position", view.position.astype(np.float32))
                set_uniform(program, "u_depth_scale", float(view.depth_scale))
                programs[extra] = program
            return program

        for key, members in _caster_groups(casters, scene).items():
            geometry, cull, mirrored, deformed = key
            apart = (self._surfaces.draw_apart and deformed is None
                     and not isinstance(geometry, InstancedMesh)
                     and heavy_and_few(geometry, len(members)))  # fmt: skip
            program = program_for(deformed, apart)
            if deformed is not None:
                self._deformation.bind(program, deformed)
            streams = None
            if isinstance(geometry, InstancedMesh):  # one node, drawn from its streams
                mesh, index = geometry, int(members[0])
                streams = instance_streams(mesh, scene.models[index])
                geometry = mesh.geometry
                flips = instance_mirroring(mesh)
                cull = cull if flips is not None else None
                mirrored = bool(flips)
                key = (mesh, cull, mirrored)
            else:
                models = scene.models[members]
                records = instance_records(models, np.broadcast_to(np.eye(3), (len(members), 3, 3)))
            if cull is None:
                ctx.disable(moderngl.CULL_FACE)
            else:
                ctx.enable(moderngl.CULL_FACE)
                ctx.cull_face = cull
            ctx.front_face = "cw" if mirrored else "ccw"
            buffer_key = (*slot, id(key[0]), cull, mirrored, id(deformed))
            if apart:  # few heavy casters on a CPU driver (surface_draws.SurfaceDraws)
                vao = self._geometries.vertex_array(geometry, program)
                model = program["i_model"]
                for record in records:
                    model.write(record[:16].tobytes())
                    vao.render(moderngl.TRIANGLES)
                continue
            if streams is None:
                instances = self._instances.buffer(buffer_key, records)
                vao = self._geometries.vertex_array(geometry, program, instances)
                vao.render(moderngl.TRIANGLES, instances=len(members))
                continue
            # The blocks of instances this map can see (the planner's test for casters).
            planes = visibility.frustum_planes(view.view_projection)
            runs = visible_runs(mesh, scene.models[index], planes)
            binding = self._instances.streams(buffer_key, streams, 0)
            vao = self._geometries.vertex_array(geometry, program, binding)
            for first, count in [(0, len(streams))] if runs is None else runs:
                binding[0].attach(vao, program, first)
                vao.render(moderngl.TRIANGLES, instances=count)
        ctx.disable(moderngl.CULL_FACE)
        ctx.front_face = "ccw"

    def view_content(self, first: int, count: int) -> bytes:
        """What the factors of views ``first`` to ``first + count - 1`` depend on: their
        squares' signatures and sides and their records but for where the atlas placed them
        (the shadow mask's test of a still light: a new atlas layout, which redraws every
        map, changes no factor of a map that kept its side)."""
        records = np.frombuffer(self._block_data, np.float32).reshape(-1, SHADOW_RECORD_BYTES // 4)
        placed = np.ones(records.shape[1], bool)
        placed[16:20] = placed[25] = False  # the rect and the texel's atlas uv
        sides = [rect[2] for rect in self._allocation.rects[first : first + count]]
        return (
            b"".join(self._signatures[first : first + count])
            + np.array(sides, np.int64).tobytes()
            + records[first : first + count][:, placed].tobytes()
        )

    def invalidate(self) -> None:
        """Forget what the atlas holds: every map is redrawn next frame."""
        self._signatures = [b""] * len(self._signatures)
        self._layers.invalidate()
        self.mask.invalidate()

    def bind(self, program: moderngl.Program, receive: bool = True) -> None:
        """Point a shadowed lit program at the atlas and the view records."""
        self._compare.use(SHADOW_COMPARE_UNIT)
        self._depth.use(SHADOW_DEPTH_UNIT)
        self._texture.use(SHADOW_COMPARE_UNIT)
        self._texture.use(SHADOW_DEPTH_UNIT)
        set_uniform(program, "u_shadow_atlas", SHADOW_COMPARE_UNIT)
        set_uniform(program, "u_shadow_atlas_depth", SHADOW_DEPTH_UNIT)
        block = program.get("ShadowBlock", None)
        if block is not None:
            block.binding = SHADOW_BLOCK_BINDING
        self._block.bind_to_uniform_block(SHADOW_BLOCK_BINDING)

    def end_frame(self) -> None:
        self._instances.end_frame()

    def _release_texture(self) -> None:
        if self._framebuffer is not None:
            self._framebuffer.release()
        if self._texture is not None:
            self._texture.release()
        self._framebuffer = self._texture = None

    def release(self) -> None:
        self._release_texture()
        self._layers.release()
        self.mask.release()
        self._instances.release()
        self._block.release()
        self._compare.release()
        self._depth.release()


def _caster_groups(casters: np.ndarray, scene: SceneMeshes) -> dict:
    """Casters by (geometry, face to cull, mirrored): closed geometry is drawn with its front
    faces culled (the depth of its far side, which keeps acne off lit closed surfaces)."""
    groups: dict = {}
    models = scene.models[casters]
    mirrored = (np.linalg.det(models[:, :3, :3]) < 0.0).tolist()
    for index, flip in zip(casters.tolist(), mirrored, strict=True):
        mesh = scene.meshes[index]
        geometry = mesh.geometry
        side = getattr(mesh.material, "side", None)
        cull = "back" if side in (None, "front") and geometry.closed else None
        # An InstancedMesh is a group of its own, keyed by the node (drawn from its records);
        # a skinned or morphed mesh too, drawn alone with its joints.
        deformed = mesh if is_deformed(mesh) else None
        owner = mesh if isinstance(mesh, InstancedMesh) else geometry
        groups.setdefault((owner, cull, flip, deformed), []).append(index)
    return {key: np.array(members) for key, members in groups.items()}


_EMPTY_VIEW = b"empty"  # the signature of a square holding a cleared, casterless view


def _plan_key(plan, packed, sizes, rects, atlas, volatile: bytes, switches) -> tuple:
    """What a light's views and records are made of besides the frame's SceneMeshes (kept,
    with the camera, while neither the scene's table nor the camera changed): its record
    (less the shadow fields written from the views), its Shadow settings, its squares in
    the atlas, and the instances and deformations of the scene's meshes."""
    record = packed.records[plan.row].copy()
    record[field_slice("shadow_first")] = 0
    record[field_slice("shadow_count")] = 0
    shadow = plan.light.shadow
    settings = (shadow.map_size, shadow.bias, shadow.normal_bias, shadow.softness,
                shadow.filter, shadow.light_size, shadow.samples, shadow.cascades,
                shadow.max_distance, getattr(plan.light, "outer_angle", None))  # fmt: skip
    return (record.tobytes(), plan.kind, plan.cube, plan.depth_range, tuple(sizes),
            tuple(map(tuple, rects)), atlas, settings, volatile, switches)  # fmt: skip


def _volatile_key(scene: SceneMeshes) -> bytes:
    """The state of the meshes whose shadow can change with their table row unchanged: an
    InstancedMesh's instances, a skin's pose, morph weights."""
    rows = scene.volatile_rows()
    parts = []
    for index in rows:
        mesh = scene.meshes[index]
        parts.append(repr((index, getattr(mesh, "instance_version", 0))).encode())
        if is_deformed(mesh):
            parts.append(deformation_signature(mesh))
    return b"".join(parts)


def _stats(maps: int, redraws: int, size, memory: int, scale: int, ms: float, empty: int,
           sizes: tuple) -> dict:  # fmt: skip
    return {
        "shadow_maps": maps,
        "shadow_redraws": redraws,
        "shadow_empty_views": empty,
        "shadow_skipped_views": 0,
        "shadow_skipped_lights": 0,
        "shadow_map_sizes": sizes,
        "shadow_atlas": size,
        "shadow_memory_bytes": memory,
        "shadow_scale": scale,
        "shadow_ms": ms,
        "shadow_layered_redraws": 0,
        "shadow_static_redraws": 0,
        "shadow_moving_casters": 0,
        "shadow_static_casters": 0,
        "shadow_mask_lights": 0,
        "shadow_mask_drawn": False,
    }
