"""The screen-space shadow mask: still lights' factors kept per pixel and read back, the
frames those of the lookups."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import luciole as lc
from luciole.io.scene_file import load_scene

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def _frames(make_renderer, name: str, samples: int, times=(0.5,) * 4, size=(160, 90)):
    loaded = load_scene(EXAMPLES / name)
    renderer = make_renderer(*size, samples=samples)
    frames, stats = [], []
    for t in times:
        frames.append(renderer.render(loaded.scene, loaded.camera, time=t))
        stats.append(dict(renderer.stats))
    fresh = [make_renderer(*size, samples=samples).render(loaded.scene, loaded.camera, time=t)
             for t in times]  # fmt: skip
    return frames, fresh, stats


def test_a_still_frame_reads_the_mask_and_matches_the_lookups_bit_for_bit(make_renderer):
    frames, fresh, stats = _frames(make_renderer, "practical6.toml", 0)
    assert [s["shadow_mask_lights"] for s in stats] == [0, 0, 4, 4]
    assert [s["shadow_mask_drawn"] for s in stats] == [False, False, True, False]
    for image, expected in zip(frames, fresh, strict=True):
        np.testing.assert_array_equal(image, expected)


@pytest.mark.parametrize("name", ["practical6.toml", "exercise5.toml"])
def test_with_msaa_each_fragment_reads_the_sample_it_wrote(make_renderer, name):
    """Bit for bit at the edges too, where a pixel's samples hold two surfaces' factors
    (320x180: the size where reading the sample nearest in depth missed 7-10 pixels)."""
    times = (0.5, 0.5 + 1 / 30, 0.5 + 2 / 30, 0.5 + 3 / 30)
    frames, fresh, stats = _frames(make_renderer, name, 4, times, size=(320, 180))
    assert stats[-1]["shadow_mask_lights"] == 4 and not stats[-1]["shadow_mask_drawn"]
    np.testing.assert_array_equal(frames[-1], fresh[-1])


def test_a_moving_light_is_looked_up_and_the_still_ones_read(make_renderer):
    times = [0.5, 0.5 + 1 / 30, 0.5 + 2 / 30, 0.5 + 3 / 30]  # the white light sweeps
    frames, fresh, stats = _frames(make_renderer, "exercise5.toml", 0, times)
    assert stats[-1]["shadow_mask_lights"] == 4  # sun, red, blue, spot; not white
    np.testing.assert_array_equal(frames[-1], fresh[-1])


def test_cast_shadow_off_draws_no_mask(make_renderer):
    loaded = load_scene(EXAMPLES / "practical6.toml")
    for light in loaded.scene.lights():
        light.cast_shadow = False
    renderer = make_renderer(64, 36)
    for _ in range(3):
        renderer.render(loaded.scene, loaded.camera)
    assert renderer.stats["shadow_mask_lights"] == 0


@pytest.mark.parametrize("samples", [0, 4])
def test_nine_still_point_lights_fill_three_targets_bit_for_bit(make_renderer, samples):
    """Past four lights the mask takes more float targets (four lights each): nine still
    shadowed point lights are all read from it, and the frame is the lookups'."""
    scene = lc.Scene(background=0.8)
    scene.add(lc.Mesh(lc.geometry.box(12, 0.2, 12), lc.materials.PEARL, translation=(0, -1.2, 0)))
    monkey = lc.geometry.monkey()
    for i in range(9):
        x, z = (i % 3 - 1) * 3.0, (i // 3 - 1) * 3.0
        scene.add(lc.Mesh(monkey, lc.materials.BRONZE, translation=(x, 0, z)))
        scene.add(lc.PointLight(position=(x + 0.8, 2.0, z + 0.8), diffuse=0.6, specular=0.6,
                                constant=1.0, linear=0.35, quadratic=0.44, cast_shadow=True,
                                shadow=lc.Shadow(map_size=256)))  # fmt: skip
    camera = lc.PerspectiveCamera(fov=50.0, position=(0, 7, 9), target=(0, -0.5, 0))
    renderer = make_renderer(160, 90, samples=samples)
    for _ in range(4):
        image = renderer.render(scene, camera)
    assert renderer.stats["shadow_mask_lights"] == 9
    assert not renderer.stats["shadow_mask_drawn"]
    np.testing.assert_array_equal(
        image, make_renderer(160, 90, samples=samples).render(scene, camera)
    )
