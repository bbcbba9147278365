"""The ``range`` key of point and spot lights in scene files (no GPU needed)."""

from __future__ import annotations

import math

import pytest

import luciole as lc
from luciole.errors import SceneFileError
from luciole.io.scene_file import loads_scene


def _lights(text: str):
    return loads_scene(text, "lights.toml").scene.lights()


def test_range_forms():
    point, spot, auto, omitted, never = _lights(
        """
        [[node]]
        type = "point"
        range = 2.5
        [[node]]
        type = "spot"
        range = 4
        [[node]]
        type = "point"
        range = "auto"
        [[node]]
        type = "point"
        linear = 0.5
        [[node]]
        type = "point"
        range = inf
        """.replace("\n        ", "\n")
    )
    assert isinstance(spot, lc.SpotLight) and isinstance(point, lc.PointLight)
    assert (point.range, spot.range, auto.range, omitted.range) == (2.5, 4.0, None, None)
    # Two lights with an automatic range (auto, omitted) share the half step: 1/1020 each.
    assert omitted.effective_range == pytest.approx((2 * 510 - 1) / 0.5)
    assert never.range == math.inf


@pytest.mark.parametrize(
    ("value", "message"),
    [
        ("-1", 'expected a distance >= 0, inf (never cut) or "auto" (the automatic range), got -1'),
        ("nan", "got nan"),
        ("-inf", "got -inf"),
        ('"automatic"', "got \"automatic\" (string); did you mean 'auto'?"),
        ('"inf"', 'got "inf" (string)'),
        ("true", "got true (boolean)"),
        ("[1, 2]", "got [1, 2] (array)"),
    ],
)
def test_bad_ranges_name_the_key(value, message):
    text = f'[[node]]\ntype = "point"\n[[node]]\ntype = "spot"\nrange = {value}\n'
    with pytest.raises(SceneFileError) as caught:
        loads_scene(text, "lights.toml")
    text = str(caught.value)
    assert text.startswith("lights.toml: node[1].range: expected a distance >= 0, inf")
    assert message in text


def test_directional_lights_have_no_range():
    with pytest.raises(SceneFileError, match=r"node\[0\].range: unknown key 'range'"):
        loads_scene('[[node]]\ntype = "directional"\nrange = 3\n', "lights.toml")


def test_range_can_be_animated_from_a_scene_file():
    loaded = loads_scene(
        """
        [[node]]
        type = "point"
        name = "lamp"
        range = 1.0
        [[animation]]
        node = "lamp"
        property = "range"
        times = [0, 2]
        values = [1.0, 5.0]
        """.replace("\n        ", "\n"),
        "lights.toml",
    )
    from luciole.animation import evaluate_frame

    evaluate_frame(loaded.scene, loaded.camera, 1.0)
    (lamp,) = loaded.scene.lights()
    assert lamp.range == pytest.approx(3.0)
