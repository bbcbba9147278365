"""The frame pipeline shared by ``luciole video --workers`` and :func:`luciole.render_batch`:
frames in (scene, settings, item), images out, on a Dask client or in this process."""

from __future__ import annotations

import itertools
import time as _time
import uuid
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

from luciole.errors import FarmError
from luciole.farm.jobs import FrameItem, RenderSettings
from luciole.farm.scenes import SceneSource
from luciole.farm.worker import ChunkResult, FrameFailure, render_chunk

#: Tasks in flight per worker: one running, one queued behind it, so no worker waits for
#: the scheduler.
TASKS_PER_WORKER = 2
#: Bytes of frames in flight (running, finished, waiting to be written in order) at most:
#: chunks are made smaller when their frames are big (1080p RGB: 6.2 MB a frame).
FRAMES_IN_FLIGHT_BYTES = 1 << 30
_RECOUNT_SECONDS = 2.0  # how often the number of workers is asked again (workers come and go)


@dataclass(frozen=True)
class Work:
    """One frame to render: its scene (``data``: the pickled bytes or the Scene for an
    ``"object"`` source, else None), the renderer settings and the frame."""

    source: SceneSource
    settings: RenderSettings
    item: FrameItem
    data: Any = None


@dataclass
class FarmStats:
    """What a run measured: tasks and frames, the per-task ``overhead`` (s), the workers'
    ``frame_seconds`` (moving average), the largest ``chunk`` given (frames per task), the
    ``workers``, and ``busy_seconds``: the workers' time loading and rendering, summed."""

    tasks: int = 0
    frames: int = 0
    overhead: float = 0.0
    frame_seconds: float | None = None
    chunk: int = 1
    workers: int = 0
    busy_seconds: float = 0.0


def rendered(client, works: Iterator[Work], *, in_order: bool, total: int | None = None,
             stats: FarmStats | None = None, chunk: int | None = None
             ) -> Iterator[tuple[FrameItem, Any]]:  # fmt: skip
    """Render ``works`` and yield ``(item, image)``: in the order of ``works`` with
    ``in_order``, else as frames finish; serially in this process when ``client`` is None.
    ``total`` (the number of works, if known) sizes the last tasks; ``chunk`` fixes the
    frames per task instead of :class:`~luciole.farm.schedule.ChunkSizer`'s choice
    (benchmarks compare them).

    Raises
    ------
    FarmError
        For the first frame that fails, naming it, the worker and the worker's message;
        the frames yielded before it are complete.
    """
    stats = stats if stats is not None else FarmStats()
    if client is None:
        yield from _serial(works, stats)
    else:
        yield from _distributed(client, works, in_order, total, stats, chunk)


def _serial(works: Iterator[Work], stats: FarmStats):
    for work in works:
        result = render_chunk(work.source, work.settings, [work.item], work.data)
        stats.tasks += 1
        failure = yield from _frames_of(result, {work.item.index: work.item}, stats)
        if failure is not None:
            raise FarmError(_failure_message(failure))


def _frames_of(result: ChunkResult, items: dict[int, FrameItem], stats: FarmStats):
    """Yield the frames of ``result``; returns its failure (or None)."""
    for index, image in result.frames:
        stats.frames += 1
        yield items[index], image
    return result.failure


def _failure_message(failure: FrameFailure) -> str:
    where = f" on worker {failure.worker}" if not failure.worker.startswith("pid ") else ""
    return f"{failure.label} failed{where}: {failure.message}"


def _distributed(client, works: Iterator[Work], in_order: bool, total, stats: FarmStats,
                 fixed_chunk: int | None):  # fmt: skip
    from luciole.farm.cluster import worker_count
    from luciole.farm.schedule import ChunkSizer, TaskFailedError, measure_overhead, run_tasks

    run = uuid.uuid4().hex[:8]
    stats.workers = worker_count(client)
    stats.overhead = measure_overhead(client)
    sizer = ChunkSizer(stats.overhead)
    works = iter(works)
    given = 0
    scattered: dict[str, Any] = {}  # source key -> the future of its pickled bytes
    counted = [_time.perf_counter(), stats.workers]
    frame_bytes = [0]  # of one rendered frame, once one came back

    def window() -> int:
        return TASKS_PER_WORKER * workers()

    def workers() -> int:
        now = _time.perf_counter()
        if now - counted[0] > _RECOUNT_SECONDS:
            counted[:] = [now, worker_count(client)]
            stats.workers = counted[1]
        return counted[1]

    failure: FrameFailure | None = None  # the first frame (by index) that failed

    def next_task():
        nonlocal works, given
        first = next(works, None) if failure is None else None
        if first is None:
            return None
        remaining = (total - given) if total is not None else 1 << 30
        size = fixed_chunk or sizer.size(remaining, workers())
        if frame_bytes[0]:
            size = min(size, max(1, FRAMES_IN_FLIGHT_BYTES // (frame_bytes[0] * window())))
        stats.chunk = max(stats.chunk, size)
        chunk = [first]
        for work in works:
            if work.source.key != first.source.key or work.settings != first.settings:
                works = itertools.chain([work], works)
                break
            chunk.append(work)
            if len(chunk) >= size:
                break
        given += len(chunk)
        data = first.data
        if first.source.kind != "object" and first.data is not None:  # a pickle, or bakes
            if first.source.key not in scattered:
                scattered[first.source.key] = client.scatter(first.data, hash=False)
            data = scattered[first.source.key]
        items = [w.item for w in chunk]
        key = f"luciole-frames-{run}-{items[0].index}-{items[-1].index}"
        return render_chunk, (first.source, first.settings, items, data), key, items

    try:
        for items, result in run_tasks(client, next_task, window, in_order):
            stats.tasks += 1
            stats.busy_seconds += result.load_seconds + result.render_seconds
            if result.frames and not frame_bytes[0]:
                frame_bytes[0] = _nbytes(result.frames[0][1])
            sizer.observe(len(result.frames), result.render_seconds)
            stats.frame_seconds = sizer.frame_seconds
            failed = yield from _frames_of(result, {item.index: item for item in items}, stats)
            if failed is not None and in_order:
                raise FarmError(_failure_message(failed))
            if failed is not None and (failure is None or failed.index < failure.index):
                # Out of order: no new task, but the tasks in flight finish, so that every
                # frame before the first failing one is written, as a serial run writes them.
                failure = failed
    except TaskFailedError as failed:
        raise FarmError(_task_failure(failed)) from None
    if failure is not None:
        raise FarmError(_failure_message(failure))


def _nbytes(image) -> int:
    if isinstance(image, dict):
        return sum(_nbytes(part) for part in image.values())
    return len(image) if isinstance(image, bytes) else int(image.nbytes)


def _task_failure(failed) -> str:
    items, error = failed.tag, failed.error
    frames = items[0].label if len(items) == 1 else f"{items[0].label} to {items[-1].label}"
    name = type(error).__name__
    if name == "KilledWorker":
        return (
            f"{frames}: every worker that ran them died (Dask's "
            "distributed.scheduler.allowed-failures times); see the workers' logs "
            "(out of memory? a crash in the OpenGL driver?)"
        )
    if isinstance(error, ModuleNotFoundError):
        return (
            f"{frames}: a worker cannot import {error.name!r}: install luciole[farm] (the same "
            "version as here) on every worker"
        )
    return f"{frames}: the task failed on the cluster: {name}: {error}"
