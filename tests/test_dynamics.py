"""lc.dynamics: the semi-implicit Euler solver against closed forms, collisions, the bake."""

import math

import numpy as np
import pytest

import luciole as lc
from luciole.dynamics import (
    ControlledForce,
    Damping,
    DynamicsBake,
    DynamicSystem,
    Gravity,
    ParticleCollision,
    PlaneCollision,
    Spring,
)
from luciole.dynamics.contacts import overlapping_pairs
from luciole.errors import ValidationError


def test_free_fall_matches_the_discrete_closed_form_and_tends_to_the_parabola():
    dt = 0.01
    system = DynamicSystem(dt=dt)
    system.add_particle((0.0, 10.0, 0.0), (1.0, 2.0, 0.0), radius=0.1)
    system.add_force(Gravity((0.0, -9.81, 0.0)))
    for n in (1, 7, 100):
        # v_n = v0 + n g dt; x_n = x0 + n dt v0 + g dt^2 n (n + 1) / 2
        expected_y = 10.0 + n * dt * 2.0 - 9.81 * dt * dt * n * (n + 1) / 2
        y = system.positions_at(n * dt)[0, 1]
        assert y == pytest.approx(expected_y, abs=2e-6)  # the cache holds float32
        assert system.positions_at(n * dt)[0, 0] == pytest.approx(n * dt, abs=1e-6)
    t = 1.0
    parabola = 10.0 + 2.0 * t - 9.81 * t * t / 2
    # semi-implicit Euler falls ahead of the parabola by g dt t / 2
    assert system.positions_at(t)[0, 1] == pytest.approx(parabola - 9.81 * dt * t / 2, abs=1e-5)


def test_damped_motion_is_geometric():
    dt, k, m = 0.02, 0.5, 2.0
    system = DynamicSystem(dt=dt)
    system.add_particle((0.0, 0.0, 0.0), (3.0, 0.0, 0.0), mass=m)
    system.add_force(Damping(k))
    r = 1.0 - dt * k / m  # v_{n+1} = r v_n
    for n in (1, 50, 400):
        expected = dt * 3.0 * r * (1.0 - r**n) / (1.0 - r)
        assert system.positions_at(n * dt)[0, 0] == pytest.approx(expected, rel=1e-6)
    # and the continuous solution x = v0 m / k (1 - exp(-k t / m)), to O(dt)
    continuous = 3.0 * m / k * (1.0 - math.exp(-k * 8.0 / m))
    assert system.positions_at(400 * dt)[0, 0] == pytest.approx(continuous, rel=0.01)


def test_spring_oscillates_at_the_discrete_frequency_and_the_period_2_pi_sqrt_m_over_k():
    dt, k, m, a = 0.005, 40.0, 0.5, 0.2
    system = DynamicSystem(dt=dt)
    anchor = system.add_particle((0.0, 0.0, 0.0), fixed=True)
    bob = system.add_particle((1.0 + a, 0.0, 0.0), mass=m)
    system.add_force(Spring(anchor, bob, k, rest_length=1.0))
    omega = math.sqrt(k / m)
    theta = math.acos(1.0 - (omega * dt) ** 2 / 2)  # per-step phase of symplectic Euler
    # u_n = A cos(n theta) + B sin(n theta); u_0 = a, u_1 = a (1 - omega^2 dt^2)
    B = (a * (1.0 - (omega * dt) ** 2) - a * math.cos(theta)) / math.sin(theta)
    steps = np.arange(0, 600, 37)
    got = np.array([system.positions_at(n * dt)[0 + 1, 0] - 1.0 for n in steps])
    expected = a * np.cos(steps * theta) + B * np.sin(steps * theta)
    np.testing.assert_allclose(got, expected, atol=2e-6)
    assert system.positions_at(1.0)[anchor].tolist() == [0.0, 0.0, 0.0]
    # the period seen in the samples: zero crossings of u every half period
    u = np.array([system.positions_at(n * dt)[1, 0] - 1.0 for n in range(2000)])
    crossings = np.flatnonzero(np.sign(u[:-1]) != np.sign(u[1:]))
    period = 2 * np.mean(np.diff(crossings)) * dt
    assert period == pytest.approx(2 * math.pi * math.sqrt(m / k), rel=2e-3)


def test_spring_rest_length_defaults_to_the_initial_distance_and_damping_slows_it():
    system = DynamicSystem(dt=0.01)
    a = system.add_particle((0, 0, 0), fixed=True)
    b = system.add_particle((0, -2, 0))
    system.add_force(Spring(a, b, 100.0, damping=5.0))
    assert system.positions_at(2.0)[b].tolist() == pytest.approx([0, -2, 0], abs=1e-9)
    system.add_force(Gravity())
    sag = 9.81 / 100.0
    assert system.positions_at(8.0)[b, 1] == pytest.approx(-2 - sag, abs=1e-3)


def test_plane_restitution_reverses_the_normal_velocity_scaled_by_e():
    dt, e = 0.01, 0.6
    system = DynamicSystem(dt=dt)
    system.add_particle((0.0, 1.0, 0.0), (0.5, -2.0, 0.0), radius=0.25)
    system.add_collision(PlaneCollision((0, 0, 0), (0, 1, 0), restitution=e))
    # moving at -2 m/s, the sphere reaches the plane (y = 0.25) at t = 0.375; after the
    # contact step it moves up at 2 e with the same tangential speed.
    before = system.positions_at(0.50)
    after = system.positions_at(0.60)
    velocity = (after - before) / 0.10
    assert velocity[0, 1] == pytest.approx(2.0 * e, rel=1e-5)
    assert velocity[0, 0] == pytest.approx(0.5, rel=1e-5)
    assert min(system.positions_at(n * dt)[0, 1] for n in range(80)) >= 0.25 - 1e-6


def test_a_dropped_ball_rebounds_to_about_e_squared_of_its_height():
    dt, e, h = 0.001, 0.8, 1.0
    system = DynamicSystem(dt=dt)
    system.add_particle((0.0, h, 0.0), radius=0.05)
    system.add_force(Gravity((0, -9.81, 0)))
    system.add_collision(PlaneCollision((0, -0.05, 0), (0, 1, 0), restitution=e))
    heights = np.array([system.positions_at(n * dt)[0, 1] for n in range(500, 1200)])
    assert heights.max() == pytest.approx(e * e * h, rel=0.01)


def test_particle_collision_conserves_momentum_and_keeps_e_of_the_relative_speed():
    dt, e = 0.01, 0.5
    system = DynamicSystem(dt=dt)
    system.add_particle((-1.0, 0, 0), (2.0, 0, 0), mass=1.0, radius=0.2)
    system.add_particle((1.0, 0, 0), (-1.0, 0, 0), mass=3.0, radius=0.2)
    system.add_collision(ParticleCollision(restitution=e))
    late = (system.positions_at(1.5) - system.positions_at(1.4)) / 0.1
    # 1-D collision: v1' = (m1 v1 + m2 v2 + m2 e (v2 - v1)) / (m1 + m2), and v2' likewise
    m1, m2, v1, v2 = 1.0, 3.0, 2.0, -1.0
    v1_after = (m1 * v1 + m2 * v2 + m2 * e * (v2 - v1)) / (m1 + m2)
    v2_after = (m1 * v1 + m2 * v2 + m1 * e * (v1 - v2)) / (m1 + m2)
    assert late[0, 0] == pytest.approx(v1_after, rel=1e-4)
    assert late[1, 0] == pytest.approx(v2_after, rel=1e-4)
    gap = system.positions_at(1.5)[1, 0] - system.positions_at(1.5)[0, 0]
    assert gap >= 0.4 - 1e-6


def test_grid_pairs_match_all_pairs():
    rng = np.random.default_rng(3)
    x = rng.uniform(-2, 2, (700, 3))
    radius = rng.uniform(0.02, 0.12, 700)
    i, j = overlapping_pairs(x, radius)
    d = np.linalg.norm(x[:, None] - x[None], axis=2)
    a, b = np.triu_indices(700, 1)
    touching = d[a, b] < radius[a] + radius[b]
    expected = {(int(p), int(q)) for p, q in zip(a[touching], b[touching], strict=True)}
    got = {(min(int(p), int(q)), max(int(p), int(q))) for p, q in zip(i, j, strict=True)}
    assert len(got) == len(i)  # each pair once
    assert got == expected and expected


def test_frames_do_not_depend_on_render_order():
    def build():
        system = DynamicSystem(dt=1 / 60)
        rng = np.random.default_rng(0)
        system.add_particles(rng.uniform(-1, 1, (200, 3)) + (0, 2, 0), rng.normal(0, 1, (200, 3)),
                             radii=0.08)  # fmt: skip
        system.add_force(Gravity())
        system.add_collision(PlaneCollision())
        system.add_collision(ParticleCollision(0.7))
        return system

    forward, backward = build(), build()
    times = [0.0, 0.25, 0.5, 1.0 / 3.0, 1.2]
    first = {t: forward.positions_at(t) for t in times}
    second = {t: backward.positions_at(t) for t in reversed(times)}
    for t in times:
        np.testing.assert_array_equal(first[t], second[t])
    # interpolated between steps
    mid = forward.positions_at(0.5 + 0.5 / 60)
    np.testing.assert_allclose(
        mid, (forward.positions_at(0.5) + forward.positions_at(0.5 + 1 / 60)) / 2
    )


def test_a_bake_shipped_elsewhere_gives_the_same_frames():
    def build():
        system = DynamicSystem(dt=0.01)
        system.add_particles([(0, 1, 0), (0.3, 2, 0)], radii=0.1)
        system.add_force(Gravity())
        system.add_collision(PlaneCollision())
        return system

    baker = build()
    bake = baker.bake(2.0)
    assert isinstance(bake, DynamicsBake) and bake.steps == 200
    worker = build()
    worker.use_bake(bake)
    worker._step = None  # a worker never simulates the baked steps
    for t in (0.0, 0.73, 2.0):
        np.testing.assert_array_equal(worker.positions_at(t), baker.positions_at(t))
    with pytest.raises(ValidationError, match="particles"):
        DynamicSystem(dt=0.01).use_bake(bake)


def test_controlled_force_changes_the_future_only_and_replays_the_same():
    system = DynamicSystem(dt=0.01)
    system.add_particle((0, 0, 0), mass=2.0)
    push = ControlledForce()
    system.add_force(push)
    before = system.positions_at(1.0)
    assert before.tolist() == [[0.0, 0.0, 0.0]]
    push.set(0.5, (4.0, 0.0, 0.0))  # a = 2 m/s^2 from t = 0.5
    early = system.positions_at(0.5)
    late = system.positions_at(1.0)
    assert early.tolist() == [[0.0, 0.0, 0.0]]
    n = 50  # steps after the change
    assert late[0, 0] == pytest.approx(2.0 * 0.01**2 * n * (n + 1) / 2, rel=1e-5)
    fresh = DynamicSystem(dt=0.01)
    fresh.add_particle((0, 0, 0), mass=2.0)
    replay = ControlledForce()
    replay.set(0.5, (4.0, 0.0, 0.0))
    fresh.add_force(replay)
    np.testing.assert_array_equal(fresh.positions_at(1.0), late)


def test_ten_thousand_particles_step_in_numpy():
    system = DynamicSystem(dt=1 / 60)
    rng = np.random.default_rng(1)
    system.add_particles(rng.uniform(-5, 5, (10_000, 3)) + (0, 6, 0), radii=0.03)
    system.add_force(Gravity())
    system.add_collision(PlaneCollision())
    system.add_collision(ParticleCollision(0.5))
    positions = system.positions_at(0.5)
    assert positions.shape == (10_000, 3)
    # the pair separation, resolved after the plane, may push a sphere a little into it
    assert positions[:, 1].min() > 0.0


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda s: s.add_particle((0, 0, 0), mass=0), "mass"),
        (lambda s: s.add_particle((0, 0, 0), radius=-1), "radius"),
        (lambda s: s.add_particle((0, 0)), r"\(N, 3\)"),
        (lambda s: s.add_force("gravity"), "expected a Force"),
        (lambda s: s.add_collision(Gravity()), "expected a Collision"),
        (lambda s: PlaneCollision(restitution=2), r"restitution: expected a number in \[0, 1\]"),
        (lambda s: Spring(0, 0, 1.0), "two different particles"),
        (lambda s: Damping(-1), "Damping.k"),
        (lambda s: DynamicSystem(dt=0), "dt"),
    ],
)
def test_bad_input_is_a_clear_error(call, message):
    with pytest.raises(ValidationError, match=message):
        call(DynamicSystem())


def test_a_spring_to_a_missing_particle_is_named():
    system = DynamicSystem()
    system.add_particle((0, 0, 0))
    system.add_force(Spring(0, 5, 1.0))
    with pytest.raises(ValidationError, match="outside 0..0"):
        system.positions_at(1.0)


def test_the_viewer_arrows_steer_and_f5_forgets_the_steering():
    from luciole.viewer import steering

    scene = lc.Scene()
    system = DynamicSystem(dt=0.01)
    system.add_particle((0, 0, 0))
    push = ControlledForce(strength=3.0)
    system.add_force(push)
    scene.add(system)
    forces = steering.controlled_forces(scene)
    assert forces == [push]
    steering.steer(forces, 0.2, {"right", "w"})
    steering.steer(forces, 0.3, {"right"})  # unchanged: nothing recorded
    steering.steer(forces, 0.5, {"right", "up"})
    steering.steer(forces, 0.7, set())
    assert push.force_at(0.1).tolist() == [0, 0, 0]
    assert push.force_at(0.4).tolist() == [3, 0, 0]
    assert push.force_at(0.6).tolist() == [3, 3, 0]
    assert push.force_at(0.8).tolist() == [0, 0, 0]
    moved = system.positions_at(1.0)
    assert moved[0, 0] > 0 and moved[0, 1] > 0
    steering.restart(forces)
    assert push.force_at(0.6).tolist() == [0, 0, 0]
    assert system.positions_at(1.0).tolist() == [[0.0, 0.0, 0.0]]


def test_a_baked_system_pickles_with_its_cache_for_the_farm():
    import pickle

    system = DynamicSystem(dt=0.01)
    system.add_particles([(0, 1, 0), (0.3, 2, 0)], radii=0.1)
    system.add_force(Gravity())
    system.add_collision(PlaneCollision())
    system.bake(1.0)
    worker = pickle.loads(pickle.dumps(system))
    worker._step = None  # the shipped steps are not simulated again
    for t in (0.0, 0.55, 1.0):
        np.testing.assert_array_equal(worker.positions_at(t), system.positions_at(t))
