"""Object ids: the number each mesh writes into the ``id`` output (0 is the background).

Every mesh gets an id when it is created, unique in the process (1, 2, 3, ... in creation
order); ``mesh.object_id = n`` sets one of your own (several meshes may share an id on
purpose: one id per class of object). Ids are unsigned 32-bit integers, 1 to 4294967295.

Creation order depends on what the process did before (a notebook cell run twice, a worker
that loaded other scenes), so :func:`number_objects` renumbers the meshes whose id was not
set, in scene order, when a scene file or script is loaded: a scene loaded from a file has
the same ids in every process.
"""

from __future__ import annotations

import itertools
import numbers
import threading

import numpy as np

from luciole.errors import ValidationError

#: the largest object id (the id output is uint32)
MAX_OBJECT_ID = 2**32 - 1

_counter = itertools.count(1)
_counter_lock = threading.Lock()


def next_object_id() -> int:
    """A fresh id, unique among the meshes created by this process (wraps past the maximum)."""
    with _counter_lock:
        return (next(_counter) - 1) % MAX_OBJECT_ID + 1


def check_object_id(value, where: str = "Mesh.object_id") -> int:
    """``value`` as an int in 1 .. :data:`MAX_OBJECT_ID`, else :class:`ValidationError`."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        raise ValidationError(
            f"{where}: expected a whole number 1 to {MAX_OBJECT_ID}, got {value!r}"
        )
    number = int(value)
    if number == 0:
        raise ValidationError(f"{where}: 0 is the background's id; use 1 to {MAX_OBJECT_ID}")
    if not 1 <= number <= MAX_OBJECT_ID:
        raise ValidationError(
            f"{where}: expected 1 to {MAX_OBJECT_ID} (an unsigned 32-bit id), got {number}"
        )
    return number


class ObjectIdentified:
    """``object_id`` for the drawn nodes that are not meshes (points, emitters, sprites,
    lines, dynamic systems): the number they write into the ``id`` output."""

    def _init_object_id(self, object_id: int | None) -> None:
        self._object_id = next_object_id()
        self._object_id_set = False
        if object_id is not None:
            self.object_id = object_id

    @property
    def object_id(self) -> int:
        """The id written into the ``id`` output: 1 to 4294967295 (0 is the background);
        unique by default, numbered in scene order after the meshes when a scene file or
        script is loaded (see :func:`number_objects`)."""
        return self._object_id

    @object_id.setter
    def object_id(self, value: int) -> None:
        self._object_id = check_object_id(value, f"{type(self).__name__}.object_id")
        self._object_id_set = True

    @property
    def object_id_is_set(self) -> bool:
        """Whether :attr:`object_id` was set (rather than given by default)."""
        return self._object_id_set


def number_objects(root) -> None:
    """Give the meshes under ``root`` whose id was never set the ids 1, 2, 3, ... in scene
    order (parents before children), then the other drawn nodes (points, emitters, sprites,
    lines, dynamic systems) the next ones, skipping the ids set explicitly under ``root``.

    Loading a scene file or script calls this, so the ids do not depend on how many meshes
    the process created before (the meshes' ids do not depend on the other nodes either).
    """
    from luciole.scene.mesh import Mesh

    nodes = list(root.traverse())
    meshes = [node for node in nodes if isinstance(node, Mesh)]
    meshes += [node for node in nodes if isinstance(node, ObjectIdentified)]
    taken = {mesh.object_id for mesh in meshes if mesh.object_id_is_set}
    candidates = (n for n in itertools.count(1) if n not in taken)
    for mesh in meshes:
        if not mesh.object_id_is_set:
            mesh._object_id = next(candidates)
