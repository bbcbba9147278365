"""Polling file watcher for live reload of the scene file and the shaders.

Why polling and not inotify (watchdog): the viewer watches a handful of files, and a
``stat`` of each every quarter second costs microseconds. Polling runs on the render thread,
so a reload happens between two frames with no thread hand-off (the GL context belongs to
that thread anyway); it works the same on every file system (network shares, container
mounts and WSL drives where inotify events never arrive), and it handles editors that save
by writing a new file and renaming it over the old one, which an inotify watch on the file
itself loses. A change is reported once the file's size and modification time have stayed
the same for one more poll, so a file caught half-written is not read.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable, Iterable
from pathlib import Path

Signature = tuple[int, int] | None
"""``(mtime_ns, size)`` of a file, or None when it does not exist."""


def file_signature(path: Path) -> Signature:
    try:
        st = os.stat(path)
    except OSError:
        return None
    return (st.st_mtime_ns, st.st_size)


class FileWatcher:
    """Report files whose content changed, by polling their size and modification time.

    Parameters
    ----------
    paths : iterable of paths
        Files to watch (missing files are watched for their appearance).
    interval : float
        Seconds between two looks at the disk (default 0.25); :meth:`poll` called more often
        returns nothing in between.
    clock : callable returning seconds
        Monotonic clock (``time.monotonic`` by default; tests pass a fake one).
    """

    def __init__(
        self,
        paths: Iterable = (),
        *,
        interval: float = 0.25,
        clock: Callable[[], float] = time.monotonic,
    ):
        self.interval = float(interval)
        self._clock = clock
        self._last_poll = -float("inf")
        self._seen: dict[Path, Signature] = {}
        self._pending: dict[Path, Signature] = {}
        self.set_paths(paths)

    @property
    def paths(self) -> list[Path]:
        return list(self._seen)

    def set_paths(self, paths: Iterable) -> None:
        """Watch exactly ``paths`` from now on; files already watched keep their history."""
        new = [Path(p).resolve() for p in paths]
        self._seen = {p: self._seen.get(p, file_signature(p)) for p in new}
        self._pending = {p: s for p, s in self._pending.items() if p in self._seen}

    def poll(self, *, force: bool = False) -> list[Path]:
        """The watched files that changed and then held still since the previous look.

        Returns an empty list when called less than ``interval`` seconds after the previous
        look (unless ``force``).
        """
        now = self._clock()
        if not force and now - self._last_poll < self.interval:
            return []
        self._last_poll = now
        changed = []
        for path, seen in self._seen.items():
            current = file_signature(path)
            if path in self._pending:
                if current == self._pending[path]:  # held still for one interval: settled
                    del self._pending[path]
                    if current != seen:
                        self._seen[path] = current
                        changed.append(path)
                else:
                    self._pending[path] = current
            elif current != seen:
                self._pending[path] = current
        return changed
