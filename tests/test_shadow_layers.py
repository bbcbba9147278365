"""A still light whose casters partly move: its maps are the kept depth of the still casters
plus the moving ones, and the image is a full redraw's, bit for bit."""

from __future__ import annotations

import numpy as np

import luciole as lc
from luciole.render.shadow_caching import STILL_FRAMES, CasterMotion, animated


def _scene():
    scene = lc.Scene(background=0.1)
    scene.add(lc.Mesh(lc.geometry.plane(6, 6), lc.materials.PEARL))
    scene.add(lc.Mesh(lc.geometry.box(0.6, 0.6, 0.6), lc.materials.GOLD,
                      translation=(-1.0, 0.3, 0.4)))  # fmt: skip
    mover = scene.add(lc.Mesh(lc.geometry.sphere(0.35), lc.materials.RUBY,
                              translation=(0.8, 0.5, 0.0)))  # fmt: skip
    scene.add(
        lc.SpotLight(
            position=(0.5, 4.0, 1.5),
            direction=(-0.1, -1, -0.3),
            outer_angle=45,
            cast_shadow=True,
            shadow=lc.Shadow(map_size=256),
        )
    )
    scene.add(lc.PointLight(position=(-1.5, 2.5, -1.0), linear=0.2, cast_shadow=True,
                            shadow=lc.Shadow(map_size=256)))  # fmt: skip
    scene.add(lc.DirectionalLight(direction=(-0.3, -1, -0.4), diffuse=0.4, cast_shadow=True,
                                  shadow=lc.Shadow(map_size=256)))  # fmt: skip
    return scene, mover


def _camera():
    return lc.PerspectiveCamera(fov=55.0, position=(0.0, 4.0, 5.0), target=(0.0, 0.0, 0.0))


def _atlas(renderer) -> bytes:
    return renderer.shadows._texture.read()


def test_a_moving_caster_under_still_lights_redraws_from_the_static_layer(make_renderer):
    scene, mover = _scene()
    camera = _camera()
    renderer = make_renderer(96, 72)
    renderer.render(scene, camera)
    assert renderer.stats["shadow_layered_redraws"] == 0  # nothing moved yet
    for step in range(1, 4):
        mover.translation = (0.8 - 0.2 * step, 0.5, 0.1 * step)
        image = renderer.render(scene, camera)
        stats = renderer.stats
        # The floor shadows nothing and is in no map (caster_shapes.py): a view holding the
        # sphere alone is drawn whole, every other redrawn view is layered over the box.
        assert 0 < stats["shadow_layered_redraws"] <= stats["shadow_redraws"]
        assert stats["shadow_moving_casters"] == 1 and stats["shadow_static_casters"] == 1
        # The static layers are drawn once, when the sphere starts moving.
        assert stats["shadow_static_redraws"] == (stats["shadow_layered_redraws"] if step == 1
                                                  else 0)  # fmt: skip
        fresh = make_renderer(96, 72)
        np.testing.assert_array_equal(image, fresh.render(scene, camera))
        assert _atlas(renderer) == _atlas(fresh)  # the maps themselves, texel for texel


def test_a_moving_light_redraws_everything(make_renderer):
    scene, mover = _scene()
    spot = next(light for light in scene.lights() if isinstance(light, lc.SpotLight))
    renderer = make_renderer(96, 72)
    renderer.render(scene, _camera())
    mover.translation = (0.5, 0.5, 0.2)
    renderer.render(scene, _camera())
    mover.translation = (0.4, 0.5, 0.3)
    spot.translation = (0.6, 4.0, 1.5)
    image = renderer.render(scene, _camera())
    stats = renderer.stats
    assert stats["shadow_redraws"] > stats["shadow_layered_redraws"]  # the spot: all of it
    np.testing.assert_array_equal(image, make_renderer(96, 72).render(scene, _camera()))


def test_an_animated_caster_is_moving_from_its_first_frame(make_renderer):
    scene, mover = _scene()
    mover.animate("translation", times=[0.0, 1.0], values=[(0.8, 0.5, 0.0), (0.0, 0.5, 0.8)])
    assert animated(mover) and not animated(scene)
    renderer = make_renderer(96, 72)
    renderer.render(scene, _camera(), time=0.0)
    image = renderer.render(scene, _camera(), time=0.5)
    assert renderer.stats["shadow_moving_casters"] == 1
    assert renderer.stats["shadow_layered_redraws"] > 0
    fresh = make_renderer(96, 72)
    np.testing.assert_array_equal(image, fresh.render(scene, _camera(), time=0.5))


def test_a_caster_that_stops_is_static_again():
    scene, mover = _scene()
    from luciole.render.shadow_planning import SceneMeshes

    meshes = list(scene.meshes())
    index = meshes.index(mover)

    def table():
        models = np.stack([np.asarray(m.world_matrix) for m in meshes])
        return SceneMeshes(meshes, models, np.zeros((len(meshes), 3)), np.ones(len(meshes)))

    motion = CasterMotion()
    everyone = np.arange(len(meshes))
    motion.begin_frame()
    assert not motion.moving(everyone, table()).any()  # first seen: static
    mover.translation = (0.0, 0.5, 0.0)
    motion.begin_frame()
    assert motion.moving(everyone, table()).tolist() == [k == index for k in everyone]
    for _ in range(STILL_FRAMES - 1):
        motion.begin_frame()
        assert motion.moving(everyone, table())[index]
    motion.begin_frame()
    assert not motion.moving(everyone, table()).any()


def test_when_every_caster_moves_the_view_is_drawn_whole(make_renderer):
    scene, mover = _scene()
    renderer = make_renderer(96, 72)
    renderer.render(scene, _camera())
    for _ in range(2):
        for mesh in scene.meshes():
            mesh.translation = np.asarray(mesh.translation) + (0.05, 0.0, 0.0)
        image = renderer.render(scene, _camera())
        assert renderer.stats["shadow_redraws"] > 0
        assert renderer.stats["shadow_layered_redraws"] == 0  # no still caster: no copy
    np.testing.assert_array_equal(image, make_renderer(96, 72).render(scene, _camera()))
