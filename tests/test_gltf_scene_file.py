"""``[[node]] type = "gltf"``: a glTF file's scene as a node of a TOML scene file."""

from __future__ import annotations

import numpy as np
import pytest

import luciole as lc
from cli_helpers import write_scene
from gltf_builder import GltfBuilder, cube
from test_gltf_scene import CHILD_MATRIX, PARENT_Q, PARENT_S, PARENT_T, hierarchy, trs


@pytest.fixture
def model_file(tmp_path):
    builder = GltfBuilder()
    parent, _child = hierarchy(builder)
    builder.lights({"type": "point", "intensity": 5.0})
    builder.node(name="lamp", translation=[0, 2, 0],
                 extensions={"KHR_lights_punctual": {"light": 0}})  # fmt: skip
    builder.animation([(parent, "translation", [0, 2], [PARENT_T, [0, 0, 0]], "LINEAR")],
                      name="slide")  # fmt: skip
    (tmp_path / "models").mkdir()
    return builder.save_glb(tmp_path / "models" / "robot.glb")


def test_a_gltf_node_holds_the_file_scene(tmp_path, model_file):
    path = write_scene(tmp_path, "scene.toml", """
        [camera]
        position = [0, 3, 9]

        [[node]]
        type = "gltf"
        name = "robot"
        file = "models/robot.glb"
        translation = [5, 0, 0]
        scale = 2

        [[node.children]]
        type = "point"
        name = "extra"
        position = [0, 1, 0]
    """)  # fmt: skip
    loaded = lc.load_scene(path)
    robot = loaded.scene.find("robot")
    assert type(robot) is lc.Node and robot.parent is loaded.scene
    group = trs([5, 0, 0], [0, 0, 0, 1], [2, 2, 2])
    parent, child = loaded.scene.find("parent"), loaded.scene.find("child")
    assert parent.parent is robot and loaded.scene.find("extra").parent is robot
    np.testing.assert_allclose(parent.world_matrix, group @ trs(PARENT_T, PARENT_Q, PARENT_S))
    expected = group @ trs(PARENT_T, PARENT_Q, PARENT_S) @ CHILD_MATRIX
    np.testing.assert_allclose(child.world_matrix, expected)
    assert loaded.scene.find("lamp").enabled
    assert not [n for n in loaded.scene.traverse() if n.name in ("default camera", "default light")]
    assert loaded.duration == 2.0  # the file's animation loops
    lc.evaluate_scene(loaded.scene, 1.0)
    np.testing.assert_allclose(parent.translation, np.array(PARENT_T) / 2)
    assert loaded.render(64, 48).std() > 1


def test_gltf_node_options(tmp_path, model_file):
    path = write_scene(tmp_path, "off.toml", """
        [[node]]
        type = "gltf"
        file = "models/robot.glb"
        animation = "none"
        lights = false
    """)  # fmt: skip
    loaded = lc.load_scene(path)
    assert not loaded.scene.find("lamp").enabled and loaded.duration is None


@pytest.mark.parametrize(
    ("entry", "message"),
    [
        ('file = "models/nothing.glb"', r"off\.toml: node\[0\]: .*nothing\.glb: glTF file not "
                                        r"found"),
        ('file = "models/robot.glb"\nanimation = true', r"node\[0\]\.animation: expected a name "
                                                         r"or an index .*got true"),
        ('file = "models/robot.glb"\nanimation = "walk"', r"robot\.glb: animations: no animation "
                                                           r"named 'walk' \(the file has: 'slide"),
        ('file = "models/robot.glb"\nmaterial = "gold"', r"node\[0\]\.material: unknown key "
                                                          r"'material'"),
        ("scale = 2", r"node\[0\]\.file: missing required key"),
    ],
)  # fmt: skip
def test_gltf_node_errors(tmp_path, model_file, entry, message):
    path = write_scene(tmp_path, "off.toml", '[[node]]\ntype = "gltf"\n' + entry + "\n")
    with pytest.raises(lc.SceneFileError, match=message):
        lc.load_scene(path)


def test_cube_file_is_usable_twice(tmp_path):
    """Two nodes can bring in the same file; each gets its own objects."""
    builder = GltfBuilder()
    positions, normals, indices = cube()
    builder.node(name="box", mesh=builder.mesh(positions, indices, normals))
    builder.save_glb(tmp_path / "box.glb")
    path = write_scene(tmp_path, "two.toml", """
        [[node]]
        type = "gltf"
        name = "a"
        file = "box.glb"
        [[node]]
        type = "gltf"
        name = "b"
        file = "box.glb"
        translation = [3, 0, 0]
    """)  # fmt: skip
    scene = lc.load_scene(path).scene
    boxes = [n for n in scene.traverse() if n.name == "box"]
    assert len(boxes) == 2 and boxes[0] is not boxes[1]
    np.testing.assert_allclose(boxes[1].world_position, (3, 0, 0))


def test_gltf_nodes_by_group_path(tmp_path, model_file):
    import pygltflib as g

    builder = GltfBuilder()
    builder.gltf.cameras.append(g.Camera(type="perspective", perspective=g.Perspective(
        yfov=0.9, znear=0.1, zfar=30.0)))  # fmt: skip
    builder.node(name="eye", camera=0, translation=[0, 1, 6])
    builder.lights({"type": "point", "intensity": 5.0})
    builder.node(name="lamp", extensions={"KHR_lights_punctual": {"light": 0}})
    builder.save_glb(tmp_path / "rig.glb")
    path = write_scene(tmp_path, "paths.toml", """
        [camera]
        node = "rig/eye"

        [[node]]
        type = "gltf"
        name = "rig"
        file = "rig.glb"
        translation = [1, 0, 0]

        [[animation]]
        node = "rig/lamp"
        property = "diffuse"
        times = [0, 1]
        values = [0, 1]
    """)  # fmt: skip
    loaded = lc.load_scene(path)
    assert loaded.camera is loaded.scene.find("eye")
    np.testing.assert_allclose(loaded.camera.world_position, (1, 1, 6))
    lamp = loaded.scene.find("lamp")
    lc.evaluate_scene(loaded.scene, 0.5)
    np.testing.assert_allclose(lamp.diffuse, 0.5)
