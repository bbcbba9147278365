"""luciole, pygfx and pyrender on one scene, same run: ms per frame, and a PNG from each.

    python benchmarks/peer_check.py [--lights 1|8|64] [--size 1280x720] [--png out/peers]

The scene: 25 spheres of 81,920 triangles (trimesh icospheres, subdivision 6) in a 5 x 5
grid over a floor, 2.05 M triangles, lit by 1 directional light, or 8 (1 directional, 4
point, 3 spot) or 64 (1 directional, 48 point, 15 spot). Blocks of frames alternate
between the renderers (each peer in its own process); the median is printed. Peers that
cannot run print why instead.
"""

from __future__ import annotations

import argparse
import statistics
import sys
from pathlib import Path

import numpy as np
import trimesh
from peer_scene import describe_frame
from peers import PeerUnavailableError, available_peers, open_peer, time_frames
from PIL import Image

import luciole as lc


def spheres_scene(light_count: int = 1, subdivisions: int = 6) -> tuple[lc.Scene, lc.Camera]:
    """25 icospheres sharing one geometry, 5 x 5 on a floor, and ``light_count`` lights."""
    sphere = trimesh.creation.icosphere(subdivisions=subdivisions, radius=0.8)
    geometry = lc.geometry.Geometry(sphere.vertices, sphere.vertex_normals, indices=sphere.faces)
    scene = lc.Scene(background=0.8)
    presets = [lc.materials.GOLD, lc.materials.JADE, lc.materials.RUBY, lc.materials.SILVER]
    for i in range(25):
        x, z = (i % 5 - 2) * 2.0, (i // 5 - 2) * 2.0
        scene.add(lc.Mesh(geometry, presets[i % 4], translation=(x, 0.0, z)))
    scene.add(lc.Mesh(lc.geometry.box(14, 0.2, 14), lc.materials.PEARL, translation=(0, -0.9, 0)))
    scene.add(lc.DirectionalLight(direction=(-0.3, -1, -0.5), diffuse=0.8, specular=0.5))
    rng = np.random.default_rng(8)
    points, spots = {1: (0, 0), 8: (4, 3), 64: (48, 15)}[light_count]
    for _ in range(points):
        colour = rng.uniform(0.2, 1.0, 3) * 2.0 / points
        position = (*rng.uniform(-6, 6, 1), rng.uniform(0.5, 3), *rng.uniform(-6, 6, 1))
        scene.add(lc.PointLight(position=position, diffuse=colour, specular=colour, linear=0.3))
    for _ in range(spots):
        x, z = rng.uniform(-5, 5, 2)
        scene.add(
            lc.SpotLight(
                position=(x, 5, z), direction=(0, -1, 0), diffuse=1.5 / spots,
                specular=1.5 / spots, inner_angle=15.0, outer_angle=25.0,
            )
        )  # fmt: skip
    camera = lc.PerspectiveCamera(fov=45.0, position=(0, 7, 11), target=(0, -0.5, 0))
    return scene, camera


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--lights", type=int, choices=(1, 8, 64), default=1)
    parser.add_argument("--size", default="1280x720", help="WIDTHxHEIGHT")
    parser.add_argument("--frames", type=int, default=5, help="frames per block")
    parser.add_argument("--rounds", type=int, default=3, help="blocks per renderer")
    parser.add_argument("--png", type=Path, help="folder for one image per renderer")
    parser.add_argument("--in-process", action="store_true", help="peers in this process")
    args = parser.parse_args(argv)
    width, height = (int(v) for v in args.size.lower().split("x"))
    scene, camera = spheres_scene(args.lights)
    described = describe_frame(scene, camera, width, height)
    print(f"# {described.triangle_count:,} triangles, {len(described.lights)} lights, "
          f"{width}x{height}")  # fmt: skip

    renderer = lc.Renderer(width, height)
    print(f"# luciole: {renderer.info()['renderer']}")
    runners = {"luciole": lambda n: time_frames(lambda: renderer.render(scene, camera), n)}
    images = {"luciole": renderer.render(scene, camera)}
    handles = []
    for name, peer in available_peers().items():
        if isinstance(peer, str):
            print(f"# {name}: not run: {peer}")
            continue
        try:
            handle = open_peer(name, described, isolate=not args.in_process)
        except PeerUnavailableError as reason:
            print(f"# {name}: not run: {reason}")
            continue
        print(f"# {name}: {', '.join(f'{v}' for v in handle.info.values())}")
        handles.append(handle)
        runners[name] = handle.time_frames
        images[name] = handle.render()
    times = {name: [] for name in runners}
    for _ in range(args.rounds):
        for name, run in runners.items():
            times[name] += run(args.frames)
    for name, samples in times.items():
        print(f"{name:<10}{statistics.median(samples):>10.1f} ms/frame  (median of "
              f"{len(samples)}, min {min(samples):.1f})")  # fmt: skip
        sys.stdout.flush()
    if args.png:
        args.png.mkdir(parents=True, exist_ok=True)
        for name, image in images.items():
            Image.fromarray(image).save(args.png / f"{name}-{args.lights}-lights.png")
    for handle in handles:
        handle.release()
    renderer.release()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
