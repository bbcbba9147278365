"""Per-instance buffers of the frame's batches, rewritten only where their records changed."""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import moderngl
import numpy as np

_tokens = itertools.count(1)


@dataclass
class _Entry:
    buffer: moderngl.Buffer
    token: int  # never reused, unlike GL names: vertex arrays are cached under it
    records: np.ndarray  # what the buffer holds now
    last_frame: int
    source: np.ndarray | None = None  # the read-only array last written, if it was one


class InstanceBuffers:
    """One GPU buffer of instance records per batch key, kept across frames.

    :meth:`buffer` compares the new records with the ones the buffer already holds and
    writes only the rows from the first to the last that differ (nothing for a static
    scene; a read-only array the buffer was last given is not even compared); a batch that
    grew past its buffer gets a new one, twice as large as needed.
    Buffers of batches not drawn for ``keep_frames`` frames are freed by :meth:`end_frame`,
    which calls ``on_release(token)`` so vertex arrays using them can be dropped.
    """

    def __init__(self, ctx: moderngl.Context, on_release=None, keep_frames: int = 2):
        self.ctx = ctx
        self._entries: dict[tuple, _Entry] = {}
        self._on_release = on_release or (lambda token: None)
        self._keep_frames = keep_frames
        self._frame = 0
        self.bytes_written = 0  # since creation (for tests and stats)

    def buffer(self, key: tuple, records: np.ndarray) -> tuple[moderngl.Buffer, int]:
        """The buffer holding ``records`` for batch ``key``, and its token."""
        entry = self._entries.get(key)
        if entry is not None and records is entry.source:  # a kept plan: nothing changed
            entry.last_frame = self._frame
            return entry.buffer, entry.token
        if entry is None or entry.buffer.size < records.nbytes:
            if entry is not None:
                self._release(entry)
            capacity = max(records.nbytes * 2, 256)
            entry = _Entry(self.ctx.buffer(reserve=capacity), next(_tokens), records[:0], 0)
            self._entries[key] = entry
        old = entry.records
        if old.shape != records.shape:
            self._write(entry, records, 0, len(records))
        else:
            changed = np.flatnonzero(np.any(old != records, axis=1))
            if len(changed):
                self._write(entry, records, int(changed[0]), int(changed[-1]) + 1)
        entry.last_frame = self._frame
        # A read-only array cannot change: the next frame holding it skips the comparison.
        entry.source = None if records.flags.writeable else records
        return entry.buffer, entry.token

    def _write(self, entry: _Entry, records: np.ndarray, start: int, stop: int) -> None:
        rows = records[start:stop]
        entry.buffer.write(rows.tobytes(), offset=start * records.strides[0])
        entry.records = records if not records.flags.writeable else records.copy()
        self.bytes_written += rows.nbytes

    def end_frame(self) -> None:
        """Free the buffers of batches that were not drawn lately."""
        self._frame += 1
        stale = [k for k, e in self._entries.items()
                 if self._frame - e.last_frame > self._keep_frames]  # fmt: skip
        for key in stale:
            self._release(self._entries.pop(key))

    def _release(self, entry: _Entry) -> None:
        self._on_release(entry.token)
        entry.buffer.release()

    def release(self) -> None:
        for entry in self._entries.values():
            self._release(entry)
        self._entries.clear()
