"""The effect examples render headless, with their effects visible, and export as video."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def _example(name: str):
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_toon_outlines_example(make_renderer, tmp_path):
    example = _example("toon_outlines")
    scene, camera = example.build_scene()
    methods = {m.outline.method for m in scene.meshes() if m.outline is not None}
    assert methods == {"hull", "screen"}
    renderer = make_renderer(160, 90)
    image = renderer.render(scene, camera, time=0.0)
    assert renderer.stats["effects"] == ("scene", "hull_outlines", "screen_outlines", "fog")
    ink = np.all(image < 40, axis=2)
    assert 0.01 < ink.mean() < 0.2  # lines, but not everywhere
    thicker = np.all(renderer.render(scene, camera, time=2.0) < 40, axis=2)
    assert thicker.sum() > ink.sum()  # the keyframed width swells
    assert example.main([str(tmp_path / "toon.png"), "--size", "64", "36"]).is_file()


def test_underwater_dive_example_switches_by_itself(make_renderer, tmp_path):
    example = _example("underwater_dive")
    scene, camera = example.build_scene()
    renderer = make_renderer(96, 54)
    states = {}
    for time in (0.5, 4.0, 7.5):
        image = renderer.render(scene, camera, time=time)
        states[time] = ("fog" in renderer.stats["effects"], camera.world_position[1], image)
    assert states[0.5][1] > 0 and states[4.0][1] < 0 and states[7.5][1] > 0
    under = states[4.0][2].reshape(-1, 3).mean(axis=0)
    above = states[0.5][2].reshape(-1, 3).mean(axis=0)
    assert under[0] < 0.5 * under[2]  # red absorbed first: blue-green under the water
    assert above[0] > under[0] + 40
    # Above the water the haze is the active fog (still a fog stage), below the water look.
    assert renderer.last_frame is not None and scene.fog.above is not None
    output = example.main([str(tmp_path / "dive.png"), "--size", "48", "27", "--time", "4"])
    assert output.is_file()


def test_effects_survive_video_export(make_renderer, tmp_path):
    from luciole.io.export import export_video

    example = _example("underwater_dive")
    scene, camera = example.build_scene()
    renderer = make_renderer(48, 32)
    result = export_video(scene, camera, tmp_path / "frames", fps=1.0, duration=5.0,
                          renderer=renderer, readback="pbo")  # fmt: skip
    assert result.frame_count == 5
    from PIL import Image

    frame4 = np.asarray(Image.open(sorted((tmp_path / "frames").glob("*.png"))[4]).convert("RGB"))
    np.testing.assert_array_equal(frame4, renderer.render(scene, camera, time=4.0))
