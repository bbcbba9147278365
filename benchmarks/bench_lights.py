"""Light ranges and clusters: the per-frame choice between cluster lists and all lights.

    python benchmarks/bench_lights.py [--quick]

For each scene, the same frame is timed three ways on one context, in alternating blocks:
the renderer's own choice, cluster lists forced, and every light looped over (lists
refused), with what the planner saw (its estimated list length per pixel against the number
of clustered lights). The choice should be the faster of the other two. Scenes: point
lights of a fixed range over bench_scenes' 160 m floor (1280x720), and the light sweep,
whose lights reach everything in view.
"""

from __future__ import annotations

import argparse
import statistics

import bench_scenes
from peers import time_frames

import luciole as lc
from luciole.gl.context import create_context
from luciole.render.clusters import ClusterSettings

WAYS = {
    "chosen": ClusterSettings(),
    "lists": ClusterSettings(max_list_fraction=1e9, max_list_fraction_unblocked=1e9),
    "all lights": ClusterSettings(max_list_fraction=0.0, max_list_fraction_unblocked=0.0),
}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer frames (a smoke run)")
    args = parser.parse_args(argv)
    frames, rounds = (1, 2) if args.quick else (2, 5)
    ctx = create_context()
    scenes = {
        f"64 lights, range {r} m": bench_scenes.ranged_lights(64, r) for r in (20, 50, 70, 90)
    }
    scenes["1024 lights, 1/510 range"] = bench_scenes.ranged_lights(1024)
    scenes["light sweep, 64 lights"] = bench_scenes.light_sweep(64)
    print(f"{'scene':<32}" + "".join(f"{way:>12}" for way in WAYS) + f"{'estimate':>16}")
    for name, (scene, camera) in scenes.items():
        renderers = {}
        for way, settings in WAYS.items():
            renderer = lc.Renderer(1280, 720, ctx=ctx)
            renderer.lights.cluster_settings = settings
            renderer.render(scene, camera)  # warm-up: compile, upload
            renderers[way] = renderer
        samples = {way: [] for way in WAYS}
        for _ in range(rounds):
            for way, renderer in renderers.items():
                samples[way] += time_frames(
                    lambda r=renderer, s=scene, c=camera: r.render(s, c), frames
                )
        stats = renderers["chosen"].lights.stats
        estimate = stats["cluster_estimate"]
        seen = "-" if estimate is None else f"{estimate:.1f} / {stats['clustered_lights']}"
        line = f"{name:<32}" + "".join(f"{statistics.median(samples[w]):>12.1f}" for w in WAYS)
        print(line + f"{seen:>16}" + ("  (lists)" if stats["clustered"] else "  (all)"))
        for renderer in renderers.values():
            renderer.release()
    print("ms per frame (median, render + read-back); estimate = list length per pixel the")
    print("planner expected / clustered lights; lists are used up to 0.7 of them.")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
