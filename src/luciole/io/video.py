"""Frame writers for animations: MP4 (H.264), animated GIF and numbered PNG sequences.

The output format follows from the path (:func:`parse_output`):

========================================  ==================================================
``NAME.mp4``                              H.264 in MP4 through the ffmpeg of imageio-ffmpeg,
                                          yuv420p (every player), even width and height
``NAME.gif``                              animated GIF, an adaptive 256-colour palette per
                                          frame, loops forever, at most 50 frames/s
``DIR/`` (or an existing folder, or a     numbered PNG sequence ``DIR/frame_00000.png``...
path without a suffix)
``DIR/NAME_%05d.png``                     numbered PNG sequence with that printf pattern
========================================  ==================================================

Every writer takes (H, W, 3) uint8 frames, row 0 at the top, through :meth:`FrameWriter.write`
and finishes the file in :meth:`FrameWriter.close`. MP4 and GIF files are written to
``NAME.partial.mp4`` (``.gif``) beside the target from the first frame and moved over it only
when finished, so an existing file is never replaced by a partial one, and a run that is
killed (SIGKILL, a lost machine) still leaves its frames under a visible name: ffmpeg runs in
a session of its own and finishes the MP4 when its input closes, and each GIF frame is flushed
whole. :meth:`FrameWriter.abort` (called on errors and interrupts, and by ``with`` when its
block raises) finishes the partial file (still playable) or deletes it, and leaves
``NAME.mp4`` as it was; the next export to the same name replaces an earlier partial file and
says so (:class:`luciole.errors.ExportWarning`). Failures raise
:class:`luciole.errors.ExportError` naming the file.
"""

from __future__ import annotations

import contextlib
import os
import re
import shutil
import subprocess
import sys
import tempfile
import warnings
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path

import numpy as np

from luciole.errors import ExportError, ExportWarning, ValidationError
from luciole.io.images import (
    as_rgb8,
    png_size,
    publish,
    remove_stale_temporaries,
    write_bytes_atomic,
    write_png_atomic,
)

SUPPORTED_OUTPUTS = (
    "NAME.mp4 (H.264 video)",
    "NAME.gif (animated GIF)",
    "DIR/ or DIR/NAME_%05d.png (numbered PNG sequence)",
)
DEFAULT_PATTERN = "frame_%05d.png"
GIF_MAX_FPS = 50.0  # GIF delays are whole 1/100 s; players slow delays under 2/100 s
_PLACEHOLDER = re.compile(r"%(0?[1-9]?\d?)d")


@dataclass(frozen=True)
class OutputSpec:
    """Where and how an animation is written.

    Attributes
    ----------
    kind : {"mp4", "gif", "png"}
    path : Path
        The file (MP4, GIF) or the frame pattern such as ``frames/frame_%05d.png``.
    """

    kind: str
    path: Path


def parse_output(output) -> OutputSpec:
    """The writer kind and path for ``output`` (see the module docstring for the forms).

    Raises
    ------
    ValidationError
        For an unknown extension (the message lists the supported forms), a ``.png`` path
        without a frame-number placeholder, or a malformed placeholder.
    """
    text = os.fspath(output)
    path = Path(text)
    suffix = path.suffix.lower()
    if "%" in text:
        if "%" in str(path.parent) or len(_PLACEHOLDER.findall(path.name)) != 1:
            raise ValidationError(
                f"output {text!r}: a PNG sequence pattern needs exactly one frame-number "
                f"placeholder such as %05d in the file name, e.g. frames/{DEFAULT_PATTERN}"
            )
        if path.name.count("%") != 1 or suffix != ".png":
            raise ValidationError(
                f"output {text!r}: a frame pattern must be a .png name with one placeholder, "
                f"e.g. frames/{DEFAULT_PATTERN}"
            )
        return OutputSpec("png", path)
    if text.endswith(("/", os.sep)) or path.is_dir() or not suffix:
        return OutputSpec("png", path / DEFAULT_PATTERN)
    if suffix == ".mp4":
        return OutputSpec("mp4", path)
    if suffix == ".gif":
        return OutputSpec("gif", path)
    if suffix == ".png":
        raise ValidationError(
            f"output {text!r}: a PNG sequence needs a frame-number placeholder, e.g. "
            f"{path.with_name(path.stem + '_%05d.png')}, or a folder such as {path.stem}/"
        )
    raise ValidationError(
        f"output {text!r}: unknown extension {suffix!r}; supported: " + ", ".join(SUPPORTED_OUTPUTS)
    )


def open_writer(output, width: int, height: int, fps: float, **options) -> FrameWriter:
    """A writer for ``output`` (format from :func:`parse_output`); ``options`` go to its class.

    Raises
    ------
    ValidationError
        When the format cannot hold these frames (odd MP4 size, GIF above 50 frames/s).
    ExportError
        When the file or folder cannot be created.
    """
    spec = parse_output(output)
    writer_class = {"mp4": Mp4Writer, "gif": GifWriter, "png": PngSequenceWriter}[spec.kind]
    return writer_class(spec.path, width, height, fps, **options)


class FrameWriter:
    """Base of the writers: frames in, one file (or sequence) out.

    Parameters
    ----------
    path : Path
    width, height : int
        Frame size in pixels; every frame must have it.
    fps : float
        Frames per second (> 0).
    """

    kind = ""
    sequential = True  # frames must arrive as 0, 1, 2... (False: any order, resumable)

    def __init__(self, path, width: int, height: int, fps: float):
        self.path = Path(path)
        self.width, self.height, self.fps = int(width), int(height), float(fps)
        self.frames_written = 0
        _make_folder(self.path.parent)

    def completed_frames(self, count: int) -> set[int]:
        """Indices in ``range(count)`` already complete on disk (resumable writers only)."""
        return set()

    def write(self, index: int, image) -> None:
        """Write frame ``index`` (an (H, W, 3) uint8 array, row 0 at the top)."""
        frame = as_rgb8(image)
        if frame.shape[:2] != (self.height, self.width):
            raise ValidationError(
                f"frame {index}: expected {self.width} x {self.height} pixels, "
                f"got {frame.shape[1]} x {frame.shape[0]}"
            )
        self._write(index, frame)
        self.frames_written += 1

    def _write(self, index: int, frame: np.ndarray) -> None:
        raise NotImplementedError

    def close(self) -> None:
        """Finish the output; safe to call twice."""

    def abort(self, keep: bool = True) -> Path | None:
        """Stop without publishing: the target is left as it was before this writer.

        With ``keep`` the frames written so far are finished into :func:`partial_path`
        (which is returned), else they are deleted; None when nothing was kept. PNG
        sequences keep their complete frames either way (each one is already published).
        """
        self.close()
        return None

    def __enter__(self) -> FrameWriter:
        return self

    def __exit__(self, exc_type, *exc) -> None:
        if exc_type is None:
            self.close()
        else:
            self.abort()


def partial_path(path) -> Path:
    """Where an unfinished MP4 or GIF export is kept: ``NAME.partial.mp4`` beside ``NAME.mp4``."""
    path = Path(path)
    return path.with_name(f"{path.stem}.partial{path.suffix}")


def start_partial(path) -> Path:
    """Create (empty) the file an MP4 or GIF export of ``path`` is written to until it is
    finished, :func:`partial_path`; an earlier one, left by an export that was interrupted or
    killed, is replaced with an :class:`~luciole.errors.ExportWarning` saying so.

    Hidden temporary files of older luciole versions (``.NAME.XXXX.tmp``) are deleted.
    """
    path = Path(path)
    remove_stale_temporaries(path.parent, path.name)
    partial = partial_path(path)
    if partial.exists():
        warnings.warn(
            f"{partial}: an earlier unfinished export of {path.name} was found and replaced "
            "(rename it before exporting again to keep it)",
            ExportWarning, stacklevel=3,
        )  # fmt: skip
    try:
        with open(partial, "wb"):
            pass
    except OSError as exc:
        raise ExportError(f"cannot write {partial}: {exc.strerror or exc}") from exc
    return partial


def _publish_finished(temp: Path, path: Path) -> None:
    """Move the finished ``temp`` over ``path``; on failure delete it and say why."""
    try:
        publish(temp, path)
    except OSError as exc:
        _discard(temp, path, exc)


def _discard(temp: Path, path: Path, exc: OSError):
    """Delete ``temp`` and raise the ExportError of ``path`` for ``exc``."""
    with contextlib.suppress(OSError):
        temp.unlink()
    raise ExportError(f"cannot write {path}: {exc.strerror or exc}") from exc


def _keep_or_delete(partial: Path, keep: bool) -> Path | None:
    """Leave the unfinished ``partial`` file where it is (``keep``: returned) or delete it."""
    if keep and partial.exists():
        return partial
    with contextlib.suppress(OSError):
        partial.unlink()
    return None


class Mp4Writer(FrameWriter):
    """H.264 MP4 through the ffmpeg binary that imageio-ffmpeg ships.

    Parameters
    ----------
    path, width, height, fps
        See :class:`FrameWriter`; width and height must be even (yuv420p halves chroma).
    crf : int, 0..51, default 18
        x264 constant rate factor: 0 lossless, 18 visually lossless, 23 x264's default.
    preset : str, default "veryfast"
        x264 speed/size trade-off ("ultrafast" ... "veryslow").

    Notes
    -----
    The RGB frames are converted with the BT.709 matrix in limited range and tagged so, which
    decoders assume for video. ffmpeg runs in its own process group, so Ctrl-C reaches only
    Python, which then closes ffmpeg's input: the file gets its index and stays playable.
    """

    kind = "mp4"

    def __init__(self, path, width, height, fps, *, crf: int = 18, preset: str = "veryfast"):
        if width % 2 or height % 2:
            raise ValidationError(
                f"{path}: H.264 MP4 (yuv420p) needs an even width and height, got "
                f"{width} x {height}; use e.g. --size {width + width % 2}x{height + height % 2}, "
                "or write a GIF or PNG sequence"
            )
        super().__init__(path, width, height, fps)
        import imageio_ffmpeg

        self._temp = start_partial(self.path)  # ffmpeg writes here; close() publishes it
        self._finished = False

        rate = Fraction(self.fps).limit_denominator(1001000)
        command = [
            imageio_ffmpeg.get_ffmpeg_exe(), "-y", "-hide_banner", "-loglevel", "error",
            "-f", "rawvideo", "-pix_fmt", "rgb24", "-s", f"{self.width}x{self.height}",
            "-r", str(rate), "-i", "-", "-an",
            "-vf", "scale=out_color_matrix=bt709:out_range=tv",
            "-c:v", "libx264", "-preset", preset, "-crf", str(int(crf)), "-pix_fmt", "yuv420p",
            "-colorspace", "bt709", "-color_primaries", "bt709", "-color_trc", "bt709",
            "-color_range", "tv", "-f", "mp4", str(self._temp),
        ]  # fmt: skip
        self._log = tempfile.TemporaryFile()  # noqa: SIM115 (closed in close())
        group = (
            {"creationflags": subprocess.CREATE_NEW_PROCESS_GROUP}
            if sys.platform == "win32"
            else {"start_new_session": True}
        )
        try:
            self._process = subprocess.Popen(
                command, stdin=subprocess.PIPE, stdout=subprocess.DEVNULL, stderr=self._log,
                **group,
            )  # fmt: skip
        except OSError as exc:
            self._log.close()
            with contextlib.suppress(OSError):
                self._temp.unlink()
            raise ExportError(f"cannot start ffmpeg to write {self.path}: {exc}") from exc

    def _write(self, index: int, frame: np.ndarray) -> None:
        try:
            self._process.stdin.write(frame.data)
        except (OSError, ValueError) as exc:
            raise self._failure(f"while writing frame {index}") from exc

    def close(self) -> None:
        if self._finish():
            _publish_finished(self._temp, self.path)

    def abort(self, keep: bool = True) -> Path | None:
        try:
            finished = self._finish()
        except ExportError:
            finished = False  # ffmpeg failed: what it wrote is not a playable file
        if finished:
            return _keep_or_delete(self._temp, keep and self.frames_written > 0)
        with contextlib.suppress(OSError):
            self._temp.unlink()
        return None

    def _finish(self) -> bool:
        """Close ffmpeg's input and wait; True the first time, when the file is complete."""
        if self._finished:
            return False
        process = self._process
        if process.stdin is None or process.stdin.closed:
            return False
        with contextlib.suppress(OSError):
            process.stdin.close()
        code = process.wait()
        if code != 0:
            raise self._failure("while finishing the file")
        self._log.close()
        self._finished = True
        return True

    def _failure(self, when: str) -> ExportError:
        process = self._process
        with contextlib.suppress(OSError):
            process.stdin.close()
        code = process.wait()
        with contextlib.suppress(OSError):
            self._temp.unlink()  # never published: the target keeps its previous content
        self._log.seek(0)
        log = self._log.read().decode(errors="replace").strip().splitlines()
        self._log.close()
        # ffmpeg's first lines name the cause; the later ones are its consequences.
        reason = " | ".join(re.sub(r"\[[^]]* @ 0x[0-9a-f]+\] ", "", line) for line in log[:2])
        reason = reason or "no message"
        kept = f"; {self.path} was left as it was" if self.path.exists() else ""
        return ExportError(
            f"ffmpeg failed {when} of {self.path} (exit code {code}): {reason}; "
            f"{self.frames_written} frames had been sent to it{kept}"
        )


class GifWriter(FrameWriter):
    """Animated GIF: an adaptive 256-colour palette per frame, looping forever.

    Each frame is quantized as it arrives (Pillow's median cut, no dithering) and streamed to a
    temporary file beside ``path``, which :meth:`close` moves over ``path``. Only the
    rectangle that changed since the previous frame is stored (a still frame stores one
    pixel), but every frame is kept, so a decoder returns exactly one image per frame. GIF
    delays are whole hundredths of a second: frame ``k`` lasts
    ``round(100 (k + 1) / fps) - round(100 k / fps)`` of them, so the total length is exact.
    """

    kind = "gif"

    def __init__(self, path, width, height, fps):
        if fps > GIF_MAX_FPS:
            raise ValidationError(
                f"{path}: a GIF plays at most {GIF_MAX_FPS:g} frames/s (delays are whole "
                f"1/100 s and players slow shorter ones), got fps {fps:g}; lower --fps or "
                "write an MP4"
            )
        super().__init__(path, width, height, fps)
        self._temp = start_partial(self.path)
        self._stream = None  # opened at the first frame
        self._previous: np.ndarray | None = None

    def _write(self, index: int, frame: np.ndarray) -> None:
        from PIL import GifImagePlugin, Image

        image = Image.fromarray(frame, "RGB").quantize(256, dither=Image.Dither.NONE)
        box = _changed_box(self._previous, frame)
        self._previous = frame
        n = self.frames_written
        delay = 10 * max(1, round(100 * (n + 1) / self.fps) - round(100 * n / self.fps))
        try:
            if self._stream is None:
                self._stream = open(self._temp, "wb")  # noqa: SIM115 (closed in close())
                header, _ = GifImagePlugin.getheader(image.copy(), info={"loop": 0})
                self._stream.writelines(header)
            chunks = GifImagePlugin.getdata(
                image.crop(box), offset=box[:2], duration=delay, disposal=1,
                include_color_table=True,
            )  # fmt: skip
            # One write and a flush per frame: a killed run leaves whole frames on disk.
            self._stream.write(b"".join(chunks))
            self._stream.flush()
        except OSError as exc:
            raise ExportError(f"cannot write {self.path}: {exc.strerror or exc}") from exc

    def close(self) -> None:
        stream, self._stream = self._stream, None
        if stream is None:  # no frame written (or closed already): no GIF, no partial file
            _keep_or_delete(self._temp, keep=False)
            return
        try:
            with stream:
                stream.write(b";")  # GIF trailer
        except OSError as exc:
            _discard(self._temp, self.path, exc)
        _publish_finished(self._temp, self.path)

    def abort(self, keep: bool = True) -> Path | None:
        stream, self._stream = self._stream, None
        if stream is None:  # no frame written
            return _keep_or_delete(self._temp, keep=False)
        try:
            with stream:
                stream.write(b";")  # a valid GIF of the frames so far
        except OSError:
            keep = False
        return _keep_or_delete(self._temp, keep)


def _changed_box(previous: np.ndarray | None, frame: np.ndarray) -> tuple[int, int, int, int]:
    """(left, top, right, bottom) of the pixels that differ; one pixel when none does."""
    height, width = frame.shape[:2]
    if previous is None:
        return (0, 0, width, height)
    changed = np.any(previous != frame, axis=2)
    rows, cols = np.flatnonzero(changed.any(axis=1)), np.flatnonzero(changed.any(axis=0))
    if rows.size == 0:
        return (0, 0, 1, 1)
    return (int(cols[0]), int(rows[0]), int(cols[-1]) + 1, int(rows[-1]) + 1)


class PngSequenceWriter(FrameWriter):
    """Numbered 8-bit RGB PNG files, each written atomically; resumable.

    Parameters
    ----------
    path : Path
        A pattern with one printf placeholder, e.g. ``frames/frame_%05d.png``.
    width, height, fps
        See :class:`FrameWriter` (fps is not stored in PNG files).
    compress_level : int, 0..9, default 1
        zlib level; on rendered frames 1 is about 2.5 times faster than 6, files a third larger.

    Notes
    -----
    Opening the writer deletes temporary files that an interrupted run left behind;
    :meth:`completed_frames` lists the frames already complete (an undamaged RGB PNG of the
    right size), so an export can skip them. With :attr:`frames_expected` set (the frames
    this run will write), the first frame written measures the disk space the others need:
    when the disk holds less, an :class:`~luciole.errors.ExportError` says so then, not when
    the disk fills up hours later (:func:`check_disk_space`).
    """

    kind = "png"
    sequential = False

    def __init__(self, path, width, height, fps, *, compress_level: int = 1):
        super().__init__(path, width, height, fps)
        self.frames_expected: int | None = None
        self.compress_level = int(compress_level)
        self.folder = self.path.parent
        self.pattern = self.path.name
        remove_stale_temporaries(self.folder, _PLACEHOLDER.sub("*", self.pattern))

    def frame_path(self, index: int) -> Path:
        """The file of frame ``index``."""
        return self.folder / (self.pattern % index)

    def completed_frames(self, count: int) -> set[int]:
        size = (self.width, self.height)
        return {k for k in self.existing_frames(count) if png_size(self.frame_path(k)) == size}

    def existing_frames(self, count: int) -> set[int]:
        """Indices in ``range(count)`` whose file exists, complete or not (one folder listing,
        not one look-up per frame)."""
        try:
            names = os.listdir(self.folder)
        except OSError:
            return set()
        head, _, tail = _PLACEHOLDER.split(self.pattern, maxsplit=1)
        number = re.compile(re.escape(head) + r"(\d+)" + re.escape(tail))
        found = set()
        for name in names:
            match = number.fullmatch(name)
            if match and int(match[1]) < count and name == self.pattern % int(match[1]):
                found.add(int(match[1]))
        return found

    def _write(self, index: int, frame: np.ndarray) -> None:
        write_png_atomic(self.frame_path(index), frame, compress_level=self.compress_level)
        self._check_space(index)

    def write_encoded(self, index: int, data: bytes) -> None:
        """Write frame ``index`` from the bytes of its PNG file, encoded elsewhere (a render
        farm's worker) with :func:`luciole.io.images.encode_png` at :attr:`compress_level`."""
        write_bytes_atomic(self.frame_path(index), data)
        self._check_space(index)
        self.frames_written += 1

    def _check_space(self, index: int) -> None:
        if self.frames_written == 0 and self.frames_expected:
            check_disk_space(self.frame_path(index), self.frames_expected - 1, self.folder)


#: The share of a disk an export keeps free beyond its estimate (frames differ in size).
DISK_MARGIN = 0.1


def check_disk_space(first_frame: Path, frames_left: int, folder: Path) -> None:
    """Refuse, after the first frame, a PNG sequence the disk cannot hold.

    The estimate is ``frames_left`` more files of the first one's size, plus
    :data:`DISK_MARGIN` (10 %); it is compared with the free space of ``folder``'s disk.

    Raises
    ------
    ExportError
        When the estimate exceeds the free space: the message gives both, and what to do.
    """
    try:
        size = first_frame.stat().st_size
        free = shutil.disk_usage(folder).free
    except OSError:
        return  # nothing to measure: the writes themselves will say what fails
    needed = size * frames_left * (1.0 + DISK_MARGIN)
    if needed > free:
        raise ExportError(
            f"{folder}: the {frames_left} frames left need about {_megabytes(needed)} (the "
            f"first one, {first_frame.name}, took {_megabytes(size)}), but only "
            f"{_megabytes(free)} is free on that disk; free some space, write them elsewhere, "
            "or write fewer or smaller frames (--duration, --fps, --size) or an MP4; the "
            "frames written are kept and the same command resumes"
        )


def _megabytes(count: float) -> str:
    return f"{count / 1e6:.1f} MB" if count >= 1e5 else f"{count / 1e3:.1f} kB"


def _make_folder(folder: Path) -> None:
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ExportError(f"cannot create the folder {folder}: {exc.strerror or exc}") from exc
