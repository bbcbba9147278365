"""The viewer window: a moderngl-window (GLFW) window drawn by the same Renderer as images.

Each frame: poll the watched files (reload on change), advance the clock, move the camera,
evaluate the animation at the viewer's time, ``Renderer.render_to(ctx.screen, ...)``, then
draw the viewer's own marks (gizmos, panel, help, errors) over it. Screenshots are read from
the window's framebuffer right after the scene pass, so they hold the scene picture exactly as
shown, without the viewer's marks.
"""

from __future__ import annotations

import json
import sys
import time as _time
from dataclasses import asdict, replace
from pathlib import Path

import numpy as np

from luciole.animation import animation_duration, evaluate_scene
from luciole.errors import LucioleError, ShaderError
from luciole.scene.camera import Camera, PerspectiveCamera
from luciole.scene.framing import scene_bounds
from luciole.viewer import steering
from luciole.viewer.controllers import make_controller, pose_from_camera
from luciole.viewer.gizmos import light_gizmos
from luciole.viewer.state import (
    Command,
    ViewerState,
    advance,
    handle_key,
    help_lines,
    movement_from_keys,
    screenshot_path,
)
from luciole.viewer.view_camera import mirror_camera
from luciole.viewer.watch import FileWatcher
from luciole.viewer.window import check_display, create_window, key_names

__all__ = ["ViewerApp", "check_display"]


class ViewerApp:
    """The interactive viewer (see :func:`luciole.viewer.view` for the parameters).

    ``scene_path`` enables live reload: the scene file and the shader files are watched, and
    a file that fails to load or compile leaves the last good scene and programs running with
    the error shown in the window and printed on stderr.
    """

    def __init__(self, scene, camera: Camera | None = None, *, size=(1280, 720),
                 scene_path=None, title: str | None = None, samples: int = 0,
                 colorspace: str = "linear",
                 state: ViewerState | None = None, fixed_dt: float | None = None,
                 vsync: bool = True, panel: bool = True, hud: bool = True,
                 screenshot_dir=None):  # fmt: skip
        self.scene_path = Path(scene_path) if scene_path else None
        title = title or f"luciole - {self.scene_path.name if self.scene_path else 'scene'}"
        from luciole.viewer.egl_guard import release_current_egl

        self._restore_egl = release_current_egl()  # see egl_guard: lc.render's context
        try:
            self.window = create_window(size, title, vsync)
        except BaseException:
            self._restore_egl()
            raise
        self.ctx = self.window.ctx
        from luciole.gl.renderer import Renderer  # the same renderer as headless images
        from luciole.viewer.gl_overlay import OverlayPainter

        try:
            self.renderer = Renderer(*self.window.buffer_size, samples=samples,
                                     colorspace=colorspace, ctx=self.ctx)  # fmt: skip
            # interactive: a shadow map keeps its size while the screen rule wavers
            self.renderer.shadows.hysteresis = True
            self.overlay = OverlayPainter(self.ctx)
        except BaseException:
            self.window.destroy()
            self._restore_egl()
            raise
        try:
            self._setup(scene, camera, state, panel)
        except BaseException:
            self.close()
            raise
        self.fixed_dt = fixed_dt
        self.hud = hud  # the status line and the transient messages
        self.screenshot_dir = Path(screenshot_dir) if screenshot_dir else Path.cwd()
        self._log("F1: help, Tab: panel, Esc: quit")

    def _setup(self, scene, camera, state, panel) -> None:
        self.imgui = self._start_imgui() if panel else None
        self.state = state or ViewerState()
        self.frames = 0
        self.errors: dict[str, str] = {}
        self.messages: list[tuple[float, str]] = []
        self.last_screenshot: Path | None = None
        self._screenshot_to: Path | None = None
        self.user_camera = False  # True once the user moved the camera
        self._held: set[str] = set()
        self._shift = False
        self._key_names = key_names(self.window)
        self._overlay_text: dict[str, object] = {}
        self._last_time = _time.perf_counter()
        self._window_ms = 0.0
        self._set_scene(scene, camera)
        paths = [self.scene_path] if self.scene_path else []
        self.watcher = FileWatcher(paths + list(self.renderer.shader_paths()))
        self._connect_events()

    # -- scene and camera --------------------------------------------------------------------
    def _set_scene(self, scene, camera: Camera | None) -> None:
        source = camera or scene.camera or next(iter(scene.cameras()), None)
        self.scene = scene
        self.source_camera = source or PerspectiveCamera(position=(0.0, 0.0, 5.0))
        self.centre, self.radius = scene_bounds(scene)
        self.state = replace(self.state, duration=animation_duration(scene) or None)
        self.controlled = steering.controlled_forces(scene)  # what the arrow keys steer
        if not self.user_camera:
            self._evaluate()
            self.view_camera = mirror_camera(self.source_camera, getattr(self, "view_camera", None))
            self._reset_controller()

    def _reset_controller(self) -> None:
        """A fresh controller of the state's kind, starting from the current view."""
        controller = make_controller(self.state.controller)
        controller.move_speed = max(self.radius, 0.05)
        if controller.name == "orbit":
            controller.max_distance = max(controller.max_distance, 100.0 * self.radius)
        self.controller = controller
        self._sync_controller()

    def _sync_controller(self) -> None:
        """Start the controller from the view camera's pose (the picture does not change)."""
        if self.controller.name == "orbit":
            self.controller.reset(*pose_from_camera(self.view_camera), pivot=self.centre)
        else:
            self.controller.reset_from_camera(self.view_camera)

    def _evaluate(self) -> None:
        try:
            evaluate_scene(self.scene, self.state.time)
            self.errors.pop("animation", None)
        except LucioleError as exc:
            self._error("animation", str(exc))

    def reload_scene(self) -> bool:
        """Load the scene file again; on failure keep the current scene and show why."""
        from luciole.io.scene_file import load_scene

        try:
            loaded = load_scene(self.scene_path)
        except (LucioleError, OSError) as exc:
            self._error("scene", str(exc))
            return False
        previous = (self.scene, self.source_camera)
        self._set_scene(loaded.scene, loaded.camera)
        try:  # a scene that loads but cannot be drawn is a broken scene too
            self._render_scene()
        except LucioleError as exc:
            self._set_scene(*previous)
            self._error("scene", str(exc))
            return False
        self.errors.pop("scene", None)
        self._log(f"reloaded {self.scene_path}")
        return True

    def reload_shaders(self) -> bool:
        try:
            self.renderer.reload_shaders()
        except ShaderError as exc:
            self._error("shader", str(exc))
            return False
        self.errors.pop("shader", None)
        self.watcher.set_paths(([self.scene_path] if self.scene_path else [])
                               + list(self.renderer.shader_paths()))  # fmt: skip
        self._log("shaders reloaded")
        return True

    # -- messages ----------------------------------------------------------------------------
    def _error(self, source: str, text: str) -> None:
        if self.errors.get(source) != text:
            print(f"luciole view: {source} error (keeping the last good one):\n{text}",
                  file=sys.stderr, flush=True)  # fmt: skip
        self.errors[source] = text

    def _log(self, text: str) -> None:
        print(f"luciole view: {text}", file=sys.stderr, flush=True)
        self.messages.append((_time.monotonic() + 3.0, text))

    # -- events ------------------------------------------------------------------------------
    def _connect_events(self) -> None:
        w = self.window
        w.key_event_func = self._on_key
        w.mouse_drag_event_func = self._on_drag
        w.mouse_position_event_func = self._on_mouse_move
        w.mouse_press_event_func = lambda x, y, b: self._on_button(x, y, b, True)
        w.mouse_release_event_func = lambda x, y, b: self._on_button(x, y, b, False)
        w.mouse_scroll_event_func = self._on_scroll
        w.unicode_char_entered_func = lambda c: self.imgui and self.imgui.text(c)
        w.resize_func = lambda width, height: self.resize(*self.window.buffer_size)

    def _on_key(self, key, action, modifiers) -> None:
        name = self._key_names.get(key)
        self._shift = bool(modifiers.shift)
        keys = self.window.keys
        if self.imgui:
            self.imgui.modifiers(modifiers.shift, modifiers.ctrl, modifiers.alt)
            if name:
                self.imgui.key(name, action != keys.ACTION_RELEASE)
            if self.imgui.wants_keyboard and action == keys.ACTION_PRESS:
                return
        if name is None:
            return
        if action == keys.ACTION_RELEASE:
            self._held.discard(name)
        elif action == keys.ACTION_PRESS:
            self._held.add(name)
            mods = [m for m in ("shift", "ctrl", "alt") if getattr(modifiers, m)]
            self.press(name, mods)

    def press(self, key: str, modifiers=()) -> None:
        """Act on one key press, as the keyboard would (used by tests too)."""
        if self.controlled and key in steering.STEER_KEYS:
            return  # held arrows steer the scene's ControlledForce (see frame)
        result = handle_key(self.state, key, modifiers)
        if key == "f5":  # restart: the time at 0 and the simulation's steering forgotten
            steering.restart(self.controlled)
        self._apply_state(result.state)
        for command in result.commands:
            if command is Command.SCREENSHOT:
                self.request_screenshot()
            elif command is Command.RELOAD_SHADERS:
                self.reload_shaders()
            elif command is Command.RESET_CAMERA:
                self.user_camera = False
                self._set_scene(self.scene, self.source_camera)
            elif command is Command.QUIT:
                self.window.is_closing = True

    def _apply_state(self, new: ViewerState) -> None:
        old, self.state = self.state, new
        if new.controller != old.controller:  # start the new controller from the current view
            self._reset_controller()
            self._log(f"camera: {new.controller.replace('_', ' ')}")

    def _button(self) -> str:
        states = self.window.mouse_states
        return "middle" if states.middle else "right" if states.right else "left"

    def _on_drag(self, x, y, dx, dy) -> None:
        if self.imgui:
            self.imgui.mouse_position(x, y)
            if self.imgui.wants_mouse:
                return
        self.controller.drag(dx, dy, button=self._button(), shift=self._shift)
        self.user_camera = True

    def _on_mouse_move(self, x, y, dx, dy) -> None:
        if self.imgui:
            self.imgui.mouse_position(x, y)

    def _on_button(self, x, y, button, down: bool) -> None:
        if self.imgui:
            self.imgui.mouse_position(x, y)
            name = {1: "left", 2: "right", 3: "middle"}.get(button)
            self.imgui.mouse_button(name, down)

    def _on_scroll(self, dx, dy) -> None:
        if self.imgui:
            self.imgui.mouse_wheel(dx, dy)
            if self.imgui.wants_mouse:
                return
        self.controller.scroll(dy)
        self.user_camera = True

    def resize(self, width: int, height: int) -> None:
        if width > 0 and height > 0:
            self.renderer.resize(width, height)

    # -- frames ------------------------------------------------------------------------------
    def _render_scene(self) -> None:
        self._evaluate()
        if self.user_camera:
            self.controller.apply_to(self.view_camera)
        else:  # follow the scene's (possibly animated) camera until the user takes over
            mirror_camera(self.source_camera, self.view_camera)
            self._sync_controller()
        if self.controller.name == "orbit":
            self.controller.view_height = float(self.window.buffer_size[1])
            self.controller.fov = getattr(self.view_camera, "fov", 45.0)
        self.renderer.wireframe = self.state.wireframe
        self.renderer.render_to(self.ctx.screen, self.scene, self.view_camera)

    def request_screenshot(self, path=None) -> None:
        """Save the next frame's scene picture to ``path`` (default: a new numbered file)."""
        if path is None:
            stem = self.scene_path.stem if self.scene_path else "luciole"
            path = screenshot_path(self.screenshot_dir, stem)
        self._screenshot_to = Path(path)

    def frame(self) -> None:
        """Process one frame: files, clock, camera, scene pass, overlays, swap."""
        now = _time.perf_counter()
        dt = self.fixed_dt if self.fixed_dt is not None else min(now - self._last_time, 0.25)
        self._window_ms = (now - self._last_time) * 1000.0
        self._last_time = now
        for path in self.watcher.poll():
            if self.scene_path and path == self.scene_path.resolve():
                self.reload_scene()
            else:
                self.reload_shaders()
        self.state = advance(self.state, dt)
        if self.controlled:
            steering.steer(self.controlled, self.state.time, self._held)
        movement = movement_from_keys(self._held, ("shift",) if self._shift else ())
        if not movement.is_still:
            self.controller.update(dt, movement)
            self.user_camera = True
        try:
            self._render_scene()
            self.errors.pop("render", None)
        except LucioleError as exc:
            self._error("render", str(exc))
            self.ctx.screen.use()
            self.ctx.clear(0.2, 0.0, 0.0)
        if self._screenshot_to is not None:
            path, self._screenshot_to = self._screenshot_to, None
            self.save_screenshot(path)
            self._log(f"screenshot saved to {path}")
        self._draw_overlays()
        self.window.swap_buffers()
        self.frames += 1

    def read_screen(self) -> np.ndarray:
        """The window's framebuffer as (H, W, 3) uint8, row 0 at the top."""
        width, height = self.window.buffer_size
        data = self.ctx.screen.read(viewport=(0, 0, width, height), components=3, alignment=1)
        return np.frombuffer(data, np.uint8).reshape(height, width, 3)[::-1].copy()

    def save_screenshot(self, path) -> Path:
        """Save the scene picture as drawn in the window (call right after the scene pass)."""
        from PIL import Image

        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        Image.fromarray(self.read_screen()).save(path)
        self.last_screenshot = path
        return path

    # -- overlays ----------------------------------------------------------------------------
    def _draw_overlays(self) -> None:
        screen = self.ctx.screen
        width, height = self.window.buffer_size
        if self.state.show_gizmos:
            aspect = width / max(height, 1)
            vp = self.view_camera.projection_matrix(aspect) @ self.view_camera.view_matrix
            gizmos = light_gizmos(self.scene, size=self.radius * 0.5, centre=self.centre)
            self.overlay.gizmos(screen, gizmos, vp)
        if self.imgui:
            self.imgui.new_frame(width, height, self._window_ms / 1000.0)
            if self.state.show_panel:
                from luciole.viewer.panel import draw_panel

                new = draw_panel(
                    self.state, self.scene, self.renderer.stats, self._window_ms, height
                )
                self._apply_state(new)
        now = _time.monotonic()
        self.messages = [(t, m) for t, m in self.messages if t > now][-4:]
        status = [] if (self.imgui and self.state.show_panel) else [self._status_line()]
        if not self.hud:
            status, self.messages = [], []
        self._text("status", status + [m for _, m in self.messages], (255, 255, 255, 255),
                   (0, 0, 0, 150), lambda w, h: (8, 8))  # fmt: skip
        errors = [line for text in self.errors.values() for line in text.splitlines()]
        if errors:
            errors = ["Error (the last good version keeps running):", *errors]
        self._text("errors", errors[:30], (255, 235, 235, 255), (140, 0, 0, 210),
                   lambda w, h: (8, height - h - 8), max_width=width - 16)  # fmt: skip
        if self.imgui:
            self.imgui.render(screen)
        self._help(width, height)  # over everything, the panel included

    def _help(self, width: int, height: int) -> None:
        from luciole.viewer.text import fitted_text_image

        key = ("help", width, height) if self.state.show_help else None
        if self._overlay_text.get("help") != key:
            self._overlay_text["help"] = key
            image = None
            if key:
                lines = ["luciole viewer keys", "", *help_lines()]
                image = fitted_text_image(lines, width - 16, height - 16, background=(0, 0, 0, 215))
            self.overlay.set_image("help", image)
        size = self.overlay.image_size("help")
        if size is not None:
            self.overlay.draw_image(self.ctx.screen, "help", (width - size[0]) // 2,
                                    max((height - size[1]) // 2, 0))  # fmt: skip

    def _status_line(self) -> str:
        s = self.state
        total = f" / {s.duration:.2f}" if s.duration else ""
        mode = ("playing" if s.playing else "paused") + ("" if s.loop else " (no loop)")
        return f"{s.controller.replace('_', ' ')}  t {s.time:.2f}{total} s  x{s.speed:g}  {mode}"

    def _text(self, key, lines, colour, background, place, max_width=None) -> None:
        """Draw a text box, re-rendering its image only when the text changes."""
        from luciole.viewer.text import text_image

        signature = (tuple(lines), max_width)
        if self._overlay_text.get(key) != signature:
            self._overlay_text[key] = signature
            image = text_image(list(lines), colour=colour, background=background,
                               max_width=max_width) if lines else None  # fmt: skip
            self.overlay.set_image(key, image)
        size = self.overlay.image_size(key)
        if size is not None:
            self.overlay.draw_image(self.ctx.screen, key, *place(*size))

    def _start_imgui(self):
        try:
            from luciole.viewer.imgui_renderer import ImGuiRenderer

            return ImGuiRenderer(self.ctx)
        except Exception as exc:  # the panel is optional: say why and go on without it
            print(f"luciole view: no ImGui panel ({type(exc).__name__}: {exc}); "
                  "using the text overlay", file=sys.stderr)  # fmt: skip
            return None

    # -- running -----------------------------------------------------------------------------
    def run(
        self, *, exit_after_frames: int | None = None, screenshot=None, state_file=None
    ) -> None:
        """Run until the window closes.

        ``exit_after_frames``, ``screenshot`` and ``state_file`` are hooks for tests and
        scripts: stop after that many frames, saving the last frame's scene picture to
        ``screenshot`` and the final state as JSON to ``state_file``.
        """
        try:
            while not self.window.is_closing:
                last = exit_after_frames is not None and self.frames + 1 >= exit_after_frames
                if last and screenshot:
                    self.request_screenshot(screenshot)
                self.frame()
                if last:
                    break
        finally:
            if state_file:
                self.write_state(state_file)
            self.close()

    def write_state(self, path) -> None:
        """Write the state, errors and camera pose as JSON (for tests and scripts)."""
        position, rotation = pose_from_camera(self.view_camera)
        data = {
            "state": asdict(self.state),
            "errors": self.errors,
            "frames": self.frames,
            "camera": {"position": position.tolist(), "rotation": rotation.tolist()},
            "user_camera": self.user_camera,
            "screenshot": str(self.last_screenshot) if self.last_screenshot else None,
        }
        Path(path).write_text(json.dumps(data, indent=2))

    def close(self) -> None:
        if self.window is None:
            return
        if getattr(self, "imgui", None):
            self.imgui.release()
            self.imgui = None
        self.overlay.release()
        self.renderer.release()
        self.window.close()
        self.window.destroy()
        self.window = None
        self._restore_egl()
