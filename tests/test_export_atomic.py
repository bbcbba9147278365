"""Exports never destroy what was there: MP4/GIF published only when finished, no scene file
overwritten by its own output, ``-o DIR.with.dots/`` taken as a PNG folder."""

from __future__ import annotations

from pathlib import Path

import imageio.v3 as iio
import numpy as np
import pytest
from typer.testing import CliRunner

import luciole as lc
from cli_helpers import flat, run_cli, write_scene
from luciole.errors import ExportError, ValidationError
from luciole.io.export import export_video
from luciole.io.video import GifWriter, Mp4Writer, partial_path
from test_export import H, W, sweep_scene

SCENE = """
[render]
size = "32x24"
[camera]
position = [0, 0, 4]
[[node]]
type = "mesh"
geometry = { primitive = "sphere", radius = 1 }
[[node]]
type = "point"
position = [2, 1, 3]
"""


@pytest.fixture(scope="module")
def renderer():
    with lc.Renderer(W, H) as shared:
        yield shared


class FailingAt:
    """Wraps a renderer; ``draw`` raises like an animation value going out of range."""

    def __init__(self, renderer, time: float):
        self._renderer, self._time = renderer, time

    def __getattr__(self, name):
        return getattr(self._renderer, name)

    def draw(self, scene, camera, *, time):
        if time >= self._time:
            raise ValidationError(f"PointLight.linear: expected >= 0, got -1.0 (at t = {time})")
        return self._renderer.draw(scene, camera, time=time)


@pytest.mark.parametrize("name", ["movie.mp4", "movie.gif"])
def test_failed_export_keeps_the_old_file_and_names_the_partial_one(tmp_path, renderer, name):
    scene, camera = sweep_scene()
    path = tmp_path / name
    export_video(scene, camera, path, fps=4.0, duration=1.0, renderer=renderer)
    good = path.read_bytes()
    with pytest.raises(ValidationError) as caught:
        export_video(scene, camera, path, fps=10.0, duration=2.0,
                     renderer=FailingAt(renderer, 1.1))  # fmt: skip
    message = str(caught.value)
    assert "got -1.0" in message and f"{path} was left as it was" in message
    assert str(partial_path(path)) in message and "11 frames written" in message
    assert path.read_bytes() == good  # untouched
    assert len(iio.imread(partial_path(path))) == 11  # the partial one decodes (t = 0 .. 1.0)
    assert not list(tmp_path.glob(".*.tmp"))


def test_interrupted_mp4_leaves_the_target_alone(tmp_path, renderer):
    scene, camera = sweep_scene()
    path = tmp_path / "cut.mp4"

    def interrupt(done, total):
        if done >= 3:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        export_video(scene, camera, path, fps=30.0, renderer=renderer, progress=interrupt)
    assert not path.exists()
    assert 3 <= len(iio.imread(partial_path(path))) < 60  # closed, playable


def test_ffmpeg_failure_deletes_its_temporary_and_keeps_the_old_file(tmp_path):
    path = tmp_path / "bad.mp4"
    path.write_bytes(b"old movie")
    writer = Mp4Writer(path, W, H, 30, preset="no-such-preset")
    with pytest.raises(ExportError, match="left as it was"):
        for k in range(1000):  # until the pipe to the dead ffmpeg breaks
            writer.write(k, np.zeros((H, W, 3), np.uint8))
        writer.close()
    assert path.read_bytes() == b"old movie"
    assert not list(tmp_path.glob(".*.tmp")) and not partial_path(path).exists()


def test_writer_in_a_failing_with_block_publishes_nothing(tmp_path):
    path = tmp_path / "w.gif"
    with pytest.raises(RuntimeError), GifWriter(path, W, H, 10) as writer:
        writer.write(0, np.zeros((H, W, 3), np.uint8))
        raise RuntimeError("the caller failed")
    assert not path.exists() and partial_path(path).exists()


# -- the command line --------------------------------------------------------------------------
def cli(*args):
    result = run_cli(CliRunner(), *args)
    return result.exit_code, flat(result.output)


@pytest.mark.parametrize("command", ["render", "video"])
def test_output_over_the_scene_file_is_refused(tmp_path, command):
    name = "scene.png" if command == "render" else "scene.mp4"
    scene = write_scene(tmp_path, name, SCENE)  # TOML under an image name
    before = scene.read_bytes()
    code, out = cli(command, scene, "-o", scene)
    assert code == 1 and "scene file being read" in out and "Traceback" not in out
    assert scene.read_bytes() == before


def test_output_folder_with_a_dot_in_its_name(tmp_path):
    scene = write_scene(tmp_path, "s.toml", SCENE)
    code, out = cli("video", scene, "-o", f"{tmp_path / 'take.2'}/", "--fps", 4, "--duration", 0.5)
    assert code == 0, out
    assert sorted(p.name for p in Path(tmp_path, "take.2").glob("*.png")) == [
        "frame_00000.png",
        "frame_00001.png",
    ]
