"""The polling file watcher, with a fake clock."""

import os

from luciole.viewer.watch import FileWatcher


class Clock:
    def __init__(self):
        self.t = 0.0

    def __call__(self):
        return self.t

    def tick(self, dt=1.0):
        self.t += dt


def touch(path, text, mtime_ns):
    path.write_text(text)
    os.utime(path, ns=(mtime_ns, mtime_ns))


def test_change_is_reported_once_after_it_settles(tmp_path):
    f = tmp_path / "scene.toml"
    touch(f, "a = 1", 1_000_000_000)
    clock = Clock()
    w = FileWatcher([f], clock=clock)
    assert w.poll() == []
    touch(f, "a = 22", 2_000_000_000)
    clock.tick()
    assert w.poll() == []  # seen changing: wait one interval in case it is half-written
    clock.tick()
    assert w.poll() == [f.resolve()]
    clock.tick()
    assert w.poll() == []


def test_file_still_changing_is_not_reported_until_stable(tmp_path):
    f = tmp_path / "s.glsl"
    touch(f, "x", 1_000_000_000)
    clock = Clock()
    w = FileWatcher([f], clock=clock)
    for i in range(2, 6):
        touch(f, "x" * i, i * 1_000_000_000)
        clock.tick()
        assert w.poll() == []
    clock.tick()
    assert w.poll() == [f.resolve()]


def test_polls_closer_than_interval_do_not_look(tmp_path):
    f = tmp_path / "a"
    touch(f, "1", 1_000_000_000)
    clock = Clock()
    w = FileWatcher([f], interval=0.25, clock=clock)
    w.poll()
    touch(f, "22", 2_000_000_000)
    clock.tick(0.1)
    assert w.poll() == [] and w.poll() == []
    assert w.poll(force=True) == []
    assert w.poll(force=True) == [f.resolve()]


def test_atomic_rename_save_and_deletion(tmp_path):
    f = tmp_path / "scene.toml"
    touch(f, "old", 1_000_000_000)
    clock = Clock()
    w = FileWatcher([f], clock=clock)
    tmp = tmp_path / "scene.toml.tmp"
    touch(tmp, "new!", 3_000_000_000)
    os.replace(tmp, f)  # how many editors save
    clock.tick()
    w.poll()
    clock.tick()
    assert w.poll() == [f.resolve()]
    f.unlink()
    clock.tick()
    w.poll()
    clock.tick()
    assert w.poll() == [f.resolve()]  # a deleted file is a change (the reload reports it)


def test_set_paths_keeps_history_and_drops_others(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    touch(a, "1", 1_000_000_000)
    touch(b, "1", 1_000_000_000)
    clock = Clock()
    w = FileWatcher([a], clock=clock)
    w.set_paths([a, b])
    assert sorted(w.paths) == sorted([a.resolve(), b.resolve()])
    clock.tick()
    assert w.poll() == []  # adding b is not a change of b
    touch(b, "22", 2_000_000_000)
    w.set_paths([b])
    clock.tick()
    w.poll()
    clock.tick()
    assert w.poll() == [b.resolve()]
