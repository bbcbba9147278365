"""Track time rules and bad input: every error names the track and the key."""

from __future__ import annotations

import math

import numpy as np
import pytest

import luciole as lc
from luciole.animation import Track
from luciole.errors import AnimationError


def head():
    return lc.Node("head")


# -- time behaviour --------------------------------------------------------------------------
def test_zero_keys_have_no_effect():
    node = head()
    node.translation = (1, 2, 3)
    track = node.animate("translation", [], [])
    assert len(track) == 0 and track.value_at(5.0) is None
    assert track.start is None and track.end is None
    node.evaluate_animation(5.0)
    assert node.translation.tolist() == [1, 2, 3]


@pytest.mark.parametrize("loop", ["hold", "repeat", "pingpong"])
def test_one_key_is_a_constant(loop):
    track = Track(head(), "translation", [2.0], [(1, 2, 3)], "smooth", loop)
    for t in (-10.0, 0.0, 2.0, 2.5, 1e6):
        assert track.value_at(t).tolist() == [1, 2, 3]


@pytest.mark.parametrize("loop", ["hold", "repeat", "pingpong"])
def test_before_the_first_key_is_the_first_key(loop):
    track = Track(head(), "translation", [1.0, 2.0], [(1, 0, 0), (2, 0, 0)], loop=loop)
    assert track.value_at(-100.0)[0] == 1.0
    assert track.value_at(0.999)[0] == 1.0


def test_after_the_last_key_holds_by_default():
    track = Track(head(), "translation", [0.0, 1.0], [(0, 0, 0), (3, 0, 0)])
    assert track.loop == "hold"
    assert track.value_at(1.0)[0] == 3.0
    assert track.value_at(1e9)[0] == 3.0


def test_key_times_give_the_keys_exactly():
    values = [(0.1, 0.2, 0.3), (0.7, 0.11, 0.13), (1.0 / 3.0, 2.0 / 7.0, 0.9)]
    for mode in ("linear", "smooth", "step"):
        track = Track(head(), "translation", [0.1, 0.7, 1.3], values, mode)
        for t, v in zip([0.1, 0.7, 1.3], values, strict=True):
            assert track.value_at(t).tolist() == list(v)


def test_evaluation_is_pure():
    track = Track(head(), "translation", [0, 1, 3], [(0,) * 3, (5,) * 3, (-1,) * 3], "smooth",
                  "pingpong")  # fmt: skip
    first = [track.value_at(t).copy() for t in np.linspace(-1, 20, 50)]
    shuffled = np.random.default_rng(0).permutation(np.linspace(-1, 20, 50))
    for t in shuffled:
        track.value_at(t)
    again = [track.value_at(t) for t in np.linspace(-1, 20, 50)]
    np.testing.assert_array_equal(first, again)


def test_cubic_alias_and_properties():
    track = Track(head(), "translation", [0, 1], [(0, 0, 0), (1, 1, 1)], "cubic", "repeat")
    assert track.interpolation == "smooth" and track.loop == "repeat"
    assert track.name == "head.translation" and track.property == "translation"
    assert track.kind == "vector" and track.values.shape == (2, 3)
    assert track.start == 0.0 and track.end == 1.0
    assert "head.translation" in repr(track)


# -- bad input -------------------------------------------------------------------------------
def expect(match, fn, *args, **kw):
    with pytest.raises(AnimationError, match=match):
        fn(*args, **kw)


def test_duplicate_key_time_names_track_and_key():
    expect(r"track 'head.translation': key 2 \(t=1\) repeats the time of key 1",
           Track, head(), "translation", [0, 1, 1], [(0,) * 3] * 3)  # fmt: skip


def test_non_monotonic_key_time_names_track_and_key():
    expect(r"track 'head.scale': key 2 \(t=0.5\) comes before key 1 \(t=2\)",
           Track, head(), "scale", [0, 2, 0.5], [1, 2, 3])  # fmt: skip


@pytest.mark.parametrize("bad", [math.nan, math.inf])
def test_nan_time_names_track_and_key(bad):
    expect(r"track 'head.translation': key 1: time is", Track, head(), "translation",
           [0, bad], [(0,) * 3] * 2)  # fmt: skip


def test_nan_value_names_track_and_key():
    expect(r"track 'head.translation': key 1 \(t=1\): .*NaN",
           Track, head(), "translation", [0, 1], [(0, 0, 0), (0, math.nan, 0)])  # fmt: skip


def test_wrong_shape_names_track_and_key():
    expect(r"track 'head.translation': key 1 \(t=2\): expected 3 numbers.*shape \(2,\)",
           Track, head(), "translation", [0, 2], [(0, 0, 0), (1, 2)])  # fmt: skip
    expect(r"track 'head.rotation': key 0 \(t=0\): expected 4 numbers",
           Track, head(), "rotation", [0], [(0, 0, 1)])  # fmt: skip
    expect(r"track 'head.rotation': key 0 \(t=0\): a zero quaternion",
           Track, head(), "rotation", [0], [(0, 0, 0, 0)])  # fmt: skip
    camera = lc.PerspectiveCamera(name="cam")
    expect(r"track 'cam.fov': key 1 \(t=1\): expected a number",
           Track, camera, "fov", [0, 1], [45, (1, 2)])  # fmt: skip


def test_value_rejected_by_the_property_names_track_and_key():
    camera = lc.PerspectiveCamera(name="cam")
    expect(r"track 'cam.fov': key 1 \(t=1\): the value is rejected.*\(0, 180\)",
           Track, camera, "fov", [0, 1], [45, 200])  # fmt: skip
    assert camera.fov == 45.0  # the trial assignment is undone
    light = lc.PointLight(name="lamp")
    expect(r"track 'lamp.diffuse': key 0 \(t=0\): .*non-negative",
           light.animate, "diffuse", [0], [(-1, 0, 0)])  # fmt: skip


def test_count_mismatch_and_unknown_modes():
    expect(r"track 'head.translation': 2 key times but 1 values",
           Track, head(), "translation", [0, 1], [(0, 0, 0)])  # fmt: skip
    expect(r"track 'head.translation': unknown interpolation 'bezier'",
           Track, head(), "translation", [0], [(0, 0, 0)], "bezier")  # fmt: skip
    expect(r"track 'head.translation': unknown loop mode 'clamp'",
           Track, head(), "translation", [0], [(0, 0, 0)], "linear", "clamp")  # fmt: skip
    expect(r"track 'head.translation': expected one value per key time",
           Track, head(), "translation", [0], 5.0)  # fmt: skip


def test_nan_evaluation_time():
    track = Track(head(), "translation", [0], [(0, 0, 0)])
    expect(r"track 'head.translation': evaluation time must be finite", track.value_at, math.nan)
    expect(r"head: the time must be finite", head().evaluate_animation, math.nan)


@pytest.mark.parametrize(
    ("obj", "prop", "message"),
    [
        (lc.Node("head"), "colour", r"head.colour: Node has no property 'colour'"),
        (lc.Node("head"), "world_matrix", r"head.world_matrix: the property is read-only"),
        (lc.Node("head"), "matrix", r"head.matrix: holds an array of shape \(4, 4\)"),
        (lc.Node("head"), "visible", r"head.visible: holds True, not a number"),
        (lc.Node("head"), "name", r"head.name: holds a str"),
        (lc.Node("head"), "traverse", r"head.traverse: is a method"),
        (lc.DirectionalLight(name="sun"), "position", r"sun.position: DirectionalLight has no"),
        (lc.PerspectiveCamera(name="cam"), "aspect", r"cam.aspect: holds None"),
        (lc.Scene(), "duration", r"Scene.duration: the scene's loop length"),
        (lc.PhongMaterial(), "_shininess", r"PhongMaterial: '_shininess' is not a property"),
    ],
)
def test_unknown_or_non_numeric_property_names_object_and_property(obj, prop, message):
    expect(message, obj.animate, prop, [0], [1.0])
