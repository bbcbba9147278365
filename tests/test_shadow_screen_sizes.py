"""Shadow maps sized from the screen, and the maps no visible pixel reads left undrawn
(luciole.render.shadow_resolution)."""

from __future__ import annotations

import numpy as np
import pytest

import luciole as lc
from luciole.render.shadow_fitting import cube_views
from luciole.render.shadow_planning import view_members
from luciole.render.shadow_resolution import SHRINK_MARGIN, SizeMemory
from luciole.render.visibility import world_boxes


def _floor_scene(size=20.0):
    scene = lc.Scene(background=0.1)
    scene.add(lc.Mesh(lc.geometry.plane(size, size), lc.materials.PEARL))
    return scene


def _top_camera():
    return lc.PerspectiveCamera(fov=60.0, position=(0.0, 12.0, 0.01), target=(0.0, 0.0, 0.0))


def _spot(x, z, angle):
    return lc.SpotLight(position=(x, 3.0, z), direction=(0.0, -1.0, 0.0), inner_angle=angle - 5,
                        outer_angle=angle, cast_shadow=True)  # fmt: skip


def test_a_light_lighting_a_corner_of_the_screen_gets_a_small_map(make_renderer):
    scene = _floor_scene()
    scene.add(lc.Mesh(lc.geometry.box(0.5, 0.5, 0.5), lc.materials.GOLD, translation=(-5, 1, 3)))
    scene.add(lc.Mesh(lc.geometry.box(0.5, 0.5, 0.5), lc.materials.GOLD, translation=(0, 1, 0)))
    scene.add(_spot(-5.0, 3.0, 12.0))  # a spot of about 1.3 m at a corner of the screen
    scene.add(_spot(0.0, 0.0, 55.0))  # one lighting the whole screen
    renderer = make_renderer(320, 240)
    renderer.render(scene, _top_camera())
    corner, whole = renderer.stats["shadow_map_sizes"]
    assert whole == 1024  # about 150 pixels across: 6 texels a pixel, rounded up
    assert corner == 256  # about 40 pixels across
    fixed = make_renderer(320, 240)
    fixed.shadows.texels_per_pixel = None  # every map at its map_size
    fixed.render(scene, _top_camera())
    assert fixed.stats["shadow_map_sizes"] == (2048, 2048)


def test_a_smaller_frame_gets_smaller_maps(make_renderer):
    scene = _floor_scene()
    scene.add(lc.Mesh(lc.geometry.box(0.5, 0.5, 0.5), lc.materials.GOLD, translation=(0, 1, 0)))
    scene.add(_spot(0.0, 0.0, 40.0))
    sides = []
    for width, height in ((64, 48), (256, 192)):
        renderer = make_renderer(width, height)
        renderer.render(scene, _top_camera())
        sides.append(renderer.stats["shadow_map_sizes"][0])
    assert sides[0] * 4 == sides[1]


def test_a_map_changes_size_only_past_the_hysteresis():
    memory = SizeMemory(hysteresis=True)
    name = ("light", 0)
    assert memory.choose(name, 900.0, 64, 2048) == 1024
    assert memory.choose(name, 1100.0, 64, 2048) == 2048  # grows at once
    assert memory.choose(name, 1000.0, 64, 2048) == 2048  # just under: stays
    assert memory.choose(name, 1024.0 / SHRINK_MARGIN + 1, 64, 2048) == 2048
    assert memory.choose(name, 1024.0 / SHRINK_MARGIN - 1, 64, 2048) == 1024
    assert memory.choose(name, 10.0, 64, 2048) == 64  # never below the minimum


def _lamp_over_floor():
    scene = lc.Scene(background=0.1)
    scene.add(lc.Mesh(lc.geometry.plane(2.4, 2.4), lc.materials.PEARL))
    scene.add(lc.Mesh(lc.geometry.box(0.6, 0.6, 0.6), lc.materials.GOLD, translation=(0.5, 0.3, 0)))
    scene.add(lc.PointLight(position=(0.0, 2.0, 0.0), linear=0.2, cast_shadow=True,
                            shadow=lc.Shadow(map_size=256)))  # fmt: skip
    camera = lc.PerspectiveCamera(fov=60.0, position=(0.0, 6.0, 6.0), target=(0.0, 0.0, 0.0))
    return scene, camera


def test_a_cube_face_no_visible_pixel_reads_is_not_drawn(make_renderer):
    """Only the -Y face looks at anything the camera sees: five faces skipped, the same
    picture."""
    scene, camera = _lamp_over_floor()
    images = []
    for skip in (True, False):
        renderer = make_renderer(96, 72)
        renderer.shadows.skip_unseen = skip
        images.append(renderer.render(scene, camera))
        assert renderer.stats["shadow_maps"] == 6
        assert renderer.stats["shadow_skipped_views"] == (5 if skip else 0)
        assert renderer.stats["shadow_redraws"] == 1
    np.testing.assert_array_equal(images[0], images[1])


def test_a_floor_reaches_only_the_cube_faces_its_box_meets():
    """A 40 m floor 1 m under a point light: its bounding sphere (radius 28 m) reaches all
    six faces, its box every face but +Y."""
    low, high = world_boxes(np.eye(4)[None], np.array([[-20.0, 0.0, -20.0]]),
                            np.array([[20.0, 0.0, 20.0]]))  # fmt: skip
    centres, radii = np.zeros((1, 3)), np.array([20.0 * np.sqrt(2.0)])
    faces = cube_views((0.0, 1.0, 0.0), 50.0, 512)
    reached = [bool(view_members(face, centres, radii, (low, high))[0]) for face in faces]
    assert reached == [True, True, False, True, True, True]  # +X -X +Y -Y +Z -Z


def test_a_ceiling_that_casts_nothing_leaves_the_upward_face_empty(make_renderer):
    """The +Y face sees the ceiling (a receiver) and no caster: the floor under the light
    no longer counts as one of its casters. Nor does it in the other faces: nothing lies
    beyond it (caster_shapes.py), so every face is empty."""
    scene = lc.Scene(background=0.1)
    scene.add(lc.Mesh(lc.geometry.plane(40, 40), lc.materials.PEARL))
    ceiling = scene.add(lc.Mesh(lc.geometry.plane(3, 3), lc.materials.PEARL,
                                translation=(0, 3, 0)))  # fmt: skip
    ceiling.cast_shadow = False
    scene.add(lc.PointLight(position=(0.0, 1.0, 0.0), cast_shadow=True,
                            shadow=lc.Shadow(map_size=256)))  # fmt: skip
    camera = lc.PerspectiveCamera(fov=80.0, position=(0.0, 1.5, 5.0), target=(0.0, 1.5, 0.0))
    renderer = make_renderer(96, 72)
    renderer.render(scene, camera)
    assert renderer.stats["shadow_skipped_views"] == 0
    assert renderer.stats["shadow_empty_views"] == 6  # +Y: the ceiling, nothing casting


@pytest.mark.parametrize("light", ["spot", "point"])
def test_a_light_touching_nothing_visible_draws_no_map(make_renderer, light):
    """A spot aimed off screen, or a point light whose range ends before what the camera
    sees: no map, and the picture of the same light casting nothing."""
    scene = _floor_scene(60.0)
    scene.add(lc.Mesh(lc.geometry.box(0.5, 0.5, 0.5), lc.materials.GOLD, translation=(0, 1, 0)))
    if light == "spot":
        lamp = scene.add(_spot(25.0, 25.0, 20.0))
    else:
        lamp = scene.add(lc.PointLight(position=(25.0, 2.0, 25.0), range=5.0, cast_shadow=True))
    renderer = make_renderer(96, 72)
    shadowed = renderer.render(scene, _top_camera())
    assert renderer.stats["shadow_skipped_lights"] == 1
    assert renderer.stats["shadow_maps"] == 0
    lamp.cast_shadow = False
    np.testing.assert_array_equal(shadowed, make_renderer(96, 72).render(scene, _top_camera()))


def test_convex_vertices_bound_the_same_region_as_the_exact_clip():
    from luciole.math.transforms import perspective
    from luciole.render.shadow_fitting import basis_view, clip_box
    from luciole.render.shadow_resolution import convex_vertices
    from luciole.render.visibility import frustum_planes

    rng = np.random.default_rng(3)
    for _ in range(20):
        low = rng.uniform(-3, 0, 3)
        high = low + rng.uniform(0, 4, 3) * (rng.uniform(0, 1, 3) > 0.2)  # some flat boxes
        eye = rng.uniform(-5, 5, 3)
        clip = perspective(60.0, 1.5, 0.1, 20.0) @ basis_view(eye, -eye, (0.0, 1.0, 0.0))
        planes = frustum_planes(clip)
        exact, fast = clip_box(low, high, planes), convex_vertices(low, high, planes)
        assert len(exact) == 0 or len(fast) > 0
        if len(exact):
            np.testing.assert_allclose(fast.min(axis=0), exact.min(axis=0), atol=1e-6)
            np.testing.assert_allclose(fast.max(axis=0), exact.max(axis=0), atol=1e-6)


def test_a_frame_is_the_same_after_other_frames_and_fresh(make_renderer):
    """The sizes are a function of the frame alone: drawn after a close-up (which asks for
    larger maps) or by a fresh renderer, a frame is the same bit for bit."""
    scene = _floor_scene()
    scene.add(lc.Mesh(lc.geometry.box(0.5, 0.5, 0.5), lc.materials.GOLD, translation=(0, 1, 0)))
    scene.add(_spot(0.0, 0.0, 40.0))
    far = lc.PerspectiveCamera(fov=60.0, position=(0.0, 14.0, 0.01), target=(0.0, 0.0, 0.0))
    near = lc.PerspectiveCamera(fov=60.0, position=(0.0, 5.0, 0.01), target=(0.0, 0.0, 0.0))
    used = make_renderer(160, 120)
    used.render(scene, near)
    after = used.render(scene, far)
    sides = used.stats["shadow_map_sizes"]
    fresh = make_renderer(160, 120)
    np.testing.assert_array_equal(after, fresh.render(scene, far))
    assert fresh.stats["shadow_map_sizes"] == sides
    sticky = make_renderer(160, 120)
    sticky.shadows.hysteresis = True  # an interactive session's choice: history counts
    sticky.render(scene, near)
    sticky.render(scene, far)
    assert sticky.stats["shadow_map_sizes"][0] > sides[0]
