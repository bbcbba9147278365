"""Fireflies (luciole is French for firefly): a swarm of glowing points over a dark meadow.

A :class:`luciole.ParticleEmitter` lets a firefly drift up out of the grass every 0.15 s;
each is an additive, round, screen-size point that fades over its 3 s life, and
:class:`luciole.EmitterLights` gives each one a small ranged point light that fades with
it, so the grass and the stones glow where the swarm passes. The frame at any time is a
function of that time alone (the emitter's closed form), so videos and the farm agree.

Run ``python examples/fireflies.py [output.png] [--time T] [--size W H]``; the default
writes ``out/fireflies.png`` at 1280 x 720.
"""

from __future__ import annotations

import luciole as lc
from luciole.cli.example_main import example_main

GLOW = (0.75, 1.0, 0.3)  # linear RGB: yellow-green


def build_scene():
    scene = lc.Scene(background=(0.01, 0.015, 0.04), duration=12.0)
    meadow = lc.PhongMaterial(ambient=(0.02, 0.03, 0.02), diffuse=(0.25, 0.45, 0.18),
                              specular=0.0, shininess=4.0)  # fmt: skip
    scene.add(lc.Mesh(lc.geometry.plane(14, 10), meadow))
    stone = lc.PhongMaterial(ambient=0.02, diffuse=0.5, specular=0.2, shininess=20.0)
    for x, z, r in ((-2.5, -1.0, 0.6), (1.8, 0.5, 0.45), (0.2, -2.5, 0.8)):
        scene.add(lc.Mesh(lc.geometry.sphere(r, 24, 12), stone, translation=(x, 0.1, z)))
    swarm = lc.ParticleEmitter(
        rate=1 / 0.15, lifetime=3.0, velocity=(0.0, 0.35, 0.0), spread=70.0, speed_spread=0.6,
        gravity=(0.0, -0.05, 0.0), emit_radius=2.2, size=7.0, size_end=3.0, color=GLOW,
        opacity=1.0, opacity_end=0.0, shape="circle", blending="additive", seed=7,
        max_particles=21, translation=(0.0, 1.0, 0.0),
    )  # fmt: skip
    scene.add(swarm)
    scene.add(lc.EmitterLights(swarm, diffuse=(1.1, 1.5, 0.45), specular=0.0, constant=1.0,
                               linear=0.0, quadratic=2.0, range=2.0))  # fmt: skip
    scene.add(lc.DirectionalLight(direction=(-0.3, -1.0, -0.4), diffuse=0.03, specular=0.0))
    camera = lc.PerspectiveCamera(fov=50.0, position=(0.0, 3.0, 7.5), target=(0.0, 0.6, 0.0))
    return scene, camera


def main(argv=None) -> None:
    example_main(build_scene, "fireflies", time=6.0, description=__doc__, argv=argv)


if __name__ == "__main__":
    main()
