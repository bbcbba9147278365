"""The Renderer: owns the GL state of one context and draws scenes into images."""

from __future__ import annotations

import contextlib
import threading
import time as _time

import moderngl
import numpy as np

from luciole.cube_textures import CubeTexture
from luciole.effects.chain import PostChain
from luciole.errors import ContextError, RendererReleasedError, ValidationError
from luciole.gl.context import (
    check_target,
    context_info,
    create_context,
    current_egl_state,
    make_egl_current,
    target_failure,
)
from luciole.gl.cube_texture_cache import GL_TEXTURE_CUBE_MAP_SEAMLESS, CubeTextureCache
from luciole.gl.debug_targets import SurfaceDataPass
from luciole.gl.gpu_cache import GeometryCache
from luciole.gl.light_store import LightStore
from luciole.gl.material_binders import bind_material
from luciole.gl.passes.chain import EffectChain
from luciole.gl.passes.lines import LinesPass
from luciole.gl.passes.points import PointsPass
from luciole.gl.passes.shadow_maps import ShadowMaps
from luciole.gl.passes.skybox import Skybox
from luciole.gl.programs import ProgramCache
from luciole.gl.surface_draws import SurfaceDraws
from luciole.gl.targets import SceneTarget, check_samples, check_size
from luciole.gl.texture_cache import TextureCache
from luciole.gl.uniforms import matrix_bytes, set_uniform
from luciole.render.batching import two_sided_passes
from luciole.render.dynamics_batches import dynamics_batches
from luciole.render.frame_state import FrameState, build_frame_state
from luciole.render.light_packing import LIGHT_TEXELS, light_kind
from luciole.render.pass_plan import chain_settings
from luciole.render.point_draws import plan_point_draws
from luciole.render.programs import material_program
from luciole.render.surface_outputs import Pick, check_outputs
from luciole.scene.camera import Camera
from luciole.scene.scene import Scene
from luciole.shaders.compose import CHUNK_DIR, PROGRAM_DIR

COLORSPACES = ("linear", "srgb")
_SHADOWED_KIND_DEFINES = (
    "SHADOWED_DIRECTIONAL_LIGHTS",
    "SHADOWED_POINT_LIGHTS",
    "SHADOWED_SPOT_LIGHTS",
)


class Renderer:
    """Draws scenes with one OpenGL context, keeping GPU resources between frames.

    Parameters
    ----------
    width, height : int
        Size of the images in pixels.
    samples : int
        Multisample anti-aliasing: 0 (off, default), 2, 4, 8...
    colorspace : {"linear", "srgb"}
        Of the output image. ``"linear"`` (default, the report's): the clamped linear colour
        is the image. ``"srgb"``: shading and effects run on a float (RGBA16F) image, encoded
        to sRGB at the end, for images meant to be looked at on a screen.
    ctx : moderngl.Context, optional
        An existing context (the viewer's window); by default a headless one is created
        (EGL: Mesa llvmpipe or a GPU) and released with the renderer.
    clustering : bool, default True
        Clustered shading of ranged lights (:attr:`clustering`).
    device : int, optional
        Render on the Nth EGL device (a GPU, or Mesa's llvmpipe), as listed by
        ``luciole info`` and :func:`luciole.gl.devices.list_devices`; default (None) is
        device 0. An index past the last device is a :class:`~luciole.ValidationError`
        listing the devices there are.

    Notes
    -----
    Meshes are uploaded once and again only when their geometry changes; light records are
    re-uploaded only when they change. Every frame, meshes outside the view are skipped
    (``frustum_culling``), back faces are culled where that cannot change the picture (see
    :attr:`luciole.materials.Material.side`), opaque meshes are drawn front to back grouped
    by program and material (``sort_objects``), and meshes sharing a geometry and a material
    are drawn with one instanced call (``instancing``); each attribute can be set to
    ``False`` for comparisons. ``stats`` describes the last frame. ``render`` returns
    (H, W, 3) uint8 linear RGB, row 0 at the top.
    """

    def __init__(
        self,
        width: int = 640,
        height: int = 480,
        *,
        samples: int = 0,
        colorspace: str = "linear",
        ctx: moderngl.Context | None = None,
        backend: str | None = None,
        clustering: bool = True,
        device: int | None = None,
    ):
        width, height = check_size(width, height)
        if colorspace not in COLORSPACES:
            raise ValidationError(
                f"colorspace: expected one of {', '.join(COLORSPACES)}, got {colorspace!r}"
            )
        if ctx is not None and device is not None:
            raise ValidationError("device: give a device or a context (ctx), not both")
        self._owns_ctx = ctx is None
        # One call at a time, from any thread (see _current); RLock: calls nest.
        self._lock = threading.RLock()
        self._nesting = 0
        self._released = False
        self._previous = None  # the EGL state current before the outermost call
        previous = current_egl_state()  # creating a context makes it current: put it back
        self.ctx = ctx if ctx is not None else create_context(backend, device)
        self.device = None if ctx is not None else (device or 0)  # None: a borrowed context
        self._egl_context = current_egl_state() if self._owns_ctx else None
        try:
            with self._current(previous):  # every resource below belongs to this context
                self._setup(width, height, samples, colorspace, clustering)
        except BaseException:
            if self._owns_ctx:
                self.ctx.release()
            self._released = True
            raise

    def _setup(self, width: int, height: int, samples, colorspace: str, clustering: bool):
        self.samples = check_samples(self.ctx, samples)
        check_target(self.ctx, width, height, self.samples)
        self.colorspace = colorspace
        self.programs = ProgramCache(self.ctx)
        self.geometries = GeometryCache(self.ctx)
        self.surfaces = SurfaceDraws(self.ctx, self.geometries)
        self.frustum_culling = True  # skip meshes outside the view (never changes the image)
        self.instancing = True  # one draw per (geometry, material) (never changes the image)
        self.sort_objects = True  # opaque front to back, grouped by program and material
        self.textures = TextureCache(self.ctx)
        self.cube_textures = CubeTextureCache(self.ctx)
        self.ctx.enable_direct(GL_TEXTURE_CUBE_MAP_SEAMLESS)  # filter across cube edges
        self.skybox = Skybox(self.ctx, self.programs, self.cube_textures)
        self.points = PointsPass(self.ctx, self.programs, self.textures)
        self.lines = LinesPass(self.ctx, self.programs)
        self.frame_environment = None  # scene.environment of the frame being drawn
        self.post_passes: list = []  # post-processing passes, applied in order
        self.effects = PostChain()  # effect settings used when scene.effects is None
        self.effect_chain = EffectChain(self.ctx, self.programs, self.surfaces)
        self.wireframe = False
        self.stats: dict = {}
        self.lights = LightStore(self.ctx)
        self.shadows = ShadowMaps(self.ctx, self.programs, self.geometries)
        self.clustering = clustering
        # (material spec, light storage in texture, shadow variant) -> program
        self._lit_programs: dict = {}
        try:
            self._target = self._new_target(width, height)
        except moderngl.Error as exc:  # e.g. 12000 x 12000 with 4 samples on llvmpipe
            raise target_failure(self.ctx, exc, width, height, self.samples) from None
        self.surface_data = SurfaceDataPass(self)  # depth, normal, id outputs; pick; debug
        self.last_frame: FrameState | None = None

    @property
    def clustering(self) -> bool:
        """Clustered shading of ranged lights (default on; never changes the image).

        Each frame the view is cut into screen tiles times depth slices, and each fragment
        loops over the ranged lights listed for its cluster, when those lists are shorter
        than all the lights (see ``luciole.render.clusters``); ``False`` always loops over all.
        """
        return self.lights.clustering

    @clustering.setter
    def clustering(self, value: bool) -> None:
        self.lights.clustering = bool(value)

    # -- size and lifetime -------------------------------------------------------------------
    @property
    def size(self) -> tuple[int, int]:
        return self._target.size

    @property
    def width(self) -> int:
        return self._target.size[0]

    @property
    def height(self) -> int:
        return self._target.size[1]

    @property
    def target(self) -> SceneTarget:
        """The offscreen target the scene is drawn into (colour and depth textures)."""
        return self._target

    def resize(self, width: int, height: int) -> None:
        """Change the image size; if the driver refuses the new size, the old one stays."""
        width, height = check_size(width, height)
        if (width, height) != self._target.size:
            with self._current():
                target = self._new_target(width, height)  # before releasing the old one
                self._target.release()
                self._target = target
                self.surface_data.release()

    def _new_target(self, width: int, height: int) -> SceneTarget:
        return SceneTarget(self.ctx, width, height, self.samples, self.colorspace == "srgb")

    def release(self) -> None:
        """Free every GPU resource (and the context if this renderer created it).

        Calling it again does nothing; any other use afterwards raises
        :class:`~luciole.errors.RendererReleasedError`.
        """
        with self._lock:
            if self._released:
                return
            with self._current():
                self._target.release()
                self.surface_data.release()
                self.surfaces.release()
                self.textures.release()
                self.cube_textures.release()
                self.skybox.release()
                self.points.release()
                self.lines.release()
                self.effect_chain.release()
                self.programs.release()
                self.lights.release()
                self.shadows.release()
            self._released = True
            if self._owns_ctx:
                self.ctx.release()

    @property
    def released(self) -> bool:
        """Whether :meth:`release` was called (the renderer cannot draw any more)."""
        return self._released

    def __enter__(self) -> Renderer:
        return self

    @property
    def light_uploads(self) -> int:
        """How many times light records were sent to the GPU (they are, only on change)."""
        return self.lights.uploads

    @contextlib.contextmanager
    def _current(self, previous=False):
        # Every call that touches GL runs here: one at a time (the lock, held by the calling
        # thread), with the context made current on the calling thread, so a renderer gives
        # correct images from any thread. A context can be current on one thread only, so
        # when the outermost call ends, a context this renderer created is released again
        # and whatever EGL context was current before on this thread is current again
        # (another thread's call could not make it current otherwise, and code using its
        # own context finds it as it left it). A borrowed context (a window's) stays
        # current: its owner decides. Several renderers, contexts and windows can take
        # turns on one thread.
        with self._lock:
            if self._released:
                raise RendererReleasedError(
                    "this Renderer was released (release() was called, or its with block "
                    "ended); create a new one"
                )
            outermost = self._nesting == 0
            if outermost and self._owns_ctx:
                self._previous = current_egl_state() if previous is False else previous
            self.ctx.mglo.__enter__()
            self._nesting += 1
            try:
                yield
            except moderngl.Error as exc:  # none escapes raw
                raise ContextError(f"OpenGL error: {exc}") from exc
            finally:
                self._nesting -= 1
                if outermost and self._owns_ctx:
                    self._put_back_previous()

    def _put_back_previous(self) -> None:
        """After the outermost call: release this renderer's own context, restore the one
        that was current before (unless it was this one)."""
        previous, self._previous = self._previous, None
        mine = self._egl_context[3] if self._egl_context else None
        if previous is not None and previous[3] != mine and make_egl_current(previous):
            return
        self.ctx.mglo.__exit__()

    def __exit__(self, *exc) -> None:
        self.release()

    def info(self) -> dict[str, str]:
        """OpenGL renderer, version, vendor, GLSL version and backend."""
        return context_info(self.ctx)

    # -- shaders -----------------------------------------------------------------------------
    def reload_shaders(self) -> None:
        """Recompile all programs from the .glsl files; on error the old ones stay in use."""
        with self._current():
            self.programs.reload()
            self._lit_programs.clear()
            self.geometries.forget_all_programs()
            self.effect_chain.forget_programs()
            self.skybox.forget_programs()

    @staticmethod
    def shader_paths() -> list:
        """Every GLSL file the renderer may compile (for file watchers)."""
        return sorted(CHUNK_DIR.glob("*.glsl")) + sorted(PROGRAM_DIR.glob("*.*"))

    # -- drawing -----------------------------------------------------------------------------
    def render(self, scene: Scene, camera: Camera | None = None, *, time: float | None = None,
               outputs=None):  # fmt: skip
        """Draw ``scene`` (at animation ``time`` if given) and return the (H, W, 3) uint8 image.

        With ``outputs`` (names among ``"color"``, ``"depth"``, ``"normal"``, ``"id"``,
        ``"position"``) it returns a dict of those arrays instead, row 0 at the top:
        ``depth`` (H, W) float32 distance along the view axis (``inf`` on the background),
        ``normal`` (H, W, 3) float32 world-space unit normals (0 on the background), ``id``
        (H, W) uint32 ``mesh.object_id`` (0 on the background), ``position`` (H, W, 3)
        float32 world space (``nan`` on the background). The data outputs are single-sampled
        (exact per pixel, with MSAA too) and ignore post effects; see
        :mod:`luciole.render.surface_outputs`. Without ``"color"`` no image is shaded.
        """
        if outputs is None:
            with self._current():
                self.draw(scene, camera, time=time)
                return self.read()
        names = check_outputs(outputs)
        with self._current():
            if "color" in names:
                self.draw(scene, camera, time=time)
            else:  # only geometry wanted: nothing to shade
                if time is not None:
                    from luciole.animation import evaluate_frame

                    evaluate_frame(scene, camera, time)
                self.last_frame = self.frame_state(scene, camera)
                result = self.read_outputs(names)
                self.surfaces.end_frame()  # what _draw does: free buffers no frame uses
                return result
            return self.read_outputs(names)

    def read_outputs(self, outputs) -> dict:
        """The ``outputs`` (as for :meth:`render`) of the last drawn frame, as a dict.

        ``"color"`` reads the image (:meth:`read`); the data outputs draw the last frame's
        surfaces once more into float32 targets (the meshes and matrices of that frame, even
        if the scene changed since).
        """
        names = check_outputs(outputs)
        with self._current():
            frame = self._frame_for("read_outputs")
            data = [name for name in names if name != "color"]
            result = self.surface_data.outputs(frame, data) if data else {}
            if "color" in names:
                result["color"] = self.read()
            return {name: result[name] for name in names}

    def pick(self, x, y) -> Pick | None:
        """The mesh and world position under pixel ``(x, y)`` of the last drawn frame.

        ``x`` is the column from the left and ``y`` the row from the top, as in the image
        ``render`` returns (``image[y, x]``); fractions pick the pixel they fall in. The
        surface is the one at the pixel's centre, as in the ``id`` output: a
        :class:`~luciole.render.surface_outputs.Pick` (``mesh``, ``position``, ``normal``,
        ``depth``, ``object_id``), or None where only the background is.
        """
        with self._current():
            return self.surface_data.pick(self._frame_for("pick"), x, y)

    def _frame_for(self, what: str) -> FrameState:
        if self.last_frame is None:
            raise ValidationError(f"{what}: nothing was drawn yet; call render() first")
        return self.last_frame

    def render_to(
        self,
        framebuffer: moderngl.Framebuffer,
        scene: Scene,
        camera: Camera | None = None,
        *,
        time: float | None = None,
    ) -> None:
        """Draw like :meth:`render`, then copy the image into ``framebuffer`` (same size)."""
        with self._current():
            self.draw(scene, camera, time=time)
            self.ctx.copy_framebuffer(framebuffer, self._target.final)

    def read(self) -> np.ndarray:
        """The last drawn image as (H, W, 3) uint8, row 0 at the top."""
        with self._current():
            return self._target.read_rgb()

    def read_async(self):
        """Start reading the image :meth:`read` would return; ``.result()`` gives it later.

        The pixels go to a pixel-pack buffer (two alternate), so the next frame can be drawn
        before this one is mapped: call ``result()`` on each handle, in order, before the next
        but one ``read_async``. Must read the same final image as :meth:`read`.
        """
        with self._current():
            handle = self._target.read_rgb_async()
        handle.current = self._current  # result() makes this renderer's context current
        return handle

    def draw(self, scene: Scene, camera: Camera | None = None, *, time: float | None = None):
        """Draw into the offscreen target without reading it back; returns the frame state."""
        with self._current():
            return self._draw(scene, camera, time)

    def _draw(self, scene: Scene, camera: Camera | None, time: float | None) -> FrameState:
        start = _time.perf_counter()
        self.last_frame = None  # it holds the last frame's materials: let freed ones go
        if time is not None:
            from luciole.animation import evaluate_frame

            evaluate_frame(scene, camera, time)
        width, height = self._target.size
        frame = self.frame_state(scene, camera)
        self.shadows.update(frame, frame.scene_meshes)  # fills the lights' shadow fields
        self.lights.upload(frame, (width, height))
        target = self._target
        target.draw.use()
        self.ctx.viewport = (0, 0, width, height)
        skybox = isinstance(frame.background, CubeTexture)  # drawn after the opaque meshes
        background = np.zeros(3) if skybox else np.clip(frame.background, 0.0, 1.0)
        target.draw.clear(*background, 1.0, depth=1.0)
        self.frame_environment = scene.environment
        # The pass sequence (luciole.effects.chain): 1. scene, 2. hull outlines in the same
        # framebuffer, resolve, 3. screen outlines, 4. fog / underwater, back into the target,
        # 5. custom post passes; read() and render_to() take the target's colour.
        settings = chain_settings(scene, self.effects)
        plan = self.effect_chain.plan(frame, settings)
        draw_calls = self._draw_items(frame)
        self.effect_chain.draw_in_scene_pass(frame, plan, (width, height))
        target.resolve()
        self.effect_chain.post_process(frame, plan, target, settings)
        for post_pass in self.post_passes:
            post_pass.apply(self, frame)
        if target.encoded is not None:
            fullscreen = self.effect_chain.fullscreen
            program = fullscreen.program("output_srgb.frag")
            target.color.use(0)
            set_uniform(program, "u_color", 0)
            fullscreen.draw(program, target.encoded)
        self.last_frame = frame
        self._update_stats(frame, start)
        self.stats["draw_calls"] = draw_calls
        self.stats["effects"] = plan.stages
        self.surfaces.end_frame()
        self.points.end_frame()
        self.lines.end_frame()
        self.shadows.end_frame()
        self.effect_chain.collect_garbage()
        return frame

    def frame_state(self, scene: Scene, camera: Camera | None = None) -> FrameState:
        """What this renderer would draw of ``scene`` now (visible meshes, batches, lights)."""
        width, height = self._target.size
        return build_frame_state(
            scene,
            camera,
            width / height,
            frustum_culling=self.frustum_culling,
            instancing=self.instancing,
            sort_objects=self.sort_objects,
        )

    def render_debug(self, scene: Scene, camera: Camera | None = None, *, time=None):
        """World position, normal and draw item of every pixel (see :mod:`.debug_targets`)."""
        from luciole.gl.debug_targets import render_debug_targets

        with self._current():
            return render_debug_targets(self, scene, camera, time=time)

    def _draw_items(self, frame: FrameState) -> int:
        ctx = self.ctx
        ctx.enable_only(moderngl.DEPTH_TEST)
        ctx.depth_func = "<"
        ctx.wireframe = self.wireframe
        view_projection = matrix_bytes(frame.view_projection)
        camera_position = frame.camera_position.astype(np.float32)
        shadow_variant = self._shadow_variant(frame)
        depth_row = frame.view[2].astype(np.float32)
        prepared: set[int] = set()  # programs whose per-frame uniforms are set
        previous = None  # (program, material) of the last draw: its bindings still hold
        receiving: dict[int, bool] = {}  # program -> the u_receive_shadow it holds

        def program_for(batch) -> moderngl.Program:
            return self.lit_program(material_program(batch.material), shadow_variant)

        def before(program: moderngl.Program, batch) -> None:
            nonlocal previous
            if program.glo not in prepared:
                prepared.add(program.glo)
                self.lights.bind(program)
                program["u_view_projection"].write(view_projection)
                set_uniform(program, "u_camera_position", camera_position)
                if shadow_variant:
                    self.shadows.bind(program)
                    set_uniform(program, "u_camera_depth_row", depth_row)
            if shadow_variant and receiving.get(program.glo) is not batch.receive_shadow:
                set_uniform(program, "u_receive_shadow", batch.receive_shadow)
                receiving[program.glo] = batch.receive_shadow
            material = batch.material
            if previous is None or previous[0] is not program or previous[1] is not material:
                # may use shared texture units: bound again on every change
                bind_material(program, material, self)
                previous = (program, material)

        # dynamic systems' spheres (colour pass only for now: no shadows, no id output) and
        # points (luciole.render.point_draws): opaque points with the opaque surfaces, before the
        # sky; translucent and additive ones after the transparent surfaces
        nodes = list(frame.scene._visible_nodes())
        spheres = dynamics_batches(nodes)
        opaque = [batch for batch in frame.batches + spheres if not batch.transparent]
        draws = self.surfaces.draw(opaque, program_for, before)
        points = plan_point_draws(nodes, frame.view)
        draws += self.points.draw(points, "opaque", frame, self._target.draw)
        draws += self.lines.draw(nodes, frame)
        if isinstance(frame.background, CubeTexture):
            self.skybox.draw(frame.background, frame.view_projection, self._target.size)
            ctx.enable_only(moderngl.DEPTH_TEST)
        transparent = [batch for batch in frame.batches + spheres if batch.transparent]
        if transparent:
            # "over", premultiplied, back to front (batching's order), testing depth against
            # the opaque surfaces without writing it; a mesh drawn on both sides draws its
            # back faces first (three.js's two passes), so its front ones blend over them.
            ctx.enable(moderngl.BLEND)
            ctx.blend_func = moderngl.ONE, moderngl.ONE_MINUS_SRC_ALPHA
            target = self._target.draw
            target.depth_mask = False
            draws += self.surfaces.draw(two_sided_passes(transparent), program_for, before)
            target.depth_mask = True
            ctx.disable(moderngl.BLEND)
        for phase in ("blended", "additive"):
            draws += self.points.draw(points, phase, frame, self._target.draw)
        ctx.wireframe = False
        return draws

    def _shadow_variant(self, frame: FrameState) -> tuple:
        """``()`` when the frame has no shadow map (the unshadowed programs), else the filter
        (``"pcss"`` when some shadowed light asks for it, else ``"pcf"``) and the light kinds
        with a shadowed light, in record order (0 directional, 1 point, 2 spot)."""
        if not self.shadows.active:
            return ()
        lights = [light for light in frame.light_objects if light.cast_shadow]
        filters = {light.shadow.filter for light in lights}
        kinds = tuple(sorted({light_kind(light) for light in lights}))
        return ("pcss" if "pcss" in filters else "pcf", *kinds)

    def lit_program(self, spec, shadows: tuple = ()) -> moderngl.Program:
        """The program of a material spec, in the variant reading the current light storage
        and, with ``shadows`` (see :meth:`_shadow_variant`), sampling shadow maps.

        Both run-time-count variants (block and texture) are compiled together with the
        first frame, so switching storage or growing past
        :data:`~luciole.gl.light_store.COMPILED_COUNT_LIMIT` lights never compiles; up to
        that many lights in the block, the frame's counts and casting records are compiled
        in (:attr:`LightStore.compiled_counts`), one program per set seen; a shadowed
        variant is compiled the first time a frame needs it.
        """
        counts = self.lights.compiled_counts
        key = (spec, self.lights.in_texture, shadows, counts)
        program = self._lit_programs.get(key)
        if program is None:
            defines = dict(spec.defines)
            if shadows:
                defines |= {"SHADOWS": 1, "SHADOW_VIEW_CAPACITY": self.shadows.capacity}
                if shadows[0] == "pcss":
                    defines["SHADOW_PCSS"] = 1
                for kind in shadows[1:]:
                    defines[_SHADOWED_KIND_DEFINES[kind]] = 1
            variants = [(False, None), (True, None)]  # run-time counts: compiled together
            if (spec, False, shadows, None) in self._lit_programs:
                variants = []
            if counts is not None:
                variants.append((False, counts))
            for in_texture, compiled in variants:
                self._lit_programs[spec, in_texture, shadows, compiled] = self.programs.get(
                    spec.vertex, spec.fragment,
                    defines | self.lights.defines(in_texture, compiled),
                )  # fmt: skip
            program = self._lit_programs[key]
        return program

    def _update_stats(self, frame: FrameState, start: float) -> None:
        lights = frame.lights
        self.stats = {
            "frame_ms": (_time.perf_counter() - start) * 1000.0,
            "triangles": frame.triangle_count,
            "meshes": len(frame.draw_items),
            "culled_meshes": frame.culled_count,
            "instances_bytes_written": self.surfaces.instances.bytes_written,
            "directional_lights": lights.directional_count,
            "point_lights": lights.point_count,
            "spot_lights": lights.spot_count,
            "light_texels": lights.count * LIGHT_TEXELS,
            **self.lights.stats,
            **self.shadows.stats,
            "shadow_redraws_total": self.shadows.redraws,
        }


_shared: dict[tuple[int, str, int | None], Renderer] = {}
_shared_lock = threading.Lock()  # guards _shared; each renderer has its own lock


def render(
    scene: Scene,
    camera: Camera | None = None,
    width: int = 640,
    height: int = 480,
    *,
    time: float | None = None,
    samples: int = 0,
    colorspace: str = "linear",
    outputs=None,
    device: int | None = None,
) -> np.ndarray | dict:
    """Render ``scene`` once, headless, to an (H, W, 3) uint8 array (row 0 at the top).

    ``samples`` and ``colorspace`` are as for :class:`Renderer`; ``outputs`` (e.g.
    ``("color", "depth", "normal", "id")``) returns a dict of arrays, as
    :meth:`Renderer.render` does; ``device`` picks the EGL device (see :class:`Renderer`).
    A renderer per combination of samples, colorspace and device is kept and reused between
    calls, so repeated calls do not recreate the context or recompile shaders. Safe from any
    thread: calls from several threads share that renderer one at a time (resize and render
    together), each getting its own image.
    """
    width, height = check_size(width, height)
    with _shared_lock:
        renderer = _shared.get((samples, colorspace, device))
        if renderer is None or renderer.released:
            renderer = Renderer(width, height, samples=samples, colorspace=colorspace,
                                device=device)  # fmt: skip
            _shared[samples, colorspace, device] = renderer
    with renderer._lock:  # resize and draw as one step: no other thread's size in between
        if (width, height) != renderer.size:
            check_target(renderer.ctx, width, height, renderer.samples)
            try:
                renderer.resize(width, height)
            except ContextError as exc:
                raise target_failure(renderer.ctx, exc, width, height, renderer.samples) from None
        return renderer.render(scene, camera, time=time, outputs=outputs)
