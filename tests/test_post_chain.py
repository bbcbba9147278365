"""The post-processing chain: order, settings, effects off = the plain image, readers."""

from __future__ import annotations

import numpy as np
import pytest

import luciole as lc
from luciole.effects import STAGES
from luciole.errors import ValidationError
from luciole.render.pass_plan import chain_settings


def _scene():
    scene = lc.Scene(background=(0.9, 0.9, 0.9))
    box = scene.add(lc.Mesh(lc.geometry.box(), lc.PhongMaterial(diffuse=(0.8, 0.3, 0.2))))
    ball = scene.add(lc.Mesh(lc.geometry.sphere(0.6), lc.materials.GOLD, translation=(1.2, 0, 0)))
    scene.add(lc.PointLight(position=(2, 3, 3), ambient=0.2))
    camera = lc.PerspectiveCamera(position=(2.5, 2, 4), target=(0.4, 0, 0))
    return scene, box, ball, camera


def test_stage_order_is_fixed_and_documented():
    assert STAGES == ("scene", "hull_outlines", "screen_outlines", "fog", "custom", "output")
    assert lc.PostChain.STAGES == STAGES


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"depth_threshold": -0.1}, "PostChain.depth_threshold"),
        ({"crease_angle": 181.0}, "PostChain.crease_angle"),
        ({"crease_angle": -1.0}, "PostChain.crease_angle"),
        ({"outlines": "no"}, "PostChain.outlines"),
        ({"fog": 0}, "PostChain.fog"),
    ],
)
def test_chain_settings_are_validated(kwargs, name):
    with pytest.raises(ValidationError, match=name):
        lc.PostChain(**kwargs)


def test_scene_effects_override_the_renderer_default():
    default = lc.PostChain()
    scene = lc.Scene()
    assert chain_settings(scene, default) is default
    scene.effects = lc.PostChain(fog=False)
    assert chain_settings(scene, default) is scene.effects
    scene.effects = {"fog": False}
    with pytest.raises(ValidationError, match="Scene.effects"):
        chain_settings(scene, default)


def test_chain_thresholds_are_keyframable():
    scene = lc.Scene()
    scene.effects = lc.PostChain()
    scene.effects.animate("crease_angle", [0.0, 1.0], [20.0, 60.0])
    lc.evaluate_scene(scene, 0.5)
    assert scene.effects.crease_angle == pytest.approx(40.0)


@pytest.mark.parametrize("samples", [0, 4])
def test_effects_off_give_the_plain_image_byte_for_byte(make_renderer, samples):
    renderer = make_renderer(96, 72, samples=samples)
    scene, box, ball, camera = _scene()
    plain = renderer.render(scene, camera)
    assert renderer.stats["effects"] == ("scene",)
    assert renderer.effect_chain._targets is None  # no post pass ever ran
    switched_off = [
        lambda: setattr(box, "outline", lc.Outline(width=0.0)),
        lambda: setattr(ball, "outline", lc.Outline(method="screen", enabled=False)),
        lambda: setattr(scene, "fog", lc.UnderwaterFog(level=-10.0)),  # camera above water
    ]
    for switch in switched_off:
        switch()
        np.testing.assert_array_equal(renderer.render(scene, camera), plain)
        assert renderer.stats["effects"] == ("scene",)
    # Effects present but disabled in the chain settings.
    box.outline = lc.Outline(width=3.0)
    ball.outline = lc.Outline(width=3.0, method="screen")
    scene.fog = lc.Fog("exp", density=0.3)
    scene.effects = lc.PostChain(outlines=False, fog=False)
    np.testing.assert_array_equal(renderer.render(scene, camera), plain)
    scene.effects = None
    assert not np.array_equal(renderer.render(scene, camera), plain)
    assert renderer.stats["effects"] == ("scene", "hull_outlines", "screen_outlines", "fog")
    # ... and off again: back to the plain image (no state left behind).
    box.outline = ball.outline = scene.fog = None
    np.testing.assert_array_equal(renderer.render(scene, camera), plain)


def test_renderer_default_settings_apply_without_scene_effects(make_renderer):
    renderer = make_renderer(64, 48)
    scene, box, _, camera = _scene()
    plain = renderer.render(scene, camera)
    box.outline = lc.Outline(width=2.0)
    renderer.effects.outlines = False
    np.testing.assert_array_equal(renderer.render(scene, camera), plain)


def test_read_render_to_and_read_async_give_the_final_image(make_renderer, gl_context):
    renderer = make_renderer(64, 48)
    scene, box, ball, camera = _scene()
    box.outline = lc.Outline(width=2.0)
    ball.outline = lc.Outline(width=2.0, method="screen", color=(0, 0, 1))
    scene.fog = lc.Fog("linear", near=2.0, far=9.0)
    image = renderer.render(scene, camera)
    np.testing.assert_array_equal(renderer.read(), image)
    pending = renderer.read_async()
    np.testing.assert_array_equal(pending.result(), image)
    texture = gl_context.texture((64, 48), 4)
    framebuffer = gl_context.framebuffer(color_attachments=[texture])
    try:
        renderer.render_to(framebuffer, scene, camera)
        data = framebuffer.read(components=3, alignment=1)
        copied = np.frombuffer(data, np.uint8).reshape(48, 64, 3)[::-1]
        np.testing.assert_array_equal(copied, image)
    finally:
        framebuffer.release()
        texture.release()


def test_custom_post_passes_run_after_the_built_in_stages(make_renderer):
    renderer = make_renderer(32, 24)
    scene, _, _, camera = _scene()
    scene.fog = lc.Fog("exp", density=0.5, color=(1, 0, 0))
    seen = []

    class Probe:
        def apply(self, renderer_, frame):
            seen.append(renderer_.read()[12, 16].copy())

    renderer.post_passes.append(Probe())
    image = renderer.render(scene, camera)
    np.testing.assert_array_equal(seen[0], image[12, 16])


def test_bad_effect_objects_are_named(make_renderer):
    renderer = make_renderer(32, 24)
    scene, box, _, camera = _scene()
    box.name = "crate"
    box.outline = "thick"
    with pytest.raises(ValidationError, match="crate.outline"):
        renderer.render(scene, camera)
    box.outline = None
    scene.fog = 0.1
    with pytest.raises(ValidationError, match="Scene.fog"):
        renderer.render(scene, camera)


def test_resize_and_shader_reload_keep_effects_working(make_renderer):
    renderer = make_renderer(48, 32)
    scene, box, ball, camera = _scene()
    box.outline = lc.Outline(width=2.0)
    ball.outline = lc.Outline(width=2.0, method="screen")
    scene.fog = lc.Fog("exp", density=0.1)
    first = renderer.render(scene, camera)
    renderer.resize(64, 40)
    assert renderer.render(scene, camera).shape == (40, 64, 3)
    renderer.resize(48, 32)
    renderer.reload_shaders()
    np.testing.assert_array_equal(renderer.render(scene, camera), first)
