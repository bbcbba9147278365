"""What runs in a worker process: a cache of loaded scenes and renderers, and the frame loop.

A worker keeps, between tasks (module state, so for the life of the worker process):

* the scenes it loaded, by :attr:`SceneSource.key`: a scene file is loaded once and used
  again while its size and modification time stay the same (a changed file is loaded
  again); a pickled scene once per content hash. The meshes and textures a renderer uploads
  stay uploaded with them;
* one :class:`~luciole.Renderer` (its own headless context) per samples, colorspace, tone
  mapping (a scene file's own) and EGL device (:func:`default_device`), resized when a task
  asks for another size.

A task is a chunk of frames of one scene (:func:`render_chunk`); each frame is rendered
exactly as a serial export renders it, which is why a farm's frames are bit-identical to a
serial run's. A frame that fails does not raise: the chunk stops there and its result says
which frame failed and why, so the client still writes the frames before it. The lock makes
tasks of one worker process run one at a time even if the worker has several threads (a
scene's animation is evaluated into the scene itself); give workers one thread each.
"""

from __future__ import annotations

import contextlib
import functools
import os
import threading
import time as _time
from collections import OrderedDict
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

from luciole.errors import LucioleError, ValidationError
from luciole.farm.jobs import FrameItem, RenderSettings
from luciole.farm.scenes import SceneSource, node_at

#: Scenes a worker keeps loaded (least recently used dropped first).
MAX_SCENES = 4

_lock = threading.RLock()
_scenes: OrderedDict[str, _Entry] = OrderedDict()
_renderers: dict[tuple, object] = {}
_counters = {"loads": 0, "frames": 0, "tasks": 0}


@dataclass
class FrameFailure:
    """A frame that could not be rendered: its index and label, where, and the message."""

    index: int
    label: str
    message: str
    worker: str


@dataclass
class ChunkResult:
    """What a task sends back: ``frames`` as ``(index, image)`` pairs in the chunk's order,
    up to the failed frame if one failed (``failure``), and the measured seconds."""

    frames: list = field(default_factory=list)
    failure: FrameFailure | None = None
    worker: str = ""
    load_seconds: float = 0.0
    render_seconds: float = 0.0


@dataclass
class _Entry:
    scene: object
    camera: object
    loaded: object | None  # the LoadedScene of a scene file (its size, samples, errors)
    stamp: tuple | None  # (size, mtime_ns) of the file when loaded
    index: dict | None = None  # nodes by name, for overrides
    base: list = field(default_factory=list)  # (object, {animated property: loaded value})
    animated: bool = False  # a timed frame changed the animated properties since loading


def worker_name() -> str:
    """The Dask worker's address, or ``"pid N"`` outside a worker."""
    with contextlib.suppress(ImportError, ValueError):
        from distributed import get_worker

        return get_worker().address
    return f"pid {os.getpid()}"


def default_device() -> int:
    """The EGL device this worker renders on when a job names none: ``LUCIOLE_DEVICE`` if
    set (start one ``dask worker`` per GPU with it); else, for a worker named by a number
    (``LocalCluster`` names them 0, 1, 2...), the GPUs of this machine taken round-robin
    (worker ``i`` on the ``i % n``-th GPU; Mesa's software device is left out when there is
    a GPU, device 0 when there is none); else 0."""
    chosen = os.environ.get("LUCIOLE_DEVICE")
    if chosen is not None:
        try:
            return int(chosen)
        except ValueError:
            raise ValidationError(
                f"LUCIOLE_DEVICE: expected a device index 0, 1, 2..., got {chosen!r}"
            ) from None
    name = None
    with contextlib.suppress(ImportError, ValueError):
        from distributed import get_worker

        name = get_worker().name
    if isinstance(name, int) and not isinstance(name, bool):
        from luciole.gl.devices import gpu_devices

        gpus = gpu_devices() or [0]
        return gpus[name % len(gpus)]
    return 0


def cache_info() -> dict:
    """This process's counters: scenes loaded, frames rendered, tasks run, scenes kept."""
    with _lock:
        return {**_counters, "scenes": len(_scenes), "renderers": len(_renderers)}


def clear_cache() -> None:
    """Drop every kept scene and release every renderer of this process."""
    with _lock:
        _scenes.clear()
        for renderer in _renderers.values():
            renderer.release()
        _renderers.clear()


def ping() -> float:
    """A task that does nothing (measures the scheduler's cost per task)."""
    return _time.perf_counter()


def render_chunk(source: SceneSource, settings: RenderSettings, items: list[FrameItem],
                 data=None) -> ChunkResult:  # fmt: skip
    """Render the frames ``items`` of the scene ``source`` (``data``: its pickled bytes, or
    the Scene itself for an ``"object"`` source); never raises for a failing frame."""
    result = ChunkResult(worker=worker_name())
    with _lock:
        _counters["tasks"] += 1
        began = _time.perf_counter()
        try:
            entry = _scene(source, data)
        except Exception as exc:
            first = items[0]
            result.failure = FrameFailure(first.index, first.label, _message(exc), result.worker)
            return result
        result.load_seconds = _time.perf_counter() - began
        began = _time.perf_counter()
        encoding = []  # (index, future of its files' bytes): frame k encodes while k+1 renders
        for item in items:
            try:
                image = _render(entry, settings, item)
            except Exception as exc:
                message = _message(exc, entry, item)
                result.failure = FrameFailure(item.index, item.label, message, result.worker)
                break
            if settings.png_level is not None:
                encoding.append((item.index, _encoder().submit(_encoded, image,
                                                               settings.png_level)))  # fmt: skip
            else:
                result.frames.append((item.index, image))
            _counters["frames"] += 1
        labels = {item.index: item.label for item in items}
        for index, future in encoding:
            try:
                result.frames.append((index, future.result()))
            except Exception as exc:  # an id above 65535 for a 16-bit PNG...
                result.failure = FrameFailure(index, labels[index], _message(exc), result.worker)
                break
        result.render_seconds = _time.perf_counter() - began
    return result


def _scene(source: SceneSource, data) -> _Entry:
    if source.kind == "object":  # the caller's live Scene: never kept (it may change)
        return _new_entry(data, None, None, None)
    entry = _scenes.get(source.key)
    if source.kind == "file":
        stamp = _file_stamp(source.path)
        if entry is None or entry.stamp != stamp:
            entry = _load_file(source, stamp)
            if data is not None:  # its dynamic systems, baked by the client
                from luciole.farm.bakes import install_bakes

                install_bakes(entry.scene, data)
    elif entry is None:
        import pickle

        scene, camera = pickle.loads(data)
        entry = _new_entry(scene, camera, None, None)
        _counters["loads"] += 1
    _scenes[source.key] = entry
    _scenes.move_to_end(source.key)
    while len(_scenes) > MAX_SCENES:
        _scenes.popitem(last=False)
    return entry


def _new_entry(scene, camera, loaded, stamp) -> _Entry:
    return _Entry(scene, camera, loaded, stamp, base=_animated_values(scene, camera))


def _file_stamp(path: str) -> tuple:
    from luciole.errors import SceneFileError

    try:
        stat = os.stat(path)
    except FileNotFoundError:
        raise SceneFileError(f"{path}: scene file not found") from None
    except OSError as exc:
        raise SceneFileError(f"{path}: cannot read the scene file ({exc.strerror})") from None
    return (stat.st_size, stat.st_mtime_ns)


def _load_file(source: SceneSource, stamp: tuple) -> _Entry:
    from luciole.farm.scenes import file_sha256
    from luciole.io.scene_file import load_scene

    if source.sha256 is not None:
        seen = file_sha256(source.path)
        if seen != source.sha256:
            raise ValidationError(
                f"{source.path}: the scene file this worker reads is not the client's "
                f"(SHA-256 {str(seen)[:12]}... here, {source.sha256[:12]}... there); every "
                "worker must read the same file"
            )
    loaded = load_scene(source.path)
    _counters["loads"] += 1
    return _new_entry(loaded.scene, loaded.camera, loaded, stamp)


def _animated_values(scene, camera) -> list:
    """The loaded values of every animated property (put back for frames without a time)."""
    from luciole.animation.evaluate import animatables
    from luciole.farm.overrides import _copy

    objects = animatables(scene)
    if camera is not None and not any(obj is camera for obj in objects):
        objects += animatables(camera)
    return [
        (obj, {t.property: _copy(getattr(obj, t.property)) for t in obj.tracks})
        for obj in objects
        if obj.tracks
    ]


def _renderer(settings: RenderSettings, entry: _Entry):
    from luciole.gl.renderer import Renderer
    from luciole.io.export import resize_renderer

    loaded = entry.loaded
    width = settings.width or (loaded.width if loaded else 640)
    height = settings.height or (loaded.height if loaded else 480)
    samples = (
        settings.samples if settings.samples is not None else (loaded.samples if loaded else 0)
    )
    colorspace = settings.colorspace or (loaded.colorspace if loaded else "linear")
    device = settings.device if settings.device is not None else default_device()
    # A scene file's tone mapping is part of its picture, as `luciole render` and a serial
    # `luciole video` draw it; a scene object has none of its own.
    tone_mapping = loaded.tone_mapping if loaded else None
    key = (samples, colorspace, device, tone_mapping)
    renderer = _renderers.get(key)
    if renderer is None or renderer.released:
        renderer = Renderer(width, height, samples=samples, colorspace=colorspace, device=device,
                            tone_mapping=tone_mapping)  # fmt: skip
        _renderers[key] = renderer
    resize_renderer(renderer, width, height)
    return renderer


def _render(entry: _Entry, settings: RenderSettings, item: FrameItem):
    from luciole.animation.evaluate import evaluate_frame
    from luciole.animation.properties import write_values
    from luciole.farm.overrides import applied, nodes_by_name

    renderer = _renderer(settings, entry)
    camera = item.camera
    if isinstance(camera, tuple):
        camera = node_at(entry.scene, camera)
    camera = camera if camera is not None else entry.camera
    if item.time is None and entry.animated:
        for obj, values in entry.base:
            write_values(obj, values)
        entry.animated = False
    outputs = settings.outputs
    if not item.overrides:
        image = renderer.render(entry.scene, camera, time=item.time, outputs=outputs)
    else:
        if item.time is not None:
            evaluate_frame(entry.scene, camera, item.time)
        if entry.index is None:
            entry.index = nodes_by_name(entry.scene)
        with applied(item.overrides, entry.scene, camera, entry.index):
            image = renderer.render(entry.scene, camera, outputs=outputs)
    entry.animated = entry.animated or item.time is not None
    return image


@functools.cache
def _encoder() -> ThreadPoolExecutor:
    """The thread that encodes PNG files while the next frame renders (zlib releases the GIL)."""
    return ThreadPoolExecutor(max_workers=1, thread_name_prefix="luciole-farm-encode")


def _encoded(image, level: int):
    """The files' bytes of a frame: the PNG of the colour image, each data output's file."""
    from luciole.io.frame_outputs import encode_output
    from luciole.io.images import encode_png

    if isinstance(image, dict):
        return {name: encode_png(array, level) if name == "color" else
                encode_output(name, array, level) for name, array in image.items()}  # fmt: skip
    return encode_png(image, level)


def _message(exc: Exception, entry: _Entry | None = None, item: FrameItem | None = None) -> str:
    """The worker's message for ``exc``: a luciole error as the serial CLI words it (naming
    the scene file and key), anything else with its type."""
    if isinstance(exc, LucioleError):
        if entry is not None and entry.loaded is not None:
            exc = entry.loaded.attribute(exc, time=item.time if item else None)
        return str(exc)
    return f"{type(exc).__name__}: {exc}"
