"""The export loop (luciole.io.export): exact frame times, determinism, resume, errors."""

from __future__ import annotations

import math
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import imageio.v3 as iio
import numpy as np
import pytest

import luciole as lc
from luciole.errors import ExportError, ValidationError
from luciole.io import images
from luciole.io.export import (
    MANIFEST_NAME,
    default_duration,
    export_video,
    frame_count,
    frame_times,
)
from luciole.io.images import read_png

W, H, FPS, SECONDS = 64, 48, 4.0, 2.0  # 8 frames at t = k / 4
COUNT = 8


def sweep_scene(duration: float | None = SECONDS):
    """A sphere lit by a point light sweeping x = 3, -3, 3 at t = 0, 1, 2 (exercise 5 in small)."""
    scene = lc.Scene(background=(0.1, 0.1, 0.1), duration=duration)
    scene.add(lc.Mesh(lc.geometry.sphere(radius=1.0), lc.PhongMaterial()))
    light = lc.PointLight(diffuse=2.0, specular=2.0, constant=1.0, linear=0.5)
    for t, x in enumerate([3.0, -3.0, 3.0]):
        light.add_keyframe(float(t), translation=(x, 0.0, 2.0))
    scene.add(light)
    return scene, lc.PerspectiveCamera(position=(0.0, 0.0, 4.0))


@pytest.fixture(scope="module")
def renderer():
    """The exporting renderer, reused; its own context, made current by each call."""
    with lc.Renderer(W, H) as shared:
        yield shared


@pytest.fixture(scope="module")
def expected():
    """Each frame as a single lc.render at k / FPS (its own renderer and context)."""
    scene, camera = sweep_scene()
    return [lc.render(scene, camera, W, H, time=k / FPS) for k in range(COUNT)]


def sequence(folder: Path, count: int = COUNT) -> list[np.ndarray]:
    return [read_png(folder / f"frame_{k:05d}.png") for k in range(count)]


def stop_after(frames: int):
    """A progress callback that interrupts the export once ``frames`` are finished."""

    def progress(done, total):
        if done >= frames:
            raise KeyboardInterrupt

    return progress


# -- frame times -------------------------------------------------------------------------------
def test_frame_times_are_exact_and_exclude_the_end():
    times = frame_times(30, 4.0)
    assert len(times) == 120
    assert all(times[k] == k / 30 for k in range(120))  # bit-exact, no accumulated sum
    assert times[-1] < 4.0
    shifted = frame_times(10, 1.0, start=0.25)
    assert shifted[3] == 0.25 + 3 / 10


@pytest.mark.parametrize(
    ("fps", "duration", "count"), [(30, 1 / 3, 10), (24, 1.5 / 24, 2), (25, 2.0, 50), (1, 0.5, 1)]
)
def test_frame_count_rounds_half_up(fps, duration, count):
    assert frame_count(fps, duration) == count


def test_too_short_a_duration_is_an_error():
    with pytest.raises(ValidationError, match="duration: .* gives no frame"):
        frame_count(30, 0.01)


@pytest.mark.parametrize("value", [0, -1, -0.5, math.nan, math.inf, "fast"])
@pytest.mark.parametrize("option", ["fps", "duration"])
def test_bad_fps_and_duration_name_the_option(value, option):
    scene, camera = sweep_scene()
    with pytest.raises(ValidationError, match=f"^{option}: "):
        export_video(scene, camera, "never.mp4", **{option: value})


def test_bad_start_names_the_option():
    with pytest.raises(ValidationError, match="^start: expected a finite number"):
        frame_times(30, 1.0, start=math.nan)


def test_default_duration():
    assert default_duration(sweep_scene(duration=4.0)[0]) == 4.0  # the loop
    assert default_duration(sweep_scene(duration=None)[0]) == 2.0  # the last key
    with pytest.raises(ValidationError, match="--duration"):
        default_duration(lc.Scene())


def test_output_is_checked_before_rendering(tmp_path, renderer):
    scene, camera = sweep_scene()
    with pytest.raises(ValidationError, match="unknown extension '.webm'"):
        export_video(scene, camera, tmp_path / "a.webm", renderer=renderer)
    with pytest.raises(ValidationError, match="even width and height"):
        export_video(scene, camera, tmp_path / "a.mp4", width=W + 1, height=H)
    assert list(tmp_path.iterdir()) == []


# -- determinism -------------------------------------------------------------------------------
@pytest.mark.parametrize("readback", ["sync", "pbo"])
def test_png_frames_equal_single_renders(tmp_path, renderer, expected, readback):
    scene, camera = sweep_scene()
    renderer.render(scene, camera, time=1.7)  # whatever came before must not matter
    seen = []
    result = export_video(scene, camera, tmp_path, fps=FPS, renderer=renderer,
                          readback=readback, progress=lambda d, n: seen.append((d, n)))  # fmt: skip
    assert (result.kind, result.frame_count, result.rendered, result.skipped) == ("png", 8, 8, 0)
    assert (result.width, result.height) == (W, H)
    frames = sequence(tmp_path)
    assert any(not np.array_equal(frames[0], f) for f in frames[1:])  # it does animate
    for k, (frame, reference) in enumerate(zip(frames, expected, strict=True)):
        assert np.array_equal(frame, reference), f"frame {k} differs from lc.render(t={k / FPS})"
    assert seen[0] == (0, COUNT) and seen[-1] == (COUNT, COUNT)
    assert [d for d, _ in seen] == sorted(d for d, _ in seen)


def test_start_offsets_every_frame(tmp_path, renderer, expected):
    scene, camera = sweep_scene()
    export_video(scene, camera, tmp_path / "f_%02d.png", fps=FPS, duration=1.0, start=0.5,
                 renderer=renderer)  # fmt: skip
    for k in range(4):
        assert np.array_equal(read_png(tmp_path / f"f_{k:02d}.png"), expected[k + 2])


def test_read_async_reads_what_read_reads(renderer):
    scene, camera = sweep_scene()
    renderer.draw(scene, camera, time=0.3)
    first = renderer.read_async()
    renderer.draw(scene, camera, time=1.1)
    second = renderer.read_async()
    now = renderer.read()
    reference = lc.render(scene, camera, W, H, time=0.3)  # another context becomes current
    assert np.array_equal(second.result(), now)
    assert np.array_equal(first.result(), reference)
    assert not np.array_equal(reference, now)
    renderer.read_async()
    renderer.read_async()  # both buffers reused: the results taken stay as they were
    assert np.array_equal(first.result(), reference) and np.array_equal(second.result(), now)


def test_read_async_results_in_any_order_and_any_number_pending(renderer):
    scene, camera = sweep_scene()
    times = (0.2, 0.7, 1.1, 1.45)
    pending = []
    for t in times:  # four reads pending on two buffers
        renderer.draw(scene, camera, time=t)
        pending.append(renderer.read_async())
    expected = [lc.render(scene, camera, W, H, time=t) for t in times]
    assert len({e.tobytes() for e in expected}) == 4
    for k in (2, 0, 3, 1):  # out of order
        assert np.array_equal(pending[k].result(), expected[k]), k


def test_read_async_after_a_resize_is_a_clear_error():
    scene, camera = sweep_scene()
    with lc.Renderer(W, H) as own:
        own.draw(scene, camera, time=0.5)
        handle = own.read_async()
        own.resize(W + 2, H)
        with pytest.raises(lc.errors.RendererReleasedError, match="take each result before"):
            handle.result()


# -- MP4 and GIF -------------------------------------------------------------------------------
@pytest.mark.parametrize(("name", "tolerance"), [("anim.mp4", 6.0), ("anim.gif", 6.0)])
def test_video_files_decode_to_every_frame(tmp_path, renderer, expected, name, tolerance):
    scene, camera = sweep_scene()
    result = export_video(scene, camera, tmp_path / name, fps=FPS, renderer=renderer)
    decoded = iio.imread(tmp_path / name)[..., :3]
    assert decoded.shape == (COUNT, H, W, 3)
    assert result.frame_count == COUNT
    assert np.abs(decoded.astype(int) - np.array(expected).astype(int)).mean() < tolerance


def test_interrupted_mp4_is_closed_and_playable(tmp_path, renderer):
    scene, camera = sweep_scene()
    path = tmp_path / "cut.mp4"
    with pytest.raises(KeyboardInterrupt):
        export_video(scene, camera, path, fps=30.0, renderer=renderer,
                     progress=stop_after(5))  # fmt: skip
    assert not path.exists()  # only a finished file is published
    decoded = iio.imread(path.with_name("cut.partial.mp4"))
    assert 5 <= len(decoded) < 60 and decoded.shape[1:] == (H, W, 3)


# -- resuming PNG sequences --------------------------------------------------------------------
def test_interrupted_png_export_resumes_without_loss(tmp_path, renderer, expected):
    scene, camera = sweep_scene()
    with pytest.raises(KeyboardInterrupt):
        # A queue of one frame: at most 2 + 3 (queued, drawn, being written) frames get done.
        export_video(scene, camera, tmp_path, fps=FPS, renderer=renderer, queue_size=1,
                     progress=stop_after(2))  # fmt: skip
    present = sorted(tmp_path.glob("frame_*.png"))
    assert 2 <= len(present) < COUNT
    # What a hard kill could leave, plus a damaged and a deleted frame.
    (tmp_path / f".frame_{len(present):05d}.png.x1y2.tmp").write_bytes(b"\x89PNG half")
    cut = present[1].read_bytes()
    present[1].write_bytes(cut[: len(cut) // 2])
    present[0].unlink()

    result = export_video(scene, camera, tmp_path, fps=FPS, renderer=renderer)
    assert result.skipped == len(present) - 2
    assert result.rendered == COUNT - result.skipped
    assert sorted(p.name for p in tmp_path.glob("frame_*.png")) == [
        f"frame_{k:05d}.png" for k in range(COUNT)
    ]
    assert not list(tmp_path.glob(".*.tmp"))
    for k, frame in enumerate(sequence(tmp_path)):
        assert np.array_equal(frame, expected[k]), f"frame {k}"
    again = export_video(scene, camera, tmp_path, fps=FPS, renderer=renderer)
    assert (again.rendered, again.skipped) == (0, COUNT)


def test_killed_png_export_resumes(tmp_path, expected):
    """A process killed (SIGKILL) mid-export: the next run completes the sequence."""
    script = textwrap.dedent(f"""
        import os, signal, sys
        sys.path.insert(0, {str(Path(__file__).parent)!r})
        from test_export import sweep_scene
        from luciole.io.export import export_video

        def kill_after_two(done, total):
            if done >= 2:
                os.kill(os.getpid(), signal.SIGKILL)

        scene, camera = sweep_scene()
        export_video(scene, camera, {str(tmp_path)!r}, fps={FPS}, width={W}, height={H},
                     progress=kill_after_two, queue_size=1)
    """)
    run = subprocess.run([sys.executable, "-c", script], capture_output=True, timeout=120)
    assert run.returncode == -9, run.stderr.decode()
    assert 2 <= len(list(tmp_path.glob("frame_*.png"))) < COUNT
    scene, camera = sweep_scene()
    result = export_video(scene, camera, tmp_path, fps=FPS, width=W, height=H)
    assert result.skipped >= 2 and result.skipped + result.rendered == COUNT
    for k, frame in enumerate(sequence(tmp_path)):
        assert np.array_equal(frame, expected[k]), f"frame {k}"
    assert not list(tmp_path.glob(".*.tmp"))


def test_other_settings_are_not_resumed(tmp_path, renderer, expected):
    scene, camera = sweep_scene()
    export_video(scene, camera, tmp_path, fps=8.0, duration=0.5, renderer=renderer)
    assert (tmp_path / MANIFEST_NAME).exists()
    with pytest.raises(ExportError, match=r"another export \(fps 8.0 there, 4.0 now\).*overwrite"):
        export_video(scene, camera, tmp_path, fps=FPS, renderer=renderer)
    result = export_video(scene, camera, tmp_path, fps=FPS, renderer=renderer, overwrite=True)
    assert (result.rendered, result.skipped) == (COUNT, 0)
    assert np.array_equal(sequence(tmp_path)[3], expected[3])


def test_frames_luciole_did_not_record_are_not_trusted(tmp_path, renderer):
    scene, camera = sweep_scene()
    images.write_png_atomic(tmp_path / "frame_00000.png", np.zeros((H, W, 3), np.uint8))
    with pytest.raises(ExportError, match="did not record.*overwrite"):
        export_video(scene, camera, tmp_path, fps=FPS, renderer=renderer)


def test_disk_full_is_an_export_error_and_keeps_earlier_frames(tmp_path, renderer, monkeypatch):
    scene, camera = sweep_scene()
    real_replace = os.replace
    calls = []

    def replace_until_full(src, dst):
        if str(dst).endswith(".png"):
            calls.append(dst)
            if len(calls) > 4:
                raise OSError(28, "No space left on device")
        return real_replace(src, dst)

    monkeypatch.setattr(images.os, "replace", replace_until_full)
    with pytest.raises(ExportError, match="frame_00004.png: No space left on device"):
        export_video(scene, camera, tmp_path, fps=FPS, renderer=renderer)
    assert sorted(p.name for p in tmp_path.glob("frame_*")) == [
        f"frame_{k:05d}.png" for k in range(4)
    ]
    assert not list(tmp_path.glob(".frame_*.tmp"))


def test_written_files_get_ordinary_permissions(tmp_path):
    """Atomic writes go through mkstemp (owner-only); results get 0666 less the umask."""
    import os

    from luciole.io.images import write_png_atomic

    umask = os.umask(0o022)
    try:
        path = write_png_atomic(tmp_path / "a.png", np.zeros((4, 6, 3), np.uint8))
    finally:
        os.umask(umask)
    assert (path.stat().st_mode & 0o777) == 0o644
