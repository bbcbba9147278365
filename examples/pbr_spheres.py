"""Metallic-roughness spheres in a studio: StandardMaterial, image-based light, tone mapping.

Two rows of :class:`luciole.StandardMaterial` spheres, gold-coloured metals on top and a red
dielectric below, roughness from 0.05 (left) to 1 (right), lit by
:func:`luciole.cube_textures.room` (a neutral studio generated in code, as
``scene.environment``) and one warm key light. The camera's exposure breathes over the 4 s
loop (one stop down and back). Its images use Khronos PBR Neutral tone mapping and sRGB
output, as glTF viewers do (module-level ``tone_mapping`` and ``colorspace``: ``luciole
render`` and the docs' gallery read them; the tests render it linear and clamped).

Run ``python examples/pbr_spheres.py [output.png] [--time T] [--size W H]``; the default
writes ``out/pbr_spheres.png`` at 1280 x 720.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from PIL import Image

import luciole as lc

ROUGHNESS = (0.05, 0.25, 0.45, 0.65, 0.85, 1.0)
#: what ``luciole render examples/pbr_spheres.py`` and the docs' gallery use
colorspace = "srgb"
tone_mapping = "neutral"
size = (1280, 720)


def build_scene() -> tuple[lc.Scene, lc.PerspectiveCamera]:
    """The scene (4 s loop) and its camera."""
    room = lc.cube_textures.room(64)
    scene = lc.Scene(background=(0.05, 0.05, 0.06), environment=room, duration=4.0)
    scene.environment_intensity = 0.8
    sphere = lc.geometry.sphere(0.42, 64, 32)
    for column, roughness in enumerate(ROUGHNESS):
        x = (column - (len(ROUGHNESS) - 1) / 2) * 1.0
        gold = lc.StandardMaterial((1.0, 0.78, 0.34), metallic=1.0, roughness=roughness)
        plastic = lc.StandardMaterial((0.7, 0.06, 0.05), metallic=0.0, roughness=roughness)
        scene.add(lc.Mesh(sphere, gold, translation=(x, 0.5, 0.0)))
        scene.add(lc.Mesh(sphere, plastic, translation=(x, -0.5, 0.0)))
    scene.add(lc.DirectionalLight(direction=(-0.4, -0.6, -1.0), diffuse=(1.6, 1.45, 1.3)))
    camera = lc.PerspectiveCamera(fov=32.0, position=(0.0, 0.0, 6.5), target=(0, 0, 0))
    camera.animate("exposure", [0.0, 2.0, 4.0], [0.0, -1.0, 0.0], interpolation="smooth")
    return scene, camera


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("output", nargs="?", default="out/pbr_spheres.png")
    parser.add_argument("--time", type=float, default=0.0)
    parser.add_argument("--size", type=int, nargs=2, default=(1280, 720), metavar=("W", "H"))
    args = parser.parse_args(argv)
    scene, camera = build_scene()
    with lc.Renderer(*args.size, samples=4, colorspace=colorspace, tone_mapping=tone_mapping) as r:
        image = r.render(scene, camera, time=args.time)
    Path(args.output).parent.mkdir(parents=True, exist_ok=True)
    Image.fromarray(image).save(args.output)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
