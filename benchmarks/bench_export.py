"""Export throughput against render-only throughput, same scene, same renderer, same run.

    python benchmarks/bench_export.py [--size 640x360] [--frames 60] [--rounds 3] [--samples N]

The scene is the report's exercise 5 (examples/exercise5.toml: practical 6 plus a white point
light sweeping in front of the heads), rendered at the exact frame times ``k / 30`` s.

* render-only: ``draw`` + ``read`` of each frame, the pixels thrown away;
* render-only, PBO: ``draw`` + ``read_async`` through two pixel-pack buffers (frame k is mapped
  after frame k + 1 is drawn), pixels thrown away;
* export to MP4 (H.264, libx264 veryfast, crf 18) and to a PNG sequence (zlib level 1) through
  :func:`luciole.io.export.export_video`, with synchronous and with PBO readback: the writer
  thread encodes frame k while the GL thread renders frame k + 1.

Each round runs render-only first and last and every other mode in between, so machine noise
hits them alike; a mode's ratio is its frames/s over the mean render-only frames/s of the same
round (paired), and the table gives the medians over the rounds (1.00 = exporting costs
nothing beyond rendering). Each export run includes opening and closing its writer (ffmpeg's
start-up and its final flush).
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
from luciole.io.export import export_video
from luciole.io.scene_file import load_scene

ROOT = Path(__file__).resolve().parent.parent
SCENE = ROOT / "examples" / "exercise5.toml"
FPS = 30.0


def exercise5():
    """The LoadedScene of examples/exercise5.toml.

    Until scene files can express keyframe tracks (issue 3, item 4) that file does not exist;
    then the same scene is built from examples/practical6.toml plus the exercise's light,
    keyed in Python exactly as the file will key it.
    """
    if SCENE.exists():
        return load_scene(SCENE)
    loaded = load_scene(ROOT / "examples" / "practical6.toml")
    light = lc.PointLight(diffuse=2.0, specular=2.0, constant=1.0, linear=0.5, quadratic=0.0)
    for t, x in enumerate([5.0, -5.0, 5.0, -5.0]):
        light.add_keyframe(float(t), translation=(x, 0.0, 2.0))
    loaded.scene.add(light)
    return loaded


def render_only(renderer, scene, camera, frames: int, pbo: bool) -> float:
    """Frames/s of drawing and reading back ``frames`` frames (pixels discarded)."""
    start = time.perf_counter()
    pending = None
    for k in range(frames):
        renderer.draw(scene, camera, time=k / FPS)
        if pbo:
            handle = renderer.read_async()
            if pending is not None:
                pending.result()
            pending = handle
        else:
            renderer.read()
    if pending is not None:
        pending.result()
    return frames / (time.perf_counter() - start)


def export(renderer, scene, camera, frames: int, output: str, readback: str) -> float:
    """Frames/s of a full export, writer closed (files written to a temporary folder)."""
    with tempfile.TemporaryDirectory() as folder:
        start = time.perf_counter()
        result = export_video(
            scene, camera, Path(folder) / output, fps=FPS, duration=frames / FPS,
            renderer=renderer, readback=readback,
        )  # fmt: skip
        seconds = time.perf_counter() - start
    assert result.rendered == frames
    return frames / seconds


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", default="640x360", help="frame size WxH (default 640x360)")
    parser.add_argument("--frames", type=int, default=60, help="frames per run (default 60)")
    parser.add_argument("--rounds", type=int, default=3, help="rounds of every mode (default 3)")
    parser.add_argument("--samples", type=int, default=None, help="MSAA (default: the file's)")
    args = parser.parse_args(argv)
    width, height = (int(v) for v in args.size.lower().split("x"))

    loaded = exercise5()
    samples = loaded.samples if args.samples is None else args.samples
    renderer = lc.Renderer(width, height, samples=samples)
    scene, camera = loaded.scene, loaded.camera
    baseline = "render only (draw + read)"
    job = (renderer, scene, camera, args.frames)
    modes = {
        "render only, PBO readback": lambda: render_only(*job, pbo=True),
        "export MP4": lambda: export(*job, "a.mp4", "sync"),
        "export MP4, PBO readback": lambda: export(*job, "a.mp4", "pbo"),
        "export PNG sequence": lambda: export(*job, "frames/", "sync"),
        "export PNG, PBO readback": lambda: export(*job, "frames/", "pbo"),
    }
    render_only(renderer, scene, camera, 3, pbo=False)  # warm-up: compile shaders, upload meshes
    fps: dict[str, list[float]] = {name: [] for name in [baseline, *modes]}
    ratios: dict[str, list[float]] = {name: [] for name in fps}
    began = time.perf_counter()
    for _ in range(args.rounds):
        first = render_only(*job, pbo=False)
        measured = {name: run() for name, run in modes.items()}
        last = render_only(*job, pbo=False)
        reference = (first + last) / 2
        measured[baseline] = reference
        for name, value in measured.items():
            fps[name].append(value)
            ratios[name].append(value / reference)
    total = time.perf_counter() - began

    info = renderer.info()
    renderer.release()
    source = SCENE.name if SCENE.exists() else "practical6.toml + the keyed light"
    print(f"exercise 5 ({source}) at {width}x{height}, MSAA {samples}, {args.frames} frames "
          f"per run at t = k / {FPS:g} s, median of {args.rounds} rounds")  # fmt: skip
    print(
        f"OpenGL: {info['renderer']} | {os.cpu_count()} CPU cores | Python {sys.version.split()[0]}"
    )
    print()
    print(f"| {'mode':<28} | frames/s | ratio to render only |")
    print(f"|{'-' * 30}|---------:|---------------------:|")
    for name in fps:
        print(f"| {name:<28} | {statistics.median(fps[name]):8.1f} "
              f"| {statistics.median(ratios[name]):20.2f} |")  # fmt: skip
    print(f"\n(benchmark wall time {total:.0f} s)")


if __name__ == "__main__":
    main()
