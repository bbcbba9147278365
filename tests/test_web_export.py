"""``lc.export_html`` and ``luciole web``: the page's file, its data and its warnings
(no browser: tests/test_web_browser.py looks at the pages)."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import luciole as lc
from cli_helpers import run_cli
from luciole.gl.passes import shadow_maps
from luciole.render.shadow_coverage import EMPTY_RECT
from luciole.render.shadow_records import SHADOW_TEXELS
from luciole.web import shadow_data
from luciole.web.export import WebExportWarning
from luciole.web.scene_data import export_scene


def _scene():
    scene = lc.Scene(duration=2.0)
    mesh = scene.add(lc.Mesh(lc.geometry.box(1, 1, 1), lc.materials.GOLD, name="box"))
    mesh.animate("translation", [0, 1], [(0, 0, 0), (1, 0, 0)])
    lamp = scene.add(lc.PointLight(position=(0, 2, 2), linear=0.3))
    lamp.animate("diffuse", [0, 2], [0.2, 1.0], interpolation="smooth")
    return scene, lc.PerspectiveCamera(position=(0, 1, 5))


def _data(page: str) -> dict:
    match = re.search(r'<script type="application/json" id="luciole-data">(.*?)</script>', page,
                      re.S)  # fmt: skip
    return json.loads(match.group(1))


def test_page_is_one_self_contained_file(tmp_path):
    scene, camera = _scene()
    path = tmp_path / "page.html"
    assert lc.export_html(scene, camera, path, size=(320, 180)) == []
    page = path.read_text()
    assert '<canvas id="luciole" width="320" height="180"' in page
    assert "width:320px;height:180px" in page
    assert not re.search(r"<script[^>]+src=|<link[^>]+href=|https?://", page)
    data = _data(page)
    assert data["size"] == [320, 180] and data["duration"] == 2.0
    assert {t["property"] for t in data["tracks"]} == {"translation", "diffuse"}
    assert data["programs"]["phong"]["fragment"].startswith("#version 300 es")
    assert 'id="luciole-time"' in page and 'id="luciole-play"' in page


def test_a_still_scene_has_no_time_controls(tmp_path):
    scene = lc.Scene()
    scene.add(lc.Mesh(lc.geometry.sphere(1.0), lc.materials.PEARL))
    path = tmp_path / "still.html"
    lc.export_html(scene, lc.PerspectiveCamera(), path)
    assert 'id="luciole-time"' not in path.read_text()


def test_tracks_carry_what_the_interpolation_derives():
    scene, camera = _scene()
    camera.add_keyframe(0.0, rotation=(0, 0, 0, 1))
    camera.add_keyframe(1.0, rotation=lc.math.quat_from_axis_angle((0, 1, 0), 30))
    data = export_scene(scene, camera, (64, 36))
    smooth = next(t for t in data["tracks"] if t["property"] == "diffuse")
    assert np.allclose(smooth["tangents"], [[0.4] * 3, [0.4] * 3])
    turn = next(t for t in data["tracks"] if t["property"] == "rotation")
    assert turn["target"] == "node" and len(turn["controls"]) == 2
    assert data["nodes"][data["camera"]]["camera"]["fov"] == 45.0


def test_what_the_page_cannot_draw_is_listed_never_dropped(tmp_path):
    scene, camera = _scene()
    sun = lc.DirectionalLight(cast_shadow=True, name="sun")
    sun.shadow.animate("map_size", [0.0, 1.0], [512, 1024], interpolation="step")
    scene.add(sun)
    with pytest.warns(WebExportWarning, match="map_size"):
        listed = lc.export_html(scene, camera, tmp_path / "w.html")
    assert any("map_size" in message for message in listed)
    assert "map_size" in (tmp_path / "w.html").read_text()


def test_shadows_reach_the_page_with_no_warning():
    """Every kind of shadowed light: its settings, the shadowed programs, the depth programs
    and the fit's constants, and nothing about shadows among the warnings."""
    scene, camera = _scene()
    scene.add(lc.DirectionalLight(cast_shadow=True, name="sun",
                                  shadow=lc.Shadow(filter="pcss", light_size=2.0)))  # fmt: skip
    scene.add(lc.PointLight(position=(0, 3, 0), cast_shadow=True, name="bulb"))
    scene.add(lc.SpotLight(position=(0, 4, 0), cast_shadow=True, name="key"))
    hidden = lc.Mesh(lc.geometry.box(), lc.PhongMaterial())
    hidden.cast_shadow = False
    scene.add(hidden)
    data = export_scene(scene, camera, (64, 36))
    assert not any("shadow" in message for message in data["warnings"]), data["warnings"]
    lights = {n["name"]: n["light"] for n in data["nodes"] if "light" in n}
    assert lights["sun"]["shadow"]["light_size"] == pytest.approx(np.tan(np.radians(2.0)))
    assert lights["bulb"]["shadow"]["light_size"] == 0.0  # PCF
    materials = {m["program"] for m in data["materials"]}
    for name in materials:
        shadowed = data["programs"][data["programs"][name]["shadowed"]]["fragment"]
        for define in ("SHADOWS", "SHADOW_PCSS", "SHADOWED_DIRECTIONAL_LIGHTS",
                       "SHADOWED_POINT_LIGHTS", "SHADOWED_SPOT_LIGHTS"):  # fmt: skip
            assert f"#define {define}" in shadowed
        assert "sampler2DShadow" in shadowed
    assert {"shadow_depth", "shadow_depth_distance"} <= set(data["programs"])
    assert data["shadows"]["record_texels"] == SHADOW_TEXELS and data["shadows"]["cube_faces"]
    assert data["shadows"]["empty_rect"] == list(EMPTY_RECT)  # the caster rects' constants
    boxes = [g for g in data["geometries"] if "caster_shape" in g]  # the box's planes
    assert boxes and all(len(g["caster_shape"]["planes"]) == 6 for g in boxes)
    assert any(n.get("mesh", {}).get("cast_shadow") is False for n in data["nodes"])
    assert shadow_data.MAX_ATLAS_SIDE == shadow_maps.MAX_ATLAS_SIDE  # the desktop's atlas limit
    scene_without = _scene()[0]
    assert export_scene(scene_without, camera, (64, 36))["shadows"] is None


def test_maps_reach_the_page_and_what_it_cannot_draw_is_listed():
    scene, camera = _scene()
    bumps = lc.Texture(np.full((4, 4, 3), 128, np.uint8), name="bumps")
    scene.add(lc.Mesh(lc.geometry.plane(4, 4), lc.PhongMaterial(normal_map=bumps, name="floor")))
    sky = lc.CubeTexture([np.full((4, 4, 3), 200, np.uint8)] * 6)
    mirror = lc.PhongMaterial(diffuse=(1, 0, 0), environment=sky, reflectivity=0.5, name="mirror")
    scene.add(lc.Mesh(lc.geometry.sphere(1.0), mirror))
    data = export_scene(scene, camera, (64, 36))
    floor = next(m for m in data["materials"] if m["name"] == "floor")
    assert floor["samplers"] == ["u_normal_map"]  # bound by the desktop's own binder
    assert "a_tangent" in data["programs"][floor["program"]]["attributes"]
    reflecting = next(m for m in data["materials"] if m["name"] == "mirror")
    assert reflecting["cubes"] == {"u_environment": 0} and len(data["cubes"]) == 1
    assert "u_environment" not in reflecting["uniforms"]  # a unit, not a value to set
    listed = data["warnings"]
    assert not any("mirror" in message for message in listed), listed


def test_bad_arguments_name_the_value(tmp_path):
    scene, camera = _scene()
    with pytest.raises(lc.ValidationError, match="Scene"):
        lc.export_html("scene", camera, tmp_path / "x.html")
    with pytest.raises(lc.ValidationError, match="size"):
        lc.export_html(scene, camera, tmp_path / "x.html", size=320)
    with pytest.raises(lc.ValidationError, match="colorspace"):
        lc.export_html(scene, camera, tmp_path / "x.html", colorspace="rec709")
    with pytest.raises(lc.errors.ExportError, match="cannot write"):
        lc.export_html(scene, camera, tmp_path / "missing" / "x.html")


EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def test_cli_writes_the_page(tmp_path):
    out = tmp_path / "p6.html"
    runner = CliRunner()
    result = run_cli(runner, "web", EXAMPLES / "practical6.toml", "-o", out, "--size", "160x90")
    assert result.exit_code == 0, result.output
    assert "wrote" in result.output and out.is_file()
    assert _data(out.read_text())["samples"] == 4  # the file's [render] samples
    bad = run_cli(runner, "web", EXAMPLES / "practical6.toml", "-o", tmp_path / "p.png")
    assert bad.exit_code == 2 and ".html" in bad.output


def test_an_instanced_mesh_reaches_the_page_as_one_record_per_instance(tmp_path):
    scene, camera = _scene()
    positions = np.array([[0.0, 0, 0], [1, 0, 0], [2, 0.5, 0]])
    colors = np.array([[1.0, 0, 0], [0, 1, 0], [1, 0, 0]])
    scene.add(lc.InstancedMesh(lc.geometry.box(), lc.PhongMaterial(diffuse=0.5), name="crowd",
                               positions=positions, colors=colors, count=3))  # fmt: skip
    data = export_scene(scene, camera, (64, 36))
    parent = next(i for i, n in enumerate(data["nodes"]) if n["name"] == "crowd")
    assert "mesh" not in data["nodes"][parent]
    instances = [n for n in data["nodes"] if n["parent"] == parent]
    assert [n["translation"] for n in instances] == positions.tolist()
    materials = [data["materials"][n["mesh"]["material"]] for n in instances]
    assert materials[0] == materials[2] != materials[1]
    many = lc.InstancedMesh(lc.geometry.box(), positions=np.zeros((6000, 3)), name="swarm")
    scene.add(many)
    with pytest.warns(WebExportWarning, match="swarm: 6000 instances"):
        lc.export_html(scene, camera, tmp_path / "swarm.html")
