"""The framework's spring net: a cloth of particles and springs hanging from two corners.

A 12 x 12 grid of 0.05 kg particles joined by structural and shear springs
(:class:`luciole.dynamics.Spring`, damped), under gravity and a little air damping, solved by
the framework's semi-implicit Euler step at 1/240 s. The two top corners are fixed; the net
falls, swings and settles. The springs are drawn as :class:`luciole.dynamics.SpringLines`
that follow the particles, the particles as small spheres.

Run ``python examples/spring_net.py [output.png] [--time T] [--size W H]``; the default
writes ``out/spring_net.png`` at 1280 x 720.
"""

from __future__ import annotations

import numpy as np

import luciole as lc
from luciole import dynamics
from luciole.cli.example_main import example_main

N = 12
SPACING = 0.25


def build_scene():
    scene = lc.Scene(background=(0.85, 0.87, 0.9), duration=6.0)
    scene.add(lc.DirectionalLight(direction=(-0.4, -1.0, -0.6), diffuse=0.9))
    scene.add(lc.Mesh(lc.geometry.plane(12, 12), lc.PhongMaterial(ambient=0.35, diffuse=0.6,
                                                                 specular=0.0)))  # fmt: skip
    system = dynamics.DynamicSystem(dt=1 / 240, material=lc.materials.preset("ruby"),
                                    sphere_segments=10, translation=(0, 3.4, 0))  # fmt: skip
    u, v = np.meshgrid(np.arange(N), np.arange(N))
    positions = np.stack([(u.ravel() - (N - 1) / 2) * SPACING, np.zeros(N * N),
                          v.ravel() * SPACING - 1.0], axis=1)  # fmt: skip
    fixed = np.zeros(N * N, bool)
    fixed[[0, N - 1]] = True  # the first row's two corners
    system.add_particles(positions, masses=0.05, radii=0.04, fixed=fixed)
    index = np.arange(N * N).reshape(N, N)
    pairs = [(index[:, :-1], index[:, 1:]), (index[:-1, :], index[1:, :]),
             (index[:-1, :-1], index[1:, 1:]), (index[:-1, 1:], index[1:, :-1])]  # fmt: skip
    for i, j in pairs:
        system.add_force(dynamics.Spring(i.ravel(), j.ravel(), stiffness=60.0, damping=0.05))
    system.add_force(dynamics.Gravity((0, -9.81, 0)))
    system.add_force(dynamics.Damping(0.01))
    system.add(dynamics.SpringLines(system, colors=(0.15, 0.15, 0.2), width=1.5))
    scene.add(system)
    camera = lc.PerspectiveCamera(fov=45, position=(2.5, 2.6, 6.5), target=(0, 2.2, 0))
    return scene, camera


def main(argv=None) -> None:
    example_main(build_scene, "spring_net", time=2.0, description=__doc__, argv=argv)


if __name__ == "__main__":
    main()
