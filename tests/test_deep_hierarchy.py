"""Hierarchies of any depth load from scene files (no recursion limit) and render."""

from __future__ import annotations

import numpy as np
import pytest

import luciole as lc
from conftest import assert_images_close
from luciole.errors import SceneFileError
from luciole.io.scene_file import loads_scene

DEPTH = 1000
LIGHT = '[[node]]\ntype = "directional"\ndirection = [-1, -1, -1]\n'


def nested(depth: int, leaf: str, step: str = "translation = [0.001, 0, 0]\n") -> str:
    """``depth`` groups each nested in the previous one, ``leaf`` keys on the innermost."""
    lines, path = [LIGHT], "node"
    for level in range(depth):
        last = level == depth - 1
        kind = leaf if last else 'type = "group"\n' + step
        lines.append(f'[[{path}]]\nname = "n{level}"\n{kind}')
        path += ".children"
    return "".join(lines)


def test_a_thousand_levels_load_and_render_in_place(make_renderer):
    leaf = 'type = "mesh"\ngeometry = { primitive = "sphere", radius = 0.5 }\n'
    loaded = loads_scene(nested(DEPTH, leaf), path="deep.toml")
    deepest = loaded.scene.find(f"n{DEPTH - 1}")
    assert np.allclose(deepest.world_position, [0.999, 0, 0])
    flat = lc.Scene(background=loaded.scene.background)
    flat.add(lc.DirectionalLight(direction=(-1, -1, -1)))
    flat.add(lc.Mesh(lc.geometry.sphere(radius=0.5), lc.PhongMaterial(), translation=(0.999, 0, 0)))
    camera = lc.PerspectiveCamera(position=(0, 0, 5))
    renderer = make_renderer(48, 36)
    assert_images_close(
        "deep", renderer.render(loaded.scene, camera), renderer.render(flat, camera)
    )


def test_an_error_deep_down_names_its_full_key():
    text = nested(400, 'type = "point"\nlinear = -1\n')
    with pytest.raises(SceneFileError) as caught:
        loads_scene(text, path="deep.toml")
    message = str(caught.value)
    assert message.startswith("deep.toml: node[1]" + ".children[0]" * 399 + ".linear")
    assert '(node "n399")' in message


def test_all_errors_of_a_nested_file_are_reported_together():
    text = nested(3, 'type = "group"\nscale = "big"\n', step="width = 1\n")
    text += "[scene]\nbackground = true\n"
    with pytest.raises(SceneFileError, match="4 errors") as caught:
        loads_scene(text, path="s.toml")
    keys = [key for key, _ in caught.value.errors]
    assert keys == ["scene.background", "node[1].width", "node[1].children[0].width",
                    "node[1].children[0].children[0].scale"]  # fmt: skip
