"""Shadows in the exported page, in Debian's Chromium (the harness of test_web_browser.py):
every light kind and filter against ``luciole render``, the page's own plan (views, atlas)
against the desktop's, cascades refitted as the viewer orbits, moving casters and lights.

Each comparison also checks that the page is far from the desktop's *unshadowed* picture,
so it fails if the page's shadows are switched off. Skipped, saying why, without Playwright
or a system Chromium.
"""

from __future__ import annotations

import numpy as np
import pytest

import luciole as lc
import test_web_browser
from conftest import assert_images_close
from luciole.web.shadow_data import shadow_constants
from test_web_browser import TOLERANCE, after_redraw, canvas_image, open_page

browser = test_web_browser.browser  # its Chromium fixture (skips, saying why, without one)
SIZE = (160, 90)


def _stage(light, *, moving=False) -> tuple[lc.Scene, lc.Camera]:
    """A floor, a box, a ball and a monkey head lit by ``light`` and a dim unshadowed fill.
    ``moving``: the box and the light are keyframed over 2 s."""
    scene = lc.Scene(background=(0.55, 0.6, 0.7), duration=2.0 if moving else None)
    floor = lc.PhongMaterial(diffuse=(0.8, 0.75, 0.7), specular=0.1)
    scene.add(lc.Mesh(lc.geometry.box(14, 0.2, 30), floor, translation=(0, -1.1, -8)))
    box = scene.add(lc.Mesh(lc.geometry.box(1, 1.6, 1), lc.PhongMaterial(diffuse=(0.8, 0.3, 0.2)),
                            translation=(-1.4, -0.2, 0)))  # fmt: skip
    scene.add(lc.Mesh(lc.geometry.sphere(0.7), lc.PhongMaterial(diffuse=(0.2, 0.5, 0.9),
                      specular=0.6), translation=(1.3, -0.3, 0.4)))  # fmt: skip
    scene.add(lc.Mesh(lc.geometry.monkey(), lc.PhongMaterial(diffuse=(0.3, 0.7, 0.3)),
                      translation=(0.2, 0.2, -3.0)))  # fmt: skip
    scene.add(light)
    scene.add(lc.DirectionalLight(direction=(0.5, -1, 0.3), diffuse=0.15, specular=0.0))
    if moving:
        box.animate("translation", [0.0, 2.0], [(-2.0, -0.2, 0.0), (0.5, 0.3, -1.0)])
        if isinstance(light, lc.DirectionalLight):
            light.animate("direction", [0.0, 2.0], [(-0.6, -1.0, -0.4), (0.7, -1.0, -0.2)])
        else:
            light.animate("translation", [0.0, 2.0], [(-2.5, 3.5, 2.0), (2.5, 3.0, 1.0)])
    camera = lc.PerspectiveCamera(position=(0, 2.2, 5.5), target=(0, -0.6, -2.0), fov=50,
                                  near=0.1, far=60)  # fmt: skip
    return scene, camera


LIGHTS = {
    "directional cascades": lambda: lc.DirectionalLight(
        direction=(-0.4, -1.0, -0.5), diffuse=0.9, cast_shadow=True
    ),
    "spot": lambda: lc.SpotLight(
        position=(0.5, 4.0, 2.5),
        direction=(-0.1, -1.0, -0.6),
        outer_angle=40,
        inner_angle=30,
        diffuse=1.2,
        cast_shadow=True,
    ),
    "wide spot (cube)": lambda: lc.SpotLight(
        position=(0.0, 3.0, 1.5),
        direction=(0, -1, -0.3),
        outer_angle=75,
        inner_angle=60,
        diffuse=1.2,
        cast_shadow=True,
    ),
    "point (cube)": lambda: lc.PointLight(
        position=(-0.5, 2.5, 1.8), diffuse=1.3, linear=0.1, cast_shadow=True
    ),
    "spot pcss": lambda: lc.SpotLight(
        position=(0.5, 4.0, 2.5),
        direction=(-0.1, -1.0, -0.6),
        outer_angle=40,
        diffuse=1.2,
        cast_shadow=True,
        shadow=lc.Shadow(filter="pcss", light_size=0.6, samples=12),
    ),
    "directional pcss": lambda: lc.DirectionalLight(
        direction=(-0.4, -1.0, -0.5),
        diffuse=0.9,
        cast_shadow=True,
        shadow=lc.Shadow(filter="pcss", light_size=3.0, map_size=1024, cascades=2),
    ),
    "point hard": lambda: lc.PointLight(
        position=(-0.5, 2.5, 1.8),
        diffuse=1.3,
        linear=0.1,
        cast_shadow=True,
        shadow=lc.Shadow(softness=0.0, map_size=512),
    ),
}


def desktop(scene, camera, time=None):
    """``luciole render``'s image and the desktop's shadow statistics."""
    renderer = lc.Renderer(*SIZE, samples=4)
    try:
        image = renderer.render(scene, camera, time=time)
        return image, dict(renderer.stats)
    finally:
        renderer.release()


def unshadowed(scene, camera, time=None) -> np.ndarray:
    for light in scene.lights():
        light.cast_shadow = False
    try:
        return lc.render(scene, camera, *SIZE, time=time, samples=4)
    finally:
        for light in scene.lights():
            light.cast_shadow = light.name == "caster"


def page_plan(page) -> dict:
    return page.evaluate("""(() => { const s = window.luciole.renderer.shadowPass;
        return { active: s.active, views: s.views, atlas: [s.width, s.height] }; })()""")


def assert_shadowed_like(name, actual, expected, flat):
    """Close to the shadowed desktop picture and clearly not the unshadowed one."""
    assert_images_close(name, actual, expected, **TOLERANCE)
    diff = np.abs(actual.astype(np.int16) - flat.astype(np.int16))
    assert diff.mean() > 1.5 or np.mean(diff <= 8) < 0.99, (
        f"{name}: the page is as close to the unshadowed picture (mean {diff.mean():.2f}): "
        "its shadows are not drawn"
    )


@pytest.mark.parametrize("kind", sorted(LIGHTS))
def test_each_light_kind_and_filter_matches_luciole_render(browser, tmp_path, kind):
    light = LIGHTS[kind]()
    light.name = "caster"
    scene, camera = _stage(light)
    path = tmp_path / "shadows.html"
    listed = lc.export_html(scene, camera, path, size=SIZE, samples=4)
    assert not listed, listed
    page = open_page(browser, path, "?still=1")
    try:
        actual = canvas_image(page)
        plan = page_plan(page)
    finally:
        page.close()
    expected, stats = desktop(scene, camera)
    assert plan["active"] and plan["views"] == stats["shadow_maps"], (plan, stats)
    assert tuple(plan["atlas"]) == tuple(stats["shadow_atlas"]), (plan, stats)
    if kind.startswith("directional") and "pcss" not in kind:
        assert plan["views"] >= 2  # a 30-unit floor seen from 5 units: cascades
    flat = unshadowed(scene, camera)
    assert_shadowed_like(f"web_shadows_{kind.replace(' ', '_')}", actual, expected, flat)


def test_the_page_fits_the_desktops_views_number_for_number(browser, tmp_path):
    """Every kind at once: the page's view records (matrices, atlas rects, scales, biases,
    splits) equal the desktop's to float32 rounding, and so do the lights' view indices."""
    scene, camera = _stage(LIGHTS["directional cascades"]())
    for make in ("spot", "wide spot (cube)", "point (cube)"):
        scene.add(LIGHTS[make]())
    path = tmp_path / "fit.html"
    lc.export_html(scene, camera, path, size=SIZE, samples=4)
    page = open_page(browser, path, "?still=1")
    try:
        views = np.array(page.evaluate("Array.from(window.luciole.renderer.shadowPass.records)"))
    finally:
        page.close()
    renderer = lc.Renderer(*SIZE, samples=4)
    try:
        renderer.render(scene, camera)
        expected = np.frombuffer(renderer.shadows._block_data, np.float32)
    finally:
        renderer.release()
    assert views.shape == expected.shape and len(views) >= 8 * (2 + 1 + 6 + 6)
    np.testing.assert_allclose(views, expected, rtol=2e-6, atol=1e-7)


def _leave_out_stage() -> tuple[lc.Scene, lc.Camera]:
    """The stage with every kind of light, named meshes, a row of instanced boxes, a slab
    hovering above the floor and a tile on it (flat casters that do shadow the floor)."""
    scene, camera = _stage(LIGHTS["directional cascades"]())
    for make in ("spot", "wide spot (cube)", "point (cube)", "spot pcss"):
        scene.add(LIGHTS[make]())
    for k, mesh in enumerate(scene.meshes()):
        mesh.name = f"mesh{k}"
    scene.add(lc.Mesh(lc.geometry.box(1.2, 0.05, 0.8), lc.PhongMaterial(diffuse=0.6),
                      translation=(2.2, 0.6, -1.0), name="slab"))  # fmt: skip
    scene.add(lc.Mesh(lc.geometry.plane(0.8, 0.8), lc.PhongMaterial(diffuse=0.6),
                      translation=(-2.5, -0.95, 1.0), name="tile"))  # fmt: skip
    positions = [(x, 0.6, 2.0) for x in (-1.0, 0.0, 1.0)]  # their sphere's box off the floor
    scene.add(lc.InstancedMesh(lc.geometry.box(0.3, 0.3, 0.3), lc.PhongMaterial(diffuse=0.4),
                               positions=positions, name="crowd"))  # fmt: skip
    return scene, camera


def test_the_page_leaves_out_the_casters_the_desktop_leaves_out(browser, tmp_path):
    """Per view, the page's casters are the desktop's (flat casters that shadow nothing
    left out: the floor under the lights, but not from the PCSS spot's map), its records,
    caster rects and gates included, equal the desktop's to float32 rounding, and so does
    its picture (within the comparisons' tolerance)."""
    scene, camera = _leave_out_stage()
    path = tmp_path / "leave_out.html"
    lc.export_html(scene, camera, path, size=SIZE, samples=4)
    page = open_page(browser, path, "?still=1")
    try:
        found = page.evaluate("""(() => { const r = window.luciole.renderer;
            const names = r.data.nodes.map((node) => node.name);
            return { records: Array.from(r.shadowPass.records),
                     casters: r.shadowPass.casterNodes.map((v) => v.map((n) => names[n])) };
            })()""")
        actual = canvas_image(page)
    finally:
        page.close()
    renderer = lc.Renderer(*SIZE, samples=4)
    try:
        picture = renderer.render(scene, camera)
        expected = np.frombuffer(renderer.shadows._block_data, np.float32)
        casters = [[kept[0].meshes[i].name for i in planned.casters.tolist()]
                   for kept in renderer.shadows._plans.values() for planned in kept[2]]  # fmt: skip
    finally:
        renderer.release()
    assert found["casters"] == casters
    left_out = [view for view in casters if view and "mesh0" not in view]  # the floor
    assert len(left_out) >= 8 and any("tile" in view for view in left_out)  # it shadows
    assert any("mesh0" in view for view in casters)  # the PCSS spot's map keeps it
    assert any("crowd" in view for view in left_out)
    records = np.array(found["records"]).reshape(len(casters), -1)
    np.testing.assert_allclose(records, expected.reshape(records.shape), rtol=2e-6, atol=1e-7)
    gate = shadow_constants()["offsets"]["caster_gate"]
    # gated, but where a caster's box reaches behind a cube face's eye (then no gate)
    assert set(records[:, gate].tolist()) == {0.0, 1.0}
    assert_shadowed_like("web_shadows_left_out", actual, picture, unshadowed(scene, camera))


@pytest.mark.parametrize("kind", ["directional cascades", "point (cube)"])
@pytest.mark.parametrize("time", [0.4, 1.7])
def test_moving_casters_and_lights_match_at_any_time(browser, tmp_path, kind, time):
    """The page fits its maps at its own time: a keyframed box and light, any t."""
    light = LIGHTS[kind]()
    light.name = "caster"
    scene, camera = _stage(light, moving=True)
    path = tmp_path / "moving.html"
    lc.export_html(scene, camera, path, size=SIZE, samples=4)
    page = open_page(browser, path, f"?time={time}&still=1")
    try:
        actual = canvas_image(page)
    finally:
        page.close()
    expected, _ = desktop(scene, camera, time)
    flat = unshadowed(scene, camera, time)
    assert_shadowed_like(f"web_shadows_moving_{time:g}", actual, expected, flat)


def test_cascades_follow_the_orbiting_viewer(browser, tmp_path):
    """After a drag the page refits the directional cascades to its new view: it matches
    the desktop rendering from the orbit's eye, and the maps were redrawn."""
    light = LIGHTS["directional cascades"]()
    light.name = "caster"
    scene, camera = _stage(light)
    path = tmp_path / "orbit.html"
    lc.export_html(scene, camera, path, size=SIZE, samples=4)
    page = open_page(browser, path, "?still=1")
    try:
        before = page.evaluate("window.luciole.renderer.shadowPass.redraws")
        box = page.locator("#luciole").bounding_box()
        x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2

        def drag():
            page.mouse.move(x, y)
            page.mouse.down()
            page.mouse.move(x - 40, y + 12, steps=2)
            page.mouse.up()

        actual = after_redraw(page, drag)
        orbit = page.evaluate("""(() => { const o = window.luciole.orbit;
            return { eye: o.eye(), pivot: o.pivot }; })()""")
        after = page.evaluate("window.luciole.renderer.shadowPass.redraws")
    finally:
        page.close()
    assert after > before  # the cascades moved with the view
    seen = lc.PerspectiveCamera(position=orbit["eye"], target=orbit["pivot"], fov=50, near=0.1,
                                far=60)  # fmt: skip
    expected, _ = desktop(scene, seen)
    flat = unshadowed(scene, seen)
    assert_shadowed_like("web_shadows_orbit", actual, expected, flat)


def test_animated_shadow_settings_play_in_the_page(browser, tmp_path):
    """A keyframed softness and bias (Shadow is animatable) play as on the desktop."""
    light = LIGHTS["spot"]()
    light.name = "caster"
    light.shadow.animate("softness", [0.0, 1.0], [0.0, 6.0])
    light.shadow.animate("bias", [0.0, 1.0], [1.0, 3.0])
    scene, camera = _stage(light)
    scene.duration = 1.0
    path = tmp_path / "soft.html"
    assert not lc.export_html(scene, camera, path, size=SIZE, samples=4)
    page = open_page(browser, path, "?time=0.8&still=1")
    try:
        actual = canvas_image(page)
    finally:
        page.close()
    expected, _ = desktop(scene, camera, 0.8)
    assert_shadowed_like("web_shadows_animated_softness", actual, expected,
                         unshadowed(scene, camera, 0.8))  # fmt: skip


def test_a_dynamic_systems_spheres_cast_and_take_shadows(browser, tmp_path):
    """The spheres are the system's InstancedMesh on the desktop: they cast, receive and
    bound the scene there, and so in the page (its baked positions)."""
    from luciole.io.scene_file import load_scene

    loaded = load_scene(test_web_browser.EXAMPLES / "bouncing_balls.py")
    for light in loaded.scene.lights():
        light.cast_shadow = True
        light.name = "caster"
    path = tmp_path / "balls.html"
    lc.export_html(loaded.scene, loaded.camera, path, size=SIZE, samples=4)
    page = open_page(browser, path, "?time=1.5&still=1")
    try:
        actual = canvas_image(page)
    finally:
        page.close()
    expected, _ = desktop(loaded.scene, loaded.camera, 1.5)
    flat = unshadowed(loaded.scene, loaded.camera, 1.5)
    assert_shadowed_like("web_shadows_dynamics", actual, expected, flat)
