"""Frame writers (luciole.io.video) and atomic PNG files (luciole.io.images), without GL."""

from __future__ import annotations

import errno
import io
from pathlib import Path

import imageio.v3 as iio
import numpy as np
import pytest
from PIL import Image

from luciole.errors import ExportError, ValidationError
from luciole.io import images
from luciole.io.images import (
    encode_png,
    png_size,
    read_png,
    remove_stale_temporaries,
    write_png_atomic,
)
from luciole.io.video import (
    GifWriter,
    Mp4Writer,
    PngSequenceWriter,
    open_writer,
    parse_output,
)

W, H = 64, 48


def frames(count: int = 6) -> list[np.ndarray]:
    """Distinct frames: a gradient with a bright square moving right."""
    y, x = np.mgrid[0:H, 0:W]
    out = []
    for k in range(count):
        f = np.zeros((H, W, 3), np.uint8)
        f[..., 0] = x * 255 // W
        f[..., 1] = y * 255 // H
        f[..., 2] = (30 * k) % 256
        f[10:26, 4 + 8 * k : 20 + 8 * k] = 250
        out.append(f)
    return out


# -- output paths ------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("output", "kind", "name"),
    [
        ("out/anim.mp4", "mp4", "anim.mp4"),
        ("anim.MP4", "mp4", "anim.MP4"),
        ("out/anim.gif", "gif", "anim.gif"),
        ("frames/", "png", "frame_%05d.png"),
        ("frames", "png", "frame_%05d.png"),
        ("frames/shot_%04d.png", "png", "shot_%04d.png"),
        ("frames/f%d.png", "png", "f%d.png"),
    ],
)
def test_parse_output_forms(output, kind, name):
    spec = parse_output(output)
    assert spec.kind == kind
    assert spec.path.name == name


def test_parse_output_existing_folder_is_a_sequence(tmp_path):
    spec = parse_output(tmp_path)
    assert spec.kind == "png"
    assert spec.path == tmp_path / "frame_%05d.png"


@pytest.mark.parametrize("output", ["anim.avi", "anim.webm", "anim.jpg"])
def test_unknown_extension_lists_the_supported_ones(output):
    with pytest.raises(ValidationError) as info:
        parse_output(output)
    message = str(info.value)
    assert output in message
    for supported in (".mp4", ".gif", "%05d.png"):
        assert supported in message


@pytest.mark.parametrize(
    "output", ["frame.png", "frames/f_%05d_%05d.png", "frames_%03d/f.png", "frames/f_%05d.jpg"]
)
def test_bad_png_patterns(output):
    with pytest.raises(ValidationError, match="placeholder|pattern"):
        parse_output(output)


# -- MP4 ---------------------------------------------------------------------------------------
def test_mp4_decodes_to_the_frames(tmp_path):
    path = tmp_path / "sub" / "clip.mp4"  # the folder is created
    source = frames(8)
    with Mp4Writer(path, W, H, 24) as writer:
        for k, f in enumerate(source):
            writer.write(k, f)
    decoded = iio.imread(path)
    assert decoded.shape == (8, H, W, 3)
    error = np.abs(decoded.astype(int) - np.array(source).astype(int))
    assert error.mean() < 4.0  # crf 18, BT.709 tagged: close to the source


def test_mp4_frame_rate_is_stored(tmp_path):
    path = tmp_path / "clip.mp4"
    with open_writer(path, W, H, 12.5) as writer:
        for k, f in enumerate(frames(5)):
            writer.write(k, f)
    meta = iio.immeta(path, plugin="FFMPEG")
    assert meta["fps"] == pytest.approx(12.5)
    assert tuple(meta["size"]) == (W, H)


@pytest.mark.parametrize(("width", "height"), [(65, 48), (64, 47)])
def test_mp4_needs_an_even_size(tmp_path, width, height):
    with pytest.raises(ValidationError, match="even width and height"):
        Mp4Writer(tmp_path / "odd.mp4", width, height, 30)


def test_ffmpeg_failure_is_an_export_error(tmp_path):
    writer = Mp4Writer(tmp_path / "bad.mp4", W, H, 30, preset="no-such-preset")
    frame = frames(1)[0]
    with pytest.raises(ExportError, match="ffmpeg failed.*bad.mp4"):
        for k in range(1000):  # until the pipe to the dead ffmpeg breaks
            writer.write(k, frame)
        writer.close()
    writer.close()  # closing again is harmless


def test_frame_of_the_wrong_size_is_rejected(tmp_path):
    writer = PngSequenceWriter(tmp_path / "f_%03d.png", W, H, 30)
    with pytest.raises(ValidationError, match="frame 0: expected 64 x 48"):
        writer.write(0, np.zeros((H, W + 2, 3), np.uint8))


# -- GIF ---------------------------------------------------------------------------------------
def test_gif_keeps_every_frame_loops_and_lasts_exactly(tmp_path):
    source = frames(6)
    source.insert(3, source[2].copy())  # a still frame must still be a frame
    path = tmp_path / "anim.gif"
    with GifWriter(path, W, H, 30) as writer:
        for k, f in enumerate(source):
            writer.write(k, f)
    decoded = iio.imread(path)
    assert decoded.shape[:3] == (7, H, W)
    assert np.abs(decoded[..., :3].astype(int) - np.array(source)).mean() < 6.0
    with Image.open(path) as gif:
        assert gif.info["loop"] == 0  # forever
        delays = []
        for k in range(gif.n_frames):
            gif.seek(k)
            delays.append(gif.info["duration"])
    assert sum(delays) == pytest.approx(1000 * 7 / 30, abs=10)  # whole 1/100 s, no drift
    assert not list(tmp_path.glob(".*.tmp"))


def test_gif_rejects_more_than_50_fps(tmp_path):
    with pytest.raises(ValidationError, match="at most 50 frames/s"):
        GifWriter(tmp_path / "fast.gif", W, H, 60)


# -- PNG files and sequences -------------------------------------------------------------------
def test_write_png_atomic_round_trip_leaves_no_temporary(tmp_path):
    image = frames(1)[0]
    path = write_png_atomic(tmp_path / "a.png", image)
    assert np.array_equal(read_png(path), image)
    assert png_size(path) == (W, H)
    assert [p.name for p in tmp_path.iterdir()] == ["a.png"]


@pytest.mark.parametrize("shape", [(1, 1, 3), (2, 5, 3), (37, 53, 3), (48, 64, 4)])
@pytest.mark.parametrize("level", [0, 1, 6, 9])
def test_encode_png_is_lossless_and_standard(shape, level):
    image = np.random.default_rng(sum(shape) + level).integers(0, 256, shape, dtype=np.uint8)
    data = encode_png(image, level)
    with Image.open(io.BytesIO(data)) as decoded:
        assert (decoded.format, decoded.mode, decoded.size) == ("PNG", "RGB", shape[1::-1])
        decoded.verify()  # chunk CRCs
    assert np.array_equal(iio.imread(data, extension=".png"), image[:, :, :3])


@pytest.mark.parametrize("level", [-1, 10, 1.5])
def test_encode_png_rejects_bad_levels(level):
    with pytest.raises(ValidationError, match="compress_level"):
        encode_png(np.zeros((2, 2, 3), np.uint8), level)


def test_png_size_rejects_damaged_and_foreign_files(tmp_path):
    good = write_png_atomic(tmp_path / "good.png", frames(1)[0]).read_bytes()
    (tmp_path / "cut.png").write_bytes(good[: len(good) // 2])
    (tmp_path / "empty.png").write_bytes(b"")
    Image.new("L", (W, H)).save(tmp_path / "grey.png")
    for name in ("cut.png", "empty.png", "grey.png", "missing.png"):
        assert png_size(tmp_path / name) is None, name


def test_failed_png_write_is_an_export_error_and_leaves_nothing(tmp_path, monkeypatch):
    def full_disk(*args, **kwargs):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(images.os, "replace", full_disk)
    with pytest.raises(ExportError, match="a.png: No space left on device"):
        write_png_atomic(tmp_path / "a.png", frames(1)[0])
    assert list(tmp_path.iterdir()) == []


def test_png_folder_that_cannot_be_created(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    with pytest.raises(ExportError, match="cannot create the folder"):
        PngSequenceWriter(blocker / "frames" / "f_%03d.png", W, H, 30)


def test_png_sequence_lists_complete_frames_and_removes_temporaries(tmp_path):
    writer = PngSequenceWriter(tmp_path / "f_%03d.png", W, H, 30)
    for k in (0, 1, 3):
        writer.write(k, frames(4)[k])
    (tmp_path / "f_002.png").write_bytes(b"\x89PNG half")  # damaged
    stale = tmp_path / ".f_004.png.abc123.tmp"
    stale.write_bytes(b"half-written")
    unrelated = tmp_path / ".notes.txt.x.tmp"
    unrelated.write_bytes(b"keep")
    reopened = PngSequenceWriter(tmp_path / "f_%03d.png", W, H, 30)
    assert not stale.exists() and unrelated.exists()
    assert reopened.completed_frames(5) == {0, 1, 3}
    assert reopened.existing_frames(5) == {0, 1, 2, 3}
    assert reopened.frame_path(7) == tmp_path / "f_007.png"
    smaller = PngSequenceWriter(tmp_path / "f_%03d.png", W // 2, H, 30)
    assert smaller.completed_frames(5) == set()  # the wrong size is not complete


def test_remove_stale_temporaries_by_name(tmp_path):
    (tmp_path / ".a.png.1.tmp").write_bytes(b"")
    (tmp_path / ".b.gif.2.tmp").write_bytes(b"")
    removed = remove_stale_temporaries(tmp_path, "*.png")
    assert [Path(p).name for p in removed] == [".a.png.1.tmp"]
    assert (tmp_path / ".b.gif.2.tmp").exists()
