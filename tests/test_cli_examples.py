"""The first minute: ``luciole demo``, ``luciole examples``, ``example:NAME``, the version,
and the Makefile installing only what each command needs."""

from __future__ import annotations

import importlib.metadata
import os
import re
import subprocess
import sys
from pathlib import Path

import imageio.v3 as iio
import numpy as np
import pytest
from typer.testing import CliRunner

import luciole
from cli_helpers import flat, run_cli
from luciole.example_files import example_names, example_path, examples_dir
from luciole.io.images import read_png
from luciole.io.scene_file import load_scene

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture
def runner():
    return CliRunner()


def test_the_version_is_the_package_metadata_version():
    # pyproject.toml reads the version from luciole.__version__: one number, two readers.
    assert importlib.metadata.version("luciole") == luciole.__version__


def test_examples_lists_the_shipped_scenes(runner):
    result = run_cli(runner, "examples")
    assert result.exit_code == 0, result.output
    names = [line.split()[0] for line in result.output.splitlines() if line.strip()]
    expected = sorted(p.stem for p in (ROOT / "examples").glob("*") if p.suffix in (".toml", ".py"))
    assert names == expected == example_names()
    assert {"practical6", "exercise5"} <= set(names)
    assert "two monkey heads" in result.output  # each with its summary line


def test_examples_of_a_checkout_are_the_repository_files():
    assert examples_dir() == ROOT / "examples"
    assert (
        example_path("practical6")
        == example_path("practical6.toml")
        == (ROOT / "examples" / "practical6.toml")
    )


def test_render_example_reads_the_shipped_file(runner, tmp_path):
    out = tmp_path / "p6.png"
    result = run_cli(runner, "render", "example:practical6", "-o", out, "--size", "48x27")
    assert result.exit_code == 0, result.output
    expected = load_scene(ROOT / "examples" / "practical6.toml").render(48, 27)
    np.testing.assert_array_equal(read_png(out), expected)


def test_unknown_example_lists_the_known_ones(runner, tmp_path):
    result = run_cli(runner, "render", "example:nope", "-o", tmp_path / "x.png")
    assert result.exit_code == 2
    message = flat(result.output)
    assert "example:nope: no such example" in message and "practical6" in message
    assert not (tmp_path / "x.png").exists()


def test_demo_renders_the_report_scene_and_its_animated_light(tmp_path):
    # As a user types it (python -m luciole), small and at 2 frames/s to keep the test short.
    result = subprocess.run(
        [sys.executable, "-m", "luciole", "demo", "-o", tmp_path / "demo", "--size", "32x18",
         "--fps", "2"],
        capture_output=True, text=True, timeout=300, cwd=tmp_path,
    )  # fmt: skip
    assert result.returncode == 0, result.stderr
    demo = tmp_path / "demo"
    assert read_png(demo / "practical6.png").shape == (18, 32, 3)
    assert read_png(demo / "exercise5.png").shape == (18, 32, 3)
    frames = iio.imread(demo / "exercise5.mp4")
    assert frames.shape[0] == 8  # 4 s at 2 frames/s
    assert frames[0].std() > 0 and np.abs(frames[0].astype(int) - frames[2]).max() > 10  # moves
    assert "the demo is in" in result.stdout


def _make_dry(*targets: str) -> str:
    return subprocess.run(
        ["make", "-n", "-B", "VENV=/nonexistent/venv", *targets],
        capture_output=True, text=True, cwd=ROOT, check=True,
    ).stdout  # fmt: skip


def test_make_demo_installs_luciole_without_extras():
    commands = _make_dry("demo")
    installs = [line for line in commands.splitlines() if "pip install" in line]
    assert installs and all(line.rstrip().endswith("-e .") for line in installs), installs
    assert "luciole demo" in commands


@pytest.mark.parametrize(
    ("target", "extras"),
    [("test", {"dev", "viewer", "bench", "notebook", "farm", "web"}), ("docs", {"docs"}),
     ("bench", {"bench"}), ("lint", {"dev"})],
)  # fmt: skip
def test_each_command_adds_its_own_extras_with_its_own_stamp(target, extras):
    installs = [line for line in _make_dry(target).splitlines() if "pip install" in line]
    assert installs[0].rstrip().endswith("-e .")  # the base first, then the extras on top
    assert len(installs) == 2
    named = set(re.search(r"\.\[([^]]*)\]", installs[-1])[1].split(","))
    assert extras <= named
    assert f"touch /nonexistent/venv/.luciole-extras-{target}" in _make_dry(target)


def test_make_installs_nothing_twice_and_again_after_a_pyproject_change(tmp_path):
    # `make -q` (question mode) exits 0 when nothing would run. Stamps newer than
    # pyproject.toml: a second `make demo` or `make test` installs nothing.
    venv = tmp_path / "venv"
    venv.mkdir()
    stamps = [venv / ".luciole-base", venv / ".luciole-extras-test"]
    later = (ROOT / "pyproject.toml").stat().st_mtime + 60
    for stamp in stamps:
        stamp.touch()
        os.utime(stamp, (later, later))

    def up_to_date(target):
        return subprocess.run(["make", "-q", f"VENV={venv}", str(target)], cwd=ROOT).returncode

    assert up_to_date(stamps[0]) == 0 and up_to_date(stamps[1]) == 0
    assert up_to_date(venv / ".luciole-extras-docs") == 1  # another set: its own stamp
    earlier = later - 3600  # pyproject.toml changed since: both install again
    for stamp in stamps:
        os.utime(stamp, (earlier, earlier))
    assert up_to_date(stamps[0]) == 1 and up_to_date(stamps[1]) == 1
