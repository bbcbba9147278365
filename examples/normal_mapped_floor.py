"""A tiled stone floor with a normal map, lit by a lamp sweeping across it.

The floor is one flat plane: the tiles' bevels and the grooves between them come from a
tangent-space normal map computed from a procedural height field
(:func:`luciole.textures.normal_map_from_heights`, no image files), and a specular map makes
the grooves matte while the tile tops stay glossy. A warm point light circles low over the
floor so the relief catches the light from every side over the 4 s loop; a cool directional
fill and a glowing (emissive) lamp bulb complete the scene.

Run ``python examples/normal_mapped_floor.py [output.png] [--time T] [--size W H]``; the
default writes ``out/normal_mapped_floor.png`` at 1280 x 720.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np
from PIL import Image

import luciole as lc

TILES = 8  # tiles across the floor, each a copy of the texture


def tile_heights(size: int = 256, bevel: float = 0.06) -> np.ndarray:
    """One tile's height field: a flat top whose edges slope down into a groove."""
    t = (np.arange(size) + 0.5) / size
    edge = np.minimum(t, 1.0 - t)  # distance to the tile's border, 0 .. 0.5
    across = np.minimum(edge[None, :], edge[:, None])
    rng = np.random.default_rng(7)
    grain = rng.normal(0.0, 1.0, (size // 8, size // 8))
    grain = np.kron(grain, np.ones((8, 8)))  # coarse stone grain, smoothed below
    for axis in (0, 1):
        grain = (np.roll(grain, 3, axis) + grain + np.roll(grain, -3, axis)) / 3.0
    return np.clip(across / bevel, 0.0, 1.0) ** 0.5 * 0.012 + grain * 0.0008


def build_scene() -> tuple[lc.Scene, lc.PerspectiveCamera]:
    """The scene (4 s loop) and its camera."""
    scene = lc.Scene(background=(0.02, 0.02, 0.03), duration=4.0)
    heights = tile_heights()
    normal_map = lc.textures.normal_map_from_heights(heights, filter="mipmap", uv_scale=TILES)
    groove = (heights < 0.011).astype(np.float64)  # the grooves and the bevels' feet
    gloss = np.round((1.0 - 0.85 * groove) * 255).astype(np.uint8)
    specular_map = lc.Texture(
        np.dstack([gloss] * 3), filter="mipmap", uv_scale=TILES, colorspace="linear"
    )  # a gloss mask: data, in either output
    stone = lc.PhongMaterial((0.12, 0.11, 0.1), (0.55, 0.5, 0.45), 0.6, 40.0,
                             normal_map=normal_map, specular_map=specular_map)  # fmt: skip
    scene.add(lc.Mesh(lc.geometry.plane(8.0, 8.0), stone))

    lamp = scene.add(lc.PointLight(diffuse=(2.4, 1.9, 1.3), specular=(1.6, 1.3, 0.9),
                                   linear=0.4, quadratic=0.6))  # fmt: skip
    bulb = lc.PhongMaterial(0.0, 0.0, 0.0, emissive=(1.0, 0.85, 0.6))
    lamp.add(lc.Mesh(lc.geometry.sphere(0.06, 16, 8), bulb))
    for k in range(9):  # a circle 0.35 m above the floor, once in 4 s
        angle = 2 * math.pi * k / 8
        lamp.add_keyframe(0.5 * k, translation=(1.6 * math.cos(angle), 0.35,
                                                1.6 * math.sin(angle)))  # fmt: skip
    scene.add(lc.DirectionalLight(direction=(0.3, -1.0, -0.4), ambient=0.05,
                                  diffuse=(0.03, 0.04, 0.07), specular=0.1))  # fmt: skip
    camera = lc.PerspectiveCamera(fov=45.0, position=(0.0, 2.6, 4.2), target=(0.0, 0.0, 0.3))
    return scene, camera


def main(argv=None) -> Path:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("output", nargs="?", default="out/normal_mapped_floor.png")
    parser.add_argument("--time", type=float, default=0.0, help="animation time in seconds")
    parser.add_argument("--size", type=int, nargs=2, default=(1280, 720), metavar=("W", "H"))
    args = parser.parse_args(argv)
    scene, camera = build_scene()
    with lc.Renderer(*args.size, samples=4, colorspace="srgb") as renderer:
        image = renderer.render(scene, camera, time=args.time)
    output = Path(args.output)
    output.parent.mkdir(parents=True, exist_ok=True)
    Image.fromarray(image).save(output)
    print(f"wrote {output}")
    return output


if __name__ == "__main__":
    main()
