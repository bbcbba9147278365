"""Scene files: type = "points" | "emitter" | "lines" | "dynamics", arrays inline or .npy."""

import numpy as np
import pytest

import luciole as lc
from luciole.dynamics import DynamicSystem
from luciole.errors import SceneFileError

HEADER = """
[camera]
position = [0, 1, 6]
"""


def load(tmp_path, body: str):
    path = tmp_path / "scene.toml"
    path.write_text(HEADER + body)
    return lc.load_scene(path)


def test_every_kind_builds_the_api_object(tmp_path):
    positions = np.random.default_rng(0).uniform(-1, 1, (20, 3))
    np.save(tmp_path / "stars.npy", positions)
    loaded = load(
        tmp_path,
        """
[[node]]
type = "points"
name = "stars"
positions = "stars.npy"
colors = [1.0, 0.9, 0.6]
sizes = 3
shape = "circle"
blending = "additive"
object_id = 9

[[node]]
type = "emitter"
name = "fountain"
rate = 200
lifetime = 1.5
velocity = [0, 4, 0]
spread = 20
gravity = [0, -9.81, 0]
color_end = [1, 0, 0]
seed = 3

[[node]]
type = "lines"
name = "axis"
points = [[0, 0, 0], [1, 0, 0], [1, 1, 0]]
width = 2

[[node]]
type = "dynamics"
name = "balls"
dt = 0.005
material = "ruby"
particles = { positions = [[0, 2, 0], [0.5, 2.5, 0]], radii = 0.2, masses = [1, 2] }
gravity = [0, -9.81, 0]
springs = { pairs = [[0, 1]], stiffness = 50, damping = 0.5 }
planes = [{ point = [0, 0, 0], normal = [0, 1, 0], restitution = 0.8 }]
particle_collisions = 0.9
""",
    )
    scene = loaded.scene
    stars = scene.find("stars")
    np.testing.assert_allclose(stars.positions, positions.astype(np.float32))
    assert (stars.shape, stars.blending, stars.object_id) == ("circle", "additive", 9)
    fountain = scene.find("fountain")
    assert (fountain.rate, fountain.seed, fountain.spread) == (200, 3, 20)
    assert scene.find("axis").width == 2
    balls = scene.find("balls")
    assert isinstance(balls, DynamicSystem) and balls.masses.tolist() == [1, 2]
    api = DynamicSystem(dt=0.005)
    api.add_particles([(0, 2, 0), (0.5, 2.5, 0)], masses=[1, 2], radii=0.2)
    api.add_force(lc.dynamics.Gravity((0, -9.81, 0)))
    api.add_force(lc.dynamics.Spring(0, 1, 50, damping=0.5))
    api.add_collision(lc.dynamics.PlaneCollision((0, 0, 0), (0, 1, 0), 0.8))
    api.add_collision(lc.dynamics.ParticleCollision(0.9))
    np.testing.assert_array_equal(balls.positions_at(1.3), api.positions_at(1.3))


@pytest.mark.parametrize(
    ("body", "message"),
    [
        ('type = "points"\npositions = "missing.npy"', r"node\[0\]\.positions: cannot read"),
        ('type = "points"\npositions = [[0, 0]]', r"node\[0\].*\(N, 3\)"),
        ('type = "points"\npositions = [[0, 0, 0]]\nshape = "star"', r"node\[0\]\.shape"),
        ('type = "emitter"\nrate = 0\nlifetime = 1', r"node\[0\].*rate"),
        ('type = "lines"\npoints = [[0, 0, 0]]\nsegments = true', "pairs of points"),
        (
            'type = "dynamics"\nparticles = { positions = [[0, 0, 0]] }\n'
            "springs = { pairs = [[0, 3]], stiffness = 1 }",
            "outside 0..0",
        ),
    ],
)
def test_bad_values_name_the_file_and_key(tmp_path, body, message):
    with pytest.raises(SceneFileError, match=message) as info:
        load(tmp_path, "[[node]]\n" + body)
    assert "scene.toml" in str(info.value)
