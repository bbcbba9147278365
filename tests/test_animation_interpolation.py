"""Interpolation of tracks against the independent NumPy reference (luciole.reference)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import luciole as lc
from luciole.animation import Track
from luciole.math import quat_from_axis_angle, quat_normalize
from luciole.reference import interpolation as ref

TIMES = np.array([0.0, 0.5, 2.0, 2.25, 4.0])
VALUES = np.array(
    [[0.0, 1.0, 2.0], [3.0, -1.0, 0.5], [1.0, 1.0, 1.0], [-2.0, 4.0, 0.0], [5.0, 0.0, -3.0]]
)
SAMPLES = np.linspace(-1.0, 13.0, 281)  # before, inside and well after the keys


def track_on(obj, prop, times, values, interpolation="linear", loop="hold"):
    return Track(obj, prop, times, values, interpolation, loop)


def sample(track, times):
    return np.array([track.value_at(t) for t in times])


@pytest.mark.parametrize("interpolation", ["linear", "step", "smooth", "cubic"])
@pytest.mark.parametrize("loop", ["hold", "repeat", "pingpong"])
def test_vector_track_matches_reference(interpolation, loop):
    track = track_on(lc.Node(), "translation", TIMES, VALUES, interpolation, loop)
    expected = ref.track_value(TIMES, VALUES, SAMPLES, interpolation, loop)
    np.testing.assert_allclose(sample(track, SAMPLES), expected, atol=1e-12)


@pytest.mark.parametrize("loop", ["hold", "repeat", "pingpong"])
def test_scalar_track_matches_reference(loop):
    camera = lc.PerspectiveCamera()
    fovs = [30.0, 90.0, 45.0, 60.0, 20.0]
    track = track_on(camera, "fov", TIMES, fovs, "smooth", loop)
    values = sample(track, SAMPLES)
    assert values.shape == (len(SAMPLES),)
    expected = ref.track_value(TIMES, fovs, SAMPLES, "smooth", loop)[:, 0]
    np.testing.assert_allclose(values, expected, atol=1e-12)


def test_loop_modes_by_hand():
    node = lc.Node()
    keys = ([1.0, 3.0], [(0, 0, 0), (2, 0, 0)])
    hold = track_on(node, "translation", *keys, loop="hold")
    repeat = track_on(node, "translation", *keys, loop="repeat")
    pingpong = track_on(node, "translation", *keys, loop="pingpong")
    x = {name: lambda t, tr=tr: tr.value_at(t)[0] for name, tr in
         (("hold", hold), ("repeat", repeat), ("pingpong", pingpong))}  # fmt: skip
    for mode in x:  # before the first key: the first key, whatever the mode
        assert x[mode](-5.0) == 0.0
        assert x[mode](3.0) == 2.0  # the last key itself
    assert x["hold"](10.0) == 2.0
    assert x["repeat"](3.5) == pytest.approx(0.5)
    assert x["repeat"](5.5) == pytest.approx(0.5)
    assert x["repeat"](6.0) == pytest.approx(1.0)
    assert x["pingpong"](3.5) == pytest.approx(1.5)
    assert x["pingpong"](5.0) == pytest.approx(0.0)
    assert x["pingpong"](6.0) == pytest.approx(1.0)


def test_cubic_tangent_rules():
    """Two keys: the one-sided end tangents make the cubic equal to the line."""
    node = lc.Node()
    cubic = track_on(node, "translation", [0, 2], [(0, 0, 0), (4, 2, -2)], "smooth")
    line = track_on(node, "translation", [0, 2], [(0, 0, 0), (4, 2, -2)], "linear")
    for t in np.linspace(0, 2, 17):
        np.testing.assert_allclose(cubic.value_at(t), line.value_at(t), atol=1e-12)
    # Three keys 0, 1, 0: the middle tangent is (0 - 0) / 2 = 0, so the middle key is an extremum.
    bump = track_on(node, "translation", [0, 1, 2], [(0, 0, 0), (1, 0, 0), (0, 0, 0)], "cubic")
    assert bump.value_at(0.99)[0] < 1.0
    assert bump.value_at(1.01)[0] < 1.0
    assert bump.value_at(0.5)[0] > 0.5  # above the straight line (0.5) with this tangent rule


def test_step_holds_until_next_key():
    track = track_on(lc.Node(), "translation", [0, 1, 2], [(0,) * 3, (1,) * 3, (2,) * 3], "step")
    assert track.value_at(0.999)[0] == 0.0
    assert track.value_at(1.0)[0] == 1.0
    assert track.value_at(1.999)[0] == 1.0
    assert track.value_at(7.0)[0] == 2.0


# -- rotations -------------------------------------------------------------------------------
ROT_TIMES = np.array([0.0, 1.0, 2.5, 3.0])
ROT_KEYS = np.array(
    [
        quat_from_axis_angle((0, 1, 0), 0.0),
        quat_from_axis_angle((0, 1, 0), 120.0),
        -quat_from_axis_angle((1, 1, 0), 200.0),  # the sign flips: same rotation as +q
        quat_from_axis_angle((0, 0, 1), -45.0),
    ]
)


@pytest.mark.parametrize("interpolation", ["linear", "step", "smooth"])
@pytest.mark.parametrize("loop", ["hold", "repeat", "pingpong"])
def test_rotation_track_matches_reference(interpolation, loop):
    track = track_on(lc.Node(), "rotation", ROT_TIMES, ROT_KEYS, interpolation, loop)
    local = ref.loop_time(ROT_TIMES, SAMPLES, loop)
    expected = ref.rotation_keys(ROT_TIMES, ROT_KEYS, local, interpolation)
    for t, want in zip(SAMPLES, expected, strict=True):
        got = track.value_at(t)
        assert ref.same_rotation(got, want, atol=1e-10), (t, got, want)
        assert np.linalg.norm(got) == pytest.approx(1.0, abs=1e-12)


def test_slerp_across_the_180_degree_ambiguity():
    """Keys q and nearly -q are nearly the same rotation: slerp must barely move."""
    q = quat_from_axis_angle((0, 0, 1), 30.0)
    nearly_minus_q = -quat_from_axis_angle((0, 0, 1), 32.0)
    track = track_on(lc.Node(), "rotation", [0, 1], [q, nearly_minus_q])
    for u in np.linspace(0, 1, 11):
        got = track.value_at(u)
        want = quat_from_axis_angle((0, 0, 1), 30.0 + 2.0 * u)
        assert ref.same_rotation(got, want, atol=1e-12)
        assert ref.same_rotation(got, ref.slerp(q, nearly_minus_q, u), atol=1e-12)
    # The long way round would pass through 30 + (360 - 2) / 2 = 209 degrees at u = 0.5.
    assert not ref.same_rotation(track.value_at(0.5), quat_from_axis_angle((0, 0, 1), 209.0))


def test_rotation_key_times_give_keys_exactly():
    track = track_on(lc.Node(), "rotation", ROT_TIMES, ROT_KEYS)
    for t, q in zip(ROT_TIMES, ROT_KEYS, strict=True):
        assert ref.same_rotation(track.value_at(t), q, atol=1e-15)


# -- properties ------------------------------------------------------------------------------
unit_quaternions = (
    st.lists(st.floats(-1, 1, allow_nan=False), min_size=4, max_size=4)
    .filter(lambda v: np.linalg.norm(v) > 1e-3)
    .map(lambda v: quat_normalize(v))
)


@settings(max_examples=150, deadline=None)
@given(a=unit_quaternions, b=unit_quaternions, u=st.floats(0, 1))
def test_slerp_unit_length_and_exact_endpoints(a, b, u):
    track = track_on(lc.Node(), "rotation", [0.0, 1.0], [a, b])
    assert np.linalg.norm(track.value_at(u)) == pytest.approx(1.0, abs=1e-12)
    # Key times give the stored (normalized) keys bit for bit, up to the sign that aligns them.
    for t, key in zip((0.0, 1.0), track.values, strict=True):
        got = track.value_at(t)
        assert np.array_equal(got, key) or np.array_equal(got, -key)
    assert ref.same_rotation(track.values[0], a, atol=1e-15)
    assert ref.same_rotation(track.values[1], b, atol=1e-15)
    assert ref.same_rotation(track.value_at(u), ref.slerp(a, b, u), atol=1e-9)


@settings(max_examples=150, deadline=None)
@given(a=unit_quaternions, b=unit_quaternions, c=unit_quaternions, u=st.floats(0, 3))
def test_squad_unit_length_and_matches_reference(a, b, c, u):
    track = track_on(lc.Node(), "rotation", [0.0, 1.0, 3.0], [a, b, c], "smooth")
    got = track.value_at(u)
    assert np.linalg.norm(got) == pytest.approx(1.0, abs=1e-12)
    want = ref.rotation_keys([0.0, 1.0, 3.0], [a, b, c], u, "smooth")[0]
    assert ref.same_rotation(got, want, atol=1e-8)


finite = st.floats(-1e3, 1e3, allow_nan=False)


@settings(max_examples=150, deadline=None)
@given(
    points=st.lists(st.tuples(finite, finite, finite), min_size=2, max_size=6),
    t=st.floats(-2, 10),
)
def test_linear_stays_in_the_convex_hull_of_its_segment(points, t):
    times = np.arange(len(points), dtype=float) * 1.5
    track = track_on(lc.Node(), "translation", times, points)
    got = track.value_at(t)
    local = np.clip(t, times[0], times[-1])
    i = min(int(np.searchsorted(times, local, side="right")) - 1, len(points) - 2)
    lo = np.minimum(points[i], points[i + 1]) - 1e-9
    hi = np.maximum(points[i], points[i + 1]) + 1e-9
    assert np.all(got >= lo) and np.all(got <= hi)
    np.testing.assert_allclose(got, ref.linear(times, points, t)[0], atol=1e-9)


@settings(max_examples=100, deadline=None)
@given(
    values=st.lists(st.floats(0, 100), min_size=1, max_size=6),
    t=st.floats(-50, 50),
    loop=st.sampled_from(["hold", "repeat", "pingpong"]),
)
def test_scalar_tracks_match_reference_everywhere(values, t, loop):
    times = np.cumsum(np.linspace(0.5, 1.0, len(values)))
    material = lc.PhongMaterial()
    track = track_on(material, "shininess", times, values, "linear", loop)
    want = ref.track_value(times, values, t, "linear", loop)[0, 0]
    assert track.value_at(t) == pytest.approx(want, abs=1e-9)
