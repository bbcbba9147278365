"""benchmarks/peer_threejs_pbr.py: luciole's StandardMaterial scenes as three.js's data (no
browser; ``benchmarks/compare_pbr_threejs.py`` draws them)."""

from __future__ import annotations

import base64
import math
import sys
from pathlib import Path

import numpy as np

import luciole as lc

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "benchmarks"))

from peer_threejs_pbr import scene_json  # noqa: E402


def test_materials_lights_and_environment_in_three_js_terms():
    scene = lc.Scene(background=0.05, environment=lc.cube_textures.room(8))
    scene.environment_intensity = 0.8
    gold = lc.StandardMaterial((1.0, 0.78, 0.34), metallic=1.0, roughness=0.3)
    scene.add(lc.Mesh(lc.geometry.sphere(0.5), gold, translation=(0.0, 0.0, 0.0)))
    scene.add(lc.DirectionalLight(direction=(0, -1, -1), diffuse=(1.6, 1.45, 1.3)))
    scene.add(lc.PointLight(position=(0, 0, 2), diffuse=1.0, quadratic=0.25))
    camera = lc.PerspectiveCamera(position=(0, 0, 4))
    data = scene_json(scene, camera, (64, 48), tone_mapping="neutral", colorspace="srgb",
                      exposure=-1.0)  # fmt: skip
    assert data["materials"] == [{"color": [1.0, 0.78, 0.34], "metalness": 1.0,
                                  "roughness": 0.3, "emissive": [0.0, 0.0, 0.0],
                                  "front": True}]  # fmt: skip
    directional, point = data["lights"]
    assert directional["intensity"] == math.pi * 1.6  # three.js's Lambert is albedo / pi
    # decay 2, scaled to luciole's 1 / (1 + 0.25 d^2) at the sphere, 2 units away
    assert point["decay"] == 2.0 and point["intensity"] == math.pi * 4.0 / 2.0
    environment = data["environment"]
    assert environment["size"] == 8 and environment["intensity"] == 0.8
    faces = [np.frombuffer(base64.b64decode(f), np.float16) for f in environment["faces"]]
    assert len(faces) == 6 and all(f.size == 8 * 8 * 4 for f in faces)
    assert data["tone_mapping"] == "neutral" and data["exposure"] == -1.0
