"""The viewer in a real window under a virtual X server (Xvfb), compared with headless renders.

Xvfb is started here on a free display (``-displayfd``) with ``-fbdir``, so the tests also read
the pixels the X server shows. Windows run in a spawned worker process and headless
references in another one, so no GL context of these tests meets the rest of the suite's.
Every test skips, saying why, where Xvfb or the viewer packages are missing.
"""

from __future__ import annotations

import multiprocessing
import os
import shutil
import struct
import subprocess
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
import pytest

SIZE = (240, 160)

SCENE_A = """
[scene]
background = [0.1, 0.12, 0.2]
[render]
size = "240x160"
[camera]
type = "perspective"
fov = 50.0
position = [0.0, 1.5, 4.0]
target = [0.0, 0.0, 0.0]
[[node]]
name = "ground"
type = "mesh"
geometry = { primitive = "box", width = 6.0, height = 0.2, depth = 6.0 }
material = "pearl"
translation = [0.0, -1.0, 0.0]
[[node]]
name = "ball"
type = "mesh"
geometry = { primitive = "sphere", radius = 0.8 }
material = "gold"
[[node]]
name = "sun"
type = "directional"
direction = [-0.3, -1.0, -0.5]
diffuse = 0.8
specular = 0.8
[[node]]
name = "lamp"
type = "point"
position = [1.5, 1.5, 1.5]
diffuse = [0.2, 0.4, 1.0]
linear = 0.3
"""
SCENE_B = SCENE_A.replace('material = "gold"', 'material = "emerald"')
SCENE_BROKEN = SCENE_A.replace('material = "gold"', 'material = "gold')  # unterminated string


# -- X server -------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def xserver(tmp_path_factory):
    for module in ("glfw", "moderngl_window", "imgui_bundle"):
        pytest.importorskip(module, reason=f"the viewer extra is not installed ({module})")
    xvfb = shutil.which("Xvfb")
    if xvfb is None:
        pytest.skip("Xvfb is not installed (Debian: apt-get install xvfb)")
    fbdir = tmp_path_factory.mktemp("xvfb")
    read_fd, write_fd = os.pipe()
    proc = subprocess.Popen(
        [
            xvfb,
            "-displayfd",
            str(write_fd),
            "-screen",
            "0",
            "800x600x24",
            "-nolisten",
            "tcp",
            "-fbdir",
            str(fbdir),
        ],  # fmt: skip
        pass_fds=(write_fd,),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
    )
    os.close(write_fd)
    number = b""
    deadline = time.monotonic() + 15
    while not number.endswith(b"\n") and time.monotonic() < deadline and proc.poll() is None:
        chunk = os.read(read_fd, 16)
        if not chunk:
            break
        number += chunk
    os.close(read_fd)
    if not number.strip().isdigit():
        proc.kill()
        reason = proc.communicate()[1].decode(errors="replace").strip().splitlines()[-1:]
        pytest.skip(f"Xvfb could not start: {reason or 'no display number reported'}")
    yield {"display": f":{number.strip().decode()}", "fbdir": fbdir}
    proc.terminate()
    proc.wait(timeout=10)


def _child_env(env: dict) -> None:
    for key, value in env.items():
        if value is None:
            os.environ.pop(key, None)
        else:
            os.environ[key] = value


@pytest.fixture(scope="module")
def window_worker(xserver):
    spawn = multiprocessing.get_context("spawn")
    env = {"DISPLAY": xserver["display"], "WAYLAND_DISPLAY": None}
    with ProcessPoolExecutor(1, mp_context=spawn, initializer=_child_env, initargs=(env,)) as pool:
        yield lambda fn, *args: pool.submit(fn, *args).result(timeout=120)


@pytest.fixture(scope="module")
def headless(xserver):
    spawn = multiprocessing.get_context("spawn")
    env = {"DISPLAY": None, "WAYLAND_DISPLAY": None}
    with ProcessPoolExecutor(1, mp_context=spawn, initializer=_child_env, initargs=(env,)) as pool:
        yield lambda fn, *args: pool.submit(fn, *args).result(timeout=120)


# -- run in the worker processes --------------------------------------------------------------
def _animated_scene():
    import luciole as lc

    scene = lc.Scene(background=(0.3, 0.3, 0.3))
    scene.add(lc.Mesh(lc.geometry.sphere(radius=1.0), lc.materials.WHITE_PLASTIC))
    light = scene.add(lc.PointLight(position=(-3, 1, 2), diffuse=(1.0, 0.8, 0.2)))
    light.animate("position", [0.0, 2.0], [(-3, 1, 2), (3, 1, 2)])
    return scene, lc.PerspectiveCamera(position=(0, 0, 4), target=(0, 0, 0))


def _render_reference(source, size, t):
    from luciole.gl.renderer import Renderer

    if source == "animated":
        scene, camera = _animated_scene()
    else:
        from luciole.io.scene_file import loads_scene

        loaded = loads_scene(source)
        scene, camera = loaded.scene, loaded.camera
    with Renderer(*size) as renderer:
        return renderer.render(scene, camera, time=t)


def read_xwd(path: Path, x: int, y: int, width: int, height: int) -> np.ndarray:
    """The RGB pixels of a rectangle of an Xvfb ``-fbdir`` screen file (XWD, 32 bpp)."""
    data = path.read_bytes()
    header = struct.unpack(">25I", data[:100])
    header_size, screen_w, screen_h, byte_order = header[0], header[4], header[5], header[7]
    bytes_per_line, ncolours = header[12], header[19]
    pixels = np.frombuffer(data, np.uint8, bytes_per_line * screen_h, header_size + ncolours * 12)
    pixels = pixels.reshape(screen_h, bytes_per_line)[:, : screen_w * 4].reshape(
        screen_h, screen_w, 4
    )
    rgb = pixels[..., [2, 1, 0]] if byte_order == 0 else pixels[..., [1, 2, 3]]
    return rgb[y : y + height, x : x + width].copy()


def _open(scene, camera, **kw):
    from luciole.viewer.app import ViewerApp
    from luciole.viewer.state import ViewerState

    state = kw.pop("state", ViewerState(playing=False))
    return ViewerApp(scene, camera, size=SIZE, state=state, panel=False, hud=False,
                     vsync=False, **kw)  # fmt: skip


def _shot(app, tmp: Path) -> np.ndarray:
    from PIL import Image

    path = tmp / f"shot-{app.frames}.png"
    app.request_screenshot(path)
    app.frame()
    return np.asarray(Image.open(path).convert("RGB"))


def _on_screen(app, fbdir) -> np.ndarray:
    time.sleep(0.1)  # let the X server finish the swap
    x, y = app.window.position
    return read_xwd(Path(fbdir) / "Xvfb_screen0", x, y, *app.window.buffer_size)


def _window_at_time(fbdir, tmp, t):
    from luciole.viewer.state import ViewerState

    scene, camera = _animated_scene()
    app = _open(scene, camera, state=ViewerState(time=t, playing=False))
    try:
        app.frame()
        shot = _shot(app, Path(tmp))
        return shot, _on_screen(app, fbdir), app.renderer.stats
    finally:
        app.close()


def _pump_until(app, condition, timeout=15.0):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        app.frame()
        if condition():
            return True
        time.sleep(0.03)
    return False


def _write(path: Path, text: str) -> None:
    # Save like an editor: write a new file, then rename it over the old one.
    tmp = path.with_suffix(".tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def _live_reload(fbdir, tmp):
    from luciole.io.scene_file import load_scene

    tmp = Path(tmp)
    path = tmp / "scene.toml"
    path.write_text(SCENE_A)
    loaded = load_scene(path)
    app = _open(loaded.scene, loaded.camera, scene_path=path)
    out = {}
    try:
        app.frame()
        out["a"] = _shot(app, tmp)
        _write(path, SCENE_B)
        out["b_seen"] = _pump_until(app, lambda: app.scene.find("ball").material.name == "emerald")
        out["b"] = _shot(app, tmp)
        _write(path, SCENE_BROKEN)
        out["error_seen"] = _pump_until(app, lambda: "scene" in app.errors)
        out["error"] = app.errors.get("scene", "")
        out["broken"] = _shot(app, tmp)
        out["broken_on_screen"] = _on_screen(app, fbdir)
        _write(path, SCENE_A)
        out["fixed_seen"] = _pump_until(app, lambda: "scene" not in app.errors)
        out["fixed"] = _shot(app, tmp)
        # The user moves the camera; a reload keeps that view.
        app.controller.drag(40, 15)
        app.user_camera = True
        app.frame()
        from luciole.viewer.controllers import pose_from_camera

        before = pose_from_camera(app.view_camera)
        _write(path, SCENE_B)
        out["b2_seen"] = _pump_until(app, lambda: app.scene.find("ball").material.name == "emerald")
        after = pose_from_camera(app.view_camera)
        out["pose_kept"] = all(np.allclose(p, q) for p, q in zip(before, after, strict=True))
        return out
    finally:
        app.close()


def _keys_through_x(fbdir, tmp):
    from luciole.io.scene_file import loads_scene

    tmp = Path(tmp)
    loaded = loads_scene(SCENE_A)
    app = _open(loaded.scene, loaded.camera, screenshot_dir=tmp)
    states = {}

    def xdo(*args):
        subprocess.run(["xdotool", *args], check=True, timeout=10)
        for _ in range(4):
            app.frame()
            time.sleep(0.02)

    try:
        app.frame()
        plain = _shot(app, tmp)
        x, y = app.window.position
        xdo("mousemove", "--sync", str(x + 60), str(y + 60))  # focus follows the pointer
        x_keys = ["F4", "space", "c", "g", "F6", "equal", "F1", "F2"]  # X keysym names
        for key in x_keys:
            xdo("key", key)
            states[key.lower()] = app.state
        app.press("f1")  # help off again, so the screenshot below shows the scene
        states["wireframe_shot_differs"] = not np.array_equal(_shot(app, tmp), plain)
        states["screenshots"] = sorted(p.name for p in tmp.glob("luciole-*.png"))
        app.press("c")
        app.press("c")  # back to orbit
        distance = app.controller.distance
        xdo("click", "4")  # wheel away from the user: zoom in
        states["zoomed_in"] = app.controller.distance < distance
        yaw = app.controller.yaw
        xdo("mousedown", "1")
        xdo("mousemove", "--sync", str(x + 120), str(y + 70))
        xdo("mouseup", "1")
        states["dragged"] = app.user_camera and app.controller.yaw != yaw
        xdo("key", "Escape")
        states["closing"] = app.window.is_closing
        return states
    finally:
        app.close()


def _shader_error(tmp):
    from luciole.errors import ShaderError
    from luciole.io.scene_file import loads_scene

    tmp = Path(tmp)
    loaded = loads_scene(SCENE_A)
    app = _open(loaded.scene, loaded.camera)
    try:
        app.frame()
        before = _shot(app, tmp)
        real = app.renderer.reload_shaders

        def broken():
            raise ShaderError("phong.frag:12: 'surfel_colour' : undeclared identifier")

        app.renderer.reload_shaders = broken
        app.press("f3")
        error = app.errors.get("shader")
        after = _shot(app, tmp)
        app.renderer.reload_shaders = real
        app.press("f3")
        watched = {str(p) for p in app.watcher.paths}
        shaders = {str(Path(p).resolve()) for p in app.renderer.shader_paths()}
        return error, before, after, app.errors.get("shader"), shaders <= watched
    finally:
        app.close()


def _resize(tmp):
    from luciole.io.scene_file import loads_scene

    loaded = loads_scene(SCENE_A)
    app = _open(loaded.scene, loaded.camera)
    try:
        app.frame()
        app.window.size = (300, 200)
        _pump_until(app, lambda: app.renderer.size == (300, 200), timeout=5)
        return _shot(app, Path(tmp))
    finally:
        app.close()


def _panel(fbdir, tmp):
    from luciole.io.scene_file import loads_scene
    from luciole.viewer.app import ViewerApp
    from luciole.viewer.state import ViewerState

    loaded = loads_scene(SCENE_A)
    app = ViewerApp(loaded.scene, loaded.camera, size=(480, 360), panel=True, vsync=False,
                    state=ViewerState(playing=False))  # fmt: skip
    try:
        for _ in range(3):
            app.frame()
        scene_only = _shot(app, Path(tmp))
        shown = _on_screen(app, fbdir)
        toggled = None
        if shutil.which("xdotool"):  # click the sun's checkbox in the panel
            from luciole.viewer.panel import item_rects

            x0, y0, x1, y1 = item_rects["light:0"]
            wx, wy = app.window.position
            cx, cy = str(int(wx + (x0 + x1) / 2)), str(int(wy + (y0 + y1) / 2))
            subprocess.run(["xdotool", "mousemove", "--sync", cx, cy, "click", "1"], timeout=10)
            _pump_until(app, lambda: not loaded.scene.find("sun").enabled, timeout=5)
            toggled = (loaded.scene.find("sun").enabled, _shot(app, Path(tmp)))
        return app.imgui is not None, scene_only, shown, dict(app.errors), toggled
    finally:
        app.close()


# -- the tests --------------------------------------------------------------------------------
def assert_close(a: np.ndarray, b: np.ndarray, tolerance: int = 2) -> None:
    assert a.shape == b.shape
    diff = np.abs(a.astype(int) - b.astype(int))
    assert diff.max() <= tolerance, f"max difference {diff.max()}, mean {diff.mean():.3f}"


def test_window_pixels_match_a_headless_render_at_the_same_time(
    window_worker, headless, xserver, tmp_path
):
    shot, on_screen, stats = window_worker(
        _window_at_time, str(xserver["fbdir"]), str(tmp_path), 0.75
    )
    reference = headless(_render_reference, "animated", SIZE, 0.75)
    assert_close(shot, reference)
    assert_close(on_screen, reference)  # what the X server shows, not only the GL buffer
    other_time = headless(_render_reference, "animated", SIZE, 0.0)
    assert np.abs(other_time.astype(int) - reference.astype(int)).max() > 20  # time matters
    assert stats["point_lights"] == 1 and stats["triangles"] > 0


def test_editing_the_scene_file_changes_the_picture_and_a_broken_edit_keeps_it(
    window_worker, headless, xserver, tmp_path
):
    out = window_worker(_live_reload, str(xserver["fbdir"]), str(tmp_path))
    assert_close(out["a"], headless(_render_reference, SCENE_A, SIZE, None))
    assert out["b_seen"], "the edited scene file was not picked up"
    assert_close(out["b"], headless(_render_reference, SCENE_B, SIZE, None))
    assert out["error_seen"], "the broken scene file raised no visible error"
    assert "scene.toml" in out["error"]
    np.testing.assert_array_equal(out["broken"], out["b"])  # the last good picture stays
    bottom_left = out["broken_on_screen"][-30:, 10:60].astype(int)
    assert (bottom_left[..., 0] - bottom_left[..., 2]).mean() > 40  # the red error box
    assert out["fixed_seen"]
    assert_close(out["fixed"], out["a"])
    assert out["b2_seen"] and out["pose_kept"]


def test_keys_sent_through_the_x_server_change_the_state(window_worker, xserver, tmp_path):
    if shutil.which("xdotool") is None:
        pytest.skip("xdotool is not installed (Debian: apt-get install xdotool)")
    s = window_worker(_keys_through_x, str(xserver["fbdir"]), str(tmp_path))
    assert s["f4"].playing is True  # started paused: F4 plays
    assert s["space"].playing is False
    assert s["c"].controller == "first_person"
    assert s["g"].show_gizmos and s["f6"].wireframe and s["f1"].show_help
    assert s["equal"].speed == 2.0
    assert s["wireframe_shot_differs"]
    assert s["screenshots"] == ["luciole-0001.png"]  # F2
    assert s["zoomed_in"] and s["dragged"]  # the mouse drives the orbit camera
    assert s["closing"]  # Escape


def test_a_broken_shader_keeps_the_old_program_and_shows_the_error(window_worker, tmp_path):
    error, before, after, error_after_fix, watched = window_worker(_shader_error, str(tmp_path))
    assert "phong.frag:12" in error
    np.testing.assert_array_equal(before, after)
    assert error_after_fix is None
    assert watched  # every shader file is watched for live reload


def test_window_resize_resizes_the_picture(window_worker, headless, tmp_path):
    shot = window_worker(_resize, str(tmp_path))
    assert_close(shot, headless(_render_reference, SCENE_A, (300, 200), None))


def test_imgui_panel_draws_over_the_scene_not_into_screenshots(
    window_worker, headless, xserver, tmp_path
):
    has_panel, scene_only, shown, errors, toggled = window_worker(
        _panel, str(xserver["fbdir"]), str(tmp_path)
    )
    assert has_panel, "Dear ImGui could not start (see the worker's stderr)"
    assert errors == {}
    assert_close(scene_only, headless(_render_reference, SCENE_A, (480, 360), None))
    differs = np.abs(shown.astype(int) - scene_only.astype(int)).max(axis=2) > 30
    assert differs[10:200, 10:300].mean() > 0.3  # the panel is on screen, top left
    assert differs[250:, 380:].mean() < 0.01  # and nowhere else
    if toggled is not None:  # a click on the panel switches the sun off, live
        enabled, picture = toggled
        assert enabled is False
        assert np.abs(picture.astype(int) - scene_only.astype(int)).max() > 30


# -- the command ------------------------------------------------------------------------------
def _luciole(args, env, cwd):
    return subprocess.run([sys.executable, "-m", "luciole", *args], env=env, cwd=cwd,
                          capture_output=True, text=True, timeout=120)  # fmt: skip


def test_view_without_a_display_says_how_to_render_headless(tmp_path):
    (tmp_path / "a.toml").write_text(SCENE_A)
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    result = _luciole(["view", "a.toml"], env, tmp_path)
    assert result.returncode == 1
    assert "no" in result.stderr and "display" in result.stderr
    assert "luciole render" in result.stderr and "xvfb-run" in result.stderr
    assert "Traceback" not in result.stderr


def test_view_of_a_broken_scene_fails_with_the_error(xserver, tmp_path):
    (tmp_path / "bad.toml").write_text(SCENE_BROKEN)
    result = _luciole(["view", "bad.toml"], {**os.environ, "DISPLAY": xserver["display"]}, tmp_path)
    assert result.returncode == 1
    assert "bad.toml" in result.stderr and "Traceback" not in result.stderr


def test_view_command_hooks_keys_and_screenshot(xserver, tmp_path):
    import json

    from PIL import Image

    (tmp_path / "a.toml").write_text(SCENE_A)
    result = _luciole(
        [
            "view",
            "a.toml",
            "--size",
            "200x150",
            "--paused",
            "--exit-after-frames",
            "3",
            "--screenshot",
            "shot.png",
            "--state-file",
            "state.json",
            "--keys",
            "f4,c,g,f6,equal,shift+right,f4",
        ],  # fmt: skip
        {**os.environ, "DISPLAY": xserver["display"]},
        tmp_path,
    )
    assert result.returncode == 0, result.stderr
    state = json.loads((tmp_path / "state.json").read_text())["state"]
    assert state["playing"] is False and state["controller"] == "first_person"
    assert state["show_gizmos"] and state["wireframe"] and state["speed"] == 2.0
    assert state["time"] == pytest.approx(1.0)
    assert Image.open(tmp_path / "shot.png").size == (200, 150)


def test_headless_render_then_viewer_then_headless_render_in_one_process(xserver, tmp_path):
    # lc.render leaves an EGL context current; the viewer must step it aside (egl_guard).
    script = f"""
import numpy as np, luciole as lc
from luciole.io.scene_file import loads_scene
from luciole.viewer.app import ViewerApp
loaded = loads_scene({SCENE_A!r})
first = lc.render(loaded.scene, loaded.camera, 64, 48)
app = ViewerApp(loaded.scene, loaded.camera, size=(64, 48), panel=False, vsync=False)
app.frame()
app.close()
again = lc.render(loaded.scene, loaded.camera, 64, 48)
print("same" if np.array_equal(first, again) else "different")
"""
    env = {**os.environ, "DISPLAY": xserver["display"]}
    result = subprocess.run([sys.executable, "-c", script], env=env, cwd=tmp_path,
                            capture_output=True, text=True, timeout=120)  # fmt: skip
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "same"
