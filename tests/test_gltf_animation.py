"""glTF node animations as luciole tracks, sampled against the glTF 2.0 formulas
(Appendix C: LINEAR, STEP, CUBICSPLINE; slerp for rotations, normalized splines)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import luciole as lc
from gltf_builder import GltfBuilder

TIMES = np.array([0.5, 1.0, 2.0, 3.5])
TRANSLATIONS = np.array([[0, 0, 0], [1, 2, 0], [1, -1, 3], [4, 0, 1]], float)
ANGLES = np.radians([0.0, 80.0, 170.0, 300.0])  # about a tilted axis
AXIS = np.array([1.0, 2.0, 2.0]) / 3.0
ROTATIONS = np.array([[*(AXIS * math.sin(a / 2)), math.cos(a / 2)] for a in ANGLES])
ROTATIONS[2] *= -1  # the same rotation written the other way round: slerp takes the short arc
SCALES = np.array([[1, 1, 1], [2, 1, 1], [2, 3, 1], [0.5, 0.5, 0.5]], float)


def f32(array):
    """The values as the file stores them (float32)."""
    return np.asarray(array, np.float32).astype(np.float64)


TRANSLATIONS, ROTATIONS, SCALES = f32(TRANSLATIONS), f32(ROTATIONS), f32(SCALES)


def spline_keys(values, seed):
    """(in-tangent, value, out-tangent) triples, the CUBICSPLINE output layout."""
    rng = np.random.default_rng(seed)
    a, b = f32(rng.normal(size=values.shape)), f32(rng.normal(size=values.shape))
    return a, b, np.stack([a, values, b], axis=1).reshape(-1, values.shape[1])


def spec_lerp(times, values, t):
    if t <= times[0]:
        return values[0]
    if t >= times[-1]:
        return values[-1]
    k = np.searchsorted(times, t, side="right") - 1
    u = (t - times[k]) / (times[k + 1] - times[k])
    return (1 - u) * values[k] + u * values[k + 1]


def spec_step(times, values, t):
    k = max(np.searchsorted(times, t, side="right") - 1, 0)
    return values[k]


def spec_slerp(times, values, t):
    """glTF's slerp: a dot product below 0 negates the second key (the shorter arc)."""
    if t <= times[0]:
        return values[0]
    if t >= times[-1]:
        return values[-1]
    k = np.searchsorted(times, t, side="right") - 1
    u = (t - times[k]) / (times[k + 1] - times[k])
    a, b = values[k], values[k + 1]
    d = np.dot(a, b)
    if d < 0:
        b, d = -b, -d
    theta = math.acos(min(d, 1.0))
    return (math.sin((1 - u) * theta) * a + math.sin(u * theta) * b) / math.sin(theta)


def spec_cubic(times, values, a, b, t, unit=False):
    """glTF's Hermite: (2t^3-3t^2+1)v_k + td(t^3-2t^2+t)b_k + (-2t^3+3t^2)v_k+1 +
    td(t^3-t^2)a_k+1."""
    if t <= times[0]:
        p = values[0]
    elif t >= times[-1]:
        p = values[-1]
    else:
        k = np.searchsorted(times, t, side="right") - 1
        td = times[k + 1] - times[k]
        s = (t - times[k]) / td
        p = (
            (2 * s**3 - 3 * s**2 + 1) * values[k]
            + td * (s**3 - 2 * s**2 + s) * b[k]
            + (-2 * s**3 + 3 * s**2) * values[k + 1]
            + td * (s**3 - s**2) * a[k + 1]
        )
    return p / np.linalg.norm(p) if unit else p


def same_rotation(q, expected):
    assert min(np.abs(q - expected).max(), np.abs(q + expected).max()) < 1e-6, (q, expected)


@pytest.fixture(scope="module")
def animated(tmp_path_factory):
    """Three nodes: LINEAR, STEP and CUBICSPLINE channels on translation, rotation, scale."""
    builder = GltfBuilder()
    nodes = [builder.node(name=name) for name in ("linear", "step", "cubic")]
    ta, tb, t_out = spline_keys(TRANSLATIONS, 1)
    ra, rb, r_out = spline_keys(ROTATIONS, 2)
    sa, sb, s_out = spline_keys(SCALES, 3)
    channels = []
    for node, mode in zip(nodes, ("LINEAR", "STEP"), strict=False):
        channels += [
            (node, "translation", TIMES, TRANSLATIONS, mode),
            (node, "rotation", TIMES, ROTATIONS, mode),
            (node, "scale", TIMES, SCALES, mode),
        ]
    channels += [
        (nodes[2], "translation", TIMES, t_out, "CUBICSPLINE"),
        (nodes[2], "rotation", TIMES, r_out, "CUBICSPLINE"),
        (nodes[2], "scale", TIMES, s_out, "CUBICSPLINE"),
    ]
    builder.animation(channels, name="all three")
    builder.animation(
        [(nodes[0], "translation", [0.0, 1.0], [[0, 0, 0], [9, 9, 9]], "LINEAR")],
        name="conflicting",
    )
    path = builder.save_glb(tmp_path_factory.mktemp("anim") / "anim.glb")
    tangents = {"translation": (ta, tb), "rotation": (ra, rb), "scale": (sa, sb)}
    return path, nodes, tangents


SAMPLE_TIMES = [0.0, 0.5, 0.6, 0.99, 1.0, 1.3, 1.75, 2.0, 2.9, 3.5]


def test_linear_step_and_cubicspline_follow_the_specification(animated):
    path, indices, tangents = animated
    with pytest.warns(lc.io.gltf.GltfWarning, match=r"animations\[1\].*animated already"):
        model = lc.load_gltf(path, loop=False)
    linear, step, cubic = (model.nodes[i] for i in indices)
    for t in SAMPLE_TIMES:
        lc.evaluate_scene(model.scene, t)
        np.testing.assert_allclose(linear.translation, spec_lerp(TIMES, TRANSLATIONS, t), atol=1e-6)
        np.testing.assert_allclose(linear.scale, spec_lerp(TIMES, SCALES, t), atol=1e-6)
        same_rotation(linear.rotation, spec_slerp(TIMES, ROTATIONS, t))
        np.testing.assert_allclose(step.translation, spec_step(TIMES, TRANSLATIONS, t), atol=1e-6)
        same_rotation(step.rotation, spec_step(TIMES, ROTATIONS, t))
        np.testing.assert_allclose(step.scale, spec_step(TIMES, SCALES, t), atol=1e-6)
        for prop, values in (("translation", TRANSLATIONS), ("scale", SCALES)):
            a, b = tangents[prop]
            np.testing.assert_allclose(
                getattr(cubic, prop), spec_cubic(TIMES, values, a, b, t), atol=1e-5
            )
        a, b = tangents["rotation"]
        same_rotation(cubic.rotation, spec_cubic(TIMES, ROTATIONS, a, b, t, unit=True))
    assert [a.name for a in model.animations] == ["all three", "conflicting"]
    assert model.animations[0].duration == 3.5 and len(model.animations[0].tracks) == 9
    assert model.animations[1].tracks == []  # its only channel was taken


def test_a_wrong_formula_is_caught(animated):
    """The comparison above can fail: linear interpolation is not the spline."""
    path, indices, tangents = animated
    model = lc.load_gltf(path, loop=False, animation=0)
    cubic = model.nodes[indices[2]]
    lc.evaluate_scene(model.scene, 1.3)
    assert np.abs(cubic.translation - spec_lerp(TIMES, TRANSLATIONS, 1.3)).max() > 0.05
    a, b = tangents["translation"]
    swapped = spec_cubic(TIMES, TRANSLATIONS, b, a, 1.3)  # in- and out-tangents exchanged
    assert np.abs(cubic.translation - swapped).max() > 0.05


def test_clips_loop_at_their_own_length(tmp_path):
    builder = GltfBuilder()
    a, b = builder.node(name="a"), builder.node(name="b")
    builder.animation(
        [
            (a, "translation", [1.0, 2.0], [[0, 0, 0], [2, 0, 0]], "LINEAR"),
            (b, "translation", [0.0, 4.0], [[0, 0, 0], [0, 4, 0]], "LINEAR"),
        ],
        name="clip",
    )
    model = lc.load_gltf(builder.save_glb(tmp_path / "loop.glb"))
    na, nb = model.nodes
    expected_a = {0.5: 0.0, 1.5: 1.0, 3.0: 2.0, 4.5: 0.0, 5.5: 1.0, 7.0: 2.0}
    for t, x in expected_a.items():  # before the first key: the first value; after: the last
        lc.evaluate_scene(model.scene, t)
        assert na.translation[0] == pytest.approx(x), t
        assert nb.translation[1] == pytest.approx(t % 4.0), t
    assert lc.animation_duration(model.scene) == 4.0


def test_selecting_animations_and_zero_scale(tmp_path):
    builder = GltfBuilder()
    node = builder.node(name="blink")
    builder.animation([(node, "scale", [0, 1], [[1, 1, 1], [0, 0, 0]], "STEP")], name="hide")
    builder.animation([(node, "translation", [0, 1], [[0, 0, 0], [1, 0, 0]], "LINEAR")])
    path = builder.save_glb(tmp_path / "sel.glb")
    assert [len(a.tracks) for a in lc.load_gltf(path).animations] == [1, 1]
    model = lc.load_gltf(path, animation="hide")
    lc.evaluate_scene(model.scene, 0.99)
    np.testing.assert_allclose(model.nodes[0].scale, 1.0)
    lc.evaluate_scene(model.scene, 1.0)  # Blender's hiding trick: scale 0, kept just above it
    np.testing.assert_allclose(model.nodes[0].scale, 1e-6)
    assert lc.load_gltf(path, animation=None).animations == []
    assert [a.name for a in lc.load_gltf(path, animation=1).animations] == ["animation1"]
    with pytest.raises(lc.ValidationError, match=r"sel\.glb: animations: no animation named"):
        lc.load_gltf(path, animation="walk")


def test_cubicspline_clips_hold_before_and_after_their_keys(tmp_path):
    builder = GltfBuilder()
    a, b = builder.node(name="a"), builder.node(name="b")
    values = np.array([[1, 0, 0], [2, 0, 0]], float)
    tangents = np.array([[5, 5, 5], [-5, -5, -5]], float)  # large, unused outside the keys
    keys = np.stack([tangents, values, tangents], 1).reshape(-1, 3)
    builder.animation(
        [
            (a, "translation", [1.0, 2.0], keys, "CUBICSPLINE"),
            (b, "translation", [0.0, 3.0], [[0, 0, 0], [0, 3, 0]], "LINEAR"),
        ]
    )
    model = lc.load_gltf(builder.save_glb(tmp_path / "hold.glb"))
    for t, x in ((0.0, 1.0), (0.5, 1.0), (0.99, 1.0), (2.0, 2.0), (2.5, 2.0), (3.0, 2.0)):
        lc.evaluate_scene(model.scene, t)
        np.testing.assert_allclose(model.nodes[a].translation, (x, 0, 0), atol=1e-12)
    lc.evaluate_scene(model.scene, 1.5)  # inside: the spline, with the file's tangents
    expected = spec_cubic(np.array([1.0, 2.0]), values, tangents, tangents, 1.5)
    np.testing.assert_allclose(model.nodes[a].translation, expected, atol=1e-6)
