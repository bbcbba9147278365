"""A PNG sequence the disk cannot hold is refused after its first frame, with the estimate
(from that frame's size) and the free space in the message."""

from __future__ import annotations

import shutil
from collections import namedtuple

import pytest
from typer.testing import CliRunner

import luciole as lc
from cli_helpers import flat, run_cli, write_scene
from luciole.errors import ExportError
from luciole.io.export import export_video
from test_export import H, W, sweep_scene

Usage = namedtuple("Usage", "total used free")


@pytest.fixture
def tiny_disk(monkeypatch):
    """A disk with 20 kB free, as luciole.io.video sees it."""
    real = shutil.disk_usage

    def disk_usage(path):
        return Usage(real(path).total, real(path).used, 20_000)

    monkeypatch.setattr("luciole.io.video.shutil.disk_usage", disk_usage)


def test_a_sequence_larger_than_the_free_space_stops_after_one_frame(tmp_path, tiny_disk):
    scene, camera = sweep_scene()
    with lc.Renderer(W, H) as renderer, pytest.raises(ExportError) as caught:
        export_video(scene, camera, tmp_path / "frames/", fps=60, duration=4.0,
                     renderer=renderer)  # fmt: skip
    message = str(caught.value)
    assert "the 239 frames left need about" in message and "20.0 kB is free" in message
    assert "frame_00000.png" in message and "resumes" in message
    assert len(list((tmp_path / "frames").glob("*.png"))) <= 2  # stopped at once


def test_the_command_line_says_so_and_an_export_that_fits_runs(tmp_path, tiny_disk):
    scene = write_scene(
        tmp_path, "s.toml", '[render]\nsize = "16x8"\n[camera]\nposition = [0, 0, 4]\n'
    )
    result = run_cli(CliRunner(), "video", scene, "-o", f"{tmp_path / 'big'}/", "--fps", 50,
                     "--duration", 20)  # fmt: skip
    assert result.exit_code == 1 and "is free on that disk" in flat(result.output)
    result = run_cli(CliRunner(), "video", scene, "-o", f"{tmp_path / 'small'}/", "--fps", 2,
                     "--duration", 1)  # fmt: skip
    assert result.exit_code == 0, result.output
    assert len(list((tmp_path / "small").glob("*.png"))) == 2
