"""Large scene files: linear-time loading (no per-key re-derivation) and a documented limit."""

from __future__ import annotations

import time

import numpy as np
import pytest

import luciole as lc
from luciole.animation import interpolation
from luciole.animation.track import Track
from luciole.errors import SceneFileError
from luciole.io.scene_file import MAX_SCENE_FILE_BYTES, load_scene, loads_scene


def test_keys_added_one_by_one_are_derived_once_and_equal_a_bulk_track(monkeypatch):
    calls = []
    real = interpolation.catmull_rom_tangents
    monkeypatch.setattr(interpolation, "catmull_rom_tangents",
                        lambda *a: calls.append(1) or real(*a))  # fmt: skip
    rng = np.random.default_rng(5)
    times, values = np.arange(3000) * 0.1, rng.uniform(0, 2, 3000)
    light = lc.PointLight()
    one_by_one = Track(light, "linear", interpolation="smooth")
    for t, v in zip(times[::-1][:10], values[::-1][:10], strict=True):  # some out of order
        one_by_one.add_key(t, v)
    for t, v in zip(times[:-10], values[:-10], strict=True):
        one_by_one.add_key(t, v)
    bulk = Track(light, "linear", times, values, interpolation="smooth")
    assert calls == []  # nothing derived while keys are added
    samples = rng.uniform(0, 300, 200)
    assert [one_by_one.value_at(t) for t in samples] == [bulk.value_at(t) for t in samples]
    assert len(calls) == 2  # once per track, at the first evaluation
    assert np.array_equal(one_by_one.times, times) and np.array_equal(one_by_one.values, values)


def test_a_long_animation_table_loads_in_linear_time():
    def file(n: int) -> str:
        times = ", ".join(str(k) for k in range(n))
        values = ", ".join(f"[{k % 7}, 0, 1]" for k in range(n))
        return (f'[[node]]\nname = "p"\ntype = "point"\n[[animation]]\nnode = "p"\n'
                f'property = "position"\ntimes = [{times}]\nvalues = [{values}]\n')  # fmt: skip

    def seconds(n: int) -> float:
        start = time.perf_counter()
        loaded = loads_scene(file(n))
        assert len(loaded.scene.find("p").track("position")) == n
        return time.perf_counter() - start

    seconds(500)  # warm-up
    small, large = seconds(2000), seconds(16000)
    assert large < 16 * small + 0.5  # 8x the keys: about 8x the time (it was 64x)


def test_an_error_in_a_long_table_still_names_its_key():
    times = ", ".join(str(k) for k in range(100))
    values = ", ".join("-1" if k == 73 else "0.5" for k in range(100))
    text = (f'[[node]]\nname = "p"\ntype = "point"\n[[animation]]\nnode = "p"\n'
            f'property = "linear"\ntimes = [{times}]\nvalues = [{values}]\n')  # fmt: skip
    with pytest.raises(SceneFileError, match=r"s.toml: animation\[0\].values\[73\]: "):
        loads_scene(text, path="s.toml")
    text = text.replace("times = [0, 1, 2", "times = [0, 2, 1")
    with pytest.raises(SceneFileError, match=r"animation\[0\].times\[2\]: .*strictly increasing"):
        loads_scene(text.replace("-1", "0.5"), path="s.toml")


def test_files_past_the_limit_are_refused_before_reading(tmp_path):
    path = tmp_path / "huge.toml"
    with path.open("wb") as stream:
        stream.truncate(MAX_SCENE_FILE_BYTES + 1)  # sparse: nothing is written
    start = time.perf_counter()
    with pytest.raises(SceneFileError, match=r"huge.toml: the scene file is 10.0 MB, more than"):
        load_scene(path)
    assert time.perf_counter() - start < 0.5
    small = tmp_path / "small.toml"
    small.write_text('[[node]]\ntype = "group"\n' * 50)
    with pytest.raises(SceneFileError, match="max_bytes=None"):
        load_scene(small, max_bytes=100)
    assert load_scene(small, max_bytes=None).scene is not None
