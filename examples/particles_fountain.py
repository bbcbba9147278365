"""A fountain of additive sparks: a ParticleEmitter's closed form over a dark basin.

Sparks leave the nozzle at 400 a second within 12 degrees of straight up, fall under gravity
and cool from white-yellow to a dim red over their 1.6 s life, drawn as round screen-size
points added to the image (``blending="additive"``: they brighten what is behind them and
write no depth). The nozzle turns slowly (a rotation track), and each spark keeps the
direction the nozzle had when it was born.

Run ``python examples/particles_fountain.py [output.png] [--time T] [--size W H]``; the
default writes ``out/particles_fountain.png`` at 1280 x 720.
"""

from __future__ import annotations

import luciole as lc
from luciole.cli.example_main import example_main
from luciole.math.quaternion import quat_from_axis_angle


def build_scene():
    scene = lc.Scene(background=(0.02, 0.02, 0.05), duration=6.0)
    basin = lc.PhongMaterial(ambient=0.05, diffuse=(0.3, 0.3, 0.35), specular=0.3, shininess=30)
    scene.add(lc.Mesh(lc.geometry.plane(12, 12), basin))
    scene.add(lc.Mesh(lc.geometry.cylinder(0.25, 0.6, 24), basin, translation=(0, 0.3, 0)))
    nozzle = lc.Node(translation=(0, 0.6, 0))
    tilt = [quat_from_axis_angle((0, 0, 1), a) for a in (-10, 10, -10)]
    nozzle.animate("rotation", [0.0, 3.0, 6.0], tilt)
    sparks = lc.ParticleEmitter(
        rate=400, lifetime=1.6, velocity=(0, 6.5, 0), spread=12, speed_spread=0.15,
        gravity=(0, -9.81, 0), size=4.0, size_end=2.0, color=(1.0, 0.85, 0.45),
        color_end=(0.5, 0.05, 0.0), opacity=0.9, opacity_end=0.2, shape="circle",
        blending="additive", seed=1,
    )  # fmt: skip
    nozzle.add(sparks)
    scene.add(nozzle)
    scene.add(lc.PointLight(position=(0, 2.5, 0), diffuse=(0.9, 0.5, 0.2), specular=0.2,
                            constant=1.0, quadratic=0.2))  # fmt: skip
    camera = lc.PerspectiveCamera(fov=50, position=(0, 2.6, 8), target=(0, 2.0, 0))
    return scene, camera


def main(argv=None) -> None:
    example_main(build_scene, "particles_fountain", time=2.0, description=__doc__, argv=argv)


if __name__ == "__main__":
    main()
