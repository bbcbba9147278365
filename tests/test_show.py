"""lc.show: the notebook output (PNG fallback, HTML, looping MP4) and lc.load_scene."""

from __future__ import annotations

import base64
import io
import re
import textwrap
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import luciole as lc
from luciole.scene.framing import frame_scene

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def small_scene(duration=None) -> lc.Scene:
    scene = lc.Scene(background=(0.1, 0.2, 0.3), duration=duration, name="small")
    scene.add(lc.Mesh(lc.geometry.box(1.5, 1.0, 1.0), lc.materials.GOLD))
    lamp = scene.add(lc.PointLight(position=(0, 2, 2)))
    if duration:
        lamp.add_keyframe(0.0, translation=(-3, 1, 2))
        lamp.add_keyframe(duration / 2, translation=(3, 1, 2))
    return scene


def decode_png(data: bytes) -> np.ndarray:
    return np.asarray(Image.open(io.BytesIO(data)).convert("RGB"))


def test_the_png_fallback_is_the_framed_render():
    scene = small_scene()
    view = lc.show(scene, size=(96, 64), interactive=False)
    expected = lc.render(scene, frame_scene(scene, 96 / 64), 96, 64, samples=4)
    assert np.array_equal(view.image, expected)
    assert np.array_equal(decode_png(view._repr_png_()), expected)
    bundle = view._repr_mimebundle_()
    assert np.array_equal(decode_png(base64.b64decode(bundle["image/png"])), expected)
    assert "text/html" not in bundle  # interactive=False: the still alone
    assert repr(view) == "<luciole image of Scene 'small', 96 x 64>"


def test_a_given_camera_and_time_are_used():
    scene = small_scene(duration=2.0)
    camera = lc.PerspectiveCamera(position=(0, 1, 4))
    view = lc.show(scene, camera, size=(64, 48), time=0.5, interactive=False, samples=0)
    assert np.array_equal(view.image, lc.render(scene, camera, 64, 48, time=0.5))
    assert not np.array_equal(view.image, lc.render(scene, camera, 64, 48, time=0.0))
    assert view.time == 0.5


def test_the_interactive_output_holds_html_and_the_png():
    view = lc.show(small_scene(), size=(96, 64))
    bundle = view._repr_mimebundle_()
    assert {"image/png", "text/plain"} <= bundle.keys()
    if getattr(lc, "export_html", None) is None:
        pytest.skip("lc.export_html (the web page) is not on this branch yet")
    html = bundle["text/html"]
    assert html.startswith('<div class="luciole-view"') and "<iframe srcdoc=" in html
    assert bundle["image/png"] in html  # the still under the page, for sanitized renderers


def test_a_video_loops_inline_with_the_still_as_poster():
    view = lc.show(small_scene(duration=1.0), size=(64, 48), duration=1.0, fps=10, samples=0)
    assert view.mp4[4:8] == b"ftyp"
    html = view._repr_html_()
    assert re.match(r"<video [^>]*autoplay loop muted playsinline", html)
    source = re.search(r'src="data:video/mp4;base64,([^"]+)"', html).group(1)
    assert base64.b64decode(source) == view.mp4
    assert f'poster="data:image/png;base64,{base64.b64encode(view.png).decode()}"' in html
    bundle = view._repr_mimebundle_()
    assert bundle["text/html"] == html and "image/png" in bundle


def test_video_frames_follow_the_animation(tmp_path):
    """The MP4's frames decode to the renders at k / fps (H.264 is lossy: close, not equal)."""
    import imageio

    scene = small_scene(duration=1.0)
    camera = lc.PerspectiveCamera(position=(0, 1, 4))
    view = lc.show(scene, camera, size=(64, 48), duration=0.5, fps=4, samples=0)
    path = view.save(tmp_path / "loop.mp4")
    frames = [np.asarray(f) for f in imageio.get_reader(path, "ffmpeg")]
    assert len(frames) == 2
    for k, frame in enumerate(frames):
        expected = lc.render(scene, camera, 64, 48, time=k / 4).astype(float)
        assert np.abs(frame - expected).mean() < 4
    assert np.abs(frames[0].astype(float) - frames[1]).mean() > 1  # the light moved


def test_bad_arguments_are_refused_by_the_call():
    scene = small_scene(duration=1.0)
    with pytest.raises(lc.ValidationError, match="even width and height"):
        lc.show(scene, size=(63, 48), duration=1.0)
    with pytest.raises(lc.ValidationError, match="size must be"):
        lc.show(scene, size=64)
    with pytest.raises(lc.ValidationError, match="time must be finite"):
        lc.show(scene, time=float("nan"))
    with pytest.raises(lc.ValidationError, match="duration must be > 0"):
        lc.show(scene, duration=0)
    with pytest.raises(lc.ValidationError, match="render size"):
        lc.show(scene, size=(0, 10))


def test_save_writes_each_kind(tmp_path):
    view = lc.show(small_scene(), size=(32, 24), interactive=False)
    assert np.array_equal(decode_png(view.save(tmp_path / "v.png").read_bytes()), view.image)
    assert "<img" in view.save(tmp_path / "v.html").read_text()
    with pytest.raises(lc.ValidationError, match=r"saves as \.png, \.html$"):
        view.save(tmp_path / "v.mp4")


def test_a_scene_file_is_shown_with_its_camera_and_settings():
    loaded = lc.load_scene(EXAMPLES / "practical6.toml")
    view = lc.show(EXAMPLES / "practical6.toml", size=(64, 36), interactive=False)
    assert np.array_equal(view.image, loaded.render(64, 36))  # the file's camera and samples


def test_load_scene_returns_what_the_file_defines(tmp_path):
    loaded = lc.load_scene(EXAMPLES / "exercise5.toml")
    assert isinstance(loaded, lc.LoadedScene) and lc.load_scene is lc.io.scene_file.load_scene
    assert isinstance(loaded.scene, lc.Scene) and loaded.scene.camera is loaded.camera
    assert loaded.size == (1280, 720) and loaded.samples == 4 and loaded.colorspace == "linear"
    assert loaded.duration == 4.0  # [scene] duration
    keyed = tmp_path / "keyed.toml"
    keyed.write_text(
        textwrap.dedent("""
        [[node]]
        name = "lamp"
        type = "point"
        [[animation]]
        node = "lamp"
        property = "position"
        times = [0.0, 2.5]
        values = [[0, 0, 0], [1, 0, 0]]
    """)
    )
    assert lc.load_scene(keyed).duration == 2.5  # no loop: the last key time
    still = tmp_path / "still.toml"
    still.write_text('[render]\nsize = "32x16"\ncolorspace = "srgb"\n')
    loaded = lc.load_scene(still)
    assert loaded.duration is None and loaded.size == (32, 16) and loaded.colorspace == "srgb"
    assert loaded.render().shape == (16, 32, 3)


def test_load_scene_reads_scripts_and_names_bad_files(tmp_path):
    loaded = lc.load_scene(EXAMPLES / "toon_outlines.py")
    assert isinstance(loaded.scene, lc.Scene) and isinstance(loaded.camera, lc.Camera)
    with pytest.raises(lc.SceneFileError, match="missing.toml: scene file not found"):
        lc.load_scene(tmp_path / "missing.toml")


def test_what_the_page_does_not_draw_is_said_from_the_callers_line():
    from luciole.web.export import WebExportWarning

    scene = small_scene()
    lamp = scene.lights()[0]
    lamp.cast_shadow = True  # drawn in the page; a map size keyframed is not played there
    lamp.shadow.animate("map_size", [0.0, 1.0], [512, 1024], interpolation="step")
    with pytest.warns(WebExportWarning, match=r"^lc.show: the interactive view: .*map_size") as got:
        lc.show(scene, size=(32, 24))
    assert all(Path(w.filename).name == "test_show.py" for w in got)
    lc.show(scene, size=(32, 24), interactive=False)  # no page, nothing to say
