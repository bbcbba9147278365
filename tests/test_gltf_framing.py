"""The default camera of a glTF file frames the whole animation (BoxAnimated's moving box)."""

from __future__ import annotations

import numpy as np

import luciole as lc
from gltf_builder import GltfBuilder, cube
from luciole.scene.framing import scene_corners


def _animated_boxes(tmp_path):
    """A still box at the origin and one that slides 6 units along +X and back up."""
    builder = GltfBuilder()
    positions, normals, indices = cube()
    mesh = builder.mesh(positions, indices, normals)
    builder.node(mesh=mesh)
    moving = builder.node(mesh=mesh, translation=[0, 0, 0])
    times = [0.0, 1.0, 2.0]
    values = [[0, 0, 0], [6, 0, 0], [6, 3, 0]]
    builder.animation([(moving, "translation", times, values, "LINEAR")])
    return builder.save_glb(tmp_path / "box_animated.glb")


def _ndc(camera, points, aspect):
    clip = (
        np.column_stack([points, np.ones(len(points))])
        @ (camera.projection_matrix(aspect) @ camera.view_matrix).T
    )
    return clip[:, :3] / clip[:, 3:]


def test_default_camera_keeps_the_animated_box_in_view(tmp_path):
    model = lc.load_gltf(_animated_boxes(tmp_path))
    camera, (width, height) = model.camera, model.size
    for t in np.linspace(0.0, 2.0, 21):
        points = scene_corners(model.scene, [t])
        ndc = _ndc(camera, points, width / height)
        assert np.all(np.abs(ndc[:, :2]) <= 1.0), f"a corner leaves the view at t={t}"
        assert np.all(np.abs(ndc[:, 2]) <= 1.0), f"a corner is clipped in depth at t={t}"
    # the scene is handed back at its start: the moving box at the origin
    lc.load_gltf(_animated_boxes(tmp_path))
    loaded = lc.load_gltf(_animated_boxes(tmp_path))
    np.testing.assert_allclose(loaded.nodes[1].translation, (0, 0, 0), atol=1e-12)


def test_still_files_are_framed_as_before(tmp_path):
    """Without animation the box is the current pose's (three.js's viewer placement)."""
    builder = GltfBuilder()
    positions, normals, indices = cube()
    builder.node(mesh=builder.mesh(positions, indices, normals), translation=[2, 0, 0])
    camera = lc.load_gltf(builder.save_glb(tmp_path / "still.glb")).camera
    size = np.sqrt(3.0)
    np.testing.assert_allclose(camera.world_position, (2 + size / 2, size / 5, size / 2))
