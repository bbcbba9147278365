"""Requests too large to finish are refused before any work starts, naming the values."""

from __future__ import annotations

import time

import pytest
from typer.testing import CliRunner

import luciole as lc
from cli_helpers import flat, run_cli, write_scene
from luciole.errors import SceneFileError, ValidationError
from luciole.geometry.primitives import MAX_VERTICES
from luciole.io.export import MAX_FRAMES, export_video, frame_count
from luciole.io.scene_file import loads_scene


@pytest.mark.parametrize(
    ("make", "named"),
    [
        (lambda: lc.geometry.plane(width_segments=100_000, depth_segments=100_000),
         "width_segments = 100000 and depth_segments = 100000"),
        (lambda: lc.geometry.sphere(segments=10**6, rings=10**4), "segments = 1000000"),
        (lambda: lc.geometry.torus(major_segments=5000, minor_segments=5000), "major_segments"),
        (lambda: lc.geometry.cylinder(segments=10**8), "segments = 100000000"),
        (lambda: lc.geometry.cone(segments=10**8), "segments = 100000000"),
    ],
)  # fmt: skip
def test_primitives_refuse_too_many_vertices_at_once(make, named):
    start = time.perf_counter()
    with pytest.raises(ValidationError, match="more than a primitive may have") as caught:
        make()
    assert named in str(caught.value) and time.perf_counter() - start < 0.5


def test_the_limit_itself_is_allowed():
    assert MAX_VERTICES >= (4095 + 1) * (4095 + 1)  # a 4095 x 4095 plane is fine (not built)


def test_scene_file_names_the_segment_key():
    text = '[[node]]\ntype = "mesh"\ngeometry = { primitive = "plane", width_segments = 100000, '
    text += "depth_segments = 100000 }\n"
    with pytest.raises(SceneFileError, match=r"s.toml: node\[0\].geometry.width_segments: "):
        loads_scene(text, path="s.toml")


@pytest.mark.parametrize(("fps", "duration"), [(30.0, 1e12), (1e7, 100.0), (1e300, 1e300)])
def test_too_many_frames_are_refused_without_allocating(fps, duration):
    with pytest.raises(ValidationError, match=r"more than one export renders \(1,000,000\)"):
        frame_count(fps, duration)
    assert frame_count(MAX_FRAMES, 1.0) == MAX_FRAMES


def test_export_refuses_before_creating_anything(tmp_path):
    scene = lc.Scene()
    with pytest.raises(ValidationError, match="more than one export renders"):
        export_video(scene, lc.PerspectiveCamera(), tmp_path / "x.mp4", fps=1e7, duration=100)
    assert not list(tmp_path.iterdir())


def test_cli_refuses_a_huge_duration_at_once(tmp_path):
    path = write_scene(tmp_path, "s.toml", '[[node]]\ntype = "group"\n')
    start = time.perf_counter()
    result = run_cli(CliRunner(), "video", path, "-o", tmp_path / "x.mp4", "--duration", "1e12")
    assert result.exit_code == 1 and time.perf_counter() - start < 5.0
    assert "3e+13 frames, more than one export renders" in flat(result.output)
