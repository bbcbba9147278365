"""A reflective monkey head under a procedural sky: skybox, environment mapping, glass.

The background is a :class:`luciole.CubeTexture` made by :func:`luciole.cube_textures.sky`
(a gradient sky, a low sun and a checkered ground, no image files), drawn as a skybox. The
chrome-like head mixes its Phong colour with the reflected sky (``reflectivity``, which
swells and relaxes over the 6 s loop); a bronze head beside it takes the scene's
environment with a lower reflectivity and Blinn-Phong highlights; a glass sphere in front is
blended over both (``opacity``). The heads turn on a turntable, so the sky slides over them.

Run ``python examples/skybox_monkey.py [output.png] [--time T] [--size W H]``; the default
writes ``out/skybox_monkey.png`` at 1280 x 720.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from PIL import Image

import luciole as lc


def build_scene() -> tuple[lc.Scene, lc.PerspectiveCamera]:
    """The scene (6 s loop) and its camera."""
    sky = lc.cube_textures.sky(
        512, zenith=(0.08, 0.22, 0.55), horizon=(0.75, 0.72, 0.68), ground=(0.35, 0.3, 0.25),
        sun_direction=(-0.35, 0.12, -0.9), sun_size=1.2, ground_squares=1.5, filter="mipmap",
    )  # fmt: skip
    scene = lc.Scene(background=sky, environment=sky, duration=6.0)

    chrome = lc.PhongMaterial(0.05, (0.25, 0.25, 0.28), 0.9, 80.0, environment=sky,
                              reflectivity=0.85)  # fmt: skip
    chrome.animate("reflectivity", [0.0, 3.0, 6.0], [0.85, 0.45, 0.85], interpolation="smooth")
    turntable = scene.add(lc.Node(name="turntable"))
    turntable.animate("rotation", [0.0, 3.0, 6.0], [lc.math.quat_from_axis_angle((0, 1, 0), a)
                                                    for a in (25.0, -25.0, 25.0)],
                      interpolation="smooth")  # fmt: skip
    turntable.add(lc.Mesh(lc.geometry.monkey(), chrome, translation=(-0.7, 0.0, 0.0)))

    bronze = lc.materials.BRONZE.copy(shading="blinn", reflectivity=0.3)  # scene.environment
    turned = lc.math.quat_from_axis_angle((0, 1, 0), -30.0)
    turntable.add(lc.Mesh(lc.geometry.monkey(), bronze, translation=(1.6, -0.25, -1.2),
                          scale=0.75, rotation=turned))  # fmt: skip

    glass = lc.PhongMaterial(0.0, (0.55, 0.75, 0.9), 1.0, 120.0, environment=sky,
                             reflectivity=0.15, opacity=0.35)  # fmt: skip
    scene.add(lc.Mesh(lc.geometry.sphere(0.45), glass, translation=(0.5, -0.55, 1.2)))

    scene.add(
        lc.DirectionalLight(direction=(0.35, -0.12, 0.9), ambient=0.25, diffuse=0.9, specular=1.0)
    )  # fmt: skip  (from the sun)
    scene.add(lc.DirectionalLight(direction=(-0.3, -0.2, -1.0), diffuse=(0.2, 0.25, 0.35)))

    camera = lc.PerspectiveCamera(fov=45.0, position=(0.0, 0.5, 5.0), target=(0.3, -0.1, 0.0))
    return scene, camera


def main(argv=None) -> Path:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("output", nargs="?", default="out/skybox_monkey.png")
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
