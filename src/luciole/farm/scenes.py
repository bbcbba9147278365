"""How a scene reaches the worker processes: by its file, or pickled.

* A **scene file** (``.toml``, or a ``.py`` scene script) crosses as its absolute path: each
  worker loads it itself with :func:`luciole.io.scene_file.load_scene`, once, and keeps it
  (:mod:`luciole.farm.worker`). The file and the mesh and texture files it names must be
  readable at that path on every worker (the same machine, or shared storage). When the
  client knows the file's SHA-256 (``luciole video`` does), a worker that reads a different
  file fails the run instead of rendering another scene.
* A **Scene built in Python** crosses pickled, with everything it holds (geometry arrays,
  texture images, materials, animation tracks): the client pickles it once and Dask sends
  the bytes to each worker once (``scatter``), which unpickles it once. No shared storage is
  needed. TOML cannot hold what Python scenes hold (vertex arrays, images, custom material
  classes), which is why the serialized form is pickle and not a generated scene file; like
  everything Dask runs, it is for clusters you trust. An object pickle cannot send (a lambda,
  an open file, a lock) is named in the error, with where it hangs in the scene.

Without a cluster (serial) a Scene object is rendered as it is, not copied.
"""

from __future__ import annotations

import hashlib
import os
import pickle
from dataclasses import dataclass
from pathlib import Path

from luciole.errors import ValidationError

PICKLE_PROTOCOL = 5


@dataclass(frozen=True)
class SceneSource:
    """What a task says about its scene.

    Attributes
    ----------
    kind : {"file", "data", "object"}
        A scene file path, pickled bytes (sent beside the task), or the object itself (only
        in this process).
    key : str
        Identifies the scene in a worker's cache.
    path : str or None
        The scene file (absolute), for ``"file"``; else None.
    sha256 : str or None
        The content hash the client saw (file) or of the pickled bytes (data).
    label : str
        How messages name the scene.
    """

    kind: str
    key: str
    path: str | None = None
    sha256: str | None = None
    label: str = "the scene"


def file_source(path, sha256: str | None = None) -> SceneSource:
    """The source of the scene file at ``path`` (not read here: the workers read it)."""
    absolute = os.path.abspath(os.fspath(path))
    return SceneSource("file", f"file:{absolute}", absolute, sha256, os.fspath(path))


def file_sha256(path) -> str | None:
    """The SHA-256 of the file at ``path``, or None when this process cannot read it."""
    try:
        return hashlib.sha256(Path(path).read_bytes()).hexdigest()
    except OSError:
        return None


def object_source(scene) -> SceneSource:
    """The source of a Scene object rendered in this process (no copy)."""
    return SceneSource("object", f"object:{id(scene)}", label=_scene_label(scene))


def pickled(scene, camera=None) -> tuple[SceneSource, bytes]:
    """Pickle ``scene`` (and the ``camera`` it renders with, None: its own) for the workers;
    returns its source and the bytes.

    Raises
    ------
    ValidationError
        When something in the scene cannot be pickled, naming the object and where it is.
    """
    try:
        data = pickle.dumps((scene, camera), protocol=PICKLE_PROTOCOL)
    except Exception as exc:  # pickle raises TypeError, AttributeError, PicklingError...
        raise ValidationError(unpicklable_message(scene, exc)) from None
    digest = hashlib.sha256(data).hexdigest()
    return SceneSource("data", f"data:{digest}", sha256=digest, label=_scene_label(scene)), data


def unpicklable_message(scene, error: Exception) -> str:
    """Why ``scene`` cannot be sent to the workers: the first object found that pickle
    refuses, named by its place in the scene (``node 'lamp' (PointLight).callback``)."""
    for node in scene.traverse():
        for name, value in _fields(node):
            where = _find_unpicklable(value, f"{_node_label(node)}.{name}", depth=3)
            if where is not None:
                path, culprit, reason = where
                return (
                    f"{_scene_label(scene)} cannot be sent to the render workers: {path} holds "
                    f"{_describe(culprit)}, which pickle cannot serialize ({reason}); remove "
                    "it from the scene, or render from a scene file"
                )
    return (
        f"{_scene_label(scene)} cannot be sent to the render workers: pickle failed "
        f"({type(error).__name__}: {error}); render from a scene file instead"
    )


def _fields(obj):
    """The attributes of ``obj`` to look into (its links in the tree excluded)."""
    state = getattr(obj, "__dict__", None)
    if not isinstance(state, dict):
        return []
    return [(k.lstrip("_"), v) for k, v in state.items() if k not in ("_parent", "_children")]


def _find_unpicklable(value, path: str, depth: int):
    """``(path, object, reason)`` of an object under ``value`` that pickle refuses, or None."""
    try:
        pickle.dumps(value, protocol=PICKLE_PROTOCOL)
        return None
    except Exception as exc:
        reason = f"{type(exc).__name__}: {exc}"
    if depth > 0:
        items = list(value.items()) if isinstance(value, dict) else []
        if isinstance(value, (list, tuple)):
            items = list(enumerate(value))
        nested = [(f"{path}[{k!r}]", v) for k, v in items]
        nested += [(f"{path}.{k}", v) for k, v in _fields(value)]
        for sub_path, sub in nested:
            found = _find_unpicklable(sub, sub_path, depth - 1)
            if found is not None:
                return found
    return path, value, reason


def _describe(value) -> str:
    name = getattr(value, "__qualname__", None)
    if name is not None:
        return f"{type(value).__name__} {name}"
    return f"a {type(value).__name__}"


def _node_label(node) -> str:
    name = f" {node.name!r}" if isinstance(node.name, str) and node.name else ""
    return f"{'the scene' if node.parent is None else 'node'}{name} ({type(node).__name__})"


def _scene_label(scene) -> str:
    name = getattr(scene, "name", None)
    return f"scene {name!r}" if isinstance(name, str) and name else "the scene"


def node_path(scene, node) -> tuple[int, ...] | None:
    """The child indices from ``scene`` down to ``node``, or None when it is not in the tree."""
    path: list[int] = []
    while node is not scene:
        parent = getattr(node, "parent", None)
        if parent is None:
            return None
        path.append(next(i for i, child in enumerate(parent.children) if child is node))
        node = parent
    return tuple(reversed(path))


def node_at(scene, path: tuple[int, ...]):
    """The node reached from ``scene`` by :func:`node_path`'s indices."""
    node = scene
    for i in path:
        node = node.children[i]
    return node


def check_scene_argument(scene) -> None:
    """Refuse what is neither a scene file path nor a Scene, naming it."""
    from luciole.scene import Scene

    if isinstance(scene, (str, os.PathLike, Scene)):
        return
    raise ValidationError(
        f"scene: expected a scene file path or a luciole Scene, got {type(scene).__name__}"
    )
