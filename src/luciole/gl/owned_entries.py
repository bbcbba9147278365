"""The lifetime shared by the GPU caches: entries keyed by an object's id, each holding a
weak reference to its owner (``entry.owner()``) and freed once the owner no longer exists."""

from __future__ import annotations


class OwnedEntries:
    """Base of the geometry, texture and cube-texture caches: ``self._entries`` maps an
    owner's id to an entry with ``owner`` (a weak reference) and ``release()``; each
    subclass creates it, typed with its own entry class."""

    _entries: dict

    def collect_garbage(self) -> None:
        """Free the GL objects of owners that no longer exist."""
        for key in [k for k, e in self._entries.items() if e.owner() is None]:
            self._entries.pop(key).release()

    def release(self) -> None:
        """Free every GL object of the cache."""
        for entry in self._entries.values():
            entry.release()
        self._entries.clear()
