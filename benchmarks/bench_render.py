"""Frame times of luciole against a hand-written moderngl Phong renderer, in the same run.

    python benchmarks/bench_render.py [--quick] [--only WORD] [--no-peers]

Rows (all render and read back full frames, alternating blocks of frames between the
renderers so machine noise hits them alike; median ms/frame):

1. The report's practical-6 scene (examples/practical6.toml) at 1280x720.
2. A light sweep: 1 to 1024 point lights over two monkeys, 640x360 (light-bound).
3. 2000 small boxes, four materials (per-draw overhead), 640x360.
4. High-poly: 25 spheres of 81,920 triangles (2.05 M) on a floor, 1, 8 and 64 lights,
   1280x720.
5. 1000 separate meshes sharing one geometry and material, 8 lights, 1280x720: the
   baseline draws them with one instanced call.
6. Ranged point lights over a 160 m floor with 500 objects, 1280x720: 8, 1024 and 4096
   lights with their automatic range, and 1024 with ``range=math.inf``; these rows are
   timed against the 8-light row (luciole / luciole).

The baseline (``baseline_phong.py``) is the best simple code: one Phong pass with lights in
uniform blocks, instanced draws of shared geometry, back faces of closed meshes culled,
frustum culling and front-to-back order. pygfx and pyrender rows are added when the
``bench`` extra is installed (see ``benchmarks/PEERS.md``).
"""

from __future__ import annotations

import argparse
import math
import statistics
import sys
import time
from pathlib import Path

import bench_scenes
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


def alternate(renderers: dict, budget_s: float, rounds: int) -> dict[str, float]:
    """Median ms per frame of each ``name -> render()``, blocks of frames taking turns.

    Each block is sized so that every renderer spends about ``budget_s`` seconds per round
    (at least 2 frames, at most 40).
    """
    for render in renderers.values():
        render()  # warm-up: compile, upload
    probe = sum(time_frames(render, 1)[0] for render in renderers.values()) / 1000.0
    frames = max(2, min(40, round(budget_s * len(renderers) / probe)))
    times: dict[str, list[float]] = {name: [] for name in renderers}
    for _ in range(rounds):
        for name, render in renderers.items():
            times[name] += time_frames(render, frames)
    return {name: statistics.median(t) for name, t in times.items()}, times


def spread(samples: list[float]) -> float:
    """Half the interquartile range over the median: the run-to-run noise of a row."""
    q1, _, q3 = statistics.quantiles(samples, n=4)
    return (q3 - q1) / 2 / statistics.median(samples)


def against_baseline(ctx, scene, camera, width, height, peers, budget_s, rounds):
    renderer = lc.Renderer(width, height, ctx=ctx)
    baseline = BaselineRenderer(ctx, width, height)
    every = build_frame_state(scene, camera, width / height, frustum_culling=False)
    items = [(i.mesh.geometry, i.model, i.mesh.material) for i in every.draw_items]
    baseline.set_meshes(items)
    baseline.set_lights(every.light_objects)
    view_projection, eye = every.view_projection, every.camera_position
    renderers = {
        "luciole": lambda: renderer.render(scene, camera),
        "baseline": lambda: baseline.render(view_projection, eye),
    }
    made = []
    for name, peer_class in peers.items():
        try:
            peer = peer_class(width, height)
            peer.set_scene(items, every.light_objects, camera)
        except Exception as exc:  # a peer that cannot draw this scene gets a note, not a crash
            print(f"#   {name}: skipped on this scene ({type(exc).__name__}: {exc})")
            continue
        made.append(peer)
        renderers[name] = peer.render
    medians, samples = alternate(renderers, budget_s, rounds)
    diff = int(np.abs(renderer.render(scene, camera).astype(int) - renderers["baseline"]()).max())
    stats = dict(renderer.stats)
    for peer in made:
        peer.release()
    baseline.release_meshes()
    renderer.release()
    return medians, samples, diff, stats


def load_peers(enabled: bool) -> dict:
    if not enabled:
        return {}
    try:
        import peers
    except ImportError as exc:
        print(f"# peers: not available ({exc})")
        return {}
    found = {}
    for name, entry in peers.available_peers().items():
        if isinstance(entry, str):
            print(f"# {name}: not timed ({entry})")
        else:
            found[name] = entry
    return found


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer frames (a smoke run)")
    parser.add_argument("--only", help="run the rows whose name contains this word")
    parser.add_argument("--no-peers", action="store_true", help="skip pygfx and pyrender")
    args = parser.parse_args(argv)
    budget_s, rounds = (0.2, 2) if args.quick else (0.6, 5)
    ctx = create_context()
    info = lc.Renderer(8, 8, ctx=ctx).info()
    print(f"# {info['renderer']} | OpenGL {info['version']} | backend {info['backend']}")
    peers = load_peers(not args.no_peers)
    peer_names = list(peers)

    def selected(name: str) -> bool:
        return args.only is None or args.only in name

    header = f"{'case':<40}{'size':>10}{'luciole':>10}{'baseline':>10}{'ratio':>7}{'±':>6}"
    header += "".join(f"{n:>10}{'ratio':>7}" for n in peer_names) + f"{'diff':>6}"
    print(header)
    loaded = load_scene(ROOT / "examples" / "practical6.toml")
    rows = [("practical-6 scene", lambda: (loaded.scene, loaded.camera), 1280, 720, False)]
    for count in (1, 8, 64, 256, 1024):
        rows.append((f"light sweep: {count} point lights",
                     lambda c=count: bench_scenes.light_sweep(c), 640, 360, False))  # fmt: skip
    rows.append(("2000 boxes, 3 lights", lambda: bench_scenes.grid_of_boxes(2000), 640, 360,
                 False))  # fmt: skip
    for count in (1, 8, 64):
        rows.append((f"2 M triangles, {count} lights",
                     lambda c=count: bench_scenes.high_poly(c), 1280, 720, True))  # fmt: skip
    rows.append(("1000 meshes, one geometry, 8 lights", bench_scenes.many_meshes, 1280, 720,
                 True))  # fmt: skip
    for name, build, width, height, with_peers in rows:
        if not selected(name):
            continue
        scene, camera = build()
        medians, samples, diff, _ = against_baseline(
            ctx, scene, camera, width, height, peers if with_peers else {}, budget_s, rounds
        )
        ours, theirs = medians["luciole"], medians["baseline"]
        line = f"{name:<40}{f'{width}x{height}':>10}{ours:>10.1f}{theirs:>10.1f}"
        line += f"{ours / theirs:>7.2f}{spread(samples['luciole']):>6.0%}"
        for peer in peer_names:
            line += (f"{medians[peer]:>10.1f}{ours / medians[peer]:>7.2f}" if peer in medians
                     else f"{'-':>10}{'-':>7}")  # fmt: skip
        print(line + f"{diff:>6d}")
        sys.stdout.flush()
    ranged_rows(ctx, budget_s, rounds, selected)
    print("ratio = luciole / other median ms per frame (render + read-back); lower is better.")
    print("± = half the interquartile range of luciole's frame times over its median.")
    print("diff = largest 8-bit channel difference between luciole's and the baseline's image.")
    return 0


def ranged_rows(ctx, budget_s, rounds, selected) -> None:
    """Ranged lights: luciole against itself with 8 ranged lights on the same scene."""
    if not selected("ranged lights"):
        return
    try:
        lc.PointLight(range=1.0)
    except TypeError:
        print("# ranged lights: this luciole has no light range yet")
        return
    width, height = 1280, 720
    cases = {
        "8 ranged": bench_scenes.ranged_lights(8),
        "1024 ranged": bench_scenes.ranged_lights(1024),
        "4096 ranged": bench_scenes.ranged_lights(4096),
        "1024 range=inf": bench_scenes.ranged_lights(1024, math.inf),
    }
    renderers = {}
    for name, (scene, camera) in cases.items():
        renderer = lc.Renderer(width, height, ctx=ctx)
        renderers[name] = lambda r=renderer, s=scene, c=camera: r.render(s, c)
    medians, samples = alternate(renderers, budget_s, rounds)
    reference = medians["8 ranged"]
    for name, ms in medians.items():
        label = f"ranged lights: {name}"
        print(f"{label:<40}{f'{width}x{height}':>10}{ms:>10.1f}{'(8 ranged)':>10}"
              f"{ms / reference:>7.2f}{spread(samples[name]):>6.0%}")  # fmt: skip
    inf, finite = medians["1024 range=inf"], medians["1024 ranged"]
    print(f"# 1024 lights: range=inf / automatic range = {inf / finite:.1f}x")


if __name__ == "__main__":
    raise SystemExit(main())
