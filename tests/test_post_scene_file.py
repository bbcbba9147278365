"""Scene-file keys of the effects: [fog], [effects] and a mesh's outline = {...} (no GPU)."""

from __future__ import annotations

import textwrap

import pytest

import luciole as lc
from luciole.errors import SceneFileError
from luciole.io.scene_file import loads_scene

MESH = '[[node]]\ntype = "mesh"\nname = "crate"\ngeometry = { primitive = "box" }\n'


def _load(text: str):
    return loads_scene(textwrap.dedent(text), "effects.toml").scene


def _error(text: str) -> str:
    with pytest.raises(SceneFileError) as info:
        _load(text)
    return str(info.value)


def test_fog_table_builds_a_fog():
    scene = _load("""
        [fog]
        mode = "exp2"
        color = [0.7, 0.75, 0.8]
        density = 0.05
        fog_background = true
    """)
    assert isinstance(scene.fog, lc.Fog) and scene.fog.mode == "exp2"
    assert scene.fog.density == 0.05 and scene.fog.fog_background
    assert scene.fog.color.tolist() == [0.7, 0.75, 0.8]
    default = _load("[fog]\nnear = 2\nfar = 9\n").fog
    assert (default.mode, default.near, default.far) == ("linear", 2.0, 9.0)


def test_underwater_table_with_fog_above():
    scene = _load("""
        [fog]
        mode = "underwater"
        level = 1.5
        absorption = [0.4, 0.1, 0.05]
        scatter_color = [0.0, 0.3, 0.4]
        density = 0.1
        above = { mode = "exp", density = 0.02 }
    """)
    water = scene.fog
    assert isinstance(water, lc.UnderwaterFog) and water.level == 1.5
    assert water.absorption.tolist() == [0.4, 0.1, 0.05]
    assert isinstance(water.above, lc.Fog) and water.above.density == 0.02


def test_effects_table_and_mesh_outlines():
    scene = _load(
        """
        [effects]
        crease_angle = 30
        fog = false

        """
        + MESH
        + 'outline = { color = [1, 0, 0], width = 3, method = "screen" }\n'
    )
    assert isinstance(scene.effects, lc.PostChain)
    assert scene.effects.crease_angle == 30.0 and not scene.effects.fog
    outline = scene.meshes()[0].outline
    assert isinstance(outline, lc.Outline)
    assert (outline.width, outline.method, outline.color.tolist()) == (3.0, "screen", [1, 0, 0])
    plain = _load(MESH).meshes()[0]
    assert plain.outline is None


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("[fog]\ndensity = -1\n", "fog.density"),
        ("[fog]\nnear = 5\nfar = 5\n", "fog.far"),
        ('[fog]\nmode = "exp3"\n', "mode"),
        ("[fog]\ndensty = 0.1\n", "did you mean 'density'"),
        ('[fog]\nmode = "underwater"\nabsorption = [-1, 0, 0]\n', "fog.absorption"),
        ('[fog]\nmode = "underwater"\nabove = { density = -2 }\n', "fog.above.density"),
        ("[effects]\ncrease_angle = 200\n", "effects.crease_angle"),
        (MESH + "outline = { width = -1 }\n", "node[0].outline.width"),
        (MESH + 'outline = { method = "sobel" }\n', "node[0].outline.method"),
        (MESH + "outline = { thickness = 2 }\n", "unknown key 'thickness'"),
        (MESH + "outline = 3\n", "node[0].outline"),
    ],
)
def test_bad_effect_keys_name_the_key(text, expected):
    message = _error(text)
    assert "effects.toml" in message and expected in message, message
