"""luciole's unshadowed frame against a hand-written Blinn-Phong pass, alternating processes.

    python benchmarks/bench_unshadowed.py [--quick] [--only WORD] [--in-process]

Issue 20's measurement, written apart from ``bench_render.py`` (whose baseline instances
shared geometry and whose scenes share one material object per colour):

* ``25 PLY spheres, N lights``: 25 icospheres of 81,920 triangles read from a PLY file
  through ``lc.geometry.load``, one ``PhongMaterial`` object per sphere in 5 colours
  (Blinn-Phong), a 40 x 40 floor, 1 directional light alone, or 8 (1 directional, 4 point,
  3 spot) or 64 lights with attenuation 1 / 0.35 / 0.44 (``bench_scenes.ply_spheres``);
* ``16 tilted tori, 16 lights``: tori of 131,072 triangles (``bench_scenes.tilted_tori``).

1280x720, no MSAA, the image read back every frame, a still camera. The baseline is
``baseline_blinn.BlinnPass``: per-object draws, the lights in one uniform block with their
counts compiled in, back faces of closed meshes culled, front to back. Each renderer runs in
a process of its own (its own context; this script with ``--worker``), the processes take
turns in blocks of frames (``bench_render.alternate``); ``--in-process`` runs both on one
context instead. Median ms per frame; ratio = luciole / hand-written (target <= 1.05);
diff = the largest 8-bit channel difference between the two images. ``--cpu`` times each
frame by its process's CPU time (every thread: llvmpipe rasterizes in the calling process)
instead of the wall clock, which a loaded machine disturbs far less.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

import bench_scenes
import numpy as np
from baseline_blinn import BlinnPass
from bench_render import alternate, spread

import luciole as lc
from luciole.gl.context import create_context
from luciole.render.frame_state import build_frame_state

HERE = Path(__file__).resolve().parent
WIDTH, HEIGHT = 1280, 720
SCENES = {
    "25 PLY spheres, 1 light": lambda: bench_scenes.ply_spheres(1),
    "25 PLY spheres, 8 lights": lambda: bench_scenes.ply_spheres(8),
    "25 PLY spheres, 64 lights": lambda: bench_scenes.ply_spheres(64),
    "16 tilted tori, 16 lights": lambda: bench_scenes.tilted_tori(16),
}


def make_renderer(name: str, scene_name: str, ctx=None):
    """``render()`` (returns the image) of ``"luciole"`` or ``"hand-written"`` on a scene."""
    scene, camera = SCENES[scene_name]()
    ctx = ctx or create_context()
    if name == "luciole":
        renderer = lc.Renderer(WIDTH, HEIGHT, ctx=ctx)
        return lambda: renderer.render(scene, camera)
    frame = build_frame_state(scene, camera, WIDTH / HEIGHT, frustum_culling=False)
    baseline = BlinnPass(ctx, WIDTH, HEIGHT, frame.light_objects, background=0.8)
    baseline.set_meshes([(i.mesh.geometry, i.model, i.mesh.material) for i in frame.draw_items])
    view_projection, eye = frame.view_projection, frame.camera_position
    return lambda: baseline.render(view_projection, eye)


class Worker:
    """One renderer in a process of its own: ``time_frames(n)`` and ``image()``."""

    def __init__(self, name: str, scene_name: str, cpu: bool = False):
        command = [sys.executable, __file__, "--worker", name, scene_name]
        command += ["--cpu"] if cpu else []
        self.process = subprocess.Popen(command, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                        text=True)  # fmt: skip
        self._ask("ping")

    def _ask(self, request: str):
        self.process.stdin.write(request + "\n")
        self.process.stdin.flush()
        line = self.process.stdout.readline()
        if not line:
            raise RuntimeError(f"worker {self.process.args[3:]} ended")
        return json.loads(line)

    def time_frames(self, frames: int) -> list[float]:
        return self._ask(str(frames))

    def image(self) -> np.ndarray:
        return np.load(self._ask("image"))

    def release(self) -> None:
        self.process.stdin.close()
        self.process.wait(timeout=60)


def cpu_frames(render, frames: int) -> list[float]:
    """CPU milliseconds of this process (all its threads) for each of ``frames`` frames."""
    times = []
    for _ in range(frames):
        start = time.process_time()
        render()
        times.append((time.process_time() - start) * 1000.0)
    return times


def serve(name: str, scene_name: str, cpu: bool = False) -> None:
    from peers import time_frames

    timer = cpu_frames if cpu else time_frames
    render = make_renderer(name, scene_name)
    for request in sys.stdin:
        request = request.strip()
        if request == "ping":
            answer = "ok"
        elif request == "image":
            path = Path(f"{HERE.parent}/build/bench_unshadowed_{name}.npy")
            path.parent.mkdir(exist_ok=True)
            np.save(path, render())
            answer = str(path)
        else:
            answer = timer(render, int(request))
        print(json.dumps(answer), flush=True)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer frames (a smoke run)")
    parser.add_argument("--only", help="only the rows whose name contains this")
    parser.add_argument("--in-process", action="store_true", help="one process, one context")
    parser.add_argument("--cpu", action="store_true", help="process CPU time, not wall time")
    parser.add_argument("--worker", nargs=2, help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.worker:
        serve(*args.worker, cpu=args.cpu)
        return 0
    if args.cpu and args.in_process:
        parser.error("--cpu times each renderer's own process: not with --in-process")
    budget_s, rounds = (0.4, 3) if args.quick else (1.0, 7)
    ctx = create_context() if args.in_process else None
    info = lc.Renderer(8, 8, ctx=ctx or create_context()).info()
    print(f"# {info['renderer']} | OpenGL {info['version']} | "
          f"{'one process' if ctx else 'a process per renderer'} | "
          f"{'CPU' if args.cpu else 'wall'} time")  # fmt: skip
    print(f"{'case':<30}{'size':>10}{'luciole':>10}{'hand':>10}{'ratio':>7}{'±':>6}{'diff':>6}")
    for scene_name in SCENES:
        if args.only and args.only not in scene_name:
            continue
        if ctx is None:
            renderers = {name: Worker(name, scene_name, args.cpu)
                         for name in ("luciole", "hand-written")}  # fmt: skip
        else:
            renderers = {name: make_renderer(name, scene_name, ctx)
                         for name in ("luciole", "hand-written")}  # fmt: skip
        medians, samples = alternate(renderers, budget_s, rounds)
        if ctx is None:
            images = [renderers[name].image() for name in ("luciole", "hand-written")]
            for worker in renderers.values():
                worker.release()
        else:
            images = [renderers[name]() for name in ("luciole", "hand-written")]
        diff = int(np.abs(images[0].astype(int) - images[1]).max())
        ours, theirs = medians["luciole"], medians["hand-written"]
        print(f"{scene_name:<30}{f'{WIDTH}x{HEIGHT}':>10}{ours:>10.1f}{theirs:>10.1f}"
              f"{ours / theirs:>7.2f}{spread(samples['luciole']):>6.0%}{diff:>6d}")  # fmt: skip
        sys.stdout.flush()
    print("ms per frame, medians (render + read-back); ratio = luciole / hand-written "
          "(target <= 1.05).")  # fmt: skip
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
