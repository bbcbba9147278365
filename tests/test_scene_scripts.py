"""Python scene scripts (``examples/*.py``) through load_scene and the command line."""

from __future__ import annotations

import importlib.util
import os
import textwrap
from pathlib import Path

import imageio.v3 as iio
import numpy as np
import pytest
from PIL import Image
from typer.testing import CliRunner

import luciole as lc
from cli_helpers import flat, run_cli
from luciole.errors import SceneFileError
from luciole.io.scene_file import load_scene
from test_viewer_window import _luciole, xserver  # noqa: F401 (the fixture)

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
SCRIPTS = sorted(EXAMPLES.glob("*.py"))


def script(tmp_path, text: str, name: str = "s.py") -> Path:
    path = tmp_path / name
    path.write_text(textwrap.dedent(text))
    return path


def built(path: Path):
    spec = importlib.util.spec_from_file_location(f"example_{path.stem}", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.build_scene()


def test_build_function_and_settings(tmp_path):
    path = script(tmp_path, """
        import luciole as lc
        size = "32x24"
        samples = 2
        def build():
            scene = lc.Scene(background=0.25)
            return scene, lc.PerspectiveCamera(position=(0, 0, 3))
        if __name__ == "__main__":
            raise SystemExit("must not run")
    """)  # fmt: skip
    loaded = load_scene(path)
    assert (loaded.width, loaded.height, loaded.samples) == (32, 24, 2)
    assert loaded.camera.position[2] == 3.0
    assert loaded.render().shape == (24, 32, 3)


def test_module_level_scene_and_a_helper_module_beside_it(tmp_path):
    script(tmp_path, "import luciole as lc\ncolour = 0.5\n", name="helpers_for_s.py")
    path = script(tmp_path, """
        import luciole as lc
        from helpers_for_s import colour
        scene = lc.Scene(background=colour)
        scene.add(lc.PerspectiveCamera(position=(0, 0, 9), name="eye"))
    """)  # fmt: skip
    loaded = load_scene(path)
    assert loaded.camera.name == "eye" and (loaded.width, loaded.height) == (640, 480)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("import luciole as lc\n\nlc.PointLight(linear=-1)\n", r"s.py:3: PointLight.linear"),
        ("x = 1\n\ny = 1 / 0\n", r"s.py:3: ZeroDivisionError: division by zero"),
        ("def build(:\n", r"s.py:1: SyntaxError"),
        ("scene = 3\n", r"s.py: the module gave 3 \(int\); a scene script defines build\(\)"),
        ("def build():\n    return None\n", r"s.py: build\(\) gave nothing"),
        ("import sys\nsys.exit(2)\n", r"s.py: the script exited \(SystemExit 2\)"),
    ],
)
def test_script_errors_name_the_file_and_line(tmp_path, text, message):
    with pytest.raises(SceneFileError, match=message):
        load_scene(script(tmp_path, text))


def test_missing_script():
    with pytest.raises(SceneFileError, match="nowhere.py: scene script not found"):
        load_scene("nowhere.py")


@pytest.mark.parametrize("path", SCRIPTS, ids=lambda p: p.name)
def test_cli_renders_every_python_example_as_the_api_does(tmp_path, path):
    out = tmp_path / "x.png"
    result = run_cli(CliRunner(), "render", path, "-o", out, "--size", "64x36", "--time", 0.5)
    assert result.exit_code == 0, flat(result.output)
    scene, camera = built(path)
    settings = lc.load_scene(path)  # the script's colorspace and tone mapping, if it sets them
    expected = lc.render(scene, camera, 64, 36, time=0.5, colorspace=settings.colorspace,
                         tone_mapping=settings.tone_mapping)  # fmt: skip
    assert np.array_equal(np.asarray(Image.open(out).convert("RGB")), expected)


def test_cli_video_of_a_python_example(tmp_path):
    out = tmp_path / "dive.mp4"
    result = run_cli(CliRunner(), "video", EXAMPLES / "underwater_dive.py", "-o", out,
                     "--size", "32x18", "--fps", 2, "--duration", 1)  # fmt: skip
    assert result.exit_code == 0, flat(result.output)
    assert iio.imread(out).shape == (2, 18, 32, 3)


def test_view_of_a_python_example(xserver, tmp_path):  # noqa: F811
    env = {**os.environ, "DISPLAY": xserver["display"]}
    args = ["view", str(EXAMPLES / "toon_outlines.py"), "--size", "96x54", "--paused",
            "--exit-after-frames", "2", "--screenshot", "shot.png"]  # fmt: skip
    result = _luciole(args, env, tmp_path)
    assert result.returncode == 0, result.stderr
    assert Image.open(tmp_path / "shot.png").size == (96, 54)
