"""Shadow work that changes nothing is skipped: a cube face with no caster is cleared once."""

from __future__ import annotations

import numpy as np

import luciole as lc


def _scene():
    scene = lc.Scene(background=0.1)
    scene.add(lc.Mesh(lc.geometry.plane(2.4, 2.4), lc.materials.PEARL))  # sphere: r 1.7
    box = scene.add(lc.Mesh(lc.geometry.box(0.6, 0.6, 0.6), lc.materials.GOLD,
                            translation=(1.0, 0.3, 0.0)))  # fmt: skip
    lamp = scene.add(lc.PointLight(position=(0.0, 2.0, 0.0), linear=0.2, cast_shadow=True,
                                   shadow=lc.Shadow(map_size=256)))  # fmt: skip
    return scene, box, lamp


def _camera():
    return lc.PerspectiveCamera(fov=60.0, position=(0.0, 6.0, 6.0), target=(0.0, 0.0, 0.0))


def test_a_point_lights_empty_face_is_cleared_once_and_never_redrawn(make_renderer):
    """Every face drawn (none skipped, map_size's sides): only -Y holds a caster's box."""
    scene, box, lamp = _scene()
    renderer = make_renderer(64, 48)
    renderer.shadows.skip_unseen, renderer.shadows.texels_per_pixel = False, None
    renderer.render(scene, _camera())
    stats = renderer.stats
    assert stats["shadow_maps"] == 6 and stats["shadow_map_sizes"] == (128,) * 6
    # the floor's and the box's spheres reach the side faces, their boxes do not
    assert stats["shadow_empty_views"] == 5
    assert stats["shadow_redraws"] == 1
    lamp.translation = (0.2, 2.0, 0.1)  # every face's volume moves
    moved = renderer.render(scene, _camera())
    assert renderer.stats["shadow_redraws"] == 1 and renderer.stats["shadow_empty_views"] == 5
    fresh = make_renderer(64, 48)
    fresh.shadows.texels_per_pixel = None  # the same sizes; its unseen faces not drawn
    np.testing.assert_array_equal(moved, fresh.render(scene, _camera()))
    assert fresh.stats["shadow_skipped_views"] == 5


def test_a_face_that_empties_is_cleared(make_renderer):
    """A ceiling that receives but casts no shadow, seen from below: the box's shadow on it
    goes when the box leaves the +Y face."""
    scene, box, lamp = _scene()
    ceiling = scene.add(lc.Mesh(lc.geometry.plane(2.4, 2.4), lc.materials.PEARL,
                                translation=(0, 4, 0)))  # fmt: skip
    ceiling.cast_shadow = False
    camera = lc.PerspectiveCamera(fov=70.0, position=(0.0, 1.0, 4.0), target=(0.0, 3.0, 0.0))
    renderer = make_renderer(64, 48)
    box.translation = (0.0, 3.0, 0.0)  # between the light and the ceiling
    shadowed = renderer.render(scene, camera)
    assert renderer.stats["shadow_empty_views"] == 0
    box.translation = (1.0, 0.3, 0.0)
    image = renderer.render(scene, camera)
    assert renderer.stats["shadow_empty_views"] == 1
    fresh = make_renderer(64, 48).render(scene, camera)
    np.testing.assert_array_equal(image, fresh)  # no stale box depth left in the +Y face
    assert (image.astype(int) - shadowed).max() > 40  # the ceiling's shadow was there
