"""The Renderer: owns the GL state of one context and draws scenes into images."""

from __future__ import annotations

import time as _time

import moderngl
import numpy as np

from luciole.cube_textures import CubeTexture
from luciole.effects.chain import PostChain
from luciole.errors import ValidationError
from luciole.gl.context import (
    ContextCurrency,
    check_target,
    context_info,
    create_context,
    current_egl_state,
    target_failure,
)
from luciole.gl.cube_texture_cache import GL_TEXTURE_CUBE_MAP_SEAMLESS, CubeTextureCache
from luciole.gl.environment_maps import EnvironmentMaps
from luciole.gl.frame_stats import frame_stats
from luciole.gl.gpu_cache import GeometryCache
from luciole.gl.light_store import LightStore
from luciole.gl.passes.chain import EffectChain
from luciole.gl.passes.fogged_points import draw_fogged_points
from luciole.gl.passes.lines import LinesPass
from luciole.gl.passes.points import PointsPass
from luciole.gl.passes.present import encode_srgb, tone_map
from luciole.gl.passes.shadow_maps import ShadowMaps
from luciole.gl.passes.skybox import Skybox
from luciole.gl.passes.surface_data import SurfaceDataPass
from luciole.gl.passes.surface_pass import LitSurfacePass
from luciole.gl.programs import ProgramCache
from luciole.gl.surface_draws import SurfaceDraws
from luciole.gl.targets import SceneTarget, check_samples
from luciole.gl.texture_cache import TextureCache
from luciole.render.frame_state import FrameState, build_frame_state
from luciole.render.image_size import check_size
from luciole.render.pass_plan import chain_settings
from luciole.render.programs import frame_environments
from luciole.render.surface_outputs import Pick, check_outputs
from luciole.scene.camera import Camera
from luciole.scene.scene import Scene
from luciole.shaders.compose import CHUNK_DIR, PROGRAM_DIR

COLORSPACES = ("linear", "srgb")
TONE_MAPPINGS = (None, "aces", "agx", "neutral")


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
    tone_mapping : {None, "aces", "agx", "neutral"}, default None
        How linear light above 1 becomes an image (:attr:`tone_mapping`). ``None``: the
        clamp to [0, 1] (the report's, byte-identical to a renderer without the option).
        ``"aces"``: ACES fitted (Hill's fit, with three.js's 1/0.6 brightening);
        ``"agx"``: AgX (Blender 4's default view, as Filament and three.js);
        ``"neutral"``: Khronos PBR Neutral (base colours up to 0.76 shown as they are).
        With tone mapping, or a camera whose ``exposure`` is not 0, shading and effects run
        on an unclamped float image, then ``operator(max(c, 0) * 2^exposure)`` is applied
        before the sRGB encode (``colorspace="srgb"``) or kept linear. NumPy reference:
        :mod:`luciole.reference.tone_mapping`.

    Notes
    -----
    Meshes are uploaded once and again only when their geometry changes; light records are
    re-uploaded only when they change. Every frame, meshes outside the view are skipped
    (``frustum_culling``), back faces are culled where that cannot change the picture (see
    :attr:`luciole.materials.Material.side`), opaque meshes are drawn front to back grouped
    by program and material (``sort_objects``), and meshes sharing a geometry and a material
    are drawn with one instanced call (``instancing``), except that on a CPU driver a few
    heavy ones are drawn one a draw (``draw_apart``); each attribute can be set to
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
        tone_mapping: str | None = None,
    ):
        width, height = check_size(width, height)
        if colorspace not in COLORSPACES:
            raise ValidationError(
                f"colorspace: expected one of {', '.join(COLORSPACES)}, got {colorspace!r}"
            )
        self.tone_mapping = tone_mapping
        if ctx is not None and device is not None:
            raise ValidationError("device: give a device or a context (ctx), not both")
        previous = current_egl_state()  # creating a context makes it current: put it back
        owns = ctx is None
        self.ctx = create_context(backend, device) if owns else ctx
        self.device = (device or 0) if owns else None  # None: a borrowed context
        self._currency = ContextCurrency(self.ctx, owns, current_egl_state() if owns else None)
        try:
            with self._current(previous):  # every resource below belongs to this context
                self._setup(width, height, samples, colorspace, clustering)
        except BaseException:
            if owns:
                self.ctx.release()
            self._currency.released = True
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
        self.textures = TextureCache(self.ctx, colorspace)  # "auto" images read per output
        self.cube_textures = CubeTextureCache(self.ctx, colorspace)
        self.ctx.enable_direct(GL_TEXTURE_CUBE_MAP_SEAMLESS)  # filter across cube edges
        self.skybox = Skybox(self.ctx, self.programs, self.cube_textures)
        self.points = PointsPass(self.ctx, self.programs, self.textures)
        self.lines = LinesPass(self.ctx, self.programs)
        self.environment_maps = EnvironmentMaps(self.ctx, self.programs, self.cube_textures)
        self.post_passes: list = []  # post-processing passes, applied in order
        self.effects = PostChain()  # effect settings used when scene.effects is None
        self.effect_chain = EffectChain(self.ctx, self.programs, self.surfaces)
        self.wireframe = False
        self.stats: dict = {}
        self.lights = LightStore(self.ctx)
        self.shadows = ShadowMaps(self.ctx, self.programs, self.surfaces)
        self.clustering = clustering
        self.lit_pass = LitSurfacePass(self.ctx, self.programs, self.surfaces, self.lights,
                                       self.shadows, self.skybox, self.textures,
                                       self.cube_textures, self.points, self.lines,
                                       self.environment_maps)  # fmt: skip
        try:
            self._target = self._new_target(width, height)
        except moderngl.Error as exc:  # e.g. 12000 x 12000 with 4 samples on llvmpipe
            raise target_failure(self.ctx, exc, width, height, self.samples) from None
        self.surface_data = SurfaceDataPass(self)  # depth, normal, id outputs; pick; debug
        self.last_frame: FrameState | None = None

    @property
    def tone_mapping(self) -> str | None:
        """``None`` (the clamp), ``"aces"``, ``"agx"`` or ``"neutral"``; settable."""
        return self._tone_mapping

    @tone_mapping.setter
    def tone_mapping(self, value) -> None:
        if isinstance(value, str):
            value = value.lower()
        if value not in TONE_MAPPINGS:
            raise ValidationError(
                f"tone_mapping: expected None, 'aces', 'agx' or 'neutral', got {value!r}"
            )
        self._tone_mapping = value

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

    @property
    def draw_apart(self) -> bool:
        """Few heavy instances drawn one a draw, their records in uniforms (default: on a CPU
        driver such as llvmpipe, where instanced draws cost more per vertex; never changes
        the image). Applies to the lit pass, every data output and the shadow maps; see
        :func:`luciole.render.batching.drawn_apart`."""
        return self.surfaces.draw_apart

    @draw_apart.setter
    def draw_apart(self, value: bool) -> None:
        self.surfaces.draw_apart = bool(value)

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
                check_target(self.ctx, width, height, self.samples)  # the driver's limits
                target = self._new_target(width, height, self._target.hdr)  # before releasing
                self._target.release()
                self._target = target
                self.surface_data.release()

    def _new_target(self, width: int, height: int, hdr: bool = False) -> SceneTarget:
        return SceneTarget(self.ctx, width, height, self.samples, self.colorspace == "srgb",
                           hdr)  # fmt: skip

    def _frame_is_hdr(self, camera) -> bool:
        """Whether this frame is shaded unclamped and tone mapped (see ``tone_mapping``)."""
        return self._tone_mapping is not None or float(getattr(camera, "exposure", 0.0)) != 0.0

    def _use_hdr_target(self, hdr: bool) -> None:
        if self._target.hdr != hdr:
            target = self._new_target(*self._target.size, hdr)
            self._target.release()
            self._target = target

    def release(self) -> None:
        """Free every GPU resource (and the context if this renderer created it).

        Calling it again does nothing; any other use afterwards raises
        :class:`~luciole.errors.RendererReleasedError`.
        """
        with self._lock:
            if self._currency.released:
                return
            with self._current():
                self._target.release()
                self.surface_data.release()
                self.surfaces.release()
                self.textures.release()
                self.environment_maps.release()
                self.cube_textures.release()
                self.skybox.release()
                self.points.release()
                self.lines.release()
                self.effect_chain.release()
                self.programs.release()
                self.lights.release()
                self.shadows.release()
            self._currency.released = True
            if self._currency.owns:
                self.ctx.release()

    @property
    def released(self) -> bool:
        """Whether :meth:`release` was called (the renderer cannot draw any more)."""
        return self._currency.released

    def __enter__(self) -> Renderer:
        return self

    @property
    def light_uploads(self) -> int:
        """How many times light records were sent to the GPU (they are, only on change)."""
        return self.lights.uploads

    @property
    def _lock(self):
        """Held by the thread whose call is running (calls nest): see :meth:`_current`."""
        return self._currency.lock

    def _current(self, previous=False):
        """Every call that touches GL runs here: one at a time, with this renderer's context
        current on the calling thread (:class:`~luciole.gl.context.ContextCurrency`)."""
        return self._currency.current(previous, _RELEASED)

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
            self.lit_pass.forget_programs()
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
                from luciole.animation.scene_locks import frame_of

                with frame_of(scene):  # as draw(): one frame of the scene at a time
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
        before this one is mapped. Take the results in any order, with any number pending (a
        third pending read first moves the oldest one's pixels out of its buffer); before a
        resize or ``release()``, which raise :class:`~luciole.errors.RendererReleasedError`
        in a later ``result()``. Must read the same final image as :meth:`read`.
        """
        with self._current():
            handle = self._target.read_rgb_async()
        handle.current = self._current  # result() makes this renderer's context current
        return handle

    def draw(self, scene: Scene, camera: Camera | None = None, *, time: float | None = None):
        """Draw into the offscreen target without reading it back; returns the frame state.

        The scene is held for the frame (:func:`luciole.animation.scene_locks.frame_of`):
        renderers on other threads drawing the same scene wait, so none draws a mixture of
        two animation times."""
        from luciole.animation.scene_locks import frame_of

        with self._current(), frame_of(scene):
            return self._draw(scene, camera, time)

    def _draw(self, scene: Scene, camera: Camera | None, time: float | None) -> FrameState:
        start = _time.perf_counter()
        self.last_frame = None  # it holds the last frame's materials: let freed ones go
        if time is not None:
            from luciole.animation import evaluate_frame

            evaluate_frame(scene, camera, time)
        frame = self.frame_state(scene, camera)
        hdr = self._frame_is_hdr(frame.camera)
        self._use_hdr_target(hdr)
        self.effect_chain.fog.hdr = hdr
        width, height = self._target.size
        for cube in frame_environments(frame.batches, frame.environment):
            self.environment_maps.get(cube)  # before the scene pass: prefiltering draws elsewhere
        # fills the lights' shadow fields; the maps' sizes follow the screen
        self.shadows.update(frame, frame.scene_meshes, (width, height))
        self.lights.upload(frame, (width, height))
        target = self._target
        target.draw.use()
        self.ctx.viewport = (0, 0, width, height)
        skybox = isinstance(frame.background, CubeTexture)  # drawn after the opaque meshes
        background = np.zeros(3) if skybox else np.clip(frame.background, 0.0, 1.0)
        if hdr:  # the clear colour is not tone mapped: the output pass lays it under (alpha 0)
            target.draw.clear(0.0, 0.0, 0.0, 0.0, depth=1.0)
        else:
            target.draw.clear(*background, 1.0, depth=1.0)
        # The pass sequence (luciole.effects.chain): 1. scene, 2. hull outlines in the same
        # framebuffer, resolve, 3. screen outlines, 4. fog / underwater, back into the target,
        # 5. custom post passes; read() and render_to() take the target's colour.
        settings = chain_settings(scene, self.effects)
        plan = self.effect_chain.plan(frame, settings)
        draw_calls = self.lit_pass.draw(frame, target, (width, height), self.wireframe, hdr,
                                        fogged=plan.fog is not None)  # fmt: skip
        self.effect_chain.draw_in_scene_pass(frame, plan, (width, height))
        target.resolve()
        self.effect_chain.post_process(frame, plan, target, settings)
        if self.lit_pass.deferred_points is not None:  # translucent points in fog
            draw_calls += draw_fogged_points(self, frame, self.lit_pass.deferred_points,
                                             plan.fog, target)  # fmt: skip
            self.lit_pass.deferred_points = None
        for post_pass in self.post_passes:
            post_pass.apply(self, frame)
        if hdr:
            exposure = float(getattr(frame.camera, "exposure", 0.0))
            tone_map(self.effect_chain.fullscreen, target, self._tone_mapping, exposure,
                     self.colorspace == "srgb", background)  # fmt: skip
        elif target.encoded is not None:
            encode_srgb(self.effect_chain.fullscreen, target)
        self.last_frame = frame
        self.stats = frame_stats(frame, start, self.surfaces, self.lights, self.shadows)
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


_RELEASED = (
    "this Renderer was released (release() was called, or its with block ended); create a new one"
)
