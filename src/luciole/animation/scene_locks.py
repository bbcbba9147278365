"""One frame of a scene at a time, whichever renderer draws it.

Evaluating an animation writes the values of time ``t`` into the scene's objects, and a draw
then reads them: two renderers (two threads) animating one scene at once would each draw a
mixture of both times. :func:`frame_of` serializes the evaluation and the reading of one
frame per scene, so each draw sees the scene at its own time, whatever the renderers (each
renderer's own lock only serializes its own calls).
"""

from __future__ import annotations

import contextlib
import threading
import weakref

_locks: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()
_guard = threading.Lock()


def scene_lock(scene) -> threading.RLock:
    """The lock of ``scene`` (created on first use, dropped with the scene; reentrant)."""
    with _guard:
        lock = _locks.get(scene)
        if lock is None:
            lock = _locks[scene] = threading.RLock()
        return lock


@contextlib.contextmanager
def frame_of(scene):
    """Hold ``scene`` for one frame: its evaluation at a time and everything read from it."""
    with scene_lock(scene):
        yield
