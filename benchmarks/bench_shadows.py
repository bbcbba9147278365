"""The cost of shadows per light, against the same frame without shadows, in the same run.

    python benchmarks/bench_shadows.py [--quick] [--only WORD] [--size WxH]

For two scenes at 1280x720 (the high-poly scene: 25 spheres of 81,920 triangles on a 30 m
floor; the report's practical-6 scene) and each light kind, one shadow-casting light
(2048 maps, PCF), median ms per frame (render + read-back), the camera orbiting a little
every frame:

* ``no shadow``: the same scene and light with ``cast_shadow = False`` (the baseline);
* ``first frame``: every map redrawn (as on the first frame; programs already compiled);
* ``cached``: scene static, camera moving: only directional cascades whose fit moved are
  redrawn;
* ``all moving``: the light and the casters move every frame, every map is redrawn;
* ``casters move``: the light still, three casters moving: a map is redrawn from the kept
  depth of its still casters plus the moving ones (``gl/passes/shadow_layers.py``);
* ``depth pass``: drawing the scene once more depth-only, 1280x720 from the camera, the
  cost the issue compares a dynamic spot shadow with.

Ratios: ``cached / no shadow`` (target <= 1.15) and ``(all moving - no shadow) / depth pass``
for spot lights (target <= 1). The renderers take turns in blocks of frames (bench_render's
``alternate``), so machine noise hits them alike; ``±`` is the spread of the cached frame.

A second table, issue 20's whole frames (``shadow_scenes.py``): exercise 5 as ``make demo``
renders it, practical-6 with a still camera (every light casting, 4x MSAA), 2 M triangles
under a moving point light, 16 shadow-casting point lights; each against the same frames with
``cast_shadow`` off (targets: <= 1.5x for exercise 5, <= 1.25x for the still frames).
``--only`` selects its rows too.

Other renderers' shadows are rows of their own, through ``PEER_ROWS``: functions
``(scene_name, light_kind, scene, camera, light, width, height, budget_s, rounds)``
returning ``(label, {column: ms})`` or a one-line reason why they cannot run (pygfx's,
``peer_shadows.pygfx_shadow_row``, when the ``bench`` extra and a Vulkan driver are there).
``--no-peers`` leaves them out.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import bench_scenes
import moderngl
import numpy as np
import shadow_scenes
from bench_render import alternate, spread

import luciole as lc
from luciole.gl.context import create_context
from luciole.io.scene_file import load_scene
from luciole.render.shadow_fitting import ShadowView

ROOT = Path(__file__).resolve().parent.parent
KINDS = ("spot", "point", "directional")
PEER_ROWS: list = []  # functions adding other renderers' shadowed frames (see the docstring)
try:
    from peer_shadows import pygfx_shadow_row

    PEER_ROWS.append(pygfx_shadow_row)
except ImportError:  # pragma: no cover - the peers' modules are in this folder
    pass


def high_poly(kind: str):
    scene, camera = bench_scenes.high_poly(0)
    light = {
        "spot": lambda: lc.SpotLight(position=(2, 9, 5), direction=(-0.2, -1, -0.5),
                                     inner_angle=30, outer_angle=40),
        "point": lambda: lc.PointLight(position=(1, 4, 1)),
        "directional": lambda: lc.DirectionalLight(direction=(-0.4, -1, -0.3)),
    }[kind]()  # fmt: skip
    light.ambient = 0.1
    scene.add(light)
    return scene, camera, light


def practical6(kind: str):
    """The report's scene with only one of its lights casting (the example casts from all)."""
    loaded = load_scene(ROOT / "examples" / "practical6.toml")
    for light in loaded.scene.lights():
        light.cast_shadow = False
    name = {"spot": "spot", "point": "red", "directional": "sun"}[kind]
    return loaded.scene, loaded.camera, loaded.scene.find(name)


SCENES = {"high-poly, 2 M triangles": high_poly, "practical-6 scene": practical6}


class Orbit:
    """Moves the camera a little around its target every frame (a slow orbit)."""

    def __init__(self, camera, step_degrees: float = 0.4):
        self.camera = camera
        self.start = np.array(camera.position, float)
        self.target = np.array(camera.target if hasattr(camera, "target") else (0, 0, 0))
        self.step, self.frame = math.radians(step_degrees), 0

    def advance(self) -> None:
        self.frame += 1
        angle = self.step * math.sin(self.frame * 0.05) * 20
        offset = self.start - self.target
        c, s = math.cos(angle), math.sin(angle)
        self.camera.position = self.target + (c * offset[0] + s * offset[2], offset[1],
                                              -s * offset[0] + c * offset[2])  # fmt: skip


class DepthPass:
    """The scene drawn once more depth-only from the camera, at the frame's size, with the
    shadow pass's own depth program and caster grouping."""

    def __init__(self, renderer: lc.Renderer, width: int, height: int):
        self.renderer = renderer
        ctx = renderer.ctx
        self.texture = ctx.depth_texture((width, height))
        self.framebuffer = ctx.framebuffer(depth_attachment=self.texture)
        self.size = (width, height)

    def render(self, scene, camera) -> None:
        renderer = self.renderer
        with renderer._current():
            frame = renderer.frame_state(scene, camera)
            meshes = frame.scene_meshes or _scene_meshes(frame)
            view = ShadowView(frame.view_projection, 1.0, 1.0, False, np.zeros(3))
            self.framebuffer.use()
            renderer.ctx.viewport = (0, 0, *self.size)
            self.framebuffer.clear(depth=1.0)
            casters = np.arange(len(meshes.meshes))
            renderer.shadows.draw_depth(view, casters, meshes, False, ("bench",))
            renderer.ctx.finish()

    def release(self) -> None:
        self.framebuffer.release()
        self.texture.release()


def _scene_meshes(frame):
    from luciole.render.shadow_planning import SceneMeshes
    from luciole.render.visibility import world_spheres

    items = frame.draw_items
    models = np.stack([item.model for item in items])
    spheres = [item.mesh.geometry.bounding_sphere for item in items]
    centres, radii = world_spheres(models, np.array([c for c, _ in spheres]),
                                   np.array([r for _, r in spheres]))  # fmt: skip
    return SceneMeshes([item.mesh for item in items], models, centres, radii)


def measure(ctx, scene, camera, light, width, height, budget_s, rounds) -> dict:
    orbit = Orbit(camera)
    plain = lc.Renderer(width, height, ctx=ctx)
    shadowed = lc.Renderer(width, height, ctx=ctx)
    first = lc.Renderer(width, height, ctx=ctx)
    moving = lc.Renderer(width, height, ctx=ctx)
    casters = lc.Renderer(width, height, ctx=ctx)
    depth = DepthPass(plain, width, height)
    movers = [m for m in scene.meshes() if m.geometry.triangle_count < 1e6][-3:]
    light_home = np.array(light.translation, float)
    clock = {"t": 0}

    def frame(renderer, cast, animate=False, invalidate=False, light_moves=True):
        def run():
            orbit.advance()
            light.cast_shadow = cast
            if animate:
                clock["t"] += 1
                wobble = 0.05 * math.sin(clock["t"] * 0.3)
                if light_moves:
                    light.translation = light_home + (wobble, 0.0, wobble)
                for mesh in movers:
                    mesh.geometry_translation = (0.0, wobble, 0.0)
            if invalidate:
                renderer.shadows.invalidate()
            renderer.render(scene, camera)
            if animate:
                light.translation = light_home
                for mesh in movers:
                    mesh.geometry_translation = (0.0, 0.0, 0.0)

        return run

    timers = {
        "no shadow": frame(plain, False),
        "first frame": frame(first, True, invalidate=True),
        "cached": frame(shadowed, True),
        "all moving": frame(moving, True, animate=True),
        "casters move": frame(casters, True, animate=True, light_moves=False),
        "depth pass": lambda: (orbit.advance(), depth.render(scene, camera)),
    }
    medians, samples = alternate(timers, budget_s, rounds)
    light.cast_shadow = True
    shadowed.render(scene, camera)
    stats = dict(shadowed.stats)
    light.cast_shadow = False
    depth.release()
    for renderer in (plain, shadowed, first, moving, casters):
        renderer.release()
    return {"medians": medians, "spread": spread(samples["cached"]), "stats": stats}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer frames (a smoke run)")
    parser.add_argument("--only", help="only rows whose scene or light kind contains this")
    parser.add_argument("--size", default="1280x720")
    parser.add_argument("--no-peers", action="store_true", help="luciole's rows only")
    args = parser.parse_args(argv)
    width, height = (int(v) for v in args.size.lower().split("x"))
    budget_s, rounds = (0.3, 2) if args.quick else (0.8, 5)
    ctx = create_context()
    info = lc.Renderer(8, 8, ctx=ctx).info()
    print(f"# {info['renderer']} | OpenGL {info['version']} | backend {info['backend']}")
    columns = ("no shadow", "first frame", "cached", "all moving", "casters move", "depth pass")
    header = f"{'scene':<26}{'light':<12}" + "".join(f"{c:>13}" for c in columns)
    print(header + f"{'cached/off':>11}{'±':>5}{'dyn/depth':>10}{'maps':>6}{'MiB':>6}")
    for scene_name, build in SCENES.items():
        for kind in KINDS:
            if args.only and args.only not in scene_name and args.only not in kind:
                continue
            scene, camera, light = build(kind)
            result = measure(ctx, scene, camera, light, width, height, budget_s, rounds)
            m = result["medians"]
            dynamic = (m["all moving"] - m["no shadow"]) / m["depth pass"]
            stats = result["stats"]
            line = f"{scene_name:<26}{kind:<12}" + "".join(f"{m[c]:>13.1f}" for c in columns)
            line += f"{m['cached'] / m['no shadow']:>11.2f}{result['spread']:>5.0%}"
            line += f"{dynamic:>10.2f}{stats['shadow_maps']:>6}"
            line += f"{stats['shadow_memory_bytes'] / 2**20:>6.0f}"
            print(line)
            for peer_row in [] if args.no_peers else PEER_ROWS:
                row = peer_row(scene_name, kind, scene, camera, light, width, height,
                               budget_s, rounds)  # fmt: skip
                if isinstance(row, str):
                    print(f"#   {scene_name}, {kind}: {row}")
                    continue
                label, times = row
                cells = "".join(
                    f"{times[c]:>13.1f}" if c in times else f"{'-':>13}" for c in columns
                )
                ratio = times["cached"] / times["no shadow"] if "no shadow" in times else 0
                print(f"{'':<26}{label:<12}{cells}{ratio:>11.2f}")
            sys.stdout.flush()
    print("ms per frame, medians (render + read-back); the camera orbits in every column.")
    print("cached/off: the cached frame over the unshadowed one (target <= 1.15).")
    print("dyn/depth: what a fully moving shadow adds, over one depth-only pass (target <= 1).")
    whole_frames(ctx, args.only, budget_s, rounds)
    return 0


def whole_frames(ctx, only, budget_s, rounds) -> None:
    """Issue 20's rows: whole frames with their casting lights on and off (1280x720)."""
    width, height = 1280, 720
    print()
    columns = f"{'target':>7}{'±':>5}{'depth':>7}{'dyn/depth':>10}{'maps':>6}{'redrawn':>8}"
    print(f"{'frame':<30}{'MSAA':>5}{'no shadow':>11}{'shadowed':>10}{'ratio':>7}{columns}")
    for name, build in shadow_scenes.CASES.items():
        if only and only not in name:
            continue
        # Two copies of the scene, one with its lights' cast_shadow off: toggling the flag
        # on one scene every frame would change its structure every frame (CHANGES), which
        # no still scene does, and end every cache keyed on it (the shadow mask's).
        case, case_off = build(), build()
        for light in case_off.casting:
            light.cast_shadow = False
        plain = lc.Renderer(width, height, samples=case.samples, ctx=ctx)
        shadowed = lc.Renderer(width, height, samples=case.samples, ctx=ctx)
        depth = DepthPass(plain, width, height)

        def frame(renderer, case):
            def run():
                renderer.render(case.scene, case.camera, time=case.advance())

            return run

        timers = {"no shadow": frame(plain, case_off), "shadowed": frame(shadowed, case),
                  "depth pass": lambda c=case, d=depth: d.render(c.scene, c.camera)}  # fmt: skip
        medians, samples = alternate(timers, budget_s, rounds)
        stats = dict(shadowed.stats)
        off, on, depth_ms = medians["no shadow"], medians["shadowed"], medians["depth pass"]
        target = shadow_scenes.TARGETS[name]
        print(f"{name:<30}{case.samples:>5}{off:>11.1f}{on:>10.1f}{on / off:>7.2f}"
              f"{f'{target:.2f}' if target else '-':>7}{spread(samples['shadowed']):>5.0%}"
              f"{depth_ms:>7.1f}{(on - off) / depth_ms:>10.2f}{stats['shadow_maps']:>6}"
              f"{stats['shadow_redraws']:>8}")  # fmt: skip
        sys.stdout.flush()
        depth.release()
        plain.release()
        shadowed.release()
    print("ratio: shadowed / no shadow, the same frames (render + read-back), medians.")
    print("depth: one depth-only pass of the scene at 1280x720; dyn/depth = (shadowed - no "
          "shadow) / depth;")  # fmt: skip
    print("maps and redrawn: the shadowed renderer's last frame (renderer.stats).")


if __name__ == "__main__":
    moderngl  # noqa: B018 - imported for the depth pass's objects
    sys.exit(main())
