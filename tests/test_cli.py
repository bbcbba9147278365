"""The ``luciole`` command line: exit codes, messages, and small real renders."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import luciole
from cli_helpers import flat, run_cli, write_scene
from luciole.io.images import read_png

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "practical6.toml"

SMALL_SCENE = """
[scene]
background = [0.2, 0.4, 0.6]
[render]
size = "32x24"
[camera]
position = [0, 0, 4]
[[node]]
type = "mesh"
geometry = { primitive = "sphere", radius = 1 }
material = { ambient = 0, diffuse = 1, specular = 0, shininess = 1 }
[[node]]
type = "directional"
direction = [0, 0, -1]
diffuse = [1, 0.5, 0]
"""


@pytest.fixture
def runner():
    return CliRunner()


@pytest.fixture
def small_scene(tmp_path) -> Path:
    return write_scene(tmp_path, "small.toml", SMALL_SCENE)


# -- no GPU needed -----------------------------------------------------------------------------
def test_version(runner):
    result = run_cli(runner, "--version")
    assert result.exit_code == 0
    assert result.output.strip() == f"luciole {luciole.__version__}"


def test_help_lists_commands(runner):
    result = run_cli(runner, "--help")
    assert result.exit_code == 0
    assert "render" in result.output and "info" in result.output


@pytest.mark.parametrize("size", ["0x10", "10x0", "abc", "12x", "-4x4", "1.5x2"])
def test_bad_size_is_a_usage_error(runner, small_scene, tmp_path, size):
    result = run_cli(
        runner, "render", str(small_scene), "-o", str(tmp_path / "x.png"), "--size", size
    )
    assert result.exit_code == 2, result.output
    message = flat(result.output)
    assert "Invalid value for '--size'" in message and "WIDTHxHEIGHT" in message, message
    assert not (tmp_path / "x.png").exists()


@pytest.mark.parametrize(
    ("args", "mentions"),
    [
        (["--samples", "-1"], "--samples"),
        (["--samples", "many"], "--samples"),
        (["--time", "nan"], "--time"),
        (["-o", "out.jpg"], ".png"),
        (["--colour", "red"], "--colour"),
    ],
)
def test_other_usage_errors(runner, small_scene, args, mentions):
    result = run_cli(runner, "render", str(small_scene), *args)
    assert result.exit_code == 2, result.output
    assert mentions in result.output, result.output


def test_missing_scene_file_is_a_clean_error(runner, tmp_path):
    result = run_cli(
        runner, "render", str(tmp_path / "nowhere.toml"), "-o", str(tmp_path / "x.png")
    )
    assert result.exit_code == 1
    assert "error:" in result.stderr
    assert "nowhere.toml: scene file not found" in result.stderr


def test_invalid_scene_file_is_one_red_paragraph(runner, tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text('[[node]]\nname = "lamp"\ntype = "spot"\ninner_angle = 50\nouter_angle = 40\n')
    result = run_cli(runner, "render", str(path), "-o", str(tmp_path / "x.png"))
    assert result.exit_code == 1
    assert result.stdout == ""
    message = flat(result.stderr)
    assert message.startswith(f'error: {path}: node[0].inner_angle (node "lamp"): '), message
    assert "must not exceed outer_angle" in message
    assert "\n\n" not in result.stderr.strip()
    assert not (tmp_path / "x.png").exists()


def test_error_text_with_brackets_is_printed_verbatim(runner, tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text('[[node]]\ntype = "mesh"\ngeometry = { primitive = "box" }\nmaterial = "x"\n')
    result = run_cli(runner, "render", str(path))
    assert result.exit_code == 1
    assert "[materials.x]" in result.stderr  # not swallowed as rich markup


def test_python_dash_m_runs_the_cli():
    result = subprocess.run(
        [sys.executable, "-m", "luciole", "--version"], capture_output=True, text=True, timeout=60
    )
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == f"luciole {luciole.__version__}"


# -- rendering (headless OpenGL) ---------------------------------------------------------------
def test_render_writes_png_in_a_new_folder(runner, small_scene, tmp_path):
    output = tmp_path / "new" / "deeper" / "out.png"
    result = run_cli(runner, "render", str(small_scene), "-o", str(output))
    assert result.exit_code == 0, result.output
    assert f"wrote {output} (32x24" in " ".join(result.stdout.split())
    image = read_png(output)
    assert image.shape == (24, 32, 3)
    np.testing.assert_array_equal(image[0, 0], (51, 102, 153))  # the background, row 0 on top
    centre = image[12, 16].astype(int)
    assert centre[0] > 200 and 100 < centre[1] < 160 and centre[2] < 10, centre  # lit sphere
    leftovers = [p.name for p in output.parent.iterdir() if p.name != "out.png"]
    assert leftovers == []  # written through a temporary file, then renamed


def test_size_samples_and_time_options(runner, small_scene, tmp_path):
    output = tmp_path / "opts.png"
    result = run_cli(runner, "render", str(small_scene), "-o", str(output), "--size", "20x10",
                 "--samples", "4", "--time", "1.5", "--quiet")  # fmt: skip
    assert result.exit_code == 0, result.output
    assert result.stdout == ""
    assert read_png(output).shape == (10, 20, 3)


def test_default_output_is_named_after_the_scene(runner, small_scene, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    result = run_cli(runner, "render", str(small_scene), "--size", "8x8", "-q")
    assert result.exit_code == 0, result.output
    assert read_png(tmp_path / "small.png").shape == (8, 8, 3)


def test_unwritable_output_is_a_clean_error(runner, small_scene, tmp_path):
    (tmp_path / "file").write_text("not a folder")
    result = run_cli(runner, "render", str(small_scene), "-o", str(tmp_path / "file" / "x.png"))
    assert result.exit_code == 1
    assert "error:" in result.stderr and "file" in result.stderr


def test_practical6_example_renders(runner, tmp_path):
    output = tmp_path / "p6.png"
    result = run_cli(runner, "render", str(EXAMPLE), "-o", str(output), "--size", "64x36")
    assert result.exit_code == 0, result.output
    image = read_png(output).astype(int)
    assert image.shape == (36, 64, 3)
    np.testing.assert_array_equal(image[0, 32], (204, 204, 204))  # grey 0.8 sky
    r, g, b = image[..., 0], image[..., 1], image[..., 2]
    green = (g > 1.5 * r + 5) & (g > 1.5 * b + 5)  # the emerald head
    bronze = (r > 2 * g + 5) & (g > b)  # the bronze head, redder than the pink floor
    assert green[:, 36:].sum() > 10 and green[:, :28].sum() == 0
    assert bronze[:, :28].sum() > 10 and bronze[:, 36:].sum() == 0


def test_info_prints_the_context(runner):
    result = run_cli(runner, "info")
    assert result.exit_code == 0, result.output
    for label in ("OpenGL renderer", "OpenGL version", "OpenGL vendor", "GLSL version",
                  "context backend", luciole.__version__):  # fmt: skip
        assert label in result.stdout, result.stdout
    details = json.loads(run_cli(runner, "info", "--json").stdout)
    assert set(details) >= {"luciole", "renderer", "version", "vendor", "glsl", "backend"}
    assert details["glsl"] != "?"
