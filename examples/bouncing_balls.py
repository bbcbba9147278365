"""Bouncing balls in a box: plane collisions, ball-to-ball impulses, restitution.

Forty balls of three sizes start at random places and speeds (seeded) in a 4 x 4 m box
with a floor and four walls (:class:`luciole.dynamics.PlaneCollision`, restitution 0.85)
and bounce off each other (:class:`luciole.dynamics.ParticleCollision`: mass-weighted
separation and an impulse, restitution 0.9), under gravity, at 1/240 s steps. The frame at
any time is simulated from 0 and cached (the bake), so frames can be asked in any order.

Run ``python examples/bouncing_balls.py [output.png] [--time T] [--size W H]``; the default
writes ``out/bouncing_balls.png`` at 1280 x 720.
"""

from __future__ import annotations

import numpy as np

import luciole as lc
from luciole import dynamics
from luciole.cli.example_main import example_main

HALF = 2.0  # the box is [-2, 2] x [0, ...] x [-2, 2]


def build_scene():
    scene = lc.Scene(background=(0.12, 0.13, 0.16), duration=6.0)
    scene.add(lc.DirectionalLight(direction=(-0.5, -1.0, -0.3), diffuse=0.8))
    scene.add(lc.PointLight(position=(0, 4, 3), diffuse=0.4, quadratic=0.02))
    floor = lc.PhongMaterial(ambient=0.2, diffuse=(0.55, 0.5, 0.45), specular=0.1)
    scene.add(lc.Mesh(lc.geometry.plane(2 * HALF, 2 * HALF), floor))
    wall = lc.PhongMaterial(ambient=0.2, diffuse=(0.35, 0.4, 0.5), specular=0.0)
    for x, z, angle in ((0, -HALF, 0), (-HALF, 0, 90), (HALF, 0, -90)):
        back = lc.Mesh(lc.geometry.plane(2 * HALF, 1.0), wall, translation=(x, 0.5, z))
        back.rotation = lc.math.quaternion.quat_multiply(
            lc.math.quaternion.quat_from_axis_angle((0, 1, 0), angle),
            lc.math.quaternion.quat_from_axis_angle((1, 0, 0), 90))  # fmt: skip
        scene.add(back)
    rng = np.random.default_rng(5)
    count = 40
    radii = rng.choice([0.12, 0.18, 0.25], count)
    positions = np.c_[rng.uniform(-1.6, 1.6, count), rng.uniform(0.5, 3.0, count),
                      rng.uniform(-1.6, 1.6, count)]  # fmt: skip
    velocities = rng.normal(0.0, 1.5, (count, 3))
    system = dynamics.DynamicSystem(dt=1 / 240, material=lc.materials.preset("gold"),
                                    sphere_segments=20)  # fmt: skip
    system.add_particles(positions, velocities, masses=radii**3 * 100, radii=radii)
    system.add_force(dynamics.Gravity((0, -9.81, 0)))
    for point, normal in (((0, 0, 0), (0, 1, 0)), ((-HALF, 0, 0), (1, 0, 0)),
                          ((HALF, 0, 0), (-1, 0, 0)), ((0, 0, -HALF), (0, 0, 1)),
                          ((0, 0, HALF), (0, 0, -1))):  # fmt: skip
        system.add_collision(dynamics.PlaneCollision(point, normal, restitution=0.85))
    system.add_collision(dynamics.ParticleCollision(restitution=0.9))
    scene.add(system)
    camera = lc.PerspectiveCamera(fov=45, position=(0, 3.2, 7.5), target=(0, 0.8, 0))
    return scene, camera


def main(argv=None) -> None:
    example_main(build_scene, "bouncing_balls", time=1.5, description=__doc__, argv=argv)


if __name__ == "__main__":
    main()
