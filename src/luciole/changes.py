"""What changed in the scene graph since a frame planner last looked (pure data, no GL).

Setters report here, so a planner can keep what it computed for the last frame:

* **structure** (:attr:`ChangeLog.structure`, a counter): anything that changes which meshes
  and lights a frame draws or how they group into batches: a node added, removed, hidden or
  shown, a mesh's geometry, material, outline or shadow flags, a light enabled, any value of
  a material. The planner keeps its tables while the counter stays the same.
* **motion** (:meth:`ChangeLog.moved`): a node whose transform or geometry transform changed
  is appended to a log; a planner reads the entries past its position and recomputes the
  world matrices of those nodes' subtrees only.

The log holds at most :data:`LOG_LIMIT` entries; past that its older half is dropped, and a
planner whose position fell in the dropped part rebuilds everything (still correct, once).
"""

from __future__ import annotations

#: entries kept in the motion log before its older half is dropped
LOG_LIMIT = 1 << 20


class ChangeLog:
    """The structure counter and the motion log (one, :data:`CHANGES`, for all scenes)."""

    __slots__ = ("structure", "nodes", "dropped")

    def __init__(self):
        self.structure = 0
        self.nodes: list = []  # nodes whose local or geometry transform changed, in order
        self.dropped = 0  # entries removed from the front of ``nodes`` so far

    @property
    def position(self) -> int:
        """How many moves were ever logged (a planner's bookmark)."""
        return self.dropped + len(self.nodes)

    def moved(self, node) -> None:
        """Log that ``node``'s transform (or geometry transform) changed."""
        nodes = self.nodes
        nodes.append(node)
        if len(nodes) > LOG_LIMIT:
            half = len(nodes) // 2
            del nodes[:half]
            self.dropped += half

    def moved_since(self, position: int) -> list | None:
        """The nodes moved since ``position`` (repeats possible), or None when the log no
        longer reaches back that far."""
        start = position - self.dropped
        return None if start < 0 else self.nodes[start:]

    def changed_structure(self) -> None:
        self.structure += 1


CHANGES = ChangeLog()
