"""Frame times of luciole against a minimal hand-written moderngl Phong shader, same run.

    python benchmarks/bench_render.py [--quick]

1. The report's practical-6 scene (examples/practical6.toml) at 1280x720.
2. A light sweep: 1, 8, 64, 256, 1024 point lights over the same meshes, at 640x360.
3. 2000 small meshes (per-draw overhead: the Python side of both renderers), at 640x360.

Each case renders and reads back full frames with both renderers on the same context,
alternating blocks of frames so machine noise hits both alike, and reports the median
ms/frame and the ratio luciole / baseline (lower is better; 1.0 = as fast as hand-written).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np
from baseline_phong import BaselineRenderer

import luciole as lc
from luciole.gl.context import create_context
from luciole.gl.frame_state import build_frame_state
from luciole.io.scene_file import load_scene

ROOT = Path(__file__).resolve().parent.parent


def time_frames(render, frames: int) -> list[float]:
    times = []
    for _ in range(frames):
        start = time.perf_counter()
        render()
        times.append((time.perf_counter() - start) * 1000.0)
    return times


def compare(ctx, scene, camera, width, height, budget_s, rounds):
    """Median ms per frame of luciole and of the baseline, and their largest pixel difference.

    Blocks of frames alternate between the two ``rounds`` times; each block is sized so
    that both renderers spend about ``budget_s`` seconds per round (at least 2 frames).
    """
    renderer = lc.Renderer(width, height, ctx=ctx)
    baseline = BaselineRenderer(ctx, width, height)
    frame = build_frame_state(scene, camera, width / height)
    baseline.set_meshes([(i.mesh.geometry, i.model, i.mesh.material) for i in frame.draw_items])
    baseline.set_lights(frame.light_objects)
    view_projection, eye = frame.view_projection, frame.camera_position

    def ours():
        return renderer.render(scene, camera)

    def theirs():
        return baseline.render(view_projection, eye)

    ours(), theirs()  # warm-up: compile, upload
    probe = (time_frames(ours, 1)[0] + time_frames(theirs, 1)[0]) / 1000.0
    frames = max(2, min(40, round(budget_s / probe)))
    luciole_ms, baseline_ms = [], []
    for _ in range(rounds):
        luciole_ms += time_frames(ours, frames)
        baseline_ms += time_frames(theirs, frames)
    same = np.abs(ours().astype(int) - theirs().astype(int)).max()
    renderer.release()
    return statistics.median(luciole_ms), statistics.median(baseline_ms), same


def many_meshes_scene(count: int) -> tuple[lc.Scene, lc.Camera]:
    """``count`` small boxes in a grid, four materials, the practical-6 lights: per-draw cost."""
    scene = lc.Scene(background=0.8)
    box = lc.geometry.box(0.12, 0.12, 0.12)
    presets = [lc.materials.GOLD, lc.materials.JADE, lc.materials.RUBY, lc.materials.SILVER]
    columns = 50
    for i in range(count):
        x, y = (i % columns) * 0.2 - 4.9, (i // columns) * 0.2 - 3.9
        scene.add(lc.Mesh(box, presets[(i // 10) % 4], translation=(x, y, 0)))
    scene.add(lc.DirectionalLight(direction=(0, -1, -1), diffuse=(0.3, 0.3, 0.1), specular=0.3))
    scene.add(lc.PointLight(position=(-8, 5, 5), diffuse=(1, 0, 0), specular=(1, 0, 0), linear=0.5))
    scene.add(lc.PointLight(position=(8, 5, 5), diffuse=(0, 0, 1), specular=(0, 0, 1), linear=0.5))
    camera = lc.PerspectiveCamera(fov=45.0, position=(0, 0, 12), target=(0, 0, 0))
    return scene, camera


def light_sweep_scene(count: int, rng) -> tuple[lc.Scene, lc.Camera]:
    scene = lc.Scene(background=0.8)
    scene.add(
        lc.Mesh(lc.geometry.box(20.0, 0.2, 20.0), lc.materials.PEARL, translation=(0, -1.2, 0))
    )
    scene.add(lc.Mesh(lc.geometry.monkey(), lc.materials.BRONZE, translation=(-2, 0, 0)))
    scene.add(lc.Mesh(lc.geometry.monkey(), lc.materials.EMERALD, translation=(2, 0, 0)))
    for _ in range(count):
        x, z = rng.uniform(-8, 8, 2)
        colour = rng.uniform(0, 2.0 / count, 3)
        scene.add(
            lc.PointLight(
                position=(x, rng.uniform(0.5, 4), z), diffuse=colour, specular=colour, linear=0.5
            )
        )
    camera = lc.PerspectiveCamera(fov=45.0, position=(0, 3, 8), target=(0, 0, 0))
    return scene, camera


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer frames (a smoke run)")
    args = parser.parse_args(argv)
    budget_s, rounds = (0.2, 2) if args.quick else (0.6, 5)
    ctx = create_context()
    info = lc.Renderer(8, 8, ctx=ctx).info()
    print(f"# {info['renderer']} | OpenGL {info['version']} | backend {info['backend']}")
    print(
        f"{'case':<34}{'size':>10}{'luciole ms':>12}{'baseline ms':>13}{'ratio':>8}{'max diff':>10}"
    )
    rows = []
    loaded = load_scene(ROOT / "examples" / "practical6.toml")
    rows.append(("practical-6 scene", loaded.scene, loaded.camera, 1280, 720))
    rng = np.random.default_rng(1)
    for count in (1, 8, 64, 256, 1024):
        scene, camera = light_sweep_scene(count, rng)
        rows.append((f"light sweep: {count} point lights", scene, camera, 640, 360))
    scene, camera = many_meshes_scene(2000)
    rows.append(("2000 meshes, 3 lights", scene, camera, 640, 360))
    for name, scene, camera, width, height in rows:
        ours, theirs, diff = compare(ctx, scene, camera, width, height, budget_s, rounds)
        print(
            f"{name:<34}{f'{width}x{height}':>10}{ours:>12.2f}{theirs:>13.2f}"
            f"{ours / theirs:>8.2f}{diff:>10d}"
        )
        sys.stdout.flush()
    print("ratio = luciole / baseline median ms per frame (render + read-back); lower is better.")
    print("max diff = largest 8-bit channel difference between the two images.")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
