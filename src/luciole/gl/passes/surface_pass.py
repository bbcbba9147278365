"""The lit surface pass: every batch of a frame drawn with its material's program, the
lights (and shadow maps) bound, opaque batches and points first, then lines and the skybox,
then transparent batches blended back to front, then blended and additive points."""

from __future__ import annotations

import moderngl
import numpy as np

from luciole.cube_textures import CubeTexture
from luciole.gl.material_binders import apply_material_uniforms
from luciole.gl.passes.shadow_mask import mask_defines
from luciole.gl.uniforms import matrix_bytes, set_uniform
from luciole.render import programs as program_choice
from luciole.render.batching import two_sided_passes
from luciole.render.frame_state import FrameState
from luciole.render.light_packing import light_kind
from luciole.render.material_uniforms import material_uniforms
from luciole.render.point_draws import plan_point_draws
from luciole.render.programs import ProgramSpec, material_program, per_instance_variant
from luciole.render.surface_variants import surface_program
from luciole.scene import live_drawables

_SHADOWED_KIND_DEFINES = (
    "SHADOWED_DIRECTIONAL_LIGHTS",
    "SHADOWED_POINT_LIGHTS",
    "SHADOWED_SPOT_LIGHTS",
)


class LitSurfacePass:
    """Draws a frame's batches into the bound scene framebuffer with lighting.

    ``programs``, ``surfaces``, ``lights``, ``shadows``, ``skybox``, ``textures`` and
    ``cube_textures`` are the renderer's caches of one context.
    """

    def __init__(self, ctx, programs, surfaces, lights, shadows, skybox, textures, cubes,
                 points, lines, environment_maps=None):  # fmt: skip
        self.ctx = ctx
        self.programs = programs
        self.surfaces = surfaces
        self.lights = lights
        self.shadows = shadows
        self.skybox = skybox
        self.textures = textures
        self.cube_textures = cubes
        self.points = points
        self.lines = lines
        self.environment_maps = environment_maps  # image-based light (StandardMaterial)
        # (material spec, light storage in texture, shadow variant, counts, hdr) -> program
        self._lit_programs: dict = {}
        self.hdr = False  # the frame being drawn writes unclamped colour (see draw)
        self.deferred_points = None  # the frame's points to draw after the fog (see draw)
        self.environment = None  # the frame's scene.environment (see draw)

    def forget_programs(self) -> None:
        """After the program cache recompiled: look every lit program up again."""
        self._lit_programs.clear()

    def draw(self, frame: FrameState, target, size: tuple[int, int], wireframe: bool,
             hdr: bool = False, fogged: bool = False) -> int:  # fmt: skip
        """Draw ``frame`` into ``target`` (a scene target, its draw framebuffer bound);
        returns the number of draw calls. ``hdr``: the programs writing unclamped colour
        (tone mapped afterwards). ``fogged``: the frame has fog, so translucent and additive
        points are left in :attr:`deferred_points` for
        :func:`~luciole.gl.passes.fogged_points.draw_fogged_points`."""
        self.deferred_points = None
        self.hdr = hdr  # the variants lit_program picks this frame
        self.environment = frame.environment  # lights StandardMaterials (lit_program)
        intensity = float(getattr(frame.scene, "environment_intensity", 1.0))
        ctx = self.ctx
        ctx.enable_only(moderngl.DEPTH_TEST)
        ctx.depth_func = "<"
        ctx.wireframe = wireframe
        view_projection = matrix_bytes(frame.view_projection)
        camera_position = frame.camera_position.astype(np.float32)
        shadow_variant = self.shadow_variant(frame)
        depth_row = frame.view[2].astype(np.float32)
        prepared: set[int] = set()  # programs whose per-frame uniforms are set
        previous = None  # (program, material) of the last draw: its bindings still hold
        receiving: dict[int, bool] = {}  # program -> the u_receive_shadow it holds

        mask = None  # the screen-space shadow mask's plan (opaque batches only)

        def program_for(batch, mode: str | None = None) -> moderngl.Program:
            spec = material_program(batch.material)
            drawing = self.surfaces.vertex_defines(batch)
            if batch.material_rows and not drawing:  # drawn apart: rows set u_material
                spec = per_instance_variant(spec)
            # the batch's geometry (and its skin or morph targets) may add defines
            spec = surface_program(spec, batch.geometry, batch.deformed, drawing)
            if mask is not None and not batch.transparent:
                return self.lit_program(spec, (*shadow_variant, mask.variant(mode or "read")))
            return self.lit_program(spec, shadow_variant)

        def before(program: moderngl.Program, batch) -> None:
            nonlocal previous
            if program.glo not in prepared:
                prepared.add(program.glo)
                self.lights.bind(program)
                program["u_view_projection"].write(view_projection)
                set_uniform(program, "u_camera_position", camera_position)
                set_uniform(program, "u_environment_intensity", intensity)
                if shadow_variant:
                    self.shadows.bind(program)
                    self.shadows.mask.bind(program)
                    set_uniform(program, "u_camera_depth_row", depth_row)
            if mask is not None and id(batch) in mask.numbers:
                # which samples of the mask its fragments wrote (shadow_sampling.glsl)
                first, triangles = mask.numbers[id(batch)]
                set_uniform(program, "u_shadow_mask_first", first)
                set_uniform(program, "u_shadow_mask_triangles", triangles)
            if shadow_variant and receiving.get(program.glo) is not batch.receive_shadow:
                set_uniform(program, "u_receive_shadow", batch.receive_shadow)
                receiving[program.glo] = batch.receive_shadow
            material = batch.material
            if previous is None or previous[0] is not program or previous[1] is not material:
                # may use shared texture units: bound again on every change
                uniforms = material_uniforms(material, frame.environment)
                apply_material_uniforms(program, uniforms, self.textures, self.cube_textures,
                                        self.environment_maps)  # fmt: skip
                previous = (program, material)
            if batch.material_rows and self.surfaces.apart(batch):
                previous = None  # its draws leave the last instance's row in u_material

        # points (luciole.render.point_draws): opaque points with the opaque surfaces, before
        # the sky; translucent and additive ones after the transparent surfaces (a dynamic
        # system's spheres are an InstancedMesh among the batches)
        nodes = frame.other_nodes  # the scene's table lists them: no walk over every node
        if nodes is None:
            nodes = list(frame.scene._visible_nodes()) if live_drawables.any_alive() else []
        opaque = [batch for batch in frame.batches if not batch.transparent]
        if shadow_variant:  # still lights' factors per pixel (gl/passes/shadow_mask.py)
            samples = target.draw.samples
            mask = self.shadows.mask.plan(frame, opaque, self.lights, self.shadows, size,
                                          samples)  # fmt: skip
            self.shadows.stats |= self.shadows.mask.stats
        if mask is not None and mask.build:
            self.shadows.mask.begin_drawing(size, mask.samples, mask.targets)
            self.surfaces.draw(opaque, lambda batch: program_for(batch, "write"), before)
            self.shadows.mask.end_drawing()
            target.draw.use()
            ctx.viewport = (0, 0, *size)
        draws = self.surfaces.draw(opaque, program_for, before)
        points = plan_point_draws(nodes, frame.view)
        draws += self.points.draw(points, "opaque", frame, target.draw)
        draws += self.lines.draw(nodes, frame)
        if isinstance(frame.background, CubeTexture):
            self.skybox.draw(frame.background, frame.view_projection, size)
            ctx.enable_only(moderngl.DEPTH_TEST)
        transparent = [batch for batch in frame.batches if batch.transparent]
        if transparent:
            # "over", premultiplied, back to front (batching's order), testing depth against
            # the opaque surfaces without writing it; a mesh drawn on both sides draws its
            # back faces first (three.js's two passes), so its front ones blend over them.
            ctx.enable(moderngl.BLEND)
            ctx.blend_func = moderngl.ONE, moderngl.ONE_MINUS_SRC_ALPHA
            target.draw.depth_mask = False
            draws += self.surfaces.draw(two_sided_passes(transparent), program_for, before,
                                        blended=True)  # fmt: skip
            target.draw.depth_mask = True
            ctx.disable(moderngl.BLEND)
        if fogged and any(draw.phase != "opaque" for draw in points):
            self.deferred_points = points  # drawn after the fog pass, fogged themselves
        else:
            for phase in ("blended", "additive"):
                draws += self.points.draw(points, phase, frame, target.draw)
        ctx.wireframe = False
        return draws

    def shadow_variant(self, frame: FrameState) -> tuple:
        """``()`` when the frame has no shadow map (the unshadowed programs), else the filter
        (``"pcss"`` when some shadowed light asks for it, else ``"pcf"``) and the light kinds
        with a shadowed light, in record order (0 directional, 1 point, 2 spot)."""
        if not self.shadows.active:
            return ()
        lights = [light for light in frame.light_objects if light.cast_shadow]
        filters = {light.shadow.filter for light in lights}
        kinds = tuple(sorted({light_kind(light) for light in lights}))
        return ("pcss" if "pcss" in filters else "pcf", *kinds)

    def lit_program(self, spec: ProgramSpec, shadows: tuple = ()) -> moderngl.Program:
        """The program of a material spec, in the variant reading the current light storage
        and, with ``shadows`` (see :meth:`shadow_variant`), sampling shadow maps.

        Both run-time-count variants (block and texture) are compiled together with the
        first frame, so switching storage or growing past
        :data:`~luciole.gl.light_store.COMPILED_COUNT_LIMIT` lights never compiles; up to
        that many lights in the block, the frame's counts and casting records are compiled
        in (:attr:`LightStore.compiled_counts`), one program per set seen; a shadowed
        variant is compiled the first time a frame needs it. In a frame drawn with ``hdr``
        (:meth:`draw`) the variants write unclamped colour (``HDR_OUTPUT``), for tone mapping;
        in a frame with ``scene.environment`` a StandardMaterial's program is the variant lit
        by it (:func:`~luciole.render.programs.with_scene_environment`).
        """
        hdr = self.hdr
        spec = program_choice.with_scene_environment(spec, self.environment)
        counts = self.lights.compiled_counts
        key = (spec, self.lights.in_texture, shadows, counts, hdr)
        program = self._lit_programs.get(key)
        if program is None:
            defines = dict(spec.defines)
            if hdr:
                defines["HDR_OUTPUT"] = 1
            masked = False
            if shadows:
                defines |= {"SHADOWS": 1, "SHADOW_VIEW_CAPACITY": self.shadows.capacity}
                if shadows[0] == "pcss":
                    defines["SHADOW_PCSS"] = 1
                for kind in shadows[1:]:
                    if isinstance(kind, tuple):  # the shadow mask (compiled counts only)
                        defines |= mask_defines(kind) | {"UNROLL_LIGHT_LOOPS": 1}
                        masked = True
                    else:
                        defines[_SHADOWED_KIND_DEFINES[kind]] = 1
            variants = [(False, None), (True, None)]  # run-time counts: compiled together
            if masked or (spec, False, shadows, None, hdr) in self._lit_programs:
                variants = []
            if counts is not None:
                variants.append((False, counts))
            for in_texture, compiled in variants:
                self._lit_programs[spec, in_texture, shadows, compiled, hdr] = self.programs.get(
                    spec.vertex, spec.fragment,
                    defines | self.lights.defines(in_texture, compiled),
                )  # fmt: skip
            program = self._lit_programs[key]
        return program
