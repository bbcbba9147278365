"""What the data outputs cost, against the colour-only frame of the same renderer, same run.

    python benchmarks/bench_outputs.py [--quick] [--colour-only]

Rows, each timed in alternating blocks with the colour-only frame (its baseline) so machine
noise hits them alike; median ms per frame, render and read-back:

1. colour only: ``renderer.render(scene, camera)`` (the baseline of every row).
2. colour + depth, normal, id: one frame and its data outputs.
3. depth, normal, id only: no shading at all.
4. pick of one pixel after a colour frame.

Scenes: the report's practical-6 scene (1280x720, 4 samples, as in the file) and 2 M
triangles with 8 lights (``bench_scenes.high_poly``), the geometry-bound case.

``--colour-only`` prints only the median colour-only frame of practical-6 at 640x360; run it
with ``PYTHONPATH`` pointing at another checkout's ``src`` to compare the colour path of two
versions of luciole (what the data outputs must not slow down).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import luciole as lc  # noqa: E402
from luciole.io.scene_file import load_scene  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
DATA = ("depth", "normal", "id")


def _frames(call, count: int) -> list[float]:
    times = []
    for _ in range(count):
        start = time.perf_counter()
        call()
        times.append((time.perf_counter() - start) * 1000.0)
    return times


def _interleaved(baseline, candidate, blocks: int, per_block: int) -> tuple[float, float, float]:
    """Median ms of ``baseline`` and ``candidate``, in alternating blocks; spread of the
    candidate (half the interquartile range over the median)."""
    base, cand = [], []
    baseline(), candidate()  # warm: programs compiled, buffers uploaded
    for _ in range(blocks):
        base += _frames(baseline, per_block)
        cand += _frames(candidate, per_block)
    q1, _, q3 = statistics.quantiles(cand, n=4)
    median = statistics.median(cand)
    return statistics.median(base), median, (q3 - q1) / 2 / median


def _cases(quick: bool):
    loaded = load_scene(ROOT / "examples" / "practical6.toml")
    yield "practical-6 scene", loaded.scene, loaded.camera, (1280, 720), loaded.samples
    if not quick:
        import bench_scenes

        scene, camera = bench_scenes.high_poly(8)
        yield "2 M triangles, 8 lights", scene, camera, (1280, 720), 0


def _bench_case(name, scene, camera, size, samples, blocks: int, per_block: int) -> None:
    width, height = size
    with lc.Renderer(width, height, samples=samples) as renderer:

        def colour():
            return renderer.render(scene, camera)

        rows = {
            "colour only": colour,
            "colour + depth,normal,id": lambda: renderer.render(
                scene, camera, outputs=("color", *DATA)
            ),
            "depth,normal,id only": lambda: renderer.render(scene, camera, outputs=DATA),
            "pick one pixel": lambda: renderer.pick(width // 2, height // 2),
        }
        for row, call in rows.items():
            base, ms, spread = _interleaved(colour, call, blocks, per_block)
            print(f"{name:<26} {width}x{height} {row:<24} {ms:8.1f} {base:8.1f} "
                  f"{ms / base:6.2f} {spread:5.0%}")  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer frames, practical-6 only")
    parser.add_argument("--colour-only", action="store_true",
                        help="print the colour-only median of practical-6 at 640x360")  # fmt: skip
    args = parser.parse_args()
    blocks, per_block = (3, 3) if args.quick else (5, 5)
    if args.colour_only:
        loaded = load_scene(ROOT / "examples" / "practical6.toml")
        with lc.Renderer(640, 360, samples=loaded.samples) as renderer:
            colour = lambda: renderer.render(loaded.scene, loaded.camera)  # noqa: E731
            colour()
            times = []
            for _ in range(blocks * per_block * 2):
                times += _frames(colour, 1)
            print(f"{lc.__file__}: colour only {statistics.median(times):.1f} ms")
        return
    print(f"{'case':<26} {'size':>9} {'row':<24} {'ms':>8} {'colour':>8} {'ratio':>6} {'±':>5}")
    for case in _cases(args.quick):
        _bench_case(*case, blocks, per_block)
    print("ratio = row / colour-only median ms in the same blocks; ± = half the interquartile")
    print("range of the row's frame times over its median. The machine is shared: noisy.")


if __name__ == "__main__":
    main()
