"""The page's StandardMaterial, image-based light, HDR cubes, tone mapping and exposure, as
data (no browser: tests/test_web_browser.py compares the pages with ``luciole render``)."""

from __future__ import annotations

import base64
import zlib

import numpy as np
import pytest

import luciole as lc
from luciole.errors import ValidationError
from luciole.render.environment_light import environment_light_data
from luciole.web.scene_data import export_scene


def _unblob(text: str, dtype) -> np.ndarray:
    return np.frombuffer(zlib.decompress(base64.b64decode(text)), dtype)


def _spheres(tone_mapping="neutral"):
    room = lc.cube_textures.room(16)
    scene = lc.Scene(environment=room, environment_intensity=0.7)
    scene.add(lc.Mesh(lc.geometry.sphere(), lc.StandardMaterial((1, 0.8, 0.3), 1.0, 0.4)))
    scene.add(lc.DirectionalLight(direction=(0, -1, -1)))
    camera = lc.PerspectiveCamera(position=(0, 0, 4))
    return scene, camera, export_scene(scene, camera, (64, 48), 0, "srgb", tone_mapping)


def test_standard_material_reads_the_desktop_prefiltered_light():
    scene, camera, data = _spheres()
    assert data["warnings"] == [] and data["hdr"] and data["tone_mapping"] == "neutral"
    (material,) = data["materials"]
    assert material["environment_light"] == 0 and material["animated"]["roughness"]
    program = data["programs"][material["program"]]["fragment"]
    assert "#define USE_ENVIRONMENT 1" in program and "#define HDR_OUTPUT 1" in program
    assert "#define TONE_MAPPING_NEUTRAL 1" in data["programs"]["output_tone_mapped"]["fragment"]
    record = data["environment_lights"][0]
    desktop = environment_light_data(scene.environment, "srgb")
    halves = _unblob(record["faces"], np.float16)
    np.testing.assert_array_equal(halves, np.concatenate([lv.ravel() for lv in desktop.levels]))
    assert record["levels"] == len(desktop.levels) and record["max_lod"] == desktop.max_lod
    np.testing.assert_allclose(record["sh"], desktop.sh.ravel(), rtol=1e-6)
    assert material["uniforms"]["u_irradiance_sh"] == pytest.approx(record["sh"])
    lut = _unblob(data["brdf_lut"]["data"], np.float16).reshape(32, 32, 2)
    np.testing.assert_allclose(lut, desktop.lut, atol=1e-3)  # half floats of the same table
    assert data["nodes"][0]["environment_intensity"] == 0.7


def test_a_float_cube_travels_as_half_floats_not_bytes():
    room = lc.cube_textures.room(8)
    scene = lc.Scene(background=room)
    scene.add(lc.Mesh(lc.geometry.sphere(), lc.PhongMaterial()))
    data = export_scene(scene, lc.PerspectiveCamera(position=(0, 0, 4)), (64, 48))
    (cube,) = data["cubes"]
    assert cube["half"] is True and cube["srgb"] is False
    faces = _unblob(cube["faces"], np.float16).reshape(6, 8, 8, 4).astype(np.float32)
    assert faces[..., :3].max() > 1.5  # the light panels' radiance, above 1
    # GL slot 1 (-X) holds +X (the flipped lookup), as the desktop uploads it
    np.testing.assert_allclose(faces[1, ..., :3], room.faces[0][..., :3], rtol=1e-3)


def test_without_tone_mapping_or_exposure_nothing_changes():
    scene, camera, data = _spheres(tone_mapping=None)
    assert not data["hdr"] and "output_tone_mapped" not in data["programs"]
    program = data["programs"][data["materials"][0]["program"]]["fragment"]
    assert "#define HDR_OUTPUT" not in program


def test_an_exposure_track_is_played_by_the_page():
    scene, camera, _ = _spheres(tone_mapping=None)
    camera.animate("exposure", [0.0, 2.0], [0.0, -1.0])
    data = export_scene(scene, camera, (64, 48), 0, "linear", None)
    assert data["hdr"] and data["warnings"] == []
    assert [t["property"] for t in data["tracks"]] == ["exposure"]
    assert data["nodes"][data["camera"]]["camera"]["exposure"] == 0.0


def test_export_html_checks_the_tone_mapping(tmp_path):
    scene, camera, _ = _spheres()
    with pytest.raises(ValidationError, match="tone_mapping: expected None, 'aces'"):
        lc.export_html(scene, camera, tmp_path / "p.html", tone_mapping="filmic")


def test_show_draws_a_loaded_files_tone_mapping(tmp_path):
    import json
    import re

    from luciole.io.scene_file import load_scene

    path = tmp_path / "s.toml"
    path.write_text(
        '[scene]\nenvironment = { room = 16 }\n[render]\ntone_mapping = "neutral"\n'
        '[materials.m]\ntype = "standard"\nmetallic = 1\nroughness = 0.4\n'
        '[[node]]\ntype = "mesh"\ngeometry = { primitive = "sphere" }\nmaterial = "m"\n'
    )
    loaded = load_scene(path)
    view = lc.show(loaded, size=(64, 48))
    script = r'<script type="application/json" id="luciole-data">(.*?)</script>'
    data = json.loads(re.search(script, view.page, re.S).group(1))
    assert data["tone_mapping"] == "neutral" and data["hdr"] and data["environment_lights"]
    expected = lc.render(loaded.scene, loaded.camera, 64, 48, samples=4, tone_mapping="neutral")
    np.testing.assert_array_equal(view.image, expected)


def test_show_takes_a_tone_mapping_for_a_scene():
    import json
    import re

    scene, camera, _ = _spheres()
    view = lc.show(scene, camera, size=(64, 48), tone_mapping="aces")
    script = r'<script type="application/json" id="luciole-data">(.*?)</script>'
    data = json.loads(re.search(script, view.page, re.S).group(1))
    assert data["tone_mapping"] == "aces"
    expected = lc.render(scene, camera, 64, 48, samples=4, tone_mapping="aces")
    np.testing.assert_array_equal(view.image, expected)
