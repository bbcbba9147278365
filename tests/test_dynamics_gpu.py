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


def shadowed_scene(system):
    scene = lc.Scene(background=(0.1, 0.1, 0.1))
    sun = lc.DirectionalLight(direction=(-0.3, -1, -0.2), cast_shadow=True)
    scene.add(sun, lc.Mesh(lc.geometry.plane(12, 12), lc.PhongMaterial(diffuse=(0.7, 0.7, 0.7))))
    scene.add(system)
    return scene


def test_spheres_cast_and_receive_shadows_as_meshes_do(make_renderer):
    camera = lc.PerspectiveCamera(position=(0, 6, 10), target=(0, 0.5, 0))
    system = build_system()
    renderer = make_renderer(64, 48)
    image = renderer.render(shadowed_scene(system), camera, time=0.5)
    assert system.spheres.count == 3
    meshes = shadowed_scene(lc.Node())
    x = system.positions_at(0.5)
    for position, radius in zip(x, system.radii, strict=True):
        meshes.add(lc.Mesh(system.sphere_geometry, system.material,
                           translation=position + (0.5, 0, 0), scale=radius))  # fmt: skip
    expected = renderer.render(meshes, camera)
    np.testing.assert_array_equal(image, expected)
    system.spheres.cast_shadow = False
    unshadowed = renderer.render(shadowed_scene(system), camera, time=0.5)
    assert (unshadowed.astype(int) - image).sum() > 0  # the floor is lit where shadows were


def test_spheres_in_the_outputs_and_pick(make_renderer):
    camera = lc.PerspectiveCamera(position=(0, 2, 10), target=(0, 1.5, 0))
    scene = lit_scene()
    system = build_system()
    system.object_id = 31
    scene.add(system)
    renderer = make_renderer(64, 48)
    out = renderer.render(scene, camera, time=0.8, outputs=("id", "instance", "position"))
    x = system.positions_at(0.8) + (0.5, 0, 0)
    covered = out["id"] == 31
    assert covered.sum() > 30
    assert set(np.unique(out["instance"][covered]).tolist()) <= {0, 1, 2}
    for i in np.unique(out["instance"][covered]).tolist():
        on = out["position"][out["instance"] == i]
        distance = np.linalg.norm(on - x[i], axis=1)
        np.testing.assert_allclose(distance, system.radii[i], rtol=0.05)  # on its sphere
    row, column = np.argwhere(out["instance"] == 1)[0]
    picked = renderer.pick(column + 0.5, row + 0.5)
    assert picked.node is system and picked.instance == 1 and picked.object_id == 31
