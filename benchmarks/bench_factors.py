"""Where the time of a heavy frame goes: each optimization of the frame loop turned off in
turn, and the render-target choices, on the 2 M-triangle scene, in one run.

    python benchmarks/bench_factors.py [--lights N] [--quick]

Rows are median ms per frame (render + read-back) at 1280x720, all alternating in blocks:

* luciole as shipped, then with ``sort_objects=False`` (scene order: the floor first),
  with every material ``side="both"`` (no back-face culling), and with both off (roughly
  what luciole did before frame preparation existed);
* the hand-written baseline drawing into its own renderbuffers, into luciole's target
  (colour and depth *textures*), and reading back RGBA instead of RGB.
"""

from __future__ import annotations

import argparse

import bench_scenes
import numpy as np
from baseline_phong import BaselineRenderer
from bench_render import alternate, spread

import luciole as lc
from luciole.gl.context import create_context
from luciole.render.frame_state import build_frame_state


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--lights", type=int, default=1)
    parser.add_argument("--quick", action="store_true")
    args = parser.parse_args(argv)
    width, height = 1280, 720
    ctx = create_context()
    scene, camera = bench_scenes.high_poly(args.lights)
    two_sided, _ = bench_scenes.high_poly(args.lights)
    for node in two_sided.traverse():
        if isinstance(node, lc.Mesh):
            node.material = node.material.copy(side="both")

    def luciole(scene, **options):
        renderer = lc.Renderer(width, height, ctx=ctx)
        for name, value in options.items():
            setattr(renderer, name, value)
        return lambda: renderer.render(scene, camera)

    every = build_frame_state(scene, camera, width / height, frustum_culling=False)
    baseline = BaselineRenderer(ctx, width, height)
    baseline.set_meshes([(i.mesh.geometry, i.model, i.mesh.material) for i in every.draw_items])
    baseline.set_lights(every.light_objects)
    vp, eye = every.view_projection, every.camera_position
    own_fbo = baseline.fbo
    target = lc.Renderer(width, height, ctx=ctx).target

    def baseline_into(fbo, components=3):
        def render():
            baseline.fbo = fbo
            baseline.render(vp, eye)
            if components == 4:
                np.frombuffer(fbo.read(components=4), np.uint8)
            baseline.fbo = own_fbo

        return render

    rows = {
        "luciole": luciole(scene),
        "luciole, sort_objects=False": luciole(scene, sort_objects=False),
        'luciole, side="both"': luciole(two_sided),
        "luciole, both of them": luciole(two_sided, sort_objects=False),
        "baseline (renderbuffers)": lambda: baseline.render(vp, eye),
        "baseline into luciole's textures": baseline_into(target.resolved),
    }
    budget, rounds = (0.2, 2) if args.quick else (0.5, 5)
    medians, samples = alternate(rows, budget, rounds)
    print(f"# 2 M triangles, {args.lights} light(s), {width}x{height}")
    print(f"{'variant':<36}{'ms':>9}{'±':>6}{'vs luciole':>12}")
    for name, ms in medians.items():
        print(f"{name:<36}{ms:>9.1f}{spread(samples[name]):>6.0%}{ms / medians['luciole']:>12.2f}")
    rgb = alternate({"rgb": lambda: target.read_rgb(),
                     "rgba": lambda: target.final.read(components=4)}, 0.1, 3)[0]  # fmt: skip
    print(f"read-back alone: RGB (alignment 1) {rgb['rgb']:.2f} ms, RGBA {rgb['rgba']:.2f} ms")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
