"""Scene-file ``[[animation]]`` tables: the same tracks as the Python API, and their errors."""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np
import pytest

import luciole as lc
from luciole.animation import animation_duration, evaluate_scene
from luciole.errors import SceneFileError
from luciole.io.scene_file import load_scene, loads_scene
from luciole.math import quat_from_axis_angle
from luciole.reference.interpolation import same_rotation

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"

# A mesh, a spot light and a camera; the tables below animate every kind of target.
SCENE = """
[scene]
background = 0.2
[camera]
fov = 50
position = [0, 1, 5]
target = [0, 0, 0]
[materials.paint]
diffuse = [0.8, 0.2, 0.1]
specular = 0.5
shininess = 16
[fog]
near = 2
far = 12
color = 0.5
[[node]]
name = "ball"
type = "mesh"
geometry = { primitive = "sphere", radius = 1, segments = 24, rings = 12 }
material = "paint"
outline = { width = 2, color = 0 }
[[node]]
name = "crate"
type = "mesh"
geometry = { primitive = "box" }
material = { preset = "jade" }
translation = [1.5, -0.5, 0]
[[node]]
name = "lamp"
type = "spot"
position = [0, 3, 3]
direction = [0, -1, -1]
inner_angle = 20
outer_angle = 30
linear = 0.1
"""

ANIMATIONS = """
[[animation]]
node = "lamp"
property = "position"
times = [0, 1, 2]
values = [[-2, 3, 3], [2, 3, 3], [0, 2, 4]]
interpolation = "smooth"
loop = "pingpong"
[[animation]]
node = "lamp"
property = "outer_angle"
times = [0, 2]
values = [25, 45]
[[animation]]
node = "lamp"
property = "diffuse"
times = [0, 1]
values = [1, [1, 0.5, 0]]
interpolation = "step"
[[animation]]
material = "paint"
property = "shininess"
times = [0, 2]
values = [4, 64]
loop = "repeat"
[[animation]]
node = "crate"
target = "material"
property = "diffuse"
times = [0, 2]
values = [[0, 0.6, 0.3], [0.9, 0.9, 0.1]]
[[animation]]
node = "crate"
keys = [
    { time = 0, rotation = { angle = 0, axis = [0, 1, 0] }, scale = 1 },
    { time = 1, rotation = { euler = [0, 90, 0] }, scale = [1, 1.5, 1] },
    { time = 2, rotation = [0, 1, 0, 0] },
]
interpolation = "cubic"
[[animation]]
node = "ball"
keys = [
    { time = 0, matrix = [[1, 0, 0, -1], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]] },
    { time = 2, matrix = [[0, 0, 1, -1.5], [0, 1, 0, 0.5], [-1, 0, 0, 0], [0, 0, 0, 1]] },
]
[[animation]]
node = "ball"
geometry = true
keys = [{ time = 0, scale = 1 }, { time = 2, scale = 0.6 }]
[[animation]]
node = "ball"
target = "outline"
property = "width"
times = [0, 2]
values = [1, 4]
[[animation]]
target = "fog"
property = "far"
times = [0, 2]
values = [12, 6]
[[animation]]
target = "camera"
property = "fov"
times = [0, 2]
values = [50, 40]
[[animation]]
target = "scene"
property = "background"
times = [0, 2]
values = [0.2, [0.3, 0.2, 0.1]]
"""

TIMES = (0.0, 0.4, 1.0, 1.7, 2.6)


def _load(text: str):
    return loads_scene(textwrap.dedent(text), "anim.toml")


def _error(text: str) -> SceneFileError:
    with pytest.raises(SceneFileError) as info:
        _load(SCENE + text)
    return info.value


def _python_equivalent(loaded):
    """The tracks of ANIMATIONS, keyed through the Python API on a scene without them."""
    scene = loaded.scene
    lamp, crate, ball = scene.find("lamp"), scene.find("crate"), scene.find("ball")
    lamp.animate("position", [0, 1, 2], [(-2, 3, 3), (2, 3, 3), (0, 2, 4)],
                 interpolation="smooth", loop="pingpong")  # fmt: skip
    lamp.animate("outer_angle", [0, 2], [25, 45])
    lamp.animate("diffuse", [0, 1], [1, (1, 0.5, 0)], interpolation="step")
    ball.material.animate("shininess", [0, 2], [4, 64], loop="repeat")
    crate.material.animate("diffuse", [0, 2], [(0, 0.6, 0.3), (0.9, 0.9, 0.1)])
    y = (0, 1, 0)
    crate.add_keyframe(0, rotation=quat_from_axis_angle(y, 0), scale=1)
    crate.add_keyframe(1, rotation=quat_from_axis_angle(y, 90), scale=(1, 1.5, 1))
    crate.add_keyframe(2, rotation=(0, 1, 0, 0))
    for name in ("rotation", "scale"):
        crate.track(name).interpolation = "cubic"
    ball.add_keyframe_matrix(0, lc.translation(-1, 0, 0))
    ball.add_keyframe_matrix(2, lc.translation(-1.5, 0.5, 0) @ lc.rotation(90, y))
    ball.add_geometry_keyframe(0, scale=1)
    ball.add_geometry_keyframe(2, scale=0.6)
    ball.outline.animate("width", [0, 2], [1, 4])
    scene.fog.animate("far", [0, 2], [12, 6])
    loaded.camera.animate("fov", [0, 2], [50, 40])
    scene.animate("background", [0, 2], [0.2, (0.3, 0.2, 0.1)])


def test_tracks_from_a_file_render_the_frames_of_the_python_api(make_renderer):
    from_file = _load(SCENE + ANIMATIONS)
    by_hand = _load(SCENE)
    _python_equivalent(by_hand)
    renderer = make_renderer(64, 48)
    changed = 0
    first = None
    for t in TIMES:
        expected = renderer.render(by_hand.scene, by_hand.camera, time=t)
        actual = renderer.render(from_file.scene, from_file.camera, time=t)
        assert np.array_equal(actual, expected), f"t={t}"
        first = expected if first is None else first
        changed += not np.array_equal(expected, first)
    assert changed == len(TIMES) - 1  # every later frame differs from t = 0: tracks do act


def test_tables_make_the_tracks_the_python_api_makes():
    from_file = _load(SCENE + ANIMATIONS).scene
    by_hand = _load(SCENE)
    _python_equivalent(by_hand)
    for t in TIMES:
        evaluate_scene(from_file, t)
        evaluate_scene(by_hand.scene, t)
        for name in ("lamp", "crate", "ball"):
            a, b = from_file.find(name), by_hand.scene.find(name)
            assert np.allclose(a.world_matrix, b.world_matrix, atol=1e-12), (name, t)
        lamp = from_file.find("lamp")
        assert lamp.outer_angle == by_hand.scene.find("lamp").outer_angle
    lamp = from_file.find("lamp")
    track = lamp.track("position")
    assert (track.interpolation, track.loop) == ("smooth", "pingpong")
    assert from_file.find("crate").track("rotation").interpolation == "smooth"  # cubic = smooth


def test_rotation_values_take_the_node_rotation_forms():
    loaded = _load(SCENE + """
        [[animation]]
        node = "crate"
        property = "rotation"
        times = [0, 1, 2]
        values = [{ angle = 90, axis = [0, 0, 1] }, { euler = [0, 0, 45] }, [0, 0, 0, 1]]
    """)  # fmt: skip
    track = loaded.scene.find("crate").track("rotation")
    assert same_rotation(track.values[0], quat_from_axis_angle((0, 0, 1), 90))
    assert same_rotation(track.values[1], quat_from_axis_angle((0, 0, 1), 45))


def test_a_materials_texture_is_a_target_and_only_its_parameters_are_offered():
    checker = """
        [materials.floor]
        texture = { checker = 4, uv_scale = 2 }
        [[node]]
        type = "mesh"
        geometry = { primitive = "plane" }
        material = "floor"
        [[animation]]
        material = "floor"
        target = "texture"
        property = "uv_offset"
        times = [0, 2]
        values = [0, [1, 0.5]]
    """
    loaded = _load(checker)
    texture = loaded.scene.meshes()[0].material.texture
    evaluate_scene(loaded.scene, 1.0)
    assert texture.uv_offset.tolist() == [0.5, 0.25]
    with pytest.raises(SceneFileError) as info:
        _load(checker.replace('"uv_offset"', '"version"'))
    message = str(info.value)
    assert "animation[0].property: the texture of [materials.floor] has no animatable " in message
    assert (
        "(animatable: border_color, uv_offset, uv_rotation, uv_scale)" in message
    )  # no bookkeeping
    with pytest.raises(SceneFileError, match=r"animation\[0\].target: \[materials.paint\] has no"):
        _load(SCENE + _table(material='"paint"', target='"texture"', property='"uv_scale"',
                             times="[0]", values="[1]"))  # fmt: skip


def test_loading_does_not_evaluate_the_tracks():
    """Without a time the file's own values stay (as ``luciole render`` without --time)."""
    lamp = _load(SCENE + ANIMATIONS).scene.find("lamp")
    assert lamp.position.tolist() == [0.0, 3.0, 3.0] and lamp.outer_angle == 30.0


def test_scene_duration_is_the_loop_length():
    scene = _load(SCENE.replace("background = 0.2", "background = 0.2\nduration = 1.5")
                  + ANIMATIONS).scene  # fmt: skip
    assert animation_duration(scene) == 1.5
    assert animation_duration(_load(SCENE + ANIMATIONS).scene) == 2.0  # the last key


# -- the report's exercise 5 ----------------------------------------------------------------------
def test_exercise5_example_sweeps_the_white_light():
    loaded = load_scene(EXAMPLES / "exercise5.toml")
    scene, white = loaded.scene, loaded.scene.find("white")
    assert isinstance(white, lc.PointLight)
    assert white.diffuse.tolist() == [2.0] * 3 and white.specular.tolist() == [2.0] * 3
    assert (white.constant, white.linear, white.quadratic) == (1.0, 0.5, 0.0)
    assert scene.duration == 4.0 and animation_duration(scene) == 4.0
    expected = {0.0: 5.0, 0.5: 0.0, 1.0: -5.0, 1.25: -2.5, 2.0: 5.0, 3.0: -5.0, 3.5: -5.0,
                4.5: 0.0}  # fmt: skip
    for t, x in expected.items():
        evaluate_scene(scene, t)
        assert np.allclose(white.position, (x, 0.0, 2.0)), t
    # the rest is the practical-6 scene, camera included
    practical6 = load_scene(EXAMPLES / "practical6.toml")
    assert np.allclose(loaded.camera.view_matrix, practical6.camera.view_matrix)
    assert (loaded.width, loaded.height, loaded.samples) == (1280, 720, 4)
    names = {n.name for n in scene.traverse()} - {"white"}
    assert names == {n.name for n in practical6.scene.traverse()}


# -- errors ---------------------------------------------------------------------------------------
def _table(**keys) -> str:
    lines = ["[[animation]]"]
    lines += [f"{k} = {v}" for k, v in keys.items()]
    return "\n" + "\n".join(lines) + "\n"


LAMP = {"node": '"lamp"'}


BAD_TABLES = [
    (_table(node='"lmp"', property='"diffuse"', times="[0]", values="[1]"),
     "animation[0].node", "no node is named 'lmp'; did you mean 'lamp'?"),
    (_table(**LAMP, property='"difuse"', times="[0]", values="[1]"),
     "animation[0].property", "no animatable property 'difuse'; did you mean 'diffuse'?"),
    (_table(material='"pain"', property='"diffuse"', times="[0]", values="[1]"),
     "animation[0].material", "no [materials.pain] table; did you mean 'paint'?"),
    (_table(target='"fgo"', property='"far"', times="[0]", values="[1]"),
     "animation[0].target", "unknown target \"fgo\" (string); did you mean 'fog'?"),
    (_table(target='"effects"', property='"crease_angle"', times="[0]", values="[1]"),
     "animation[0].target", "the scene has no effects; add an [effects] table"),
    (_table(**LAMP, target='"outline"', property='"width"', times="[0]", values="[1]"),
     "animation[0].target", "is a SpotLight, not a mesh"),
    (_table(node='"crate"', target='"outline"', property='"width"', times="[0]",
            values="[1]"),
     "animation[0].target", 'node "crate" has no outline'),
    (_table(**LAMP, property='"diffuse"', times="[0, 1, 1]", values="[1, 2, 3]"),
     "animation[0].times[2]", "repeats the previous key's time 1; key times must be "
     "strictly increasing"),
    (_table(**LAMP, property='"diffuse"', times="[0, 2, 1]", values="[1, 2, 3]"),
     "animation[0].times[2]", "1 comes before the previous key's time 2"),
    (_table(node='"crate"', keys="[{time = 1, scale = 1}, {time = 0, scale = 2}]"),
     "animation[0].keys[1].time", "comes before the previous key's time 1"),
    (_table(**LAMP, property='"diffuse"', times="[0, 1, 2]", values="[1, 2, [1, 2]]"),
     "animation[0].values[2]", "expected one number or 3 numbers for node \"lamp\"'s "
     "diffuse, got [1.0, 2.0]"),
    (_table(**LAMP, property='"linear"', times="[0, 1]", values="[0, [0, 1, 0]]"),
     "animation[0].values[1]", "expected a number for node \"lamp\"'s linear"),
    (_table(node='"crate"', property='"rotation"', times="[0]", values="[[0, 0, 1]]"),
     "animation[0].values[0]", "expected a rotation: a quaternion [x, y, z, w]"),
    (_table(**LAMP, property='"diffuse"', times="[0, 1]", values="[{angle = 1}, 1]"),
     "animation[0].values[0]", "a table is a rotation value"),
    (_table(node='"crate"', keys="[{time = 0, translation = [1, 2]}]"),
     "animation[0].keys[0].translation", "expected 3 numbers [x, y, z], got [1, 2]"),
    (_table(**LAMP, property='"diffuse"', times="[0, 1]", values="[1, nan]"),
     "animation[0].values[1]", "expected finite numbers, got nan"),
    (_table(**LAMP, property='"diffuse"', times="[0, nan]", values="[1, 2]"),
     "animation[0].times[1]", "expected a finite number, got nan"),
    (_table(node='"crate"', keys="[{time = 0, translation = [0, inf, 0]}]"),
     "animation[0].keys[0].translation", "expected finite numbers"),
    (_table(**LAMP, property='"diffuse"', times="[0, 1]", values="[1, 2]",
            interpolation='"cubc"'),
     "animation[0].interpolation", "expected 'linear', 'step', 'smooth' or 'cubic', got "
     "\"cubc\" (string); did you mean 'cubic'?"),
    (_table(**LAMP, property='"diffuse"', times="[0, 1]", values="[1, 2]", loop='"ping"'),
     "animation[0].loop", "expected 'hold', 'repeat' or 'pingpong', got \"ping\" (string); "
     "did you mean 'pingpong'?"),
    (_table(**LAMP, property='"diffuse"', times="[0, 1]", values="[1]"),
     "animation[0].values", "expected one value per key time: 2 times, 1 values"),
    (_table(**LAMP, property='"diffuse"', times="[0, 1]", values="[1, -2]"),
     "animation[0].values[1]", "SpotLight.diffuse: expected non-negative RGB values"),
    (_table(node='"crate"', keys="[{time = 0, scale = 0}]"),
     "animation[0].keys[0].scale", "expected non-zero factors"),
    (_table(node='"crate"', keys="[{time = 0, matrix = [[1, 1, 0, 0], [0, 1, 0, 0], "
            "[0, 0, 1, 0], [0, 0, 0, 1]]}]"),
     "animation[0].keys[0].matrix", "shear cannot be expressed"),
    (_table(**LAMP, property='"inner_angle"', times="[0, 1]", values="[20, 35]"),
     "animation[0].values[1]", "inner_angle (35.0) must not exceed outer_angle (30.0)"),
    (_table(**LAMP, property='"matrix"', times="[0]", values="[1]"),
     "animation[0].property", "a matrix is keyed by transform keys"),
    (_table(target='"scene"', property='"duration"', times="[0]", values="[1]"),
     "animation[0].property", "the scene's loop length is [scene] duration"),
    (_table(material='"paint"', keys="[{time = 0, scale = 1}]"),
     "animation[0].keys", "transform keys need a node"),
    (_table(property='"far"', times="[0]", values="[1]"),
     "animation[0]", 'missing the animated object: node = "NAME"'),
    (_table(**LAMP, property='"diffuse"'),
     "animation[0]", "missing 'times', 'values'"),
    (_table(**LAMP, property='"diffuse"', times="[]", values="[]"),
     "animation[0].times", "expected at least one key time"),
    (_table(**LAMP, keys="[{time = 0}]"),
     "animation[0].keys[0]", "a key needs 'translation', 'rotation', 'scale' or 'matrix'"),
    (_table(**LAMP, keys="[{time = 0, scale = 1}]", property='"diffuse"'),
     "animation[0]", "'keys' (transform keys) cannot be combined with 'property'"),
    (_table(**LAMP, property='"diffuse"', times="[0]", values="[1]", colour="1"),
     "animation[0].colour", "unknown key 'colour'"),
    (_table(**LAMP, property='"diffuse"', times="[0]", values="[1]")
     + _table(**LAMP, property='"diffuse"', times="[1]", values="[2]"),
     "animation[1]", "node \"lamp\"'s diffuse is already animated by an earlier "
     "[[animation]] table"),
]  # fmt: skip


@pytest.mark.parametrize(
    ("table", "key", "expected"), BAD_TABLES, ids=[f"{i}-{c[1]}" for i, c in enumerate(BAD_TABLES)]
)
def test_bad_tables_name_the_file_the_key_and_what_was_expected(table, key, expected):
    error = _error(table)
    assert str(error).startswith(f"anim.toml: {key}: "), str(error)
    assert expected in str(error), str(error)
    assert "Traceback" not in str(error) and "track '" not in str(error)


def test_values_checked_together_are_checked_at_every_key_with_every_track():
    # Attenuation all zero at t = 1, only when the two tables are taken together.
    both = _table(**LAMP, property='"constant"', times="[0, 1]", values="[1, 0]") + _table(
        **LAMP, property='"linear"', times="[0, 1]", values="[0.1, 0]"
    )
    error = _error(both)
    assert str(error).startswith("anim.toml: animation[0].values[1]: "), str(error)
    assert "must not all be zero" in str(error)
    # Valid together (a later table raises the linear term): no error, the file's values kept.
    fine = both.replace("values = [0.1, 0]", "values = [0.1, 0.5]")
    lamp = _load(SCENE + fine).scene.find("lamp")
    assert (lamp.constant, lamp.linear) == (1.0, 0.1)


def test_error_table_is_listed_with_schema_errors_of_other_tables():
    error = _error(_table(**LAMP, property='"diffuse"', times="[0, nan]", values="[1, 2]")
                   + _table(**LAMP, property='"linear"', times="[0]", values="[1]",
                            loop='"rpeat"'))  # fmt: skip
    assert [path for path, _ in error.errors] == ["animation[0].times[1]", "animation[1].loop"]
