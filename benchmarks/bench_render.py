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
6. Issue 20's scenes: 25 icospheres read from a PLY file, one material object each, 8
   attenuated lights; 16 tilted tori of 131,072 triangles, 16 lights (1280x720;
   ``bench_unshadowed.py`` times them against a per-object hand-written pass, in processes
   of their own).
7. Ranged point lights over a 160 m floor with 500 objects, 1280x720: 8, 1024 and 4096
   lights with one light's automatic range (the 1/510 cut, given explicitly), and 1024
   with ``range=math.inf``; these rows are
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
from pathlib import Path

import bench_scenes
import numpy as np
from baseline_phong import BaselineRenderer
from peer_scene import describe_frame
from peers import PeerUnavailableError, available_peers, open_peer, time_frames

import luciole as lc
from luciole.gl.context import create_context
from luciole.io.scene_file import load_scene
from luciole.render.frame_state import build_frame_state

ROOT = Path(__file__).resolve().parent.parent


def alternate(renderers: dict, budget_s: float, rounds: int):
    """Median ms per frame of each ``name -> render()``, blocks of frames taking turns.

    A value may also be a timer, an object whose ``time_frames(n)`` renders ``n`` frames and
    returns their times (a peer in its own process times itself). Each block is sized so
    that every renderer spends about ``budget_s`` seconds per round (2 to 40 frames).
    Returns ``(medians, samples)``.
    """
    timers = {
        name: (r.time_frames if hasattr(r, "time_frames") else lambda n, r=r: time_frames(r, n))
        for name, r in renderers.items()
    }
    for timer in timers.values():
        timer(1)  # warm-up: compile, upload
    probe = sum(timer(1)[0] for timer in timers.values()) / 1000.0
    frames = max(2, min(40, round(budget_s * len(timers) / probe)))
    times: dict[str, list[float]] = {name: [] for name in timers}
    for _ in range(rounds):
        for name, timer in timers.items():
            times[name] += timer(frames)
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
    if peers:
        description = describe_frame(scene, camera, width, height)
    for name in peers:
        try:
            handle = open_peer(name, description)
        except PeerUnavailableError as exc:  # a case past a peer's limits: a note, no crash
            print(f"#   {name} on this scene: {exc}")
            continue
        made.append(handle)
        renderers[name] = handle
    medians, samples = alternate(renderers, budget_s, rounds)
    diff = int(np.abs(renderer.render(scene, camera).astype(int) - renderers["baseline"]()).max())
    stats = dict(renderer.stats)
    for handle in made:
        handle.release()
    baseline.release_meshes()
    renderer.release()
    return medians, samples, diff, stats


def load_peers(enabled: bool) -> list[str]:
    """The names of the peers that can run here (a line for each one that cannot)."""
    if not enabled:
        return []
    found = []
    for name, entry in available_peers().items():
        if isinstance(entry, str):
            print(f"# {name}: not timed ({entry})")
        else:
            found.append(name)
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
    peer_names = load_peers(not args.no_peers)

    def selected(name: str) -> bool:
        return args.only is None or args.only in name

    header = f"{'case':<40}{'size':>10}{'luciole':>10}{'baseline':>10}{'ratio':>7}{'±':>6}"
    header += "".join(f"{n:>10}{'ratio':>7}" for n in peer_names) + f"{'diff':>6}"
    print(header)
    loaded = load_scene(ROOT / "examples" / "practical6.toml")
    for light in loaded.scene.lights():  # the baseline has no shadows: bench_shadows.py times them
        light.cast_shadow = False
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
    rows.append(("25 PLY spheres, 8 attenuated lights", lambda: bench_scenes.ply_spheres(8),
                 1280, 720, False))  # fmt: skip
    rows.append(("16 tilted tori, 16 lights", lambda: bench_scenes.tilted_tori(16), 1280, 720,
                 False))  # fmt: skip
    for name, build, width, height, with_peers in rows:
        if not selected(name):
            continue
        scene, camera = build()
        medians, samples, diff, _ = against_baseline(
            ctx, scene, camera, width, height, peer_names if with_peers else [], budget_s, rounds
        )
        ours, theirs = medians["luciole"], medians["baseline"]
        line = f"{name:<40}{f'{width}x{height}':>10}{ours:>10.1f}{theirs:>10.1f}"
        line += f"{ours / theirs:>7.2f}{spread(samples['luciole']):>6.0%}"
        for peer in peer_names:
            line += (f"{medians[peer]:>10.1f}{ours / medians[peer]:>7.2f}" if peer in medians
                     else f"{'-':>10}{'-':>7}")  # fmt: skip
        print(line + f"{diff:>6d}")
        sys.stdout.flush()
    ranged_rows(ctx, budget_s, rounds, selected, peer_names)
    print("ratio = luciole / other median ms per frame (render + read-back); lower is better.")
    print("± = half the interquartile range of luciole's frame times over its median.")
    print("diff = largest 8-bit channel difference between luciole's and the baseline's image.")
    return 0


def ranged_rows(ctx, budget_s, rounds, selected, peer_names) -> None:
    """Ranged lights: luciole against itself with 8 ranged lights on the same scene, and the
    peers on the 1024- and 4096-light scenes."""
    if not selected("ranged lights"):
        return
    width, height = 1280, 720
    cases = {
        "8 ranged": bench_scenes.ranged_lights(8),
        "1024 ranged": bench_scenes.ranged_lights(1024),
        "4096 ranged": bench_scenes.ranged_lights(4096),
        "1024 range=inf": bench_scenes.ranged_lights(1024, math.inf),
    }
    renderers, made = {}, []
    for name, (scene, camera) in cases.items():
        renderer = lc.Renderer(width, height, ctx=ctx)
        renderers[name] = lambda r=renderer, s=scene, c=camera: r.render(s, c)
        made.append(renderer)
    handles = []
    for case in ("1024 ranged", "4096 ranged"):
        scene, camera = cases[case]
        for peer in peer_names:
            try:
                handle = open_peer(peer, describe_frame(scene, camera, width, height))
            except PeerUnavailableError as exc:
                print(f"#   {peer} on {case} lights: {exc}")
                continue
            handles.append(handle)
            renderers[f"{peer}: {case}"] = handle
    medians, samples = alternate(renderers, budget_s, rounds)
    reference = medians["8 ranged"]
    for name in cases:
        ms = medians[name]
        label = f"ranged lights: {name}"
        line = (f"{label:<40}{f'{width}x{height}':>10}{ms:>10.1f}{'8 ranged':>10}"
                f"{ms / reference:>7.2f}{spread(samples[name]):>6.0%}")  # fmt: skip
        for peer in peer_names:
            theirs = medians.get(f"{peer}: {name}")
            line += f"{theirs:>10.1f}{ms / theirs:>7.2f}" if theirs else f"{'-':>10}{'-':>7}"
        print(line)
    inf, finite = medians["1024 range=inf"], medians["1024 ranged"]
    print(f"# 1024 lights: range=inf / 1/510 range = {inf / finite:.1f}x")
    for handle in handles:
        handle.release()
    for renderer in made:
        renderer.release()


if __name__ == "__main__":
    raise SystemExit(main())
