"""Skinned and morphed meshes on the GPU against luciole.reference.skinning.

The reference deforms the vertices on the CPU (float64); the same renderer then draws that
result as a plain mesh. The GPU's skinned draw must give the same picture (99 % of values
within 2/255 and a mean difference under 0.3/255: the GPU's float32 joint matrices move
vertices by about 1e-7 of the extent, which flips the coverage of a few silhouette pixels),
the same debug positions, and the same shadows, at several times of the animation.
"""

from __future__ import annotations

import numpy as np
import pytest

import luciole as lc
from conftest import assert_images_close
from luciole.animation import evaluate_scene
from luciole.reference.skinning import deformed_vertices
from skinned_models import morph_cube, rigged_simple

CLOSE = dict(tolerance=2, fraction=0.99, mean=0.3)


def frozen_copy(scene, time):
    """``scene`` at ``time`` with every deformed mesh replaced by its reference-deformed,
    undeformed twin (same material, placed by the same matrix)."""
    evaluate_scene(scene, time)
    twins = []
    for mesh in list(scene.meshes()):
        if mesh.skin is None and not mesh.geometry.morph_target_count:
            continue
        positions, normals = deformed_vertices(mesh)
        geometry = lc.geometry.Geometry(positions, normals, None, mesh.geometry.indices)
        twin = lc.Mesh(geometry, mesh.material)
        twin.matrix = mesh.geometry_world_matrix
        twins.append((mesh, twin))
    return twins


def render_both(renderer, scene, camera, time):
    """The GPU-deformed image, then the image of the reference-deformed twins."""
    evaluate_scene(scene, time)
    deformed = renderer.render(scene, camera, time=time)
    twins = frozen_copy(scene, time)
    for mesh, twin in twins:
        mesh.visible = False
        scene.add(twin)
    try:
        evaluate_scene(scene, time)
        reference = renderer.render(scene, camera, time=time)
    finally:
        for mesh, twin in twins:
            mesh.visible = True
            scene.remove(twin)
    return deformed, reference


def lit(model) -> lc.Scene:
    scene = model.scene
    scene.background = (0.1, 0.1, 0.1)
    return scene


@pytest.mark.parametrize("time", [0.0, 0.4, 1.0])
def test_skinned_tube_matches_the_reference(make_renderer, tmp_path, time):
    model = lc.load_gltf(rigged_simple(tmp_path), loop=False)
    renderer = make_renderer(64, 64)
    deformed, reference = render_both(renderer, lit(model), model.camera, time)
    assert_images_close(f"skinned_{time:g}", deformed, reference, **CLOSE)
    if time == 1.0:  # bent 90 degrees: far from the bind pose
        rest, _ = render_both(renderer, lit(model), model.camera, 0.0)
        assert np.abs(rest.astype(int) - deformed).max() > 100


@pytest.mark.parametrize("time", [0.5, 1.5])
def test_morphed_cube_matches_the_reference(make_renderer, tmp_path, time):
    model = lc.load_gltf(morph_cube(tmp_path), loop=False)
    renderer = make_renderer(64, 64)
    deformed, reference = render_both(renderer, lit(model), model.camera, time)
    assert_images_close(f"morphed_{time:g}", deformed, reference, **CLOSE)


def test_skinned_debug_positions_are_the_deformed_ones(make_renderer, tmp_path):
    """The data outputs (debug targets) see the deformed surface, not the bind pose."""
    model = lc.load_gltf(rigged_simple(tmp_path), loop=False)
    scene = model.scene
    camera = lc.PerspectiveCamera(fov=40, position=(-0.5, 1.0, 4.0), target=(-0.5, 1.0, 0.0))
    renderer = make_renderer(48, 48)
    evaluate_scene(scene, 1.0)
    debug = renderer.render_debug(scene, camera, time=1.0)
    ((mesh, twin),) = frozen_copy(scene, 1.0)
    mesh.visible = False
    scene.add(twin)
    reference = renderer.render_debug(scene, camera, time=1.0)
    covered = (debug.item >= 0) & (reference.item >= 0)
    assert covered.sum() > 200 and np.mean(covered == (debug.item >= 0)) > 0.99
    np.testing.assert_allclose(debug.position[covered], reference.position[covered], atol=1e-4)
    assert debug.position[covered][:, 0].min() < -0.9  # the bent top, past the bind pose


def test_a_skinned_caster_shadows_where_it_is_bent(make_renderer, tmp_path):
    """Shadow maps redraw when only the joints move, and draw the deformed caster."""
    model = lc.load_gltf(rigged_simple(tmp_path), loop=False, default_lights=False)
    scene = lit(model)
    floor = lc.Mesh(lc.geometry.plane(8, 8), lc.PhongMaterial(0.2, 0.8, 0.0, 1.0),
                    rotation=lc.math.quat_from_axis_angle((1, 0, 0), -90))  # fmt: skip
    scene.add(floor)
    sun = lc.DirectionalLight(direction=(0.2, -1, -0.1), ambient=0.2, diffuse=0.8)
    sun.cast_shadow = True
    scene.add(sun)
    camera = lc.PerspectiveCamera(position=(0, 5, 4), target=(0, 0.5, 0))
    renderer = make_renderer(64, 64)
    renderer.render(scene, camera, time=0.0)  # the map drawn for the bind pose
    redraws = renderer.shadows.redraws
    deformed, reference = render_both(renderer, scene, camera, 1.0)
    assert renderer.shadows.redraws > redraws
    assert_images_close("skinned_shadow", deformed, reference, **CLOSE)
    still, _ = render_both(renderer, scene, camera, 0.0)
    assert np.abs(still.astype(int) - deformed).max() > 60  # the shadow moved


def test_deformed_meshes_are_not_culled_by_their_bind_pose(make_renderer, tmp_path):
    """The bent top leaves the bind pose's sphere: a camera looking only there still sees it."""
    model = lc.load_gltf(rigged_simple(tmp_path), loop=False)
    scene = lit(model)
    camera = lc.PerspectiveCamera(fov=20, position=(-1.5, 1.2, 4.0), target=(-1.5, 1.2, 0.0))
    renderer = make_renderer(32, 32)
    deformed, reference = render_both(renderer, scene, camera, 1.0)
    assert (reference.astype(int) - 25).max() > 40  # something is in view
    assert_images_close("skinned_culling", deformed, reference, **CLOSE)
