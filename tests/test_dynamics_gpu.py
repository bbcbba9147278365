"""DynamicSystem drawn: its spheres are the meshes a scene would hold at positions_at(t)."""

import numpy as np

import luciole as lc
from luciole.dynamics import DynamicSystem, Gravity, PlaneCollision


def build_system():
    material = lc.PhongMaterial(diffuse=(0.8, 0.3, 0.2))
    system = DynamicSystem(dt=0.01, material=material, translation=(0.5, 0, 0))
    system.add_particles([(-2, 2, 0), (0, 3, 0), (2, 1.5, 0)], [(1, 0, 0), (0, 0, 0), (-1, 2, 0)],
                         radii=[0.3, 0.5, 0.4])  # fmt: skip
    system.add_force(Gravity())
    system.add_collision(PlaneCollision((0, 0, 0), (0, 1, 0), restitution=0.7))
    return system


def lit_scene():
    scene = lc.Scene(background=(0.1, 0.1, 0.1))
    scene.add(lc.PointLight(position=(3, 6, 8)))
    return scene


def test_spheres_are_drawn_where_the_solver_puts_them(make_renderer):
    camera = lc.PerspectiveCamera(position=(0, 2, 10), target=(0, 1.5, 0))
    scene = lit_scene()
    system = build_system()
    scene.add(system)
    renderer = make_renderer(64, 48)
    image = renderer.render(scene, camera, time=0.8)
    assert system.time == 0.8

    meshes = lit_scene()
    x = system.positions_at(0.8)
    for position, radius in zip(x, system.radii, strict=True):
        meshes.add(lc.Mesh(system.sphere_geometry, system.material,
                           translation=position + (0.5, 0, 0), scale=radius))  # fmt: skip
    expected = renderer.render(meshes, camera)
    np.testing.assert_array_equal(image, expected)
    early = renderer.render(scene, camera, time=0.0)
    assert (early != image).any()
