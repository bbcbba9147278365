"""What sizing shadow maps from the screen and skipping unseen maps save, in one run.

    python benchmarks/bench_shadow_planning.py [--quick] [--only WORD]

Issue 20's whole frames (``shadow_scenes.py``, 1280x720) drawn by renderers that differ only
in ``renderer.shadows`` settings, taking turns in blocks of frames (bench_render's
``alternate``), so the ratios are of the same run:

* ``no shadow``: the casting lights with ``cast_shadow = False``;
* ``map_size``: every map drawn at its ``map_size`` (``texels_per_pixel = None``,
  ``skip_unseen = False``: the plan before the screen-sized maps; casters still culled by
  box);
* ``skip``: at ``map_size``, but views no visible pixel reads left undrawn;
* ``screen``: the default (sizes from the screen at 6 texels a pixel, unseen views skipped);
* ``1 tpp``: sizes from the screen at 1 texel a pixel;
* ``map_size/4``: the default, every casting light's ``map_size`` divided by 4 for its
  frames (16 times fewer texels: what much smaller maps alone would save).

Prints median ms per frame (render + read-back) and each over ``no shadow``, with the maps'
sizes and skipped views of the default renderer's last frame.
"""

from __future__ import annotations

import argparse
import os
import sys

import shadow_scenes
from bench_render import alternate, spread

import luciole as lc
from luciole.gl.context import create_context

VARIANTS = {
    "no shadow": None,
    "map_size": (None, False),
    "skip": (None, True),
    "screen": ("default", True),
    "1 tpp": (1.0, True),
    "map_size/4": ("default", True),
}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer frames (a smoke run)")
    parser.add_argument("--only", help="only rows whose name contains this")
    args = parser.parse_args(argv)
    budget_s, rounds = (0.3, 2) if args.quick else (0.8, 4)
    ctx = create_context()
    info = lc.Renderer(8, 8, ctx=ctx).info()
    print(f"# {info['renderer']} | load average {os.getloadavg()[0]:.1f} at the start")
    names = list(VARIANTS)
    print(f"{'frame':<30}" + "".join(f"{n:>11}" for n in names)
          + "".join(f"{n + '/off':>15}" for n in names[1:]) + f"{'±':>5}")  # fmt: skip
    for name, build in shadow_scenes.CASES.items():
        if args.only and args.only not in name:
            continue
        case = build()
        renderers = {}
        for variant, setting in VARIANTS.items():
            renderer = lc.Renderer(1280, 720, samples=case.samples, ctx=ctx)
            if setting is not None:
                tpp, skip = setting
                if tpp != "default":
                    renderer.shadows.texels_per_pixel = tpp
                renderer.shadows.skip_unseen = skip
            renderers[variant] = renderer

        def frame(renderer, cast, shrink=1, case=case):
            def run():
                time = case.advance()
                sizes = [light.shadow.map_size for light in case.casting]
                for light in case.casting:
                    light.cast_shadow = cast
                    light.shadow.map_size = max(64, light.shadow.map_size // shrink)
                renderer.render(case.scene, case.camera, time=time)
                for light, size in zip(case.casting, sizes, strict=True):
                    light.shadow.map_size = size

            return run

        timers = {v: frame(r, VARIANTS[v] is not None, 4 if v == "map_size/4" else 1)
                  for v, r in renderers.items()}  # fmt: skip
        medians, samples = alternate(timers, budget_s, rounds)
        off = medians["no shadow"]
        line = f"{name:<30}" + "".join(f"{medians[n]:>11.0f}" for n in names)
        line += "".join(f"{medians[n] / off:>15.2f}" for n in names[1:])
        print(line + f"{spread(samples['screen']):>5.0%}")
        for variant in ("map_size", "screen", "1 tpp", "map_size/4"):
            stats = renderers[variant].stats
            sizes = stats.get("shadow_map_sizes", ())
            counts = {s: sizes.count(s) for s in sorted(set(sizes), reverse=True)}
            print(f"    {variant:<9} sizes " + ", ".join(f"{s}x{n}" for s, n in counts.items())
                  + f"; skipped views {stats.get('shadow_skipped_views', 0)}, lights "
                  f"{stats.get('shadow_skipped_lights', 0)}; empty "
                  f"{stats.get('shadow_empty_views', 0)}")  # fmt: skip
        sys.stdout.flush()
        for renderer in renderers.values():
            renderer.release()
    print(f"# load average {os.getloadavg()[0]:.1f} at the end")
    print("ms per frame, medians; x/off: over the unshadowed frame of the same run.")
    return 0


if __name__ == "__main__":
    sys.exit(main())
