"""Per-instance buffers of the frame's batches, rewritten only where their records changed.

A batch of meshes has one buffer of interleaved records
(:data:`luciole.render.batching.INSTANCE_FORMAT`); an InstancedMesh has a buffer per stream
(:class:`~luciole.render.instanced_items.InstanceStreams`), bound attribute by attribute
(:class:`StreamBinding`) and written where the stream's version says it changed.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import moderngl
import numpy as np

from luciole.render.instanced_items import STREAM_FORMATS, InstanceStreams

_tokens = itertools.count(1)


@dataclass
class _Entry:
    buffer: moderngl.Buffer
    token: int  # never reused, unlike GL names: vertex arrays are cached under it
    records: np.ndarray  # what the buffer holds now
    last_frame: int
    source: np.ndarray | None = None  # the read-only array last written, if it was one


#: a divisor no instance count reaches: the attribute is the same for every instance
_CONSTANT = 0x7FFFFFFF


class StreamBinding:
    """The GPU buffers of one InstancedMesh's streams for one batch key, and how they bind.

    :meth:`attach` points a vertex array's instance attributes at the streams, from instance
    ``first`` on (so a run of blocks draws with ``gl_InstanceID`` from 0): GL 3.3 has no
    base-instance draw, so a run is drawn by moving the attribute offsets.
    """

    def __init__(self, ctx: moderngl.Context):
        self.ctx = ctx
        self.token = next(_tokens)
        self.buffers: dict[str, moderngl.Buffer] = {}
        self.written: dict[str, tuple] = {}  # stream -> (streams, version, rows) held
        self.item = ctx.buffer(reserve=4)
        self.item_value: float | None = None
        self.last_frame = 0
        self._generation = 0  # grows when a buffer is replaced (vertex arrays bind again)

    def update(self, streams: InstanceStreams, item: int) -> int:
        """Write what changed in ``streams`` since this binding last held them; returns the
        bytes written."""
        written = 0
        for name in ("placement", "translation", "rows"):
            array = getattr(streams, name)
            if array is None:
                continue
            version = (streams, streams.versions[name], len(array))  # held: ids stay unique
            held = self.written.get(name)
            if held is not None and held[0] is streams and held[1:] == version[1:]:
                continue
            buffer = self.buffers.get(name)
            if buffer is None or buffer.size < max(array.nbytes, 4):
                if buffer is not None:
                    buffer.release()
                buffer = self.buffers[name] = self.ctx.buffer(reserve=max(array.nbytes, 4))
                held = None
                self._generation += 1  # vertex arrays point at the old buffer
            if held is not None and held[0] is streams and held[1:] == (version[1] - 1, version[2]):
                start, stop = streams.changed[name]  # only what the last change touched
            else:
                start, stop = 0, len(array)
            if stop > start:
                rows = np.ascontiguousarray(array[start:stop])
                buffer.write(rows, offset=start * array.strides[0])
                written += rows.nbytes
            self.written[name] = version
        if self.item_value != item:
            self.item.write(np.float32(item).tobytes())
            self.item_value = item
        return written

    def attach(self, vao: moderngl.VertexArray, program: moderngl.Program,
               first: int = 0) -> None:  # fmt: skip
        """Bind the instance attributes of ``vao`` (of ``program``) from instance ``first``."""
        bound = (self.token, self._generation, first)
        if vao.extra == bound:
            return
        for name, attributes in STREAM_FORMATS.items():
            buffer = self.buffers.get(name)
            if buffer is None:
                continue
            stride = sum(size for _, _, size in attributes) * 4
            offset = 0
            for attribute, column, size in attributes:
                member = program.get(attribute, None)
                if member is not None:
                    vao.bind(member.location + column, "f", buffer, f"{size}f",
                             offset=first * stride + offset, stride=stride, divisor=1)  # fmt: skip
                offset += size * 4
        member = program.get("i_item", None)
        if member is not None:
            vao.bind(member.location, "f", self.item, "1f", stride=4, divisor=_CONSTANT)
        vao.extra = bound

    def release(self) -> None:
        for buffer in self.buffers.values():
            buffer.release()
        self.item.release()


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
        self._streams: dict[tuple, StreamBinding] = {}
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

    def streams(self, key: tuple, streams: InstanceStreams, item: int) -> tuple:
        """``(binding, token)`` of an InstancedMesh's streams for batch ``key``, its buffers
        written where the streams changed (see :class:`StreamBinding`)."""
        binding = self._streams.get(key)
        if binding is None:
            binding = self._streams[key] = StreamBinding(self.ctx)
        self.bytes_written += binding.update(streams, item)
        binding.last_frame = self._frame
        return binding, binding.token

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
        stale = [k for k, b in self._streams.items()
                 if self._frame - b.last_frame > self._keep_frames]  # fmt: skip
        for key in stale:
            binding = self._streams.pop(key)
            self._on_release(binding.token)
            binding.release()

    def _release(self, entry: _Entry) -> None:
        self._on_release(entry.token)
        entry.buffer.release()

    def release(self) -> None:
        for entry in self._entries.values():
            self._release(entry)
        self._entries.clear()
        for binding in self._streams.values():
            self._on_release(binding.token)
            binding.release()
        self._streams.clear()
