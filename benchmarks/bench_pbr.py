"""StandardMaterial against PhongMaterial on the same scene, and environment prefiltering.

    python benchmarks/bench_pbr.py [--quick]

1. The 2 M-triangle scene of bench_render.py (25 icospheres of 81,920 triangles on a floor,
   1280x720) with 1 and 8 point lights: every material PhongMaterial (the scene as
   bench_render.py draws it) against the same meshes with StandardMaterials (metallic and
   roughness varied per sphere), then StandardMaterial with the room environment's
   image-based light. Frames render and read back; blocks of frames alternate between the
   two renderers (median ms/frame). The baseline is luciole's own Phong frame, the fastest
   lit frame luciole draws (it matches the hand-written pass of bench_render.py).
2. Prefiltering one environment cube (room(size)) on the GPU, per source size: the first
   frame of a scene lit by it, minus the same frame with the cube already prefiltered.
"""

from __future__ import annotations

import argparse
import time

import bench_scenes
from bench_render import alternate, spread

import luciole as lc
from luciole.gl.context import create_context


def standard_copy(scene: lc.Scene) -> lc.Scene:
    """The scene with each mesh's Phong material replaced by a StandardMaterial."""
    for k, mesh in enumerate(scene.meshes()):
        colour = mesh.material.diffuse
        mesh.material = lc.StandardMaterial(colour, metallic=(k % 2) * 1.0,
                                            roughness=0.2 + 0.15 * (k % 5))  # fmt: skip
    return scene


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="shorter timing")
    args = parser.parse_args(argv)
    budget, rounds = (0.5, 3) if args.quick else (1.5, 5)
    ctx = create_context()
    width, height = 1280, 720
    print(f"# {ctx.info['GL_RENDERER']}")
    print("| case | Phong ms | Standard ms | ratio | ± | Standard + IBL ms | ratio |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    for lights in (1, 8):
        phong_scene, camera = bench_scenes.high_poly(lights)
        standard_scene, _ = bench_scenes.high_poly(lights)
        standard_copy(standard_scene)
        lit_scene, _ = bench_scenes.high_poly(lights)
        standard_copy(lit_scene).environment = lc.cube_textures.room(64)
        renderers = {
            name: lc.Renderer(width, height, ctx=ctx) for name in ("phong", "standard", "ibl")
        }
        scenes = {"phong": phong_scene, "standard": standard_scene, "ibl": lit_scene}
        medians, samples = alternate(
            {name: (lambda r=r, s=scenes[name], c=camera: r.render(s, c))
             for name, r in renderers.items()},
            budget, rounds,
        )  # fmt: skip
        phong = medians["phong"]
        print(f"| 2 M triangles, {lights} light{'s' * (lights > 1)} | {phong:.0f} | "
              f"{medians['standard']:.0f} | {medians['standard'] / phong:.2f} | "
              f"{spread(samples['standard']) * 100:.0f}% | {medians['ibl']:.0f} | "
              f"{medians['ibl'] / phong:.2f} |")  # fmt: skip
        for renderer in renderers.values():
            renderer.release()

    print()
    print("| environment size | prefiltered size, levels | prefilter ms |")
    print("|---:|---:|---:|")
    from luciole.gl.environment_maps import prefilter_plan

    for size in (16, 32, 64, 128, 256):
        scene = lc.Scene(environment=lc.cube_textures.room(size))
        scene.add(lc.Mesh(lc.geometry.sphere(1.0), lc.StandardMaterial()))
        camera = lc.PerspectiveCamera(position=(0, 0, 4))
        with lc.Renderer(64, 64, ctx=ctx) as renderer:
            renderer.render(scene, camera)  # compiles the programs once
            times = []
            for _ in range(3):
                scene.environment.set_faces(scene.environment.faces)  # a new version
                start = time.perf_counter()
                renderer.render(scene, camera)
                first = time.perf_counter() - start
                start = time.perf_counter()
                renderer.render(scene, camera)
                times.append((first - (time.perf_counter() - start)) * 1000.0)
            edge, levels = prefilter_plan(size)
            print(f"| {size} | {edge}, {levels} | {min(times):.0f} |")
    ctx.release()


if __name__ == "__main__":
    main()
