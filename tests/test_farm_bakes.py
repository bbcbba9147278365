"""A farmed scene file with dynamic systems: baked once by the client, shipped to the
workers (luciole.farm.bakes); the worker functions run in this process here."""

import numpy as np

import luciole as lc
from luciole.dynamics import DynamicSystem
from luciole.farm import worker
from luciole.farm.bakes import baked_file_source
from luciole.farm.jobs import FrameItem, RenderSettings

SCENE = """
[camera]
position = [0, 1.5, 6]
target = [0, 1, 0]

[[node]]
type = "point"
position = [2, 5, 4]

[[node]]
type = "dynamics"
name = "balls"
dt = 0.01
particles = { positions = [[0, 2, 0], [0.6, 2.5, 0]], radii = 0.25 }
gravity = [0, -9.81, 0]
planes = [{ point = [0, 0, 0], normal = [0, 1, 0], restitution = 0.8 }]
"""


def scene_file(tmp_path, text=SCENE):
    path = tmp_path / "balls.toml"
    path.write_text(text)
    return str(path)


def test_the_client_bakes_and_a_worker_draws_without_simulating(tmp_path, monkeypatch):
    path = scene_file(tmp_path)
    source, data = baked_file_source(path, None, until=1.5)
    assert data is not None and "#bakes:" in source.key
    expected = lc.render(lc.load_scene(path).scene, None, 48, 36, time=1.2)

    def no_simulation(self, x, v, n):
        raise AssertionError("a worker simulated a step the client baked")

    monkeypatch.setattr(DynamicSystem, "_step", no_simulation)
    worker.clear_cache()
    items = [FrameItem(0, "frame 0", 1.2)]
    result = worker.render_chunk(source, RenderSettings(48, 36, 0), items, data)
    assert result.failure is None, result.failure
    np.testing.assert_array_equal(result.frames[0][1], expected)
    worker.clear_cache()


def test_a_scene_file_without_dynamics_ships_no_bake(tmp_path):
    path = scene_file(tmp_path, SCENE.split('[[node]]\ntype = "dynamics"')[0])
    source, data = baked_file_source(path, None, until=2.0)
    assert data is None and source.key.endswith("balls.toml")


def test_a_looping_scene_is_baked_over_its_duration(tmp_path):
    from luciole.farm.bakes import dynamics_bakes

    scene = lc.load_scene(scene_file(tmp_path)).scene
    scene.duration = 3.0
    [(path, bake)] = dynamics_bakes(scene, until=0.5)
    assert path == (1,)
    assert bake.steps == 300


def test_a_worker_draws_a_scene_files_tone_mapping(tmp_path):
    """A farmed frame of a tone-mapped file is the frame `luciole render` draws of it."""
    lights = SCENE.split('[[node]]\ntype = "dynamics"')[0]
    box = '[[node]]\ntype = "mesh"\ngeometry = { primitive = "box" }\ntranslation = [0, 1, 0]\n'
    text = lights.replace("[2, 5, 4]", "[2, 5, 4]\ndiffuse = 3") + box
    path = scene_file(tmp_path, '[render]\ntone_mapping = "aces"\n' + text)
    loaded = lc.load_scene(path)
    assert loaded.tone_mapping == "aces"
    expected = loaded.render(48, 36, time=0.5)
    untoned = loaded.render(48, 36, time=0.5, tone_mapping=None)
    assert np.abs(expected.astype(int) - untoned).max() > 10  # the file's tone mapping shows
    source, data = baked_file_source(path, None, until=1.0)
    worker.clear_cache()
    result = worker.render_chunk(
        source, RenderSettings(48, 36), [FrameItem(0, "frame 0", 0.5)], data
    )
    assert result.failure is None, result.failure
    np.testing.assert_array_equal(result.frames[0][1], expected)
    worker.clear_cache()
