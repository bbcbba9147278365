"""Exported pages in a real browser: Debian's Chromium driven by Playwright (WebGL2 on its
SwiftShader, no GPU), against the desktop renderer's images of the same frames.

Skipped, saying why, without the ``web`` extra (Playwright) or a system Chromium
(``apt-get install chromium``; ``LUCIOLE_CHROMIUM`` names another executable). One browser
serves the whole module; pages are small (160 x 90).
"""

from __future__ import annotations

import base64
import io
import os
import shutil
from pathlib import Path

import numpy as np
import pytest

import luciole as lc
from conftest import assert_images_close
from luciole.io.scene_file import load_scene

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
SIZE = (160, 90)
#: Rasterizers differ at edges: the issue's tolerance over all channel values.
TOLERANCE = {"tolerance": 8, "fraction": 0.99, "mean": 1.5}
#: What Debian's Chromium needs to offer WebGL2 with no GPU (ANGLE on SwiftShader).
CHROMIUM_ARGS = ("--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--ignore-gpu-blocklist")


def chromium_path() -> str | None:
    """The system Chromium: ``LUCIOLE_CHROMIUM``, else ``chromium`` or ``chromium-browser``."""
    given = os.environ.get("LUCIOLE_CHROMIUM")
    if given:
        return given
    return shutil.which("chromium") or shutil.which("chromium-browser")


@pytest.fixture(scope="module")
def browser():
    sync_api = pytest.importorskip(
        "playwright.sync_api",
        reason="the web tests need the 'web' extra (pip install luciole[web])",
    )
    executable = chromium_path()
    if executable is None:
        pytest.skip("no system Chromium (Debian: apt-get install chromium)")
    with sync_api.sync_playwright() as playwright:
        try:
            launched = playwright.chromium.launch(executable_path=executable, args=CHROMIUM_ARGS)
        except Exception as exc:  # noqa: BLE001 - any launch failure is a reason to skip
            pytest.skip(f"Chromium at {executable} did not start: {exc}")
        yield launched
        launched.close()


def open_page(browser, path: Path, query: str = ""):
    """A tab showing ``path``, once its first frame is on screen (fails on a page error)."""
    page = browser.new_page(viewport={"width": 480, "height": 320})
    errors: list[str] = []
    page.on("pageerror", lambda error: errors.append(str(error)))
    page.goto(path.as_uri() + query)
    page.wait_for_function(
        "document.body.dataset.ready === '1' || document.body.dataset.error !== undefined",
        timeout=60000,
    )
    failure = page.evaluate("document.body.dataset.error")
    assert failure is None and not errors, failure or errors
    return page


def canvas_image(page) -> np.ndarray:
    """The canvas as (H, W, 3) uint8, from a screenshot of the element."""
    from PIL import Image

    png = page.locator("#luciole").screenshot()
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"))


def after_redraw(page, action) -> np.ndarray:
    """Do ``action()`` (user input), wait until the page has drawn and shown a new frame,
    and return the canvas."""
    start = page.evaluate("window.luciole.frames")
    action()
    page.wait_for_function(f"window.luciole.frames > {start}", timeout=10000)
    page.evaluate("new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)))")
    return canvas_image(page)


def export(example: str, folder: Path) -> Path:
    loaded = load_scene(EXAMPLES / example)
    path = folder / (Path(example).stem + ".html")
    lc.export_html(loaded.scene, loaded.camera, path, size=SIZE, samples=loaded.samples,
                   colorspace=loaded.colorspace, tone_mapping=loaded.tone_mapping)  # fmt: skip
    return path


def desktop_image(example: str, time: float) -> np.ndarray:
    """What ``luciole render EXAMPLE --time T --size 160x90`` writes (shadows and all)."""
    loaded = load_scene(EXAMPLES / example)
    return loaded.render(*SIZE, time=time)


#: Frames worth comparing per example; any other example is compared at 1 s.
TIMES = {
    "exercise5.toml": (1.3,),
    "figure5_cartoon.py": (2.5,),  # posterize steps keyed to 3, the red light mid-sweep
    "underwater_dive.py": (0.5, 4.0),  # above the water (the haze), and under it
    "practical6.toml": (0.0,),
}
#: Examples the page does not draw as luciole render does yet, and why.
NOT_IN_THE_PAGE: dict[str, str] = {}
#: Examples compared with another tolerance, and why.
TOLERANCE_FOR = {
    # hundreds of 2-4 px sparks are nearly all edge pixels, whose 4x MSAA coverage differs
    # between SwiftShader and llvmpipe; the closed form itself is compared number for number
    # (test_the_page_evaluates_the_emitters_closed_form_as_luciole_does)
    "particles_fountain.py": {"tolerance": 8, "fraction": 0.98, "mean": 1.5},
}
EXAMPLE_FRAMES = [
    pytest.param(
        path.name,
        time,
        marks=[pytest.mark.xfail(strict=True, reason=NOT_IN_THE_PAGE[path.name])]
        if path.name in NOT_IN_THE_PAGE
        else [],
    )
    for path in sorted(EXAMPLES.glob("*.toml")) + sorted(EXAMPLES.glob("*.py"))
    for time in TIMES.get(path.name, (1.0,))
]


@pytest.mark.filterwarnings("ignore::luciole.web.export.WebExportWarning")
@pytest.mark.parametrize(("example", "time"), EXAMPLE_FRAMES)
def test_still_frame_matches_luciole_render(browser, tmp_path, example, time):
    """Every example: the page at ?time=T&still=1 against luciole render --time T."""
    assert {"practical6.toml", "toon_outlines.py", "underwater_dive.py"} <= set(
        frame.values[0] for frame in EXAMPLE_FRAMES
    )
    path = export(example, tmp_path)
    page = open_page(browser, path, f"?time={time}&still=1")
    try:
        actual = canvas_image(page)
    finally:
        page.close()
    name = f"web_{Path(example).stem}_{time:g}"
    tolerance = TOLERANCE_FOR.get(example, TOLERANCE)
    assert_images_close(name, actual, desktop_image(example, time), **tolerance)


def _surfaces_scene():
    """Issue 10's maps: a bump-mapped Blinn-Phong floor with an emissive tint, a bumpy ball."""
    y, x = np.mgrid[0:64, 0:64] / 64.0
    bumps = lc.textures.normal_map_from_heights(
        0.5 + 0.5 * np.sin(6.28 * 4 * x) * np.sin(6.28 * 3 * y), scale=4.0
    )
    scene = lc.Scene(background=(0.2, 0.2, 0.25))
    floor = lc.PhongMaterial(
        diffuse=(0.8, 0.7, 0.5), specular=0.6, shininess=30.0, normal_map=bumps,
        shading="blinn", emissive=(0.05, 0.0, 0.0),
    )  # fmt: skip
    turn = lc.math.quat_from_axis_angle((1, 0, 0), 30)
    scene.add(lc.Mesh(lc.geometry.plane(6, 6), floor, rotation=turn))
    ball = lc.PhongMaterial(diffuse=(0.2, 0.4, 0.9), specular=0.8, shininess=60.0, normal_map=bumps)
    scene.add(lc.Mesh(lc.geometry.sphere(0.8), ball, translation=(1.5, 0.8, 0)))
    scene.add(lc.PointLight(position=(-1, 2, 2), linear=0.2))
    scene.add(lc.DirectionalLight(direction=(0.3, -1, -0.4), diffuse=0.4))
    return scene, lc.PerspectiveCamera(position=(0, 3, 6), target=(0, 0, 0))


def _cube_scene():
    """A skybox, a sphere reflecting it, a transparent box in front of both."""
    faces = []
    colours = [(1, 0, 0), (0, 1, 1), (0, 1, 0), (1, 0, 1), (0, 0, 1), (1, 1, 0)]
    y, x = np.mgrid[0:16, 0:16]
    checks = 0.4 + 0.6 * ((x // 4 + y // 4) % 2)
    for colour in colours:
        faces.append(np.round(255 * np.array(colour) * checks[..., None]).astype(np.uint8))
    sky = lc.CubeTexture(faces, filter="linear")
    scene = lc.Scene(background=sky)
    mirror = lc.PhongMaterial(diffuse=0.3, specular=0.5, shininess=40.0, environment=sky,
                              reflectivity=0.7)  # fmt: skip
    scene.add(lc.Mesh(lc.geometry.sphere(1.0), mirror))
    glass = lc.PhongMaterial(diffuse=(0.9, 0.5, 0.2), opacity=0.5)
    scene.add(lc.Mesh(lc.geometry.box(1, 1, 1), glass, translation=(1.6, 0, 0.5)))
    scene.add(lc.DirectionalLight(direction=(0.3, -1, -0.4)))
    return scene, lc.PerspectiveCamera(position=(0.5, 1, 4), target=(0, 0, 0))


def _vertex_colors_scene():
    """Vertex colours (Geometry.colors) on a Phong sphere and a toon box, a plain sphere
    sharing the Phong material (it keeps the material's own program), and a rotated texture
    with a wrap mode per axis."""
    scene = lc.Scene(background=(0.1, 0.1, 0.12))
    sphere = lc.geometry.sphere(0.9)
    sphere.colors = 0.5 + 0.5 * sphere.normals  # a colour per direction, alpha 1
    plain = lc.PhongMaterial(diffuse=(0.9, 0.9, 0.9), specular=0.4, shininess=30.0)
    scene.add(lc.Mesh(sphere, plain, translation=(-1.1, 0, 0)))
    scene.add(lc.Mesh(lc.geometry.sphere(0.5), plain, translation=(0, 1.2, -1)))
    box = lc.geometry.box(1, 1, 1)
    box.colors = np.clip(box.positions + 0.5, 0.0, 1.0)
    scene.add(lc.Mesh(box, lc.ToonMaterial(color=(1, 1, 1)), translation=(1.1, 0, 0)))
    # a rotated texture with a wrap mode per axis (KHR_texture_transform, wrapS / wrapT)
    turned = lc.Texture(lc.textures.checker(4, 8).image, wrap=("mirrored_repeat", "clamp_to_edge"),
                        uv_scale=(2.0, 1.5), uv_offset=(-0.2, -0.1), uv_rotation=0.5)  # fmt: skip
    floor = lc.PhongMaterial(diffuse=0.8, texture=turned)
    scene.add(lc.Mesh(lc.geometry.plane(5, 3), floor, translation=(0, -1, -1),
                      rotation=lc.math.quat_from_axis_angle((1, 0, 0), -70)))  # fmt: skip
    scene.add(lc.PointLight(position=(-1, 2, 2), linear=0.2))
    scene.add(lc.DirectionalLight(direction=(0.3, -1, -0.4), diffuse=0.4))
    return scene, lc.PerspectiveCamera(position=(0, 1, 4.5), target=(0, 0, 0))


@pytest.mark.parametrize("build", [_surfaces_scene, _cube_scene, _vertex_colors_scene],
                         ids=["maps", "cubes", "vertex_colors"])  # fmt: skip
def test_surfaces_match_luciole_render(browser, tmp_path, build):
    """Issue 10's surfaces, which the page knows nothing about by name: the desktop's
    programs and binders, and cube maps as the desktop stores them."""
    scene, camera = build()
    path = tmp_path / "surfaces.html"
    assert lc.export_html(scene, camera, path, size=SIZE) == []
    page = open_page(browser, path, "?still=1")
    try:
        actual = canvas_image(page)
    finally:
        page.close()
    expected = lc.render(scene, camera, *SIZE, samples=4)
    assert_images_close(f"web_surfaces_{build.__name__}", actual, expected, **TOLERANCE)


def test_hidpi_draws_at_the_device_pixel_ratio(browser, tmp_path):
    """deviceScaleFactor 2: a drawing buffer of twice the size (sharp), the canvas's CSS size
    unchanged, the picture that of luciole render at the doubled size."""
    scene, camera = _surfaces_scene()
    path = tmp_path / "hidpi.html"
    lc.export_html(scene, camera, path, size=SIZE)
    context = browser.new_context(viewport={"width": 480, "height": 320}, device_scale_factor=2)
    page = context.new_page()
    try:
        page.goto(path.as_uri() + "?still=1")
        page.wait_for_function("document.body.dataset.ready === '1'", timeout=30000)
        sizes = page.evaluate(
            "(() => { const c = document.getElementById('luciole');"
            " return [c.width, c.height, c.clientWidth, c.clientHeight]; })()"
        )
        actual = canvas_image(page)
    finally:
        context.close()
    assert sizes == [2 * SIZE[0], 2 * SIZE[1], *SIZE]
    assert actual.shape == (2 * SIZE[1], 2 * SIZE[0], 3)
    expected = lc.render(scene, camera, 2 * SIZE[0], 2 * SIZE[1], samples=4)
    assert_images_close("web_hidpi", actual, expected, **TOLERANCE)


def test_a_new_pixel_ratio_resizes_the_drawing_buffer(browser, tmp_path):
    """A page shown at ratio 1, then at 2 (a window moved to a HiDPI screen): redrawn sharp."""
    scene, camera = _surfaces_scene()
    path = tmp_path / "moved.html"
    lc.export_html(scene, camera, path, size=SIZE)
    page = open_page(browser, path, "?still=1")
    try:
        assert page.evaluate("document.getElementById('luciole').width") == SIZE[0]
        cdp = page.context.new_cdp_session(page)
        metrics = {"width": 480, "height": 320, "deviceScaleFactor": 2, "mobile": False}
        cdp.send("Emulation.setDeviceMetricsOverride", metrics)
        page.wait_for_function(f"document.getElementById('luciole').width === {2 * SIZE[0]}")
        # The drawing buffer itself (Playwright's screenshots keep the context's own scale),
        # read in the task that draws it.
        url = page.evaluate(
            "(() => { window.luciole.frame();"
            " return document.getElementById('luciole').toDataURL(); })()"
        )
    finally:
        page.close()
    from PIL import Image

    png = base64.b64decode(url.split(",", 1)[1])
    actual = np.asarray(Image.open(io.BytesIO(png)).convert("RGB"))
    expected = lc.render(scene, camera, 2 * SIZE[0], 2 * SIZE[1], samples=4)
    assert_images_close("web_moved_to_hidpi", actual, expected, **TOLERANCE)


@pytest.mark.parametrize("start", [1.0, 0.4])
def test_opacity_animated_across_one_switches_the_pass(browser, tmp_path, start):
    """A glass ball's opacity keyed 1 -> 0.3 -> 1 (and 0.4 -> 1 -> 0.4): blended below 1,
    opaque at 1, in the page as on the desktop, whichever side the export started on."""
    scene, camera = _cube_scene()
    ball = scene.add(lc.Mesh(lc.geometry.sphere(0.6), lc.PhongMaterial(diffuse=(0.2, 0.8, 0.3)),
                             translation=(-0.8, 0.3, 1.2)))  # fmt: skip
    other = 0.3 if start == 1.0 else 1.0
    ball.material.animate("opacity", [0.0, 1.0, 2.0], [start, other, start])
    path = tmp_path / "opacity.html"
    assert lc.export_html(scene, camera, path, size=SIZE) == []
    for time in (0.0, 1.0):
        page = open_page(browser, path, f"?time={time}&still=1")
        try:
            actual = canvas_image(page)
        finally:
            page.close()
        expected = lc.render(scene, camera, *SIZE, samples=4, time=time)
        assert_images_close(f"web_opacity_{start:g}_{time:g}", actual, expected, **TOLERANCE)


def _many_lights(count: int):
    """``count`` small point lights over a floor and a ball: past the unrolled loops' limit
    (40), past the uniform block's capacity (180: the data texture)."""
    scene = lc.Scene(background=0.1)
    scene.add(lc.Mesh(lc.geometry.box(8, 0.2, 8), lc.materials.PEARL, translation=(0, -1, 0)))
    scene.add(lc.Mesh(lc.geometry.sphere(0.8), lc.materials.GOLD))
    angles = np.linspace(0.0, 2.0 * np.pi, count, endpoint=False)
    for k, angle in enumerate(angles):
        colour = [(0.3, 0.05, 0.05), (0.05, 0.3, 0.05), (0.05, 0.05, 0.3)][k % 3]
        radius = 1.5 + 2.0 * (k % 5) / 5
        position = (radius * np.cos(angle), -0.4 + 0.3 * (k % 4), radius * np.sin(angle))
        scene.add(lc.PointLight(position=position, diffuse=colour, specular=colour,
                                linear=1.0, quadratic=2.0))  # fmt: skip
    scene.add(lc.DirectionalLight(direction=(0.2, -1, -0.3), diffuse=0.2))
    return scene, lc.PerspectiveCamera(position=(0, 4, 6), target=(0, -0.5, 0))


@pytest.mark.parametrize("count", [40, 180])
def test_light_loops_and_storages_match_luciole_render(browser, tmp_path, count):
    """Up to 32 lights the page writes its light loops out (every example); past that it
    loops, and past the uniform block's 170 records it reads a data texture."""
    scene, camera = _many_lights(count)
    path = tmp_path / "lights.html"
    assert lc.export_html(scene, camera, path, size=SIZE) == []
    page = open_page(browser, path, "?still=1")
    try:
        actual = canvas_image(page)
        storage = page.evaluate("[window.luciole.data.lights_in_texture,"
                                " window.luciole.data.unrolled_light_counts]")  # fmt: skip
    finally:
        page.close()
    assert storage == [count > 170, None]
    expected = lc.render(scene, camera, *SIZE, samples=4)
    assert_images_close(f"web_lights_{count}", actual, expected, **TOLERANCE)


def test_every_program_of_a_page_compiles_in_the_browser(browser, tmp_path):
    """Every material kind, both outline methods, fog and the sRGB output, compiled by
    Chromium's GLSL ES compiler (the pages compile a program on first use)."""
    scene, camera = _surfaces_scene()
    texture = lc.textures.checker(2, 4)
    for k, material in enumerate(
        [lc.PhongMaterial(texture=texture), lc.CartoonTextureMaterial(texture=texture),
         lc.ToonMaterial(rim=True), lc.PhongMaterial(opacity=0.5)]
    ):  # fmt: skip
        mesh = scene.add(lc.Mesh(lc.geometry.box(0.5, 0.5, 0.5), material, translation=(k, 0, 1)))
        mesh.outline = lc.Outline(width=2, method="hull" if k % 2 else "screen")
    scene.fog = lc.Fog("linear", near=1.0, far=20.0)
    scene.add(lc.SpotLight(position=(0, 4, 2), cast_shadow=True,  # every shadowed variant
                           shadow=lc.Shadow(filter="pcss")))  # fmt: skip
    path = tmp_path / "all.html"
    lc.export_html(scene, camera, path, size=SIZE, colorspace="srgb")
    page = open_page(browser, path, "?still=1")
    try:
        names = page.evaluate(
            "Object.keys(window.luciole.data.programs)"
            ".filter((name) => window.luciole.renderer.program(name))"
        )
    finally:
        page.close()
    assert len(names) >= 13, names  # 5 material variants, 7 passes, the sRGB output
    assert sum(name.endswith(";shadows") for name in names) >= 5, names  # and shadowed
    assert {"shadow_depth", "shadow_depth_distance"} <= set(names)


def _animated_scene():
    """Tracks of every kind, interpolation (glTF's cubicspline too) and loop mode, and lights
    of every kind."""
    scene = lc.Scene(duration=5.0)
    box = scene.add(lc.Mesh(lc.geometry.box(1, 1, 1), lc.materials.GOLD, name="box"))
    keys = [0.0, 0.7, 1.5, 2.0]
    box.animate("translation", keys, [(0, 0, 0), (1, 2, 0), (-1, 0.5, 3), (0, 1, 1)],
                interpolation="smooth", loop="pingpong")  # fmt: skip
    pairs = [((0, 1, 0), 0), ((1, 1, 0), 120), ((0, 0, 1), 250), ((1, 0, 0), 40)]
    turns = [lc.math.quat_from_axis_angle(axis, angle) for axis, angle in pairs]
    box.animate("rotation", keys, turns, interpolation="smooth", loop="repeat")
    box.animate("scale", [0.0, 1.0], [(1, 1, 1), (2, 0.5, 1)], interpolation="step")
    lamp = scene.add(lc.PointLight(position=(0, 3, 2), linear=0.3, name="lamp"))
    lamp.animate("diffuse", [0.0, 1.0, 3.0], [0.2, 1.5, 0.4], interpolation="smooth")
    spot = scene.add(lc.SpotLight(position=(2, 4, 0), direction=(0, -1, 0.2), quadratic=0.05))
    spot.animate("outer_angle", [0.0, 2.0], [30.0, 50.0], loop="repeat")
    spot.range = 12.0
    sun = scene.add(lc.DirectionalLight(direction=(1, -1, 0)))
    sun.animate("rotation", [0.0, 2.0], turns[:2])
    box.add(lc.PointLight(position=(0, 1, 0), diffuse=(0.5, 0.2, 0.1)))  # follows the box
    ball = scene.add(lc.Mesh(lc.geometry.sphere(0.5), lc.materials.GOLD, name="ball"))
    spline_keys = [0.0, 1.0, 2.5]
    ball.animate("translation", spline_keys, [(0, 0, 0), (1, 2, 0), (-1, 0, 1)],
                 interpolation="cubicspline", loop="repeat",
                 tangents=([(0, 0, 0), (1, -1, 2), (0, 3, 0)],
                           [(2, 0, 0), (-1, 1, 0), (0, 0, 0)]))  # fmt: skip
    ball.animate("rotation", spline_keys, turns[:3], interpolation="cubicspline",
                 tangents=([(0, 0, 0, 0), (0.3, 0, 0.1, 0), (0, 0.2, 0, 0)],
                           [(0.1, 0.4, 0, 0), (0, 0, 0.5, 0.1), (0, 0, 0, 0)]))  # fmt: skip
    camera = lc.PerspectiveCamera(position=(0, 2, 8))
    return scene, camera


def test_the_page_evaluates_tracks_and_packs_lights_as_luciole_does(browser, tmp_path):
    """The page's own runtime against luciole.animation and light_packing, to float64
    rounding: every track at many times (past the ends, through the loops) and the light
    records the shaders read."""
    from luciole.render.frame_state import build_frame_state

    scene, camera = _animated_scene()
    path = tmp_path / "tracks.html"
    lc.export_html(scene, camera, path, size=SIZE)
    page = open_page(browser, path, "?still=1")
    times = [-1.0, 0.0, 0.35, 0.7, 1.0, 1.99, 2.0, 2.6, 3.3, 4.99, 5.0, 7.25, 11.4]
    try:
        values = page.evaluate(
            "(times) => window.luciole.data.tracks.map((track) => times.map((t) =>"
            " LAnimation.value(track, LAnimation.sceneTime(window.luciole.data.duration, t))))",
            times,
        )
        records = page.evaluate(
            "(times) => times.map((t) => { const s = window.luciole.scene; s.evaluate(t);"
            " return Array.from(s.frame(16 / 9).lights.records); })",
            times,
        )
    finally:
        page.close()
    tracks = [t for obj in lc.animation.evaluate.animatables(scene) for t in obj.tracks]
    assert len(tracks) == len(values) == 8
    for track, page_values in zip(tracks, values, strict=True):
        for time, page_value in zip(times, page_values, strict=True):
            expected = track.value_at(lc.animation.evaluate.scene_time(scene, time))
            np.testing.assert_allclose(page_value, expected, rtol=1e-12, atol=1e-12,
                                       err_msg=f"{track.name} at t={time}")  # fmt: skip
    for time, page_records in zip(times, records, strict=True):
        lc.evaluate_scene(scene, time)
        packed = build_frame_state(scene, camera, 16 / 9).lights.records
        assert np.array_equal(np.asarray(page_records, np.float32).reshape(packed.shape), packed)


def test_the_comparison_can_fail(browser, tmp_path):
    """A desktop frame at another time (the white light elsewhere) is out of tolerance."""
    page = open_page(browser, export("exercise5.toml", tmp_path), "?time=1.3&still=1")
    try:
        actual = canvas_image(page)
    finally:
        page.close()
    with pytest.raises(AssertionError):
        assert_images_close("web_can_fail", actual, desktop_image("exercise5.toml", 0.3),
                            **TOLERANCE)  # fmt: skip


def test_orbit_drag_and_wheel_change_the_picture(browser, tmp_path):
    page = open_page(browser, export("practical6.toml", tmp_path), "?still=1")
    try:
        before = canvas_image(page)
        box = page.locator("#luciole").bounding_box()
        x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2

        def drag():
            page.mouse.move(x, y)
            page.mouse.down()
            page.mouse.move(x + 40, y + 10, steps=4)
            page.mouse.up()

        dragged = after_redraw(page, drag)
        zoomed = after_redraw(page, lambda: page.mouse.wheel(0, 400))
    finally:
        page.close()
    assert np.abs(dragged.astype(int) - before).mean() > 5.0
    assert np.abs(zoomed.astype(int) - dragged).mean() > 2.0


def test_time_slider_changes_an_animated_scene(browser, tmp_path):
    page = open_page(browser, export("exercise5.toml", tmp_path), "?time=0&still=1")
    try:
        before = canvas_image(page)
        assert page.locator("#luciole-play").text_content() == "Play"  # paused
        slider = page.locator("#luciole-time")
        box = slider.bounding_box()
        position = {"x": box["width"] * 0.3, "y": box["height"] / 2}
        after = after_redraw(page, lambda: slider.click(position=position))
        shown = float(page.evaluate("window.luciole.time"))
    finally:
        page.close()
    assert 0.5 < shown < 2.0  # about 0.3 of the 4 s loop
    assert np.abs(after.astype(int) - before).mean() > 1.0


def _points_scene():
    """Points of every style, a sprite and an emitter, centred on pixel centres."""
    scene = lc.Scene(background=(0.1, 0.1, 0.15))
    scene.add(lc.Mesh(lc.geometry.box(30, 2, 1), lc.PhongMaterial(ambient=0.4, diffuse=0,
                                                                 specular=0)))  # fmt: skip
    scene.add(lc.Points([(-60.5, 20.5, 2), (-40, 20, 2), (-20.5, 20.5, -2)], sizes=[5, 6, 9],
                        colors=[(1, 0.5, 0), (0, 1, 0.25), (0.25, 0.5, 1)]))  # fmt: skip
    scene.add(lc.Points([(0.5, 20.5, 2), (20, 20, 2)], sizes=[9, 10], shape="circle",
                        colors=(1, 0.9, 0.2)))  # fmt: skip
    scene.add(lc.Points([(40.5, 20.5, 0), (42.5, 22.5, 1)], sizes=7, colors=[
        (1, 0, 0, 0.6), (0, 0, 1, 0.6)]))  # fmt: skip
    scene.add(lc.Points([(-50.5, -20.5, 0), (-48.5, -18.5, 1)], sizes=5, blending="additive",
                        colors=[(0.5, 0.2, 0.0), (0.2, 0.5, 0.25)]))  # fmt: skip
    scene.add(lc.Points([(-20.5, -20.5, 0)], sizes=4.4, size_space="world", colors=(0, 1, 1)))
    texels = np.zeros((2, 2, 4), np.uint8)
    texels[0, 0], texels[0, 1] = (255, 0, 0, 255), (0, 255, 0, 255)
    texels[1, 0], texels[1, 1] = (0, 0, 255, 255), (255, 255, 255, 255)
    sprite = lc.Texture(texels, filter="nearest", wrap="clamp_to_edge")
    scene.add(lc.Sprite(sprite, size=(8, 4), translation=(0, -20, 2)))
    emitter = lc.ParticleEmitter(
        20.0,
        1.0,
        velocity=(30, 20, 0),
        spread=60,
        speed_spread=0.3,
        gravity=(0, -30, 0),
        emit_radius=3.0,
        size=3.0,
        color=(1, 0.6, 0.1),
        color_end=(0.2, 0, 0.4),
        opacity_end=0.3,
        blending="additive",
        seed=4,
        translation=(40, -25, 3),
    )
    emitter.animate("translation", [0.0, 2.0], [(30, -25, 3), (50, -30, 3)])
    scene.add(emitter)
    camera = lc.OrthographicCamera(height=SIZE[1], position=(0, 0, 10), target=(0, 0, 0))
    return scene, camera


def test_points_sprites_and_emitters_match_luciole_render(browser, tmp_path):
    """The page's points pass and its port of the emitter's closed form (hash, births,
    motion) against the desktop: one world unit per pixel, both with 4x MSAA."""
    scene, camera = _points_scene()
    path = tmp_path / "points.html"
    assert lc.export_html(scene, camera, path, size=SIZE) == []
    page = open_page(browser, path, "?still=1&time=1.7")
    try:
        actual = canvas_image(page)
    finally:
        page.close()
    expected = lc.render(scene, camera, *SIZE, time=1.7, samples=4)  # the page default
    assert_images_close("web_points", actual, expected, **TOLERANCE)


def test_the_page_evaluates_the_emitters_closed_form_as_luciole_does(browser, tmp_path):
    """LEmission.frame (points.js) against ParticleEmitter.frame_at: the same particles,
    positions, colours and sizes, with an animated emitter (poses at the birth times)."""
    scene, camera = _points_scene()
    emitter = next(n for n in scene.children if isinstance(n, lc.ParticleEmitter))
    path = tmp_path / "emitter.html"
    lc.export_html(scene, camera, path, size=SIZE)
    page = open_page(browser, path, "?still=1")
    try:
        rows = page.evaluate(
            """() => {
                const scene = window.luciole.scene;
                const index = scene.data.nodes.findIndex((n) => n.points
                    && n.points.kind === "emitter");
                const out = {};
                for (const t of [0.3, 1.7, 2.9]) {
                    scene.evaluate(t);
                    const frame = scene.frame(1.0);
                    const item = frame.points.find((p) => p.node === index);
                    out[t] = Array.from(LEmission.frame(item.record, scene.time,
                        scene.poseAt(index, item.world)));
                }
                return out;
            }"""
        )
    finally:
        page.close()
    for t in (0.3, 1.7, 2.9):
        frame = emitter.frame_at(t)
        got = np.array(rows[str(t)], dtype=np.float64).reshape(-1, 8)
        assert len(got) == frame.count > 0
        np.testing.assert_allclose(got[:, :3], frame.positions, rtol=0, atol=1e-4)
        np.testing.assert_allclose(got[:, 3:7], frame.colors, rtol=0, atol=1e-6)
        np.testing.assert_allclose(got[:, 7], frame.sizes, rtol=0, atol=1e-6)


def _soft_and_animated_scene():
    """Soft points crossing a slanted wall, and an emitter whose colour, size, velocity,
    gravity and opacity are animated (the page plays them as frame_at does)."""
    scene = lc.Scene(background=(0.1, 0.1, 0.15))
    wall = lc.Mesh(lc.geometry.box(200, 120, 0.5), lc.PhongMaterial(ambient=0.5, diffuse=0,
                                                                    specular=0),
                   rotation=lc.math.quat_from_axis_angle((0, 1, 0), 40))  # fmt: skip
    scene.add(wall)
    xs = np.linspace(-70.5, -10.5, 7)
    scene.add(lc.Points(np.c_[xs, np.full(7, 20.5), -0.02 * xs * xs / 5], sizes=13,
                        colors=(1, 0.8, 0.2, 0.8), soft=12.0))  # fmt: skip
    scene.add(lc.Points(np.c_[xs + 80, np.full(7, 20.5), np.zeros(7)], sizes=13,
                        blending="additive", colors=(0.2, 0.6, 1.0), soft=20.0))  # fmt: skip
    emitter = lc.ParticleEmitter(15.0, 1.5, velocity=(20, 10, 0), spread=40, size=3.0,
                                 color=(1, 0.6, 0.1), opacity=0.9, opacity_end=0.2,
                                 blending="normal", seed=2, translation=(-40, -25, 30))  # fmt: skip
    emitter.animate("color", [0.0, 2.0], [(1, 0.6, 0.1), (0.1, 0.4, 1.0)])
    emitter.animate("size", [0.0, 2.0], [3.0, 6.0])
    emitter.animate("velocity", [0.0, 2.0], [(20, 10, 0), (30, 25, 0)])
    emitter.animate("gravity", [0.0, 2.0], [(0, 0, 0), (0, -20, 0)])
    emitter.animate("opacity", [0.0, 2.0], [0.9, 0.6])
    scene.add(emitter)
    camera = lc.OrthographicCamera(height=SIZE[1], position=(0, 0, 60), target=(0, 0, 0),
                                   near=1, far=200)  # fmt: skip
    return scene, camera


def test_soft_points_and_animated_emitter_properties_match_luciole_render(browser, tmp_path):
    """Soft points against a copy of the page's depth, and an emitter's animated colour,
    size, velocity, gravity and opacity, against the desktop (no warning left)."""
    scene, camera = _soft_and_animated_scene()
    path = tmp_path / "soft.html"
    assert lc.export_html(scene, camera, path, size=SIZE) == []
    for time in (0.4, 1.6):
        page = open_page(browser, path, f"?still=1&time={time}")
        try:
            actual = canvas_image(page)
        finally:
            page.close()
        expected = lc.render(scene, camera, *SIZE, time=time, samples=4)
        assert_images_close(f"web_soft_{time}", actual, expected, **TOLERANCE)
    # the comparison can tell: drawn hard, more pixels change than the tolerance lets differ
    for node in scene.children:
        if isinstance(node, lc.Points):
            node.soft = 0.0
    hard = lc.render(scene, camera, *SIZE, time=1.6, samples=4)
    changed = np.abs(hard.astype(int) - expected).max(axis=2) > TOLERANCE["tolerance"]
    assert changed.sum() > 1.5 * (1 - TOLERANCE["fraction"]) * SIZE[0] * SIZE[1]


@pytest.mark.parametrize(
    "fog",
    [
        lc.Fog("exp", color=(0.5, 0.6, 0.7), density=0.02),
        lc.Fog("linear", color=(0.6, 0.5, 0.4), near=10, far=90),
    ],
)
def test_translucent_points_in_fog_match_luciole_render(browser, tmp_path, fog):
    """Translucent and additive points in fog, in front of a far wall and of the sky: drawn
    after the fog, fogged by their own depth, as on the desktop."""
    scene = lc.Scene(background=(0.1, 0.1, 0.15))
    scene.add(lc.Mesh(lc.geometry.box(90, 200, 0.5), lc.PhongMaterial(ambient=0.6, diffuse=0,
                                                                     specular=0),
                      translation=(-40, 0, -30)))  # fmt: skip
    xs = np.linspace(-70.5, 69.5, 8)
    scene.add(lc.Points(np.c_[xs, np.full(8, 15.5), -np.linspace(0, 60, 8)], sizes=11,
                        colors=(1, 0.8, 0.2, 0.7)))  # fmt: skip
    scene.add(lc.Points(np.c_[xs, np.full(8, -15.5), -np.linspace(60, 0, 8)], sizes=11,
                        colors=(0.3, 0.7, 1.0), blending="additive"))  # fmt: skip
    scene.fog = fog
    camera = lc.OrthographicCamera(height=SIZE[1], position=(0, 0, 30), target=(0, 0, 0),
                                   near=1, far=200)  # fmt: skip
    path = tmp_path / "fogged.html"
    assert lc.export_html(scene, camera, path, size=SIZE) == []
    page = open_page(browser, path, "?still=1")
    try:
        actual = canvas_image(page)
    finally:
        page.close()
    expected = lc.render(scene, camera, *SIZE, samples=4)
    assert_images_close("web_fogged_points", actual, expected, **TOLERANCE)


@pytest.mark.parametrize("model, time", [("rigged_simple", 0.6), ("morph_cube", 1.4)])
def test_skins_and_morph_targets_play_in_the_page(browser, tmp_path, model, time):
    """The page deforms skinned and morphed meshes as the desktop does, at a time of their
    animation (joints are animated nodes; morph weights an animated mesh property)."""
    import skinned_models

    path = getattr(skinned_models, model)(tmp_path)
    loaded = load_scene(path)  # StandardMaterial, the room, neutral tone mapping, sRGB
    assert loaded.tone_mapping == "neutral" and loaded.scene.environment is not None
    page_path = tmp_path / f"{model}.html"
    assert lc.export_html(loaded.scene, loaded.camera, page_path, size=SIZE,
                          samples=loaded.samples, colorspace=loaded.colorspace,
                          tone_mapping=loaded.tone_mapping) == []  # fmt: skip
    page = open_page(browser, page_path, f"?time={time}&still=1")
    try:
        actual = canvas_image(page)
    finally:
        page.close()
    expected = loaded.render(*SIZE, time=time)
    assert_images_close(f"web_{model}", actual, expected, **TOLERANCE)
    still = loaded.render(*SIZE, time=0.0)
    assert np.abs(still.astype(int) - expected).max() > 40  # the deformation shows
