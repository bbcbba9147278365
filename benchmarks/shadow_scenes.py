"""The scenes of issue 20's shadow rows in ``bench_shadows.py`` (whole frames as users render
them), each a :class:`ShadowCase`: a scene, its camera, MSAA, and what moves per frame.

* ``exercise 5 (make demo)``: ``examples/exercise5.toml`` as ``luciole video`` renders it
  (1280x720, 4x MSAA, every light casting, the white light sweeping, 30 frames a second);
* ``practical-6, still``: ``examples/practical6.toml`` (every light casting, 4x MSAA), camera
  and scene still: every map cached;
* ``2 M triangles, point moving``: ``bench_scenes.high_poly`` under one point light that moves
  every frame (its six faces redrawn), no MSAA;
* ``16 point lights``: 16 monkeys on a floor, each under a shadow-casting point light
  (attenuation 1 / 0.35 / 0.44), still; no MSAA.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import bench_scenes
import numpy as np

import luciole as lc
from luciole.io.scene_file import load_scene

ROOT = Path(__file__).resolve().parent.parent


@dataclass
class ShadowCase:
    """A frame to time with its casting lights on and off (``advance()`` before each frame:
    returns the animation time to render at, or None)."""

    scene: object
    camera: object
    samples: int
    casting: list
    advance: object = field(default=lambda: None)


def exercise5() -> ShadowCase:
    loaded = load_scene(ROOT / "examples" / "exercise5.toml")
    clock = {"frame": 0}

    def advance():
        clock["frame"] += 1
        return (clock["frame"] % 120) / 30.0  # the video's 30 frames/s over the 4 s loop

    casting = [light for light in loaded.scene.lights() if light.cast_shadow]
    return ShadowCase(loaded.scene, loaded.camera, loaded.samples, casting, advance)


def practical6_still() -> ShadowCase:
    loaded = load_scene(ROOT / "examples" / "practical6.toml")
    casting = [light for light in loaded.scene.lights() if light.cast_shadow]
    return ShadowCase(loaded.scene, loaded.camera, loaded.samples, casting)


def high_poly_point_moving() -> ShadowCase:
    scene, camera = bench_scenes.high_poly(0)
    light = lc.PointLight(position=(1, 4, 1), ambient=0.1, cast_shadow=True)
    scene.add(light)
    clock = {"frame": 0}

    def advance():
        clock["frame"] += 1
        angle = clock["frame"] * 0.05
        light.translation = (1 + 0.5 * math.cos(angle), 4.0, 1 + 0.5 * math.sin(angle))

    return ShadowCase(scene, camera, 0, [light], advance)


def sixteen_point_lights() -> ShadowCase:
    scene = lc.Scene(background=0.8)
    scene.add(lc.Mesh(lc.geometry.box(24, 0.2, 24), lc.materials.PEARL, translation=(0, -1.2, 0)))
    monkey = lc.geometry.monkey()
    presets = [lc.materials.BRONZE, lc.materials.EMERALD, lc.materials.RUBY, lc.materials.JADE]
    rng = np.random.default_rng(6)
    lights = []
    for i in range(16):
        x, z = (i % 4 - 1.5) * 3.0, (i // 4 - 1.5) * 3.0
        scene.add(lc.Mesh(monkey, presets[i % 4], translation=(x, 0, z)))
        colour = rng.uniform(0.5, 1.0, 3) * 2.0
        falloff = {"constant": 1.0, "linear": 0.35, "quadratic": 0.44}
        light = lc.PointLight(position=(x + 0.8, 2.0, z + 0.8), diffuse=colour, specular=colour,
                              cast_shadow=True, **falloff)  # fmt: skip
        scene.add(light)
        lights.append(light)
    camera = lc.PerspectiveCamera(fov=50.0, position=(0, 9, 12), target=(0, -0.5, 0))
    return ShadowCase(scene, camera, 0, lights)


CASES = {
    "exercise 5 (make demo)": exercise5,
    "practical-6, still": practical6_still,
    "2 M triangles, point moving": high_poly_point_moving,
    "16 point lights, still": sixteen_point_lights,
}
#: The issue's target for each case (shadowed / unshadowed frame).
TARGETS = {
    "exercise 5 (make demo)": 1.5,
    "practical-6, still": 1.25,
    "2 M triangles, point moving": None,
    "16 point lights, still": 1.25,
}
