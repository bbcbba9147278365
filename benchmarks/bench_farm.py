"""The render farm against the serial export, same scene, same run; and the farm's own cost.

    python benchmarks/bench_farm.py [--size 320x180] [--frames 48] [--rounds 3] [--trivial 2000]

1. **Throughput**: the exercise-5 animation (examples/exercise5.toml, MSAA 4 from the file)
   exported to a PNG sequence (what ``luciole video -o DIR/`` writes), serially
   (:func:`luciole.io.export.export_video`, the baseline) and on a LocalCluster of 1 and 2
   worker processes (:func:`luciole.farm.export_video` with the cluster already started:
   the cluster's start-up, and each worker's first scene load and shader compilation, are
   timed apart, in the "cold" row). Each round runs serial, 1 worker, 2 workers, serial;
   ratios are over the mean of the round's two serial runs (paired); the table gives
   medians over the rounds, and the spread.
2. **Scheduling overhead per frame**: a trivial scene (one small quad, 8 x 8 pixels, a frame
   costs well under a millisecond) rendered by ``render_batch`` serially and on 2 workers
   with one frame per task and with the chunks the farm chooses; the overhead per frame is
   the farm's wall time per frame minus the serial time per frame divided by the workers.
   Also the scheduler's own round trip: no-op tasks, all submitted at once
   (:func:`luciole.farm.schedule.measure_overhead`).

On a 2-core machine shared with other jobs llvmpipe already uses both cores for one frame,
so more workers cannot be much faster here: these numbers measure the farm's costs, not its
speed-up on N GPU machines (docs/farm.md models that from them). They are noisy: repeat.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

import luciole as lc
from luciole.farm import FarmStats, export_video
from luciole.farm.cluster import farm_client
from luciole.farm.engine import Work, rendered
from luciole.farm.jobs import FrameItem, RenderSettings
from luciole.farm.scenes import object_source, pickled
from luciole.farm.schedule import measure_overhead
from luciole.io.export import export_video as export_serially
from luciole.io.scene_file import load_scene

ROOT = Path(__file__).resolve().parent.parent
SCENE = ROOT / "examples" / "exercise5.toml"
FPS = 30.0


def serial_export(size, frames: int) -> float:
    """Frames/s of the serial PNG-sequence export (renderer created and released inside)."""
    loaded = load_scene(SCENE)
    with tempfile.TemporaryDirectory() as folder:
        began = time.perf_counter()
        export_serially(loaded.scene, loaded.camera, f"{folder}/", fps=FPS,
                        duration=frames / FPS, width=size[0], height=size[1],
                        samples=loaded.samples)  # fmt: skip
        return frames / (time.perf_counter() - began)


def farm_export(client, size, frames: int, stats: FarmStats | None = None) -> float:
    """Frames/s of the same export on ``client``'s workers."""
    with tempfile.TemporaryDirectory() as folder:
        began = time.perf_counter()
        export_video(SCENE, f"{folder}/", client=client, fps=FPS, duration=frames / FPS,
                     width=size[0], height=size[1], stats=stats)  # fmt: skip
        return frames / (time.perf_counter() - began)


def trivial_scene():
    scene = lc.Scene(background=0.1)
    scene.add(lc.Mesh(lc.geometry.plane(1.0, 1.0), lc.materials.PEARL))
    scene.add(lc.DirectionalLight(direction=(0, -1, -1)))
    return scene, lc.PerspectiveCamera(position=(0, 2, 2))


def trivial_frames(client, count: int, chunk: int | None, stats: FarmStats) -> tuple:
    """Seconds per frame of ``count`` trivial 8 x 8 frames (serial when ``client`` is None),
    and the share of the wall time the workers spent rendering."""
    scene, camera = trivial_scene()
    source, data = (object_source(scene), scene) if client is None else pickled(scene, camera)
    settings = RenderSettings(8, 8, 0, "linear")
    works = (Work(source, settings, FrameItem(k, f"frame {k}", k / FPS, camera if client is None
                                              else None), data) for k in range(count))  # fmt: skip
    began = time.perf_counter()
    for _ in rendered(client, works, in_order=False, total=count, stats=stats, chunk=chunk):
        pass
    wall = time.perf_counter() - began
    return wall / count, stats.busy_seconds / (wall * max(1, stats.workers))


def spread(values) -> str:
    return f"{min(values):.2f}-{max(values):.2f}" if len(values) > 1 else "-"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--size", default="320x180")
    parser.add_argument("--frames", type=int, default=48)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--trivial", type=int, default=2000, help="frames of the trivial scene")
    args = parser.parse_args(argv)
    size = tuple(int(v) for v in args.size.split("x"))
    with lc.Renderer(8, 8) as probe:
        renderer = probe.info()["renderer"]
    print(f"luciole farm benchmark: {args.frames} frames of exercise 5 at {args.size} "
          f"(MSAA 4), {args.rounds} rounds; {os.cpu_count()} CPUs; "
          f"{renderer}")  # fmt: skip

    rows: dict[str, list[float]] = {"serial": [], "--workers 1": [], "--workers 2": []}
    ratios: dict[str, list[float]] = {"--workers 1": [], "--workers 2": []}
    cold: dict[str, tuple[float, float]] = {}
    chunks: dict[str, int] = {}
    with farm_client(workers=1) as one, farm_client(workers=2) as two:
        clients = {"--workers 1": one, "--workers 2": two}
        for name, client in clients.items():  # first scene load and shaders, apart
            began = time.perf_counter()
            farm_export(client, size, 2)
            cold[name] = (time.perf_counter() - began, 0.0)
        for _ in range(args.rounds):
            first = serial_export(size, args.frames)
            measured = {}
            for name, client in clients.items():
                stats = FarmStats()
                measured[name] = farm_export(client, size, args.frames, stats)
                chunks[name] = stats.chunk
            last = serial_export(size, args.frames)
            base = (first + last) / 2
            rows["serial"] += [first, last]
            for name, fps in measured.items():
                rows[name].append(fps)
                ratios[name].append(fps / base)

        print("\n| run | frames/s (median) | vs serial (median, spread) | frames per task |")
        print("|---|---|---|---|")
        print(f"| serial export (baseline) | {statistics.median(rows['serial']):.1f} | 1.00 | - |")
        for name in ratios:
            print(f"| {name} | {statistics.median(rows[name]):.1f} | "
                  f"{statistics.median(ratios[name]):.2f} ({spread(ratios[name])}) | "
                  f"{chunks[name]} |")  # fmt: skip
        for name, (seconds, _) in cold.items():
            print(f"| {name}, first 2 frames (scene load, shaders) | {2 / seconds:.1f} | - | - |")

        serial = statistics.median(trivial_frames(None, args.trivial, None, FarmStats())[0]
                                   for _ in range(args.rounds))  # fmt: skip
        runs: dict[str, list[tuple]] = {"1 frame per task": [], "chunks the farm chose": []}
        chosen = []
        for _ in range(args.rounds):
            runs["1 frame per task"].append(trivial_frames(two, args.trivial, 1, FarmStats()))
            stats = FarmStats()
            runs["chunks the farm chose"].append(trivial_frames(two, args.trivial, None, stats))
            chosen.append(f"{stats.frames / stats.tasks:.0f} mean, {stats.chunk} largest")
        round_trip = statistics.median(measure_overhead(two) for _ in range(args.rounds))
        ideal = serial / 2  # two workers, no overhead
        print(f"\n| trivial scene, 8 x 8, {args.trivial} frames, 2 workers | ms per frame | "
              "overhead per frame (ms) | workers busy |")  # fmt: skip
        print("|---|---|---|---|")
        print(f"| serial render_batch (baseline) | {serial * 1e3:.3f} | - | - |")
        for name, values in runs.items():
            per_frame = statistics.median(v[0] for v in values)
            busy = statistics.median(v[1] for v in values)
            label = name if name != "chunks the farm chose" else f"{name} ({chosen[-1]})"
            print(f"| farm, {label} | {per_frame * 1e3:.3f} | {(per_frame - ideal) * 1e3:.3f} | "
                  f"{busy:.0%} |")  # fmt: skip
        print(f"| no-op task round trip (per task) | {round_trip * 1e3:.3f} | - | - |")
    print("\nNoisy (a shared 2-core machine): repeat before drawing conclusions.")
    return 0


if __name__ == "__main__":
    sys.exit(main())
