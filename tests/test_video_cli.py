"""``luciole video``: formats, defaults, resume and error messages through the command line."""

from __future__ import annotations

from pathlib import Path

import imageio.v3 as iio
import numpy as np
import pytest
from typer.testing import CliRunner

from cli_helpers import flat, run_cli, write_scene
from luciole.io.images import read_png
from luciole.io.scene_file import load_scene

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"

STILL_SCENE = """
[render]
size = "32x24"
[camera]
position = [0, 0, 4]
[[node]]
type = "mesh"
geometry = { primitive = "sphere", radius = 1 }
material = { ambient = 0.1, diffuse = 1, specular = 0.5, shininess = 16 }
[[node]]
type = "point"
position = [2, 1, 3]
"""


def run(*args) -> tuple[int, str]:
    """``luciole video *args``: the exit code and the flattened output."""
    result = run_cli(CliRunner(), "video", *args)
    return result.exit_code, flat(result.output)


@pytest.fixture
def still(tmp_path) -> Path:
    return write_scene(tmp_path, "still.toml", STILL_SCENE)


def test_mp4_with_explicit_duration(still, tmp_path):
    code, out = run(still, "-o", tmp_path / "out" / "still.mp4", "--fps", 10, "--duration", 0.6)
    assert code == 0, out
    assert "wrote" in out and "6 frames" in out and "32x24 at 10 fps" in out
    assert "ETA" not in out  # no progress bar when the output is not a terminal
    assert iio.imread(tmp_path / "out" / "still.mp4").shape == (6, 24, 32, 3)


def test_gif_with_size_override(still, tmp_path):
    code, out = run(still, "-o", tmp_path / "a.gif", "--duration", 0.25, "--fps", 8,
                    "--size", "20x10")  # fmt: skip
    assert code == 0, out
    assert iio.imread(tmp_path / "a.gif").shape[:3] == (2, 10, 20)


def test_png_sequence_resumes_and_quiet_prints_nothing(still, tmp_path):
    frames = tmp_path / "frames"
    code, out = run(still, "-o", f"{frames}/", "--duration", 0.5, "--fps", 8, "-q")
    assert (code, out) == (0, "")
    assert len(list(frames.glob("frame_*.png"))) == 4
    (frames / "frame_00002.png").unlink()
    code, out = run(still, "-o", f"{frames}/", "--duration", 0.5, "--fps", 8)
    assert code == 0 and "4 frames, 3 already complete" in out
    code, out = run(still, "-o", f"{frames}/", "--duration", 0.5, "--fps", 12)
    assert code == 1 and "another export" in out and "--overwrite" in out
    code, out = run(still, "-o", f"{frames}/", "--duration", 0.5, "--fps", 12, "--overwrite")
    assert code == 0 and "already complete" not in out


@pytest.mark.parametrize(
    ("option", "value"),
    [("--fps", "0"), ("--fps", "-30"), ("--fps", "nan"), ("--duration", "0"),
     ("--duration", "-1"), ("--duration", "inf"), ("--start", "nan")],
)  # fmt: skip
def test_bad_numbers_are_usage_errors_naming_the_option(still, tmp_path, option, value):
    code, out = run(still, "-o", tmp_path / "x.mp4", option, value)
    assert code == 2
    assert f"Invalid value for '{option}'" in out
    assert not (tmp_path / "x.mp4").exists()


def test_unknown_extension_lists_supported_formats(still, tmp_path):
    code, out = run(still, "-o", tmp_path / "x.avi", "--duration", 1)
    assert code == 1
    assert "unknown extension '.avi'" in out and ".mp4" in out and ".gif" in out
    assert "%05d.png" in out


def test_still_scene_needs_a_duration(still, tmp_path):
    code, out = run(still, "-o", tmp_path / "x.mp4")
    assert code == 1 and "--duration" in out


def test_odd_mp4_size_is_explained(still, tmp_path):
    code, out = run(still, "-o", tmp_path / "x.mp4", "--duration", 1, "--size", "33x24")
    assert code == 1 and "even width and height" in out


def test_exercise5_frames_equal_single_renders(tmp_path):
    """The example's frames at k / fps, through the CLI, equal one render each."""
    scene_file = EXAMPLES / "exercise5.toml"
    if not scene_file.exists():
        pytest.skip("examples/exercise5.toml not written yet")
    code, out = run(scene_file, "-o", tmp_path / "f_%03d.png", "--size", "48x27", "--samples",
                    0, "--fps", 2, "-q")  # fmt: skip
    assert code == 0, out
    loaded = load_scene(scene_file)
    frames = sorted(tmp_path.glob("f_*.png"))
    assert len(frames) == 8  # 4 s loop at 2 frames/s, end excluded
    for k, path in enumerate(frames):
        expected = loaded.render(48, 27, time=k / 2, samples=0)
        assert np.array_equal(read_png(path), expected), path.name
