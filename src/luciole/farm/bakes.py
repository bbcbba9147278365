"""Dynamic systems baked once by the client and shipped to the workers with a scene file.

A scene file crosses to the workers as its path, and each worker loads it; a
:class:`~luciole.dynamics.DynamicSystem` loaded from it would then be simulated from time 0
by every worker (the same frames, the work done once per worker). So when a farmed scene
file holds dynamic systems, the client loads it once, simulates each system up to the last
time the run needs (:meth:`~luciole.dynamics.DynamicSystem.bake`) and sends the bakes beside
the path (scattered once, like a pickled scene); a worker installs them
(:meth:`~luciole.dynamics.DynamicSystem.use_bake`) right after loading the file. A frame
past the bake's end continues from the state the bake keeps, which is the state a simulation
from 0 reaches, so the frames are the same either way.
"""

from __future__ import annotations

import hashlib
import pickle
from pathlib import Path

from luciole.farm.scenes import PICKLE_PROTOCOL, SceneSource, file_source, node_at, node_path

#: a file without this text holds no dynamics section or script (checked before loading)
_MARKERS = (b"dynamics", b"DynamicSystem")


def dynamics_bakes(scene, until: float) -> list[tuple[tuple[int, ...], object]]:
    """``(node path, bake)`` of every DynamicSystem under ``scene``, simulated to ``until``
    seconds (its whole duration when the scene loops: times wrap into it)."""
    from luciole.dynamics import DynamicSystem

    duration = getattr(scene, "duration", None)
    horizon = float(duration) if duration else max(float(until), 0.0)
    return [(node_path(scene, node), node.bake(horizon)) for node in scene.traverse()
            if isinstance(node, DynamicSystem) and node.particle_count]  # fmt: skip


def baked_file_source(path, sha256: str | None, until: float,
                      scene=None) -> tuple[SceneSource, bytes | None]:  # fmt: skip
    """The source of the scene file at ``path`` and, when it holds dynamic systems, the
    pickled bakes to send beside it (else None). ``scene``: the file already loaded here."""
    source = file_source(path, sha256)
    if scene is None:
        try:
            text = Path(path).read_bytes()
        except OSError:
            return source, None  # the workers say what is wrong with the path
        if not any(marker in text for marker in _MARKERS):
            return source, None
        from luciole.io.scene_file import load_scene

        scene = load_scene(path).scene
    bakes = dynamics_bakes(scene, until)
    if not bakes:
        return source, None
    data = pickle.dumps(bakes, protocol=PICKLE_PROTOCOL)
    digest = hashlib.sha256(data).hexdigest()
    keyed = SceneSource("file", f"{source.key}#bakes:{digest}", source.path, source.sha256,
                        source.label)  # fmt: skip
    return keyed, data


def install_bakes(scene, data: bytes) -> None:
    """Give the DynamicSystems of a freshly loaded ``scene`` the bakes of ``data``."""
    for path, bake in pickle.loads(data):
        node_at(scene, path).use_bake(bake)
