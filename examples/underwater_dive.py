"""A camera that dives under the sea and comes back up: the underwater look switching itself.

Above the water a lighthouse stands on a rock and a crate floats, under a light haze
(``UnderwaterFog(above=Fog(...))``). The sea surface is a plane at ``level = 0``. Below it:
sand, rocks, kelp stalks, a sunken monkey-head statue and a few fish. The camera
(:class:`luciole.PerspectiveCamera` keyed with ``add_keyframe``) goes down through the
surface at about 2 s, swims toward the statue and rises out again at about 6.5 s. The renderer
checks the camera's height every frame: under the surface the colours are absorbed per
channel with distance (Beer-Lambert, red first) and fade into the scattering colour. Nothing
is switched by hand.

Run ``python examples/underwater_dive.py [output.png] [--size W H] [--video dive.mp4]``; the
default writes ``out/underwater_dive.png``, a strip of frames at 0.5, 2.5, 4 and 7.5 s, each
1280 x 720 (``--time T`` writes one frame instead; ``--video`` exports the 8 s loop).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from PIL import Image

import luciole as lc

STRIP_TIMES = (0.5, 2.5, 4.0, 7.5)


def _matte(colour, ambient=0.5, **kwargs) -> lc.PhongMaterial:
    colour = np.asarray(colour, dtype=float)
    return lc.PhongMaterial(ambient=colour * ambient, diffuse=colour, **kwargs)


def build_scene() -> tuple[lc.Scene, lc.PerspectiveCamera]:
    """The scene (8 s loop) and its animated camera (also ``scene.camera``)."""
    scene = lc.Scene(background=(0.62, 0.78, 0.95), duration=8.0)
    haze = lc.Fog("linear", color=(0.62, 0.78, 0.95), near=15.0, far=70.0)
    scene.fog = lc.UnderwaterFog(level=0.0, absorption=(0.18, 0.04, 0.025),
                                 scatter_color=(0.05, 0.33, 0.43), density=0.045,
                                 above=haze)  # fmt: skip

    # The sea surface: its top seen from the air, and a bright underside just below it (the
    # sky seen through the water) that the top hides from above.
    sea = lc.PhongMaterial(ambient=(0.02, 0.16, 0.3), diffuse=(0.05, 0.35, 0.55),
                           specular=(0.9, 0.9, 0.9), shininess=400.0)  # fmt: skip
    scene.add(lc.Mesh(lc.geometry.plane(200.0, 200.0), sea, name="sea"))
    underside = lc.PhongMaterial(ambient=(1.6, 2.4, 2.6), diffuse=0.0, specular=0.0)
    scene.add(lc.Mesh(lc.geometry.plane(200.0, 200.0), underside, translation=(0, -0.02, 0),
                      rotation=lc.math.quat_from_axis_angle((1, 0, 0), 180.0)))  # fmt: skip

    # Above the water: a rock with a lighthouse, and a floating crate.
    rock = _matte((0.45, 0.42, 0.4))
    scene.add(lc.Mesh(lc.geometry.sphere(3.0), rock, translation=(-7.0, -2.5, -14.0),
                      scale=(1.3, 1.3, 1.0)))  # fmt: skip
    scene.add(lc.Mesh(lc.geometry.cylinder(0.7, 5.0), _matte((0.95, 0.95, 0.92)),
                      translation=(-7.0, 3.7, -14.0)))  # fmt: skip
    scene.add(lc.Mesh(lc.geometry.cone(1.0, 1.4), _matte((0.85, 0.15, 0.1)),
                      translation=(-7.0, 6.9, -14.0)))  # fmt: skip
    crate = scene.add(lc.Mesh(lc.geometry.box(1.2, 1.2, 1.2), _matte((0.6, 0.42, 0.22)),
                              translation=(2.5, 0.1, -4.0)))  # fmt: skip
    bobbing = [(2.5, 0.1, -4.0), (2.5, -0.1, -4.0), (2.5, 0.1, -4.0)]
    crate.animate("translation", [0.0, 4.0, 8.0], bobbing, interpolation="smooth")

    # Under the water.
    scene.add(lc.Mesh(lc.geometry.plane(200.0, 200.0), _matte((0.85, 0.75, 0.5)),
                      translation=(0.0, -6.0, 0.0)))  # fmt: skip
    rng = np.random.default_rng(7)
    for _ in range(14):
        x, z = rng.uniform(-14, 14), rng.uniform(-26, 2)
        size = rng.uniform(0.5, 1.6)
        grey = rng.uniform(0.35, 0.6)
        scene.add(lc.Mesh(lc.geometry.sphere(size, 20, 10), _matte((grey, grey * 0.95, grey * 0.9)),
                          translation=(x, -6.0 + 0.3 * size, z),
                          scale=(1.0, 0.6, 1.2)))  # fmt: skip
    kelp = _matte((0.25, 0.6, 0.2))
    for _ in range(18):
        x, z = rng.uniform(-12, 12), rng.uniform(-24, 0)
        height = rng.uniform(2.0, 4.5)
        scene.add(lc.Mesh(lc.geometry.cylinder(0.12, height, 10), kelp,
                          translation=(x, -6.0 + height / 2, z)))  # fmt: skip
    statue = lc.PhongMaterial(ambient=(0.2, 0.15, 0.05), diffuse=(0.8, 0.6, 0.25),
                              specular=(0.9, 0.8, 0.5), shininess=40.0)  # fmt: skip
    scene.add(lc.Mesh(lc.geometry.monkey(), statue, translation=(0.0, -4.6, -9.0), scale=1.4,
                      rotation=lc.math.quat_from_axis_angle((1, 0, 0), -15.0)))  # fmt: skip
    for i in range(7):  # a small school swimming across and back
        fish = lc.Mesh(lc.geometry.sphere(0.16, 16, 8), _matte((1.0, 0.6 - 0.05 * i, 0.15)),
                       scale=(2.0, 0.9, 0.5))  # fmt: skip
        x, y, z = rng.uniform(-1.0, 1.0), rng.uniform(-3.8, -2.2), rng.uniform(-8.0, -5.0)
        fish.animate("translation", [0.0, 4.0, 8.0],
                     [(x - 5.0, y, z), (x + 5.0, y + 0.4, z - 1.0), (x - 5.0, y, z)])  # fmt: skip
        scene.add(fish)

    scene.add(lc.DirectionalLight(direction=(0.3, -1.0, -0.4), ambient=0.35, diffuse=0.9,
                                  specular=0.8))  # fmt: skip
    # Low sun ahead of the camera: only its glint on the sea.
    scene.add(lc.DirectionalLight(direction=(0.12, -0.16, 1.0), diffuse=0.0, specular=0.9))

    camera = lc.PerspectiveCamera(fov=55.0, position=(0.0, 3.0, 10.0), far=150.0)
    path = [  # time, camera position, point looked at
        (0.0, (0.0, 3.0, 10.0), (-2.0, 0.5, -8.0)),
        (2.0, (0.0, 0.4, 6.0), (0.0, -1.5, -6.0)),
        (3.0, (0.0, -2.0, 3.0), (0.0, -4.0, -8.0)),
        (5.0, (1.5, -3.0, -2.5), (0.0, -4.6, -9.0)),
        (6.5, (0.5, -0.3, 3.0), (0.0, 0.0, -10.0)),
        (8.0, (0.0, 3.0, 10.0), (-2.0, 0.5, -8.0)),
    ]
    for time, position, target in path:
        rotation = lc.math.look_at_rotation(position, target)
        camera.add_keyframe(time, translation=position, rotation=rotation)
    scene.camera = camera  # evaluate_scene animates the scene's camera
    return scene, camera


def main(argv=None) -> Path:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("output", nargs="?", default="out/underwater_dive.png")
    parser.add_argument("--size", type=int, nargs=2, default=(1280, 720), metavar=("W", "H"))
    parser.add_argument("--time", type=float, default=None, help="one frame at this time")
    parser.add_argument("--video", default=None, help="also export the loop (mp4, gif, dir/)")
    args = parser.parse_args(argv)
    scene, camera = build_scene()
    times = STRIP_TIMES if args.time is None else (args.time,)
    with lc.Renderer(*args.size, samples=4) as renderer:
        frames = [renderer.render(scene, camera, time=t) for t in times]
        if args.video:
            from luciole.io.export import export_video

            export_video(scene, camera, args.video, fps=24.0, renderer=renderer)
            print(f"wrote {args.video}")
    output = Path(args.output)
    output.parent.mkdir(parents=True, exist_ok=True)
    Image.fromarray(np.hstack(frames) if len(frames) > 1 else frames[0]).save(output)
    print(f"wrote {output}")
    return output


if __name__ == "__main__":
    main()
