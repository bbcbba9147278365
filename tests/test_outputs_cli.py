"""``--outputs`` and ``--device`` on the command line, and ``luciole info``'s device list."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

import luciole as lc
from cli_helpers import flat, run_cli, write_scene
from luciole.io.images import read_png, read_png16
from luciole.io.scene_file import load_scene

SCENE = """\
    [render]
    size = "80x60"
    [camera]
    position = [0, 1, 6]
    target = [0, 0, 0]
    [[node]]
    type = "mesh"
    name = "ball"
    geometry = { primitive = "sphere" }
    translation = [-0.8, 0, 0]
    object_id = 7
    [[node]]
    type = "mesh"
    name = "crate"
    geometry = { primitive = "box" }
    translation = [1.2, 0, 0]
    [[node]]
    type = "point"
    name = "lamp"
    position = [2, 3, 4]
    [[node]]
    type = "mesh"
    name = "mover"
    geometry = { primitive = "box", width = 0.5, height = 0.5, depth = 0.5 }
    [[animation]]
    node = "mover"
    keys = [{ time = 0, translation = [0, -1, 1] }, { time = 1, translation = [0, 1, 1] }]
    """


@pytest.fixture
def runner():
    return CliRunner()


@pytest.fixture
def scene_file(tmp_path):
    return write_scene(tmp_path, "two.toml", SCENE)


def test_render_writes_the_outputs_beside_the_image(runner, scene_file, tmp_path):
    target = tmp_path / "out" / "shot.png"
    result = run_cli(runner, "render", scene_file, "-o", target, "--outputs", "depth,normal,id",
                     "--samples", "4")  # fmt: skip
    assert result.exit_code == 0, result.output
    assert "shot_depth.npy" in result.stdout
    loaded = load_scene(scene_file)
    expected = loaded.render(samples=4, outputs=("color", "depth", "normal", "id"))
    np.testing.assert_array_equal(read_png(target), expected["color"])
    depth = np.load(tmp_path / "out" / "shot_depth.npy")
    assert depth.dtype == np.float32 and np.isinf(depth[0, 0])
    np.testing.assert_array_equal(depth, expected["depth"])
    np.testing.assert_array_equal(np.load(tmp_path / "out" / "shot_normal.npy"), expected["normal"])
    ids = read_png16(tmp_path / "out" / "shot_id.png")
    np.testing.assert_array_equal(ids, expected["id"])
    assert set(np.unique(ids)) >= {0, 7, 1}  # the crate and the mover get 1 and 2: 7 is taken
    assert not list((tmp_path / "out").glob(".*.tmp"))


def test_ids_past_16_bits_are_refused_before_rendering(runner, scene_file, tmp_path):
    scene_file.write_text(scene_file.read_text().replace("object_id = 7", "object_id = 70000"))
    target = tmp_path / "big.png"
    result = run_cli(runner, "render", scene_file, "-o", target, "--outputs", "id")
    assert result.exit_code == 1
    message = flat(result.output)
    assert "ball (70000)" in message and "65535" in message
    assert not target.exists()


def test_bad_output_names_are_usage_errors(runner, scene_file, tmp_path):
    result = run_cli(runner, "render", scene_file, "-o", tmp_path / "x.png", "--outputs", "depht")
    assert result.exit_code == 2 and "unknown output 'depht'" in flat(result.output)


def test_video_frames_get_their_outputs_and_resume_per_frame(runner, scene_file, tmp_path):
    frames = tmp_path / "frames"
    args = ("video", scene_file, "-o", f"{frames}/", "--fps", "4", "--duration", "1",
            "--outputs", "id,depth", "-q")  # fmt: skip
    assert run_cli(runner, *args).exit_code == 0
    names = sorted(p.name for p in frames.iterdir() if not p.name.startswith("."))
    assert names == sorted(f"frame_{k:05d}{s}" for k in range(4)
                           for s in (".png", "_id.png", "_depth.npy"))  # fmt: skip
    loaded = load_scene(scene_file)
    with lc.Renderer(80, 60) as renderer:
        expected = renderer.render(loaded.scene, loaded.camera, time=0.5, outputs=("id", "depth"))
    np.testing.assert_array_equal(read_png16(frames / "frame_00002_id.png"), expected["id"])
    np.testing.assert_array_equal(np.load(frames / "frame_00002_depth.npy"), expected["depth"])
    (frames / "frame_00001_depth.npy").unlink()  # that frame is incomplete now
    before = (frames / "frame_00003_id.png").stat().st_mtime_ns
    result = run_cli(runner, *args[:-1])
    assert "3 already complete" in flat(result.stdout), result.stdout
    assert (frames / "frame_00001_depth.npy").exists()
    assert (frames / "frame_00003_id.png").stat().st_mtime_ns == before


def test_video_outputs_of_an_mp4_go_to_a_folder(runner, scene_file, tmp_path):
    movie = tmp_path / "clip.gif"
    result = run_cli(runner, "video", scene_file, "-o", movie, "--fps", "4", "--duration", "0.5",
                     "--outputs", "normal", "-q")  # fmt: skip
    assert result.exit_code == 0, result.output
    files = sorted(p.name for p in (tmp_path / "clip_outputs").iterdir())
    assert files == ["frame_00000_normal.npy", "frame_00001_normal.npy"]


def test_info_lists_the_devices_and_device_options_check_them(runner, scene_file, tmp_path):
    details = json.loads(run_cli(runner, "info", "--json").stdout)
    assert details["devices"] and details["devices"][0]["index"] == 0
    assert details["devices"][0]["renderer"] == details["renderer"]
    assert "EGL device 0" in run_cli(runner, "info").stdout
    zero = tmp_path / "zero.png"
    assert run_cli(runner, "render", scene_file, "-o", zero, "--device", "0").exit_code == 0
    np.testing.assert_array_equal(read_png(zero), load_scene(scene_file).render())
    result = run_cli(runner, "render", scene_file, "-o", tmp_path / "far.png", "--device", "99")
    assert result.exit_code == 1
    assert "device: 99 is out of range" in flat(result.output) and "0: " in flat(result.output)
    result = run_cli(runner, "video", scene_file, "-o", f"{tmp_path}/v/", "--fps", "2",
                     "--device", "99", "-q")  # fmt: skip
    assert result.exit_code == 1 and "luciole info" in flat(result.output)
