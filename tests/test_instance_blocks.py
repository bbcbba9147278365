"""An InstancedMesh culled by blocks of instances, drawn as runs, and uploaded by streams."""

from __future__ import annotations

import numpy as np

import luciole as lc
from luciole.render.instanced_items import BLOCK, MAX_RUNS, STREAM_BYTES, visible_runs
from luciole.render.visibility import frustum_planes


def _row_scene(count: int, spacing: float = 0.5):
    """``count`` small boxes along x from the origin, most far outside a narrow view."""
    positions = np.column_stack([np.arange(count) * spacing, np.zeros(count), np.zeros(count)])
    colours = np.column_stack([np.linspace(0.2, 1, count), np.full(count, 0.5),
                               np.linspace(1, 0.2, count)])  # fmt: skip
    scene = lc.Scene(background=0.1)
    inst = lc.InstancedMesh(lc.geometry.box(0.3, 0.3, 0.3), positions=positions, colors=colours)
    scene.add(inst)
    scene.add(lc.DirectionalLight(direction=(-0.3, -0.5, -1)))
    camera = lc.PerspectiveCamera(fov=40, position=(3, 1.5, 6), target=(3, 0, 0))
    return scene, inst, camera


def test_blocks_off_screen_are_not_drawn_and_the_image_stays(make_renderer):
    scene, inst, camera = _row_scene(6 * BLOCK)
    renderer = make_renderer(96, 64)
    outputs = ("color", "instance", "depth")
    culled = renderer.render(scene, camera, outputs=outputs)
    drawn = renderer.stats["triangles"]
    assert renderer.stats["draw_calls"] == 1  # one run: the first block
    assert drawn == BLOCK * inst.geometry.triangle_count
    renderer.frustum_culling = False
    whole = renderer.render(scene, camera, outputs=outputs)
    assert renderer.stats["triangles"] == 6 * BLOCK * inst.geometry.triangle_count
    for name in outputs:
        assert np.array_equal(culled[name], whole[name]), name


def test_a_run_far_down_the_arrays_names_its_instances(make_renderer):
    scene, inst, camera = _row_scene(6 * BLOCK)
    camera.translation = (3 * BLOCK * 0.5 + 3, 1.5, 6)  # looking at block 3's start
    camera.look_at((3 * BLOCK * 0.5 + 3, 0, 0))
    renderer = make_renderer(96, 64)
    ours = renderer.render(scene, camera, outputs=("color", "instance"))
    assert 1 <= renderer.stats["draw_calls"] <= 2
    seen = ours["instance"][ours["instance"] >= 0]
    assert seen.size and seen.min() >= 3 * BLOCK - 20 and seen.max() < 4 * BLOCK
    renderer.frustum_culling = False
    whole = renderer.render(scene, camera, outputs=("color", "instance"))
    assert np.array_equal(ours["color"], whole["color"])
    assert np.array_equal(ours["instance"], whole["instance"])


def test_runs_are_merged_to_a_few_draws():
    count = 64 * BLOCK
    # every other block near the origin, the others far away: 32 visible runs
    positions = np.zeros((count, 3))
    far = (np.arange(count) // BLOCK) % 2 == 1
    positions[far, 0] = 1000.0
    inst = lc.InstancedMesh(lc.geometry.box(0.1, 0.1, 0.1), positions=positions)
    camera = lc.PerspectiveCamera(fov=40, position=(0, 0, 5), target=(0, 0, 0))
    planes = frustum_planes(camera.projection_matrix(1.0) @ camera.view_matrix)
    runs = visible_runs(inst, np.eye(4), planes)
    assert len(runs) == MAX_RUNS
    covered = np.zeros(count, bool)
    for start, size in runs:
        covered[start : start + size] = True
    assert covered[~far].all()  # every visible block is drawn
    assert runs[0][0] == 0 and sum(size for _, size in runs) < count


def test_moving_positions_uploads_the_translations_only(make_renderer):
    scene, inst, camera = _row_scene(2 * BLOCK)
    renderer = make_renderer(64, 48)
    renderer.render(scene, camera)
    written = renderer.stats["instances_bytes_written"]
    inst.positions = inst.positions + (0.0, 0.1, 0.0)
    image = renderer.render(scene, camera)
    assert (
        renderer.stats["instances_bytes_written"] - written
        == 2 * BLOCK * (STREAM_BYTES["translation"])
    )
    fresh_scene, _, _ = _row_scene(2 * BLOCK)
    fresh_scene.children[0].positions = inst.positions.copy()
    assert np.array_equal(image, make_renderer(64, 48).render(fresh_scene, camera))


def test_matrices_assigned_again_with_the_same_rotations_keep_the_placement(make_renderer):
    scene, inst, camera = _row_scene(BLOCK)
    matrices = inst.matrices.copy()
    moved = lc.InstancedMesh(inst.geometry, matrices=matrices, colors=inst.colors)
    scene.remove(inst)
    scene.add(moved)
    renderer = make_renderer(64, 48)
    renderer.render(scene, camera)
    written = renderer.stats["instances_bytes_written"]
    matrices = matrices.copy()
    matrices[:, 1, 3] += 0.1
    moved.matrices = matrices
    renderer.render(scene, camera)
    assert (
        renderer.stats["instances_bytes_written"] - written == BLOCK * (STREAM_BYTES["translation"])
    )


def _glass_boxes(instanced: bool, reverse: bool = False):
    """Overlapping translucent boxes in a row going away from the camera."""
    count = 12
    positions = np.column_stack([np.linspace(-1, 1, count), np.zeros(count),
                                 -np.linspace(0, 6, count)])  # fmt: skip
    colours = np.column_stack([np.linspace(1, 0.2, count), np.linspace(0.2, 1, count),
                               np.full(count, 0.6)])  # fmt: skip
    if reverse:  # farthest first (index order is nearest first otherwise)
        positions, colours = positions[::-1], colours[::-1]
    box = lc.geometry.box(0.8, 0.8, 0.8)
    scene = lc.Scene(background=0.05)
    scene.add(lc.Mesh(lc.geometry.plane(20, 20), translation=(0, 0, -9)))
    if instanced:
        glass = lc.PhongMaterial(ambient=0.3, diffuse=0.9, opacity=0.5)
        scene.add(lc.InstancedMesh(box, glass, positions=positions, colors=colours))
    else:
        for p, c in zip(positions, colours, strict=True):
            material = lc.PhongMaterial(ambient=0.3 * c, diffuse=0.9 * c, opacity=0.5)
            scene.add(lc.Mesh(box, material, translation=p))
    scene.add(lc.DirectionalLight(direction=(-0.3, -0.5, -1)))
    camera = lc.PerspectiveCamera(fov=40, position=(0.5, 0.8, 4), target=(0, 0, -3))
    return scene, camera


def test_transparent_instances_blend_back_to_front_like_separate_meshes(make_renderer):
    for reverse in (False, True):
        scene, camera = _glass_boxes(True, reverse)
        image = make_renderer(96, 64).render(scene, camera)
        separate, _ = _glass_boxes(False, reverse)
        assert np.array_equal(image, make_renderer(96, 64).render(separate, camera))
    scene, camera = _glass_boxes(True)
    renderer = make_renderer(96, 64)
    renderer.sort_objects = False  # index order, nearest first: blended wrongly
    assert not np.array_equal(renderer.render(scene, camera), image)


def test_shadow_maps_draw_the_blocks_they_see(make_renderer):
    """A point light among rows of boxes: each cube face draws the blocks it sees; the
    picture is that of the same boxes as separate meshes."""
    count = 3 * BLOCK
    side = 64
    positions = np.column_stack([(np.arange(count) % side - side / 2) * 0.4, np.zeros(count),
                                 (np.arange(count) // side - count / side / 2) * 0.4])  # fmt: skip
    box = lc.geometry.box(0.2, 0.2, 0.2)
    scenes = []
    for instanced in (True, False):
        scene = lc.Scene(background=0.1)
        floor = scene.add(lc.Mesh(lc.geometry.plane(40, 40), translation=(0, -0.1, 0)))
        floor.rotation = (-np.sqrt(0.5), 0, 0, np.sqrt(0.5))
        if instanced:
            scene.add(lc.InstancedMesh(box, positions=positions))
        else:
            for p in positions:
                scene.add(lc.Mesh(box, translation=p))
        scene.add(lc.PointLight(position=(0, 1.0, 0), cast_shadow=True, linear=0.2))
        scenes.append(scene)
    camera = lc.PerspectiveCamera(fov=50, position=(0, 4, 5), target=(0, 0, 0))
    image = make_renderer(96, 64).render(scenes[0], camera)
    expected = make_renderer(96, 64).render(scenes[1], camera)
    assert np.abs(image.astype(int) - expected).max() <= 1
