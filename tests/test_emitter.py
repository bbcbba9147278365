"""lc.ParticleEmitter: the closed form (births, ages, motion, draws), pure data."""

import math

import numpy as np
import pytest

import luciole as lc
from luciole.errors import ValidationError
from luciole.scene.emission import alive_range, lowbias32, uniforms


def test_lowbias32_is_the_published_hash():
    # lowbias32 (Chris Wellons, "Hash Prospector"): its C definition, in Python integers
    x = np.array([0, 1, 2, 0xFFFFFFFF], dtype=np.uint32)
    expected = [_c_lowbias32(int(v)) for v in x]
    assert lowbias32(x).tolist() == expected


def _c_lowbias32(x: int) -> int:
    mask = 0xFFFFFFFF
    x ^= x >> 16
    x = (x * 0x7FEB352D) & mask
    x ^= x >> 15
    x = (x * 0x846CA68B) & mask
    x ^= x >> 16
    return x


def test_uniforms_are_uniform_and_depend_on_the_particle_alone():
    k = np.arange(100_000)
    u = uniforms(7, k, 0)
    assert u.min() >= 0.0 and u.max() < 1.0
    counts = np.histogram(u, bins=10, range=(0, 1))[0]
    assert np.all(np.abs(counts - 10_000) < 500)  # 5 sigma
    np.testing.assert_array_equal(uniforms(7, k[500:510], 0), u[500:510])
    assert not np.array_equal(uniforms(8, k[:10], 0), u[:10])
    assert not np.array_equal(uniforms(7, k[:10], 1), u[:10])


@pytest.mark.parametrize(
    ("time", "expected"),
    [(-1.0, (0, 0)), (0.0, (0, 1)), (0.25, (0, 3)), (1.0, (0, 11)), (2.5, (6, 26))],
)
def test_alive_range(time, expected):
    # rate 10/s, lifetime 2 s: particle k lives on [k / 10, k / 10 + 2)
    assert alive_range(time, 10.0, 2.0) == expected


def test_alive_range_keeps_the_newest_max_particles():
    assert alive_range(2.5, 10.0, 2.0, max_particles=5) == (21, 26)


def test_frame_follows_the_ballistic_closed_form():
    emitter = lc.ParticleEmitter(4.0, 3.0, velocity=(0, 5, 0), gravity=(0, -10, 0), size=2.0,
                                 size_end=6.0, color=(1, 0, 0), color_end=(0, 0, 1),
                                 opacity_end=0.0, translation=(1, 2, 3))  # fmt: skip
    frame = emitter.frame_at(1.0)
    assert frame.ids.tolist() == [0, 1, 2, 3, 4]
    np.testing.assert_allclose(frame.ages, [1.0, 0.75, 0.5, 0.25, 0.0])
    a = frame.ages
    np.testing.assert_allclose(frame.positions[:, 1], 2 + 5 * a - 5 * a * a)
    np.testing.assert_allclose(frame.positions[:, [0, 2]], np.tile([1.0, 3.0], (5, 1)))
    np.testing.assert_allclose(frame.sizes, 2 + 4 * a / 3)
    np.testing.assert_allclose(frame.colors[:, 0], 1 - a / 3)
    np.testing.assert_allclose(frame.colors[:, 2], a / 3)
    np.testing.assert_allclose(frame.colors[:, 3], 1 - a / 3)


def test_spread_draws_directions_uniformly_on_the_cap():
    emitter = lc.ParticleEmitter(1000.0, 1.0, velocity=(0, 0, 2), spread=30.0, seed=3)
    frame = emitter.frame_at(0.999)
    moving = frame.ages > 0.1
    v = (frame.positions[moving]) / frame.ages[moving, None]
    speed = np.linalg.norm(v, axis=1)
    np.testing.assert_allclose(speed, 2.0)
    cos_theta = v[:, 2] / speed
    assert cos_theta.min() >= math.cos(math.radians(30)) - 1e-12
    # uniform on the cap: cos(theta) uniform in [cos 30, 1]
    lo = math.cos(math.radians(30))
    assert np.mean(cos_theta) == pytest.approx((1 + lo) / 2, abs=0.01)


def test_frames_do_not_depend_on_order_or_on_the_object():
    def emitter():
        return lc.ParticleEmitter(50.0, 1.5, velocity=(1, 2, 0), spread=40, speed_spread=0.5,
                                  emit_radius=0.3, gravity=(0, -9.8, 0), seed=11)  # fmt: skip

    a, b = emitter(), emitter()
    late = a.frame_at(3.3)
    a.frame_at(0.2)
    b.frame_at(9.0)
    again = b.frame_at(3.3)
    np.testing.assert_array_equal(late.positions, again.positions)
    np.testing.assert_array_equal(a.frame_at(3.3).positions, late.positions)


def test_a_moving_emitter_leaves_each_particle_where_it_was_born():
    emitter = lc.ParticleEmitter(10.0, 5.0, velocity=(0, 0, 0))
    emitter.animate("translation", [0.0, 1.0], [(0, 0, 0), (10, 0, 0)])
    frame = emitter.frame_at(0.95)
    births = frame.ids / 10.0
    np.testing.assert_allclose(frame.positions[:, 0], 10 * births)
    emitter.evaluate_animation(0.95)
    np.testing.assert_allclose(emitter.world_position[0], 9.5)


def test_a_rotated_emitter_turns_its_velocity():
    parent = lc.Node(rotation=lc.math.quaternion.quat_from_axis_angle((0, 0, 1), 90))
    emitter = lc.ParticleEmitter(10.0, 5.0, velocity=(1, 0, 0))
    parent.add(emitter)
    frame = emitter.frame_at(1.0)
    np.testing.assert_allclose(frame.positions[0], (0, 1, 0), atol=1e-12)


def test_capacity_bounds_the_live_particles():
    emitter = lc.ParticleEmitter(33.0, 0.7, max_particles=1000)
    assert emitter.capacity == math.floor(33 * 0.7) + 1
    assert max(emitter.frame_at(t / 100).count for t in range(500)) <= emitter.capacity


def test_emitter_style_defaults_and_errors():
    emitter = lc.ParticleEmitter(1.0, 1.0, blending="additive")
    assert emitter.resolved_sort == "none"
    assert lc.ParticleEmitter(1.0, 1.0, opacity_end=0.0).resolved_sort == "back_to_front"
    with pytest.raises(ValidationError, match="ParticleEmitter.rate"):
        lc.ParticleEmitter(0.0, 1.0)
    with pytest.raises(ValidationError, match="ParticleEmitter.spread"):
        lc.ParticleEmitter(1.0, 1.0, spread=190)
    with pytest.raises(ValidationError, match="blending"):
        lc.ParticleEmitter(1.0, 1.0, blending="screen")
    with pytest.raises(ValidationError, match="seed"):
        lc.ParticleEmitter(1.0, 1.0, seed=1.5)


def test_emitter_lights_follow_and_fade_with_their_particles():
    emitter = lc.ParticleEmitter(5.0, 2.0, velocity=(0, 1, 0), spread=90, opacity_end=0.0,
                                 max_particles=8, seed=2)  # fmt: skip
    group = lc.Node(translation=(1, 0, 0))
    lights = lc.EmitterLights(emitter, diffuse=2.0)
    group.add(lights)
    scene = lc.Scene()
    scene.add(emitter, group)
    assert len(lights.lights) == emitter.capacity == 8
    lc.evaluate_scene(scene, 3.1)
    frame = emitter.frame_at(3.1)
    on = [light for light in lights.lights if light.enabled]
    assert len(on) == frame.count == 8
    for row, k in enumerate(frame.ids):
        light = lights.lights[k % 8]
        np.testing.assert_allclose(light.world_position, frame.positions[row])
        np.testing.assert_allclose(light.diffuse, 2.0 * frame.colors[row, 3])
    lc.evaluate_scene(scene, 0.05)
    assert sum(light.enabled for light in lights.lights) == 1
    with pytest.raises(ValidationError, match="max_particles <= 256"):
        lc.EmitterLights(lc.ParticleEmitter(1000.0, 1.0))


def test_spring_lines_follow_the_particles():
    from luciole import dynamics

    system = dynamics.DynamicSystem(dt=0.01)
    system.add_particles([(0, 0, 0), (1, 0, 0), (2, 0, 0)], fixed=[True, False, False])
    system.add_force(dynamics.Spring([0, 1], [1, 2], 20.0))
    system.add_force(dynamics.Gravity())
    lines = dynamics.SpringLines(system)
    system.add(lines)
    scene = lc.Scene()
    scene.add(system)
    lc.evaluate_scene(scene, 0.7)
    x = system.positions_at(0.7)
    np.testing.assert_allclose(lines.points, x[[0, 1, 1, 2]].astype(np.float32))
