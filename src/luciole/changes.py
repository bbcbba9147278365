"""What changed in the scene graph since a frame planner last looked (pure data, no GL).

Setters report here, so a planner can keep what it computed for the last frame:

* **reshaped nodes** (:meth:`ChangeLog.changed_node`): a node whose change alters which meshes
  and lights a frame draws or how they group into batches (a child added or removed, hidden
  or shown, a mesh's geometry, material, outline or shadow flags, a light enabled) is
  appended to a log; a scene's planner rebuilds its tables only when one of the logged nodes
  is one of its own, so building or changing one scene leaves the others' tables alone.
* **structure** (:attr:`ChangeLog.structure`, a counter): what is not tied to one node: any
  value of a material (a material may be shared by many scenes), a geometry's closedness, a
  geometry transform. Every planner rebuilds when it moves.
* **motion** (:meth:`ChangeLog.moved`): a node whose transform or geometry transform changed
  is appended to a log; a planner reads the entries past its position and recomputes the
  world matrices of those nodes' subtrees only.

Each log holds at most :data:`LOG_LIMIT` entries; past that its older half is dropped, and a
planner whose position fell in the dropped part rebuilds everything (still correct, once).
Appending takes no lock (a list append is atomic); dropping and reading past a position take
the log's lock, so a planner on one thread never reads a half-dropped log while another
thread's setters append.
"""

from __future__ import annotations

import threading

#: entries kept in each log before its older half is dropped
LOG_LIMIT = 1 << 20


class NodeLog:
    """Nodes appended in order, read past a position (see the module docstring)."""

    __slots__ = ("nodes", "dropped", "_lock")

    def __init__(self):
        self.nodes: list = []
        self.dropped = 0  # entries removed from the front of ``nodes`` so far
        self._lock = threading.Lock()

    @property
    def position(self) -> int:
        """How many nodes were ever logged (a planner's bookmark)."""
        with self._lock:
            return self.dropped + len(self.nodes)

    def append(self, node) -> None:
        nodes = self.nodes
        nodes.append(node)
        if len(nodes) > LOG_LIMIT:
            with self._lock:
                if len(nodes) > LOG_LIMIT:  # another thread may have dropped them meanwhile
                    half = len(nodes) // 2
                    del nodes[:half]
                    self.dropped += half

    def since(self, position: int) -> tuple[list | None, int]:
        """The nodes logged since ``position`` (repeats possible), or None when the log no
        longer reaches back that far, and the position after them."""
        with self._lock:
            start = position - self.dropped
            if start < 0:
                return None, self.dropped + len(self.nodes)
            nodes = self.nodes[start:]
            return nodes, position + len(nodes)


class ChangeLog:
    """The structure counter, the reshaped nodes and the motion log (one, :data:`CHANGES`,
    for all scenes)."""

    __slots__ = ("structure", "motion", "reshaped")

    def __init__(self):
        self.structure = 0
        self.motion = NodeLog()  # nodes whose local or geometry transform changed
        self.reshaped = NodeLog()  # nodes whose change alters what their scene draws

    @property
    def position(self) -> int:
        """How many moves were ever logged (a planner's bookmark)."""
        return self.motion.position

    def moved(self, node) -> None:
        """Log that ``node``'s transform (or geometry transform) changed."""
        self.motion.append(node)

    def moved_since(self, position: int) -> list | None:
        """The nodes moved since ``position`` (repeats possible), or None when the log no
        longer reaches back that far."""
        return self.motion.since(position)[0]

    def changed_node(self, node) -> None:
        """Log that ``node``'s change alters which meshes its scene draws or how they
        batch (see the module docstring)."""
        self.reshaped.append(node)

    def changed_structure(self) -> None:
        self.structure += 1


CHANGES = ChangeLog()
