"""Exporting an animation: render frames at exact times and write them to a video or sequence.

Frame ``k`` of an export is the scene at time ``t_k = start + k / fps`` seconds, for
``k = 0 .. N - 1`` with ``N = round(duration * fps)`` (halves round up). The end time
``start + duration`` is excluded: for a looping scene it is the first frame again, so the video
loops seamlessly. Each frame is rendered from ``t_k`` alone (the animation clock is
stateless), so frame ``k`` equals ``lc.render(scene, camera, width, height, time=t_k)``.

Reading pixels back and encoding overlap with rendering: the GL thread draws frame ``k + 1``
while frame ``k`` is read back (two pixel-pack buffers, when ``readback="pbo"``) and a writer
thread encodes frames from a bounded queue.

PNG sequences resume: a folder keeps a small manifest (``.luciole-export.json``) of the
settings that decide the pixels (size, samples, fps, start, scene fingerprint); running the same
export again skips the frames already complete on disk and renders only the missing ones.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import queue
import threading
import time as _time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from luciole.errors import ExportError, LucioleError, ValidationError
from luciole.io.frame_outputs import FrameOutputFiles, check_ids_fit, data_names
from luciole.io.video import FrameWriter, PngSequenceWriter, open_writer, parse_output

MANIFEST_NAME = ".luciole-export.json"
#: The most frames one export renders (about 9 hours at 30 frames/s); more is refused before
#: anything starts (``--duration 1e12`` or ``--fps 1e7`` are mistakes, not plans).
MAX_FRAMES = 1_000_000
READBACKS = ("sync", "pbo")
DEFAULT_READBACK = "sync"  # measured faster or equal on Mesa llvmpipe; see bench_export.py


@dataclass(frozen=True)
class ExportResult:
    """What an export did.

    Attributes
    ----------
    path : Path
        The file written, or the frame pattern of a PNG sequence.
    kind : {"mp4", "gif", "png"}
    frame_count : int
        Frames in the output (``N``).
    rendered, skipped : int
        Frames rendered by this run, and frames already complete (PNG resume).
    seconds : float
        Wall-clock time of the run, writer closed.
    width, height : int
    fps : float
    """

    path: Path
    kind: str
    frame_count: int
    rendered: int
    skipped: int
    seconds: float
    width: int
    height: int
    fps: float

    @property
    def frames_per_second(self) -> float:
        """Frames rendered and written per wall-clock second by this run."""
        return self.rendered / self.seconds if self.seconds > 0 else float("inf")


def check_positive(value, name: str) -> float:
    """``value`` as a finite float > 0, else :class:`ValidationError` naming ``name``."""
    number = check_finite(value, name)
    if number <= 0:
        raise ValidationError(f"{name}: expected a number > 0, got {value!r}")
    return number


def check_finite(value, name: str) -> float:
    """``value`` as a finite float, else :class:`ValidationError` naming ``name``."""
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ValidationError(f"{name}: expected a number, got {value!r}") from None
    if not math.isfinite(number):
        raise ValidationError(f"{name}: expected a finite number, got {value!r}")
    return number


def frame_count(fps: float, duration: float) -> int:
    """``N = round(duration * fps)``, halves up; 1 to :data:`MAX_FRAMES`, or
    :class:`ValidationError`."""
    fps, duration = check_positive(fps, "fps"), check_positive(duration, "duration")
    total = duration * fps + 0.5
    if not math.isfinite(total) or total >= MAX_FRAMES + 1:
        raise ValidationError(
            f"duration: {duration:g} s at {fps:g} frames/s is {duration * fps:.3g} frames, "
            f"more than one export renders ({MAX_FRAMES:,}); lower --duration or --fps"
        )
    count = math.floor(total)
    if count < 1:
        raise ValidationError(
            f"duration: {duration:g} s at {fps:g} frames/s gives no frame; "
            f"pass a duration of at least {0.5 / fps:g} s"
        )
    return count


def frame_times(fps: float, duration: float, start: float = 0.0) -> np.ndarray:
    """The exact frame times ``start + k / fps`` for ``k = 0 .. N - 1``, in seconds.

    The end ``start + duration`` is excluded (for a loop it equals the first frame).
    """
    count = frame_count(fps, duration)
    start = check_finite(start, "start")
    return start + np.arange(count, dtype=np.float64) / float(fps)


def default_duration(scene) -> float:
    """``scene.duration`` if set, else the last key time; :class:`ValidationError` if neither."""
    from luciole.animation import animation_duration

    duration = animation_duration(scene)
    if not duration or duration <= 0:
        raise ValidationError(
            "duration: the scene has no loop duration and no keyframes after t = 0; "
            "pass a duration (--duration SECONDS)"
        )
    return float(duration)


def export_video(
    scene,
    camera,
    output,
    *,
    fps: float = 30.0,
    duration: float | None = None,
    start: float = 0.0,
    width: int | None = None,
    height: int | None = None,
    samples: int = 0,
    colorspace: str = "linear",
    renderer=None,
    progress: Callable[[int, int], None] | None = None,
    overwrite: bool = False,
    fingerprint: str | None = None,
    readback: str = DEFAULT_READBACK,
    queue_size: int = 4,
    writer_options: dict | None = None,
    outputs=None,
    device: int | None = None,
    tone_mapping: str | None = None,
) -> ExportResult:
    """Render ``scene`` at ``start + k / fps`` and write the frames to ``output``.

    Parameters
    ----------
    scene : Scene
    camera : Camera or None
        None uses the scene's camera, as :meth:`Renderer.draw` does.
    output : str or Path
        ``NAME.mp4``, ``NAME.gif``, a folder, or a pattern like ``frames/frame_%05d.png``
        (see :mod:`luciole.io.video`).
    fps : float, > 0, default 30
    duration : float, > 0, optional
        Seconds; default :func:`default_duration` (the loop length, else the last key time).
    start : float, default 0
        Time of frame 0, in seconds.
    width, height : int, optional
        Frame size in pixels; default the renderer's size, else 640 x 480.
    samples : int, default 0
        MSAA samples of the renderer created here (ignored when ``renderer`` is given).
    colorspace : {"linear", "srgb"}, default "linear"
        Of the frames, for the renderer created here (see :class:`luciole.Renderer`).
    renderer : Renderer, optional
        Reuse a renderer (it is resized); by default one is created and released.
    progress : callable(done, total), optional
        Called on the calling thread after each frame with the frames finished so far
        (written or skipped) and ``N``. An exception it raises (e.g. KeyboardInterrupt)
        stops the export after the frames already rendered are written.
    overwrite : bool, default False
        PNG sequences: render every frame even if complete frames exist, and replace a
        manifest of other settings (otherwise that is an :class:`ExportError`).
    fingerprint : str, optional
        Identifies the scene content (the CLI passes a hash of the scene file); a PNG
        sequence of another fingerprint is not resumed.
    readback : {"sync", "pbo"}, default "sync"
        "pbo" reads frame ``k`` through a pixel-pack buffer while frame ``k + 1`` is drawn.
    queue_size : int, default 4
        Frames waiting for the writer thread before rendering blocks.
    writer_options : dict, optional
        Passed to the writer (``crf``, ``preset`` for MP4, ``compress_level`` for PNG).
    outputs : names, optional
        Data outputs to write beside each frame (``("depth", "normal", "id")``, see
        :mod:`luciole.io.frame_outputs`): ``frame_00012_depth.npy`` beside
        ``frame_00012.png`` in a PNG sequence, in ``NAME_outputs/`` for ``NAME.mp4`` or
        ``NAME.gif``. A PNG frame counts as complete for resuming only with all its outputs.
    device : int, optional
        EGL device of the renderer created here (see :class:`luciole.Renderer`).
    tone_mapping : {None, "aces", "agx", "neutral"}
        Of the renderer created here (see :class:`luciole.Renderer`).

    Returns
    -------
    ExportResult

    Raises
    ------
    ValidationError
        Bad fps, duration, start, size, readback or output path (the message names it).
    ExportError
        Writing failed. An MP4 or GIF is published only when finished: after any failure or
        interrupt the target keeps its previous content, and the frames written so far are
        in ``NAME.partial.mp4`` (closed and playable; deleted when the writer itself failed),
        named in the message.
    """
    fps = check_positive(fps, "fps")
    duration = default_duration(scene) if duration is None else check_positive(duration, "duration")
    times = FrameTimes(frame_count(fps, duration), fps, check_finite(start, "start"))
    if readback not in READBACKS:
        raise ValidationError(f"readback: expected one of {READBACKS}, got {readback!r}")
    spec = parse_output(output)
    names = data_names(outputs) if outputs is not None else ()
    if "id" in names:
        check_ids_fit(scene)
    own_renderer = renderer is None
    if own_renderer:
        from luciole.gl.renderer import Renderer

        renderer = Renderer(width or 640, height or 480, samples=samples, colorspace=colorspace,
                            device=device, tone_mapping=tone_mapping)  # fmt: skip
    try:
        if width or height:
            resize_renderer(renderer, width or renderer.width, height or renderer.height)

        def rendered(todo, _in_order, _count):
            for k in todo:
                renderer.draw(scene, camera, time=float(times[k]))
                image = renderer.read_async() if readback == "pbo" else renderer.read()
                yield (k, image, renderer.read_outputs(names)) if names else (k, image)

        settings = export_settings(*renderer.size, renderer.samples, renderer.colorspace,
                                   fps, times[0], fingerprint)  # fmt: skip
        return export_frames(spec.path, rendered, len(times), settings, overwrite=overwrite,
                             progress=progress, queue_size=queue_size,
                             writer_options=writer_options, outputs=names)  # fmt: skip
    finally:
        if own_renderer:
            renderer.release()


def export_settings(width, height, samples, colorspace, fps, start, fingerprint) -> dict:
    """The settings that decide an export's pixels, as its PNG folder's manifest records them
    (a run with other settings does not resume there)."""
    return {"width": int(width), "height": int(height), "samples": int(samples),
            "colorspace": colorspace, "fps": float(fps), "start": float(start),
            "fingerprint": fingerprint}  # fmt: skip


def export_frames(
    output,
    frames: Callable,
    count: int,
    settings: dict,
    *,
    overwrite: bool = False,
    progress: Callable[[int, int], None] | None = None,
    queue_size: int = 4,
    writer_options: dict | None = None,
    outputs: tuple[str, ...] = (),
) -> ExportResult:
    """Write the ``count`` frames that ``frames`` renders to ``output``, resuming a PNG sequence.

    The part of :func:`export_video` that does not render, shared with the render farm
    (:mod:`luciole.farm`): the writer, the data output files, the manifest and resume, the
    writer thread, the progress calls and the partial file on failure are the same whoever
    renders.

    Parameters
    ----------
    output : str or Path
        As for :func:`export_video`.
    frames : callable(todo, in_order, todo_count) -> iterator of (index, image[, outputs])
        Renders the ``todo_count`` frames of ``todo`` (an iterator of increasing indices, never
        a list of all of them) and yields ``(k, image)``, an image being an (H, W, 3) uint8
        array or a read handle with ``result()`` (or, for a PNG sequence, the bytes of the
        PNG file already encoded at the writer's ``compress_level``), followed by the dict of
        the data ``outputs`` (arrays, or their files' bytes) when there are any. With
        ``in_order`` (MP4, GIF) they must come in the order of ``todo``; without (PNG
        sequences), in any order.
    count : int
        Frames of the export (``N``).
    settings : dict
        :func:`export_settings` of the frames (``width``, ``height`` and ``fps`` also set up
        the writer).
    outputs : tuple of str
        The data outputs written beside each frame (:func:`luciole.io.frame_outputs.data_names`).
    overwrite, progress, queue_size, writer_options
        As for :func:`export_video`.
    """
    spec = parse_output(output)
    width, height, fps = settings["width"], settings["height"], settings["fps"]
    began = _time.perf_counter()
    writer = open_writer(spec.path, width, height, fps, **(writer_options or {}))
    files = None
    if outputs:
        files = (FrameOutputFiles(writer.path, outputs) if isinstance(writer, PngSequenceWriter)
                 else FrameOutputFiles.for_video(spec.path, outputs))  # fmt: skip
        files.prepare()
    done = set()
    if isinstance(writer, PngSequenceWriter):
        done = _resume_state(writer, settings, count, overwrite)
        if files is not None:
            done = {k for k in done if files.complete(k)}
        writer.frames_expected = count - len(done)  # the first frame checks the disk space
    todo = (k for k in range(count) if k not in done)  # never a list of N frames
    rendered = frames(todo, writer.sequential, count - len(done))
    _run(rendered, count, len(done), writer, queue_size, progress, files)
    seconds = _time.perf_counter() - began
    return ExportResult(spec.path, spec.kind, count, count - len(done), len(done), seconds,
                        width, height, fps)  # fmt: skip


class FrameTimes:
    """``start + k / fps`` for ``k < count``, computed when asked (as :func:`frame_times`)."""

    def __init__(self, count: int, fps: float, start: float):
        self.count, self.fps, self.start = count, float(fps), float(start)

    def __len__(self) -> int:
        return self.count

    def __getitem__(self, k: int) -> float:
        return self.start + k / self.fps


def resize_renderer(renderer, width: int, height: int) -> None:
    """``renderer.resize``, refusing what the driver cannot allocate with a clear message."""
    import moderngl

    from luciole.errors import ContextError
    from luciole.gl.context import check_target, target_failure

    if (width, height) == renderer.size:
        return
    check_target(renderer.ctx, width, height, renderer.samples)
    try:
        renderer.resize(width, height)
    except (moderngl.Error, ContextError) as exc:  # the renderer reports GL errors so
        raise target_failure(renderer.ctx, exc, width, height, renderer.samples) from None


def _run(frames, total, skipped, writer, queue_size, progress, files=None) -> None:
    """Queue the frames of the iterator ``frames`` (which renders them, on this thread) to
    the writer thread; always closes the writer.

    A finished MP4 or GIF is published over the target; one that stops early (an error, an
    interrupt) is not: the target keeps its previous content and the frames written so far
    go to :func:`~luciole.io.video.partial_path`, named in the error.
    """
    pipeline = _WriterThread(writer, queue_size, files)
    pending = None  # (index, image or read handle[, outputs]) drawn but not yet queued
    finished = False
    try:
        if progress is not None:
            progress(skipped, total)
        for current in frames:
            if pending is not None:
                # Cleared first: a frame interrupted while being queued is never queued twice.
                frame, pending = pending, None
                pipeline.put(*frame)
            pending = current
            if progress is not None:
                progress(skipped + pipeline.written, total)
        if pending is not None:
            frame, pending = pending, None
            pipeline.put(*frame)
        finished = True
    except BaseException as exc:
        # Also on errors and KeyboardInterrupt: write what was rendered, keep it apart.
        with contextlib.suppress(ExportError):
            if pending is not None and pipeline.error is None:
                pipeline.put(*pending)
        pipeline.finish()
        kept = writer.abort(keep=pipeline.error is None)
        if pipeline.error is not None:
            raise _as_export_error(pipeline.error, writer) from pipeline.error
        if kept is not None:
            note = _partial_note(writer, kept)
            if isinstance(exc, LucioleError):
                raise type(exc)(f"{exc}; {note}") from exc
            if hasattr(exc, "add_note"):  # Python 3.11+
                exc.add_note(note)
        raise
    finally:
        if finished:
            pipeline.finish()
            try:
                writer.close()
            except ExportError as exc:
                if pipeline.error is None:
                    pipeline.error = exc
    if pipeline.error is not None:
        raise _as_export_error(pipeline.error, writer) from pipeline.error
    if progress is not None:
        progress(total, total)


def _partial_note(writer: FrameWriter, kept: Path) -> str:
    before = "left as it was" if writer.path.exists() else "not written"
    return f"{writer.path} was {before}; the {writer.frames_written} frames written are in {kept}"


class _WriterThread:
    """Writes queued frames on a background thread, in queue order."""

    def __init__(self, writer: FrameWriter, size: int, files=None):
        self.writer = writer
        self.files = files  # FrameOutputFiles of the data outputs, or None
        self.written = 0
        self.error: BaseException | None = None
        self._queue: queue.Queue = queue.Queue(maxsize=max(1, int(size)))
        self._thread = threading.Thread(target=self._work, name="luciole-export", daemon=True)
        self._thread.start()

    def put(self, index: int, image, outputs: dict | None = None) -> None:
        """Queue frame ``index`` (an array, or a read handle resolved here) and its data
        ``outputs``; raises if writing failed."""
        if self.error is not None:
            raise _as_export_error(self.error, self.writer)
        if hasattr(image, "result"):
            image = image.result()
        while True:
            try:
                self._queue.put((index, image, outputs), timeout=0.1)
                return
            except queue.Full:
                if self.error is not None:
                    raise _as_export_error(self.error, self.writer) from None

    def finish(self) -> None:
        """Write every queued frame (unless writing failed) and stop the thread."""
        self._queue.put(None)
        self._thread.join()

    def _work(self) -> None:
        while True:
            item = self._queue.get()
            if item is None:
                return
            if self.error is not None:
                continue  # drain without writing after a failure
            index, image, outputs = item
            try:
                if outputs is not None:  # before the frame: a complete frame has its outputs
                    self.files.write(index, outputs)
                if isinstance(image, bytes):  # a PNG file encoded by a farm worker
                    self.writer.write_encoded(index, image)
                else:
                    self.writer.write(index, image)
                self.written += 1
            except BaseException as exc:  # reported on the GL thread
                self.error = exc


def _as_export_error(error: BaseException, writer: FrameWriter) -> ExportError:
    if isinstance(error, ExportError):
        return error
    reason = getattr(error, "strerror", None) or str(error) or type(error).__name__
    return ExportError(
        f"writing {writer.path} failed: {reason}; {writer.frames_written} frames were written"
    )


def _resume_state(writer: PngSequenceWriter, settings: dict, count: int, overwrite: bool):
    """Frames to skip, after checking (or writing) the folder's manifest."""
    manifest_path = writer.folder / MANIFEST_NAME
    manifest = _read_manifest(manifest_path)
    previous = manifest.get(writer.pattern)
    existing = writer.existing_frames(count)
    if not overwrite and existing:
        if previous is None:
            raise ExportError(
                f"{writer.folder} already holds frames named {writer.pattern} that luciole "
                "did not record; pass --overwrite (overwrite=True) to replace them, or choose "
                "another folder"
            )
        changed = [key for key in settings if previous.get(key) != settings[key]]
        if changed:
            details = ", ".join(
                f"{k} {previous.get(k)!r} there, {settings[k]!r} now" for k in changed
            )
            raise ExportError(
                f"{writer.folder} holds frames {writer.pattern} of another export ({details}); "
                "pass --overwrite (overwrite=True) to re-render every frame, or choose another "
                "folder"
            )
    manifest[writer.pattern] = settings
    _write_manifest(manifest_path, manifest)
    return set() if overwrite else writer.completed_frames(count)


def _read_manifest(path: Path) -> dict:
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return {}
    return data if isinstance(data, dict) else {}


def _write_manifest(path: Path, manifest: dict) -> None:
    temp = path.with_name(f"{path.name}.{os.getpid()}.tmp")
    try:
        temp.write_text(json.dumps(manifest, indent=2, sort_keys=True), encoding="utf-8")
        os.replace(temp, path)
    except OSError as exc:
        with contextlib.suppress(OSError):
            temp.unlink()
        raise ExportError(f"cannot write {path}: {exc.strerror or exc}") from exc
