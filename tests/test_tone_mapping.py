"""Exposure and tone mapping: the NumPy operators, the GPU output pass against them, and
the default (no tone mapping, exposure 0) left exactly as before."""

from __future__ import annotations

import numpy as np
import pytest

import luciole as lc
from luciole.reference.color import linear_to_srgb
from luciole.reference.tone_mapping import (
    TONE_MAPPINGS,
    aces_tone_mapping,
    agx_tone_mapping,
    neutral_tone_mapping,
    tone_map,
)
from stylized_support import facing_plane, front_camera


def test_the_operators_map_light_into_the_unit_range_and_keep_order():
    grey = np.linspace(0.0, 50.0, 400)[:, None] * np.ones(3)
    for operator in (aces_tone_mapping, agx_tone_mapping, neutral_tone_mapping):
        mapped = operator(grey)
        assert mapped.min() >= 0.0 and mapped.max() <= 1.0
        assert np.all(np.diff(mapped[:, 0]) >= -1e-9), operator.__name__
        assert mapped[-1, 0] > 0.95  # bright light goes to (nearly) white


def test_neutral_keeps_base_colours_below_its_compression_start():
    colour = np.array([0.7, 0.3, 0.1])
    np.testing.assert_allclose(neutral_tone_mapping(colour), colour - 0.04)
    dark = np.array([0.05, 0.02, 0.01])
    x = 0.01
    np.testing.assert_allclose(neutral_tone_mapping(dark), dark - (x - 6.25 * x * x))


def test_aces_is_the_fitted_curve():
    # ACES fitted of mid grey, with three.js's 1/0.6: a known value of its curve
    assert aces_tone_mapping(np.full(3, 0.18))[0] == pytest.approx(0.2131, abs=2e-4)


def test_none_is_the_clamp_and_exposure_is_in_stops():
    c = np.array([0.2, 0.6, 1.5])
    np.testing.assert_allclose(tone_map(c, None), [0.2, 0.6, 1.0])
    np.testing.assert_allclose(tone_map(c, None, -1.0), [0.1, 0.3, 0.75])
    np.testing.assert_allclose(tone_map(c, "neutral", 1.0), neutral_tone_mapping(2 * c))


def _emissive_scene(scale=8.0, size=16):
    """A plane whose emitted light is ``scale`` times a random linear texel, one per pixel."""
    texels = np.random.default_rng(7).integers(0, 256, (size, size, 3), dtype=np.uint8)
    texture = lc.Texture(texels, filter="nearest", colorspace="linear")
    black = (0.0, 0.0, 0.0)
    material = lc.PhongMaterial(black, black, black, emissive=scale, emissive_map=texture)
    scene = lc.Scene(background=black)
    scene.add(facing_plane(material))
    return scene, scale * texels.astype(np.float64) / 255.0


@pytest.mark.parametrize("tone_mapping", [*TONE_MAPPINGS, None])
@pytest.mark.parametrize("exposure", [0.0, -1.5])
def test_the_gpu_tone_maps_like_the_reference(make_renderer, tone_mapping, exposure):
    scene, light = _emissive_scene()
    camera = front_camera()
    camera.exposure = exposure
    for colorspace in ("linear", "srgb"):
        renderer = make_renderer(16, 16, tone_mapping=tone_mapping, colorspace=colorspace)
        image = renderer.render(scene, camera)
        expected = tone_map(light, tone_mapping, exposure)
        if colorspace == "srgb":
            expected = linear_to_srgb(expected)
        expected = np.round(expected * 255.0)
        difference = np.abs(image.astype(float) - expected)
        # the emitted light passes an RGBA16F image (3 significant digits) first
        assert difference.max() <= 2, (colorspace, difference.max())
        assert difference.mean() < 0.3


def test_without_tone_mapping_and_exposure_nothing_changes(make_renderer):
    scene, _ = _emissive_scene(scale=0.8)
    scene.add(lc.PointLight(position=(0.5, 0.5, 2.0), diffuse=0.7))
    camera = front_camera()
    plain = make_renderer(16, 16).render(scene, camera)
    renderer = make_renderer(16, 16, tone_mapping=None)
    assert np.array_equal(renderer.render(scene, camera), plain)
    assert not renderer.target.hdr
    camera.exposure = 1.0  # an exposure alone: unclamped shading, then 2x and the clamp
    brighter = renderer.render(scene, camera)
    assert renderer.target.hdr
    assert brighter.astype(int).sum() > plain.astype(int).sum()
    camera.exposure = 0.0
    assert np.array_equal(renderer.render(scene, camera), plain)  # back to the 8-bit target


def test_tone_mapping_is_validated():
    with pytest.raises(lc.ValidationError, match="tone_mapping: expected None, 'aces'"):
        lc.Renderer(8, 8, tone_mapping="filmic")
    with pytest.raises(lc.ValidationError, match="exposure"):
        lc.PerspectiveCamera(exposure=float("nan"))


def test_exposure_is_read_from_scene_files_and_animates(tmp_path):
    path = tmp_path / "exposed.toml"
    path.write_text(
        '[camera]\nnode = "eye"\n[[node]]\ntype = "camera"\nname = "eye"\nexposure = -1.5\n'
        '[[animation]]\nnode = "eye"\nproperty = "exposure"\ntimes = [0, 1]\n'
        "values = [-1.5, 0.5]\n"
    )
    loaded = lc.load_scene(path)
    assert loaded.camera.exposure == -1.5
    lc.evaluate_scene(loaded.scene, 0.5)
    assert loaded.camera.exposure == pytest.approx(-0.5)


def test_render_sections_and_scripts_choose_the_tone_mapping(tmp_path):
    path = tmp_path / "toned.toml"
    path.write_text(
        '[render]\nsize = "8x8"\ntone_mapping = "agx"\n[[node]]\ntype = "mesh"\n'
        'geometry = { primitive = "sphere", radius = 1 }\n'
        '[[node]]\ntype = "directional"\ndirection = [0, 0, -1]\ndiffuse = 3\n'
    )
    loaded = lc.load_scene(path)
    assert loaded.tone_mapping == "agx"
    toned, clamped = loaded.render(), loaded.render(tone_mapping=None)
    assert not np.array_equal(toned[4, 4], clamped[4, 4])  # the sphere, tone mapped by AgX
    np.testing.assert_array_equal(toned[0, 0], clamped[0, 0])  # the clear colour is not
    path.write_text('[render]\ntone_mapping = "filmic"\n')
    with pytest.raises(lc.SceneFileError, match="tone_mapping"):
        lc.load_scene(path)
    script = tmp_path / "toned.py"
    script.write_text("import luciole as lc\nscene = lc.Scene()\ntone_mapping = 'neutral'\n")
    assert lc.load_scene(script).tone_mapping == "neutral"


def test_fog_runs_on_the_unclamped_image_before_tone_mapping(make_renderer):
    from luciole.gl.passes.present import read_texture
    from luciole.reference.fog import fog_image

    scene = lc.Scene(background=(0.1, 0.2, 0.6))
    floor = lc.StandardMaterial((0.9, 0.8, 0.7), 0.0, 0.8)
    scene.add(lc.Mesh(lc.geometry.plane(60, 60), floor, translation=(0, -1, 0)))
    scene.add(lc.Mesh(lc.geometry.sphere(1.0), lc.StandardMaterial((1, 0.6, 0.2), 1.0, 0.3)))
    scene.add(lc.DirectionalLight(direction=(0.3, -1, -0.5), ambient=0.5, diffuse=4.0))
    camera = lc.PerspectiveCamera(position=(0, 1, 6), target=(0, 0, -5), near=0.5, far=60.0)
    renderer = make_renderer(64, 48, tone_mapping="neutral")
    renderer.render(scene, camera)
    drawn = read_texture(renderer.target.color).astype(np.float64)  # GL order
    hdr, coverage = drawn[..., :3], drawn[..., 3:]  # cleared to alpha 0
    assert hdr.max() > 2.0  # light above 1 reaches the fog pass
    scene.fog = lc.Fog("exp", color=(0.6, 0.6, 0.7), density=0.12)
    image = renderer.render(scene, camera)
    depth = read_texture(renderer.target.depth)
    fogged = fog_image(hdr, depth, scene.fog, camera.near, camera.far,
                       renderer.last_frame.projection)  # fmt: skip
    # the clear colour laid under the uncovered part, not tone mapped (no fog_background)
    uncovered = (1.0 - np.clip(coverage, 0.0, 1.0)) * np.asarray(scene.background)
    expected = np.round((tone_map(fogged, "neutral") + uncovered) * 255.0)[::-1]
    assert np.abs(image.astype(float) - expected).max() <= 2  # half floats in between


@pytest.mark.parametrize("operator", ["aces", "agx", "neutral"])
def test_the_clear_colour_is_neither_exposed_nor_tone_mapped(make_renderer, operator):
    """As three.js treats its clear colour: the glTF viewer's #191919 stays #191919."""
    grey = lc.reference.color.srgb_to_linear(np.full(3, 0x19 / 255.0))
    scene = lc.Scene(background=grey)
    scene.add(lc.Mesh(lc.geometry.sphere(0.5), lc.StandardMaterial((0.8, 0.8, 0.8))))
    scene.add(lc.DirectionalLight(direction=(0, 0, -1), diffuse=3.0))
    camera = lc.PerspectiveCamera(position=(0, 0, 4), exposure=-1.0)
    image = make_renderer(32, 24, colorspace="srgb", tone_mapping=operator).render(scene, camera)
    assert (image[0, 0] == 0x19).all() and (image[-1, -1] == 0x19).all()
    assert image[12, 16].min() > 0x30  # the sphere is drawn, and tone mapped


def test_videos_take_the_tone_mapping(tmp_path):
    from PIL import Image

    from luciole.io.export import export_video

    scene = lc.Scene(environment=lc.cube_textures.room(8))
    scene.add(lc.Mesh(lc.geometry.sphere(0.8), lc.StandardMaterial((1, 0.8, 0.3), 1.0, 0.4)))
    scene.add(lc.DirectionalLight(direction=(0, -1, -1), diffuse=3.0))
    camera = lc.PerspectiveCamera(position=(0, 0, 3))
    export_video(scene, camera, tmp_path / "frames/", fps=1.0, duration=1.0, width=32,
                 height=24, tone_mapping="aces")  # fmt: skip
    (frame,) = sorted((tmp_path / "frames").glob("*.png"))
    expected = lc.render(scene, camera, 32, 24, tone_mapping="aces")
    np.testing.assert_array_equal(np.asarray(Image.open(frame).convert("RGB")), expected)
    assert not np.array_equal(expected, lc.render(scene, camera, 32, 24))
