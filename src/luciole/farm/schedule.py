"""Cutting frames into tasks, and keeping a bounded number of tasks in flight.

Every task costs the scheduler and the network a roughly fixed time, whatever it renders:
``overhead``, the round trip of a no-op task (:func:`measure_overhead`; a few milliseconds
on one machine). A task of ``n`` frames of ``f`` seconds each spends ``overhead / (n f)`` of
its time on that; :class:`ChunkSizer` picks the smallest ``n`` that keeps this under
:data:`OVERHEAD_FRACTION` (5 %), from the overhead measured at the start and the frame time
the workers report (a moving average), but no larger than leaves every worker a few tasks
(:data:`TAIL_TASKS_PER_WORKER`) to balance the end of the run (guided self-scheduling: the
last tasks are the smallest).

:func:`run_tasks` keeps at most ``window`` tasks submitted (so memory stays bounded however
many frames there are: finished frames wait on the workers, not in the client) and yields
their results in submission order (for MP4 and GIF) or as they finish (PNG, batches).
A worker that dies takes its tasks with it; Dask gives them to another worker, and a result
already computed but not yet fetched is computed again.
"""

from __future__ import annotations

import math
import time as _time
from collections import deque
from collections.abc import Callable, Iterator

OVERHEAD_FRACTION = 0.05
#: Never more frames than this in one task (a killed worker loses at most that much work).
MAX_CHUNK = 256
#: Tasks left for each worker at the end of the run: bounds the chunk from above so that
#: the last tasks finish together.
TAIL_TASKS_PER_WORKER = 3
_SMOOTHING = 0.3  # weight of the newest frame time in the moving average


class ChunkSizer:
    """Frames per task from the measured costs (see the module docstring).

    Parameters
    ----------
    overhead : float
        Seconds a task costs besides its frames (:func:`measure_overhead`).
    fraction : float, default :data:`OVERHEAD_FRACTION`
        Largest share of the work the overhead may take.
    """

    def __init__(self, overhead: float, fraction: float = OVERHEAD_FRACTION):
        self.overhead = float(overhead)
        self.fraction = float(fraction)
        self.frame_seconds: float | None = None

    def observe(self, frames: int, seconds: float) -> None:
        """Record that a task rendered ``frames`` frames in ``seconds`` (scene loads excluded)."""
        if frames <= 0 or seconds <= 0:
            return
        per_frame = seconds / frames
        if self.frame_seconds is None:
            self.frame_seconds = per_frame
        else:
            self.frame_seconds += _SMOOTHING * (per_frame - self.frame_seconds)

    def ideal(self) -> int:
        """The smallest chunk whose overhead is at most ``fraction`` of its frames' time."""
        if self.frame_seconds is None:
            return 1  # the first tasks measure the frame time
        return max(1, math.ceil(self.overhead / (self.fraction * self.frame_seconds)))

    def size(self, remaining: int, workers: int) -> int:
        """Frames for the next task, with ``remaining`` frames not yet given out."""
        tail = max(1, math.ceil(remaining / (TAIL_TASKS_PER_WORKER * max(1, workers))))
        return max(1, min(self.ideal(), tail, MAX_CHUNK))


def measure_overhead(client, rounds: int = 5) -> float:
    """Seconds a task costs besides its work: the median round trip of a no-op task (client
    to scheduler to worker and its result back), one at a time after a first one."""
    import statistics

    from luciole.farm.worker import ping

    stamp = time_key()
    client.submit(ping, pure=False, key=f"luciole-ping-{stamp}-warm").result()
    trips = []
    for i in range(rounds):
        began = _time.perf_counter()
        client.submit(ping, pure=False, key=f"luciole-ping-{stamp}-{i}").result()
        trips.append(_time.perf_counter() - began)
    return max(5e-4, statistics.median(trips))


def time_key() -> str:
    """A fresh token for task keys."""
    return f"{_time.time_ns():x}"


def _error_of(future, result) -> BaseException:
    """Why ``future`` did not finish (its exception, or the cancellation)."""
    if isinstance(result, BaseException):
        return result
    try:
        return future.exception() or RuntimeError(f"task {future.status}")
    except BaseException as exc:  # a cancelled future raises CancelledError here
        return exc


class TaskFailedError(Exception):
    """A task raised (or its workers kept dying): ``tag`` is the task's, ``error`` the cause."""

    def __init__(self, tag, error: BaseException):
        super().__init__(f"{type(error).__name__}: {error}")
        self.tag, self.error = tag, error


def run_tasks(client, next_task: Callable[[], tuple | None], window: Callable[[], int],
              in_order: bool) -> Iterator:  # fmt: skip
    """Submit tasks while fewer than ``window()`` are in flight and yield ``(tag, result)``.

    ``next_task()`` returns ``(function, args, key, tag)`` for the next task, or None when
    there is none left; results come in submission order with ``in_order``, else as tasks
    finish. A task that raises ends the run with :class:`TaskFailedError`. Unfinished tasks are
    cancelled when the caller stops early (an error, an interrupt).
    """
    from distributed import as_completed

    pending: deque = deque()  # futures, in submission order
    tags: dict = {}
    finished = as_completed()  # out of order: which future finished first
    exhausted = False

    def fill() -> None:
        nonlocal exhausted
        while not exhausted and len(pending) < max(1, window()):
            task = next_task()
            if task is None:
                exhausted = True
                return
            function, args, key, tag = task
            future = client.submit(function, *args, key=key, pure=False)
            tags[future.key] = tag
            pending.append(future)
            if not in_order:
                finished.add(future)

    try:
        fill()
        while pending:
            future = pending[0] if in_order else next(finished)
            try:
                # Fetched on this thread: as_completed(with_results=True) fetches on Dask's
                # event loop while this thread submits, and tornado's stream then failed an
                # assertion and the run hung (distributed 2026.11, seen in bench_farm.py).
                result = future.result()
            except Exception as exc:
                raise TaskFailedError(tags[future.key], _error_of(future, exc)) from exc
            pending.remove(future)
            tag = tags.pop(future.key)
            del future  # the worker may forget the result once it is here
            yield tag, result
            fill()
    finally:
        if pending:
            client.cancel(list(pending))
