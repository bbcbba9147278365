"""Scene-file keys of shadows: cast_shadow on lights, [node.shadow], mesh flags (no GPU)."""

from __future__ import annotations

import textwrap

import pytest

import luciole as lc
from luciole.errors import SceneFileError
from luciole.io.scene_file import loads_scene

SCENE = """
    [[node]]
    type = "mesh"
    name = "floor"
    geometry = { primitive = "box" }
    receive_shadow = true
    cast_shadow = false

    [[node]]
    type = "spot"
    name = "lamp"
    position = [0, 5, 0]
    cast_shadow = true

    [node.shadow]
    map_size = 1024
    softness = 2.5
    filter = "pcss"
    light_size = 0.3

    [[node]]
    type = "directional"
    name = "sun"
    shadow = { cascades = 3, max_distance = 80 }
"""


def _load(text: str):
    return loads_scene(textwrap.dedent(text), "shadows.toml").scene


def _error(text: str) -> str:
    with pytest.raises(SceneFileError) as info:
        _load(text)
    return str(info.value)


def _named(scene, name):
    return scene.find(name)


def test_shadow_keys_build_the_objects():
    scene = _load(SCENE)
    floor, lamp, sun = (_named(scene, n) for n in ("floor", "lamp", "sun"))
    assert (floor.cast_shadow, floor.receive_shadow) == (False, True)
    assert lamp.cast_shadow and not sun.cast_shadow  # cast_shadow defaults to false
    assert isinstance(lamp.shadow, lc.Shadow)
    assert (lamp.shadow.map_size, lamp.shadow.softness, lamp.shadow.filter) == (1024, 2.5, "pcss")
    assert lamp.shadow.light_size == 0.3 and lamp.shadow.bias == 1.0  # the API's default
    assert (sun.shadow.cascades, sun.shadow.max_distance) == (3, 80.0)


@pytest.mark.parametrize(
    ("change", "expected"),
    [
        ("map_size = 1024", 'shadows.toml: node[1].shadow.map_size (node "lamp"): expected a'),
        ("softness = 2.5", "node[1].shadow.softnes (node \"lamp\"): unknown key 'softnes'; did"),
        ('filter = "pcss"', "node[1].shadow.filter (node \"lamp\"): expected 'pcf' or 'pcss'"),
        ("cast_shadow = true", 'node[1].cast_shadow (node "lamp"): expected true or false'),
        ("cast_shadow = false", 'node[0].cast_shadow (node "floor"): expected true or false'),
        ("cascades = 3", 'node[2].shadow.cascades (node "sun"): expected an integer from 1'),
    ],
)
def test_shadow_keys_are_validated_naming_file_and_key(change, expected):
    wrong = {
        "map_size = 1024": "map_size = 1000",
        "softness = 2.5": "softnes = 2.5",
        'filter = "pcss"': 'filter = "vsm"',
        "cast_shadow = true": 'cast_shadow = "yes"',
        "cast_shadow = false": "cast_shadow = 1",
        "cascades = 3": "cascades = 9",
    }[change]
    assert expected in _error(SCENE.replace(change, wrong))


def test_a_lights_shadow_settings_can_be_animated():
    scene = _load(
        SCENE
        + """
    [[animation]]
    node = "lamp"
    target = "shadow"
    property = "softness"
    times = [0, 2]
    values = [0, 4]
    """
    )
    lc.evaluate_scene(scene, 1.0)
    assert _named(scene, "lamp").shadow.softness == pytest.approx(2.0)
    message = _error(
        SCENE + '\n[[animation]]\nnode = "floor"\ntarget = "shadow"\nproperty = "bias"\n'
        "times = [0]\nvalues = [1]\n"
    )
    assert 'node "floor" is a Mesh, not a light' in message
