"""Frames kept on a signal: ``luciole video`` stopped by SIGTERM, SIGHUP or SIGKILL, sent for
real to a real ``python -m luciole`` process, leaves ``NAME.partial.EXT`` visible and
decodable; SIGTERM and SIGHUP say so and exit 143 and 129; the next export replaces an
earlier partial file and says so."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
import warnings

import imageio.v3 as iio
import numpy as np
import pytest
from typer.testing import CliRunner

from cli_helpers import flat, run_cli, write_scene
from luciole.cli.signals import Terminated, exit_status, signals_as_interrupts
from luciole.errors import ExportWarning
from luciole.io.video import GifWriter, Mp4Writer, partial_path

pytestmark = pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals")

# A light circling a sphere: every frame differs, so the MP4 grows from its first frames.
SCENE = """
[scene]
duration = 600.0
[render]
size = "128x96"
[camera]
position = [0, 0, 4]
[[node]]
type = "mesh"
geometry = { primitive = "sphere", radius = 1 }
[[node]]
type = "point"
name = "lamp"
position = [2, 1, 3]
[[animation]]
node = "lamp"
property = "translation"
times = [0, 1, 2]
values = [[3, 0, 3], [-3, 0, 3], [3, 0, 3]]
"""


def _start_export(tmp_path, name: str) -> tuple[subprocess.Popen, object]:
    scene = write_scene(tmp_path, "scene.toml", SCENE)
    output = tmp_path / "out" / name
    process = subprocess.Popen(
        [sys.executable, "-m", "luciole", "video", scene, "-o", output, "--fps", "30",
         "--samples", "0"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=tmp_path,
    )  # fmt: skip
    return process, output


def _wait_for_frames(process, path, timeout: float = 120.0) -> None:
    """Wait until the partial file of ``path`` holds data: frames were written to it (ffmpeg
    writes the MP4's first bytes once it has a frame; each GIF frame is flushed)."""
    partial = partial_path(path)
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if process.poll() is not None:
            pytest.fail(f"the export ended early: {process.communicate()}")
        if partial.exists() and partial.stat().st_size > 0:
            time.sleep(0.5)  # a few frames more
            return
        time.sleep(0.05)
    process.kill()
    pytest.fail(f"{partial} did not grow in {timeout} s")


def _decoded(path, timeout: float = 60.0):
    """The frames of ``path``, retried while a detached ffmpeg may still be finishing it."""
    deadline = time.monotonic() + timeout
    while True:
        try:
            return iio.imread(path)
        except Exception:
            if time.monotonic() > deadline:
                raise
            time.sleep(0.2)


@pytest.mark.parametrize(
    ("sig", "name", "status"),
    [(signal.SIGTERM, "movie.mp4", 143), (signal.SIGHUP, "movie.gif", 129)],
)  # fmt: skip
def test_sigterm_and_sighup_keep_the_frames_and_say_where(tmp_path, sig, name, status):
    process, output = _start_export(tmp_path, name)
    _wait_for_frames(process, output)
    process.send_signal(sig)
    out, err = process.communicate(timeout=120)
    assert process.returncode == status, err
    message = flat(err)
    assert f"stopped by {sig.name}" in message, message
    assert f"are in {partial_path(output)}" in message and "was not written" in message
    assert "Traceback" not in err
    frames = _decoded(partial_path(output))
    assert len(frames) >= 1 and frames.shape[1:] == (96, 128, 3)
    assert not output.exists()
    assert not list(output.parent.glob(".*.tmp"))


@pytest.mark.parametrize("name", ["movie.mp4", "movie.gif"])
def test_sigkill_leaves_a_visible_decodable_partial_file_replaced_next_time(tmp_path, name):
    process, output = _start_export(tmp_path, name)
    _wait_for_frames(process, output)
    process.kill()  # SIGKILL: no handler runs, no finally
    process.communicate(timeout=60)
    assert process.returncode == -signal.SIGKILL
    partial = partial_path(output)
    assert partial.exists() and not list(output.parent.glob(".*.tmp"))
    # ffmpeg runs in its own session: it sees its input close and finishes the MP4; the
    # GIF is flushed frame by frame (a decoder reads it without its trailer).
    assert len(_decoded(partial)) >= 1

    # The next export to the same name finds it, says so, and replaces it.
    result = run_cli(
        CliRunner(), "video", tmp_path / "scene.toml", "-o", output, "--fps", 4,
        "--duration", 0.5, "--size", "32x24", "--samples", 0,
    )  # fmt: skip
    assert result.exit_code == 0, result.output
    message = flat(result.output)
    assert f"{partial}: an earlier unfinished export of {name} was found and replaced" in message
    assert len(iio.imread(output)) == 2 and not partial.exists()


@pytest.mark.parametrize("writer_class", [Mp4Writer, GifWriter])
def test_the_unfinished_file_is_the_partial_one_from_the_first_frame(tmp_path, writer_class):
    path = tmp_path / f"clip.{writer_class.kind}"
    writer = writer_class(path, 32, 24, 10)
    frame = np.full((24, 32, 3), 90, np.uint8)
    writer.write(0, frame)
    assert partial_path(path).exists() and not path.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == [partial_path(path).name]
    writer.close()
    assert path.exists() and not partial_path(path).exists()


def test_a_replaced_partial_file_is_warned_about(tmp_path):
    path = tmp_path / "clip.gif"
    partial_path(path).write_bytes(b"frames of an earlier run")
    with pytest.warns(ExportWarning, match="earlier unfinished export of clip.gif"):
        writer = GifWriter(path, 32, 24, 10)
    writer.close()
    assert not partial_path(path).exists()  # no frame written: nothing left behind
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        GifWriter(path, 32, 24, 10).close()  # none found this time: no warning


def test_signals_raise_terminated_inside_the_block_only():
    before = signal.getsignal(signal.SIGTERM)
    with pytest.raises(Terminated) as caught, signals_as_interrupts():
        os.kill(os.getpid(), signal.SIGTERM)
        time.sleep(5)  # the handler raises before this ends
    assert exit_status(caught.value) == 143 and isinstance(caught.value, KeyboardInterrupt)
    assert exit_status(KeyboardInterrupt()) == 130
    assert signal.getsignal(signal.SIGTERM) is before
